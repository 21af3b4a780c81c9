// Drive cycles as the API and the CLI take them: JSON, CSV or the EPA two-header text,
// picked by content (codec::CycleFromText), then the canonical JSON.
#include "server/codec/model_json.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = hevcal::fuzz::Text(data, size);
  for (int parser = 0; parser < 3; ++parser) {
    const auto cycle = parser == 0   ? hevcal::codec::CycleFromText(text, "fuzz")
                       : parser == 1 ? hevcal::codec::CycleFromCsv(text, "fuzz")
                                     : hevcal::codec::CycleFromEpaText(text, "fuzz");
    if (!cycle.ok()) {
      hevcal::fuzz::CheckError(cycle.status());
      continue;
    }
    FUZZ_CHECK(cycle->size() >= 2);
    const nlohmann::json canonical = hevcal::codec::CycleToJson(*cycle);
    hevcal::fuzz::CheckDocument(canonical);
    FUZZ_CHECK(hevcal::codec::CycleFromJson(canonical).ok());
  }
  return 0;
}
