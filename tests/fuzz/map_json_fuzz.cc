// Map documents (engine, motor, battery) through what POST /api/v1/maps/{kind}/{name} runs:
// the strict parse, the codec, the core factory and the canonical form. The first byte
// picks the kind.
#include "server/codec/json_parse.h"
#include "server/service/catalog.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static constexpr const char* kKinds[] = {"engine", "motor", "battery"};
  const char* kind = kKinds[data[0] % 3];
  const auto parsed = hevcal::codec::ParseJson(hevcal::fuzz::Text(data + 1, size - 1));
  if (!parsed.ok()) return 0;
  const auto canonical = hevcal::service::CanonicalMap(kind, "", *parsed);
  if (!canonical.ok()) {
    hevcal::fuzz::CheckError(canonical.status());
    return 0;
  }
  hevcal::fuzz::CheckDocument(*canonical);
  // The canonical form is a fixed point: stored content read again gives the same bytes.
  const auto again = hevcal::service::CanonicalMap(kind, "", *canonical);
  FUZZ_CHECK(again.ok());
  FUZZ_CHECK(hevcal::service::CanonicalBytes(*again) == hevcal::service::CanonicalBytes(*canonical));
  return 0;
}
