// The CSV tables of map uploads: 2-D grids with a corner cell naming both axes
// (codec::ParseGridCsv) and 1-D tables with a header row (codec::ParseTableCsv).
#include "server/codec/map_form.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = hevcal::fuzz::Text(data, size);
  const auto grid = hevcal::codec::ParseGridCsv(text);
  if (grid.ok()) {
    FUZZ_CHECK(grid->values.size() == grid->rows.size());
    for (const auto& row : grid->values) FUZZ_CHECK(row.size() == grid->cols.size());
  } else {
    hevcal::fuzz::CheckError(grid.status());
  }
  const auto table = hevcal::codec::ParseTableCsv(text);
  if (table.ok()) {
    FUZZ_CHECK(table->columns.size() == table->names.size());
    for (const auto& column : table->columns) FUZZ_CHECK(column.size() == table->columns.front().size());
  } else {
    hevcal::fuzz::CheckError(table.status());
  }
  return 0;
}
