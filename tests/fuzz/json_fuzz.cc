// codec::ParseJson, the strict parser every JSON body and file goes through: it accepts
// exactly what nlohmann accepts minus duplicate keys and deep nesting, and what it
// accepts serializes back to the same document.
#include "server/codec/json_parse.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using hevcal::fuzz::Text;
  const std::string_view text = Text(data, size);
  const auto parsed = hevcal::codec::ParseJson(text);
  const nlohmann::json reference = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!parsed.ok()) {
    hevcal::fuzz::CheckError(parsed.status());
    FUZZ_CHECK(!parsed.status().Pointer().empty());
    return 0;
  }
  FUZZ_CHECK(!reference.is_discarded());
  FUZZ_CHECK(*parsed == reference);
  hevcal::fuzz::CheckDocument(*parsed);
  return 0;
}
