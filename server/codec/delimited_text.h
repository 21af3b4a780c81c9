// A tolerant reader for delimited text tables (CSV, TSV, semicolon files) as test cells,
// spreadsheets, FASTSim and published cycle tables write them.
//
// Accepted:
// - UTF-8 with or without a byte-order mark (UTF-16 is refused with a message); CRLF or LF.
// - Separators: tab, ';' or ',', detected from the first 20 non-blank, non-comment lines
//   (the one found in the most lines; ties prefer tab, then ';').
// - Decimal commas when the separator is not ',' ("12,5"); a cell with both '.' and ','
//   is not a number.
// - RFC 4180 quoting ("a, b", "say ""x""", line breaks inside quotes); spaces around
//   unquoted cells are trimmed.
// - Blank lines and lines of separators only are skipped; lines starting with '#' are
//   comments (their text is kept in DelimitedTable::comments, e.g. "step_s: 0.1").
// - The header is the last text line before the first line of numbers (a line most of
//   whose non-empty cells are numbers); title lines above it are ignored. A header cell carries its unit as "speed [km/h]", "speed (km/h)",
//   "speed / km/h" or "Speed, mph"; a units row right under the header (every non-empty
//   cell a known unit or bracketed, "[s]") gives the units of the columns whose header
//   has none.
// - Data rows with fewer cells than the header (the missing cells are empty); empty cells,
//   "nan" and "NaN" are missing values (NaN). Cells that are not numbers are remembered
//   per column: a column of text (a phase name, a mode) is no error until its numbers
//   are asked for (Numbers()).
// Refused: no header line, a data row with more non-empty cells than the header, more
// than max_columns columns, or more cells than max_cells_per_byte × the input size
// (short rows must not make the table much larger than its text).
//
// Errors name the line and column: "line 12, speed_kph: not a number ('12.3.4')",
// "line 40: 7 cells, the header (line 2) has 5".
//
// Value types and free functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_DELIMITED_TEXT_H_
#define HEVCAL_SERVER_CODEC_DELIMITED_TEXT_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"

namespace hevcal::codec {

struct DelimitedOptions {
  size_t max_columns = 4096;
  size_t max_cells_per_byte = 2;
};

struct DelimitedColumn {
  std::string header;            // the header cell as written ("speed [km/h]")
  std::string name;              // without its unit ("speed")
  std::string unit;              // "km/h"; "" when neither the header nor a units row gives one
  std::vector<double> values;    // one per data row; NaN where the cell is empty
  int bad_line = 0;              // the first line whose cell is not a number (0: none)
  std::string bad_text;          // that cell
};

struct DelimitedTable {
  char separator = ',';
  bool decimal_comma = false;    // some cell used ',' as its decimal separator
  int header_line = 0;           // 1-based
  int units_line = 0;            // 0 when there is no units row
  std::vector<DelimitedColumn> columns;
  std::vector<int> row_lines;    // the 1-based line of each data row
  std::vector<std::string> comments;

  size_t rows() const { return row_lines.size(); }
  // The first column whose name or header equals `name` (ASCII case-insensitive); -1 if none.
  int Find(std::string_view name) const;
  // How messages name a column: its header cell, or "column 3" when that is empty.
  std::string ColumnLabel(size_t column) const;
  // The column's values; kInvalidArgument "line 12, speed_kph: not a number ('x')" when a
  // cell of it is text.
  Result<const std::vector<double>*> Numbers(size_t column) const;
};

Result<DelimitedTable> ParseDelimitedText(std::string_view bytes, const DelimitedOptions& options = {});

// "speed [km/h]" → {"speed", "km/h"}; also "(km/h)", " / km/h" and ", mph" forms.
struct NameAndUnit {
  std::string name;
  std::string unit;
};
NameAndUnit SplitHeaderUnit(std::string_view header);

// A number cell: "12.5", "+1e3", "12,5" (when decimal_comma is allowed); nullopt for
// anything else. Empty, "nan" and "NaN" give NaN.
std::optional<double> ParseNumberCell(std::string_view cell, bool allow_decimal_comma, bool* used_comma = nullptr);

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_DELIMITED_TEXT_H_
