// Test-run uploads (POST /api/v1/testruns: a `meta` JSON part and a `file` part): the
// first line of the input is the meta JSON (testcell::TestRunMetaFromJson, then written
// back and read again), the rest the file — CSV or TSV text, or MDF4 when it starts like
// one — decoded with that mapping (testcell::DecodeMeasuredFile): channel picking and
// guessing, unit conversion, plausibility limits, time order.
#include "server/codec/json_parse.h"
#include "server/testcell/measured_file.h"
#include "server/testcell/testrun_meta.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/measured_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = hevcal::fuzz::Text(data, size);
  const std::size_t eol = text.find('\n');
  const std::string_view meta_text = eol == std::string_view::npos ? std::string_view("{}") : text.substr(0, eol);
  const std::string_view file = eol == std::string_view::npos ? text : text.substr(eol + 1);
  hevcal::testcell::TestRunMeta meta;
  if (const auto parsed = hevcal::codec::ParseJson(meta_text); parsed.ok()) {
    auto read = hevcal::testcell::TestRunMetaFromJson(*parsed);
    if (!read.ok()) {
      hevcal::fuzz::CheckError(read.status());
      return 0;
    }
    const nlohmann::json written = hevcal::testcell::TestRunMetaToJson(*read);
    hevcal::fuzz::CheckDocument(written);
    const auto again = hevcal::testcell::TestRunMetaFromJson(written);
    FUZZ_CHECK(again.ok());
    FUZZ_CHECK(hevcal::testcell::TestRunMetaToJson(*again) == written);
    meta = std::move(read).value();
  }
  const auto decoded = hevcal::testcell::DecodeMeasuredFile(file, meta);
  if (!decoded.ok()) {
    hevcal::fuzz::CheckError(decoded.status());
    return 0;
  }
  hevcal::fuzz::CheckMeasuredRun(decoded->run);
  FUZZ_CHECK(decoded->format == "csv" || decoded->format == "mf4");
  const auto guessed = hevcal::testcell::GuessChannels(decoded->channels);
  for (const auto& [key, channel] : guessed) FUZZ_CHECK(!channel.empty());
  return 0;
}
