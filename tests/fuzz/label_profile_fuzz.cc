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
#include "tests/fuzz/tiny_calibration.h"

namespace {

const hevcal::exports::CalibrationExport& Calibration() {
  static const hevcal::exports::CalibrationExport calibration = [] {
    auto input =
        hevcal::exports::CalibrationExportFromJson(nlohmann::json::parse(hevcal::fuzz::kTinyCalibration), "fuzz", 1);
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
