// Vehicle documents with inline maps: the codec and Vehicle::Create, then the contract JSON
// written back (what a stored vehicle becomes) read again.
#include "server/codec/json_parse.h"
#include "server/codec/model_json.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parsed = hevcal::codec::ParseJson(hevcal::fuzz::Text(data, size));
  if (!parsed.ok()) return 0;
  const auto spec = hevcal::codec::VehicleFromJson(*parsed);
  if (!spec.ok()) {
    hevcal::fuzz::CheckError(spec.status());
    return 0;
  }
  const auto vehicle = hevcal::Vehicle::Create(*spec);
  if (!vehicle.ok()) {
    hevcal::fuzz::CheckError(vehicle.status());
    return 0;
  }
  const nlohmann::json written = hevcal::codec::VehicleToJson(*spec);
  hevcal::fuzz::CheckDocument(written);
  FUZZ_CHECK(hevcal::codec::VehicleModelFromJson(written).ok());
  return 0;
}
