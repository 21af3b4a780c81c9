// Label profiles (POST /api/v1/profiles/{name}): the strict parse, the codec and its
// validation, the canonical form read back as itself, then a small calibration exported
// in every format under the profile — the encodings, conversions, addresses and label
// templates of an outside document drive the DCM, CDFX, A2L and C writers, which must give
// bytes or an error naming the field, never a crash.
#include "server/codec/json_parse.h"
#include "server/codec/label_profile_json.h"
#include "server/export/calibration_export.h"
#include "server/export/export_input.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

// A 4-gear 2-D schedule, 3 APP × 4 speed points, with a never-shift cell.
constexpr std::string_view kCalibration = R"({"app_pct":[0.0,50.0,100.0],
 "downshift_kph":[[[19.85,19.85,19.85],[25.0,25.0,38.5],[29.0,29.0,61.9]]],
 "gear_map":[[[1,4,4,4],[1,4,4,4],[1,2,3,4]]],"gears":4,"kind":"shift_schedule",
 "params":{"app_pct":[0.0,50.0,100.0],"current_saturation_a":45.0,"hysteresis_kph":5.0,
  "soc_pct":[30.0,40.0],"soc_sigma_pct":2.5,"soc_target_pct":35.0,"speed_kph":[0.0,30.0,60.0,90.0],
  "weight_efficiency":0.5,"weight_power_loss":0.5},
 "soc_dependent":false,"soc_pct":[35.0],"source":{"vehicle":{"name":"tiny"}},
 "speed_kph":[0.0,30.0,60.0,90.0],
 "upshift_kph":[[[null,24.85,24.85],[30.0,30.0,43.5],[30.0,30.0,66.9]]]})";

const hevcal::exports::CalibrationExport& Calibration() {
  static const hevcal::exports::CalibrationExport calibration = [] {
    auto input = hevcal::exports::CalibrationExportFromJson(nlohmann::json::parse(kCalibration), "fuzz", 1);
    FUZZ_CHECK(input.ok());
    return std::move(input).value();
  }();
  return calibration;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parsed = hevcal::codec::ParseJson(hevcal::fuzz::Text(data, size));
  if (!parsed.ok()) return 0;
  const auto profile = hevcal::codec::LabelProfileFromJson(*parsed);
  if (!profile.ok()) {
    hevcal::fuzz::CheckError(profile.status());
    return 0;
  }
  FUZZ_CHECK(hevcal::codec::ValidateLabelProfile(*profile).ok());
  const nlohmann::json canonical = hevcal::codec::LabelProfileToJson(*profile);
  hevcal::fuzz::CheckDocument(canonical);
  const auto again = hevcal::codec::LabelProfileFromJson(canonical);
  FUZZ_CHECK(again.ok());
  FUZZ_CHECK(hevcal::codec::LabelProfileToJson(*again) == canonical);
  hevcal::exports::ExportOptions options;
  options.profile = &*profile;
  for (const auto format : hevcal::exports::kAllExportFormats) {
    const auto bytes = hevcal::exports::Export(Calibration(), format, options);
    if (bytes.ok()) {
      FUZZ_CHECK(!bytes->empty());
    } else {
      hevcal::fuzz::CheckError(bytes.status());
    }
  }
  return 0;
}
