// Calibration and schedule documents as POST /api/v1/calibrations/{name} takes them: the
// strict parse, the codec (schedule, shift logic, torque split), the canonical form read
// back, and every export format of what would be stored.
#include "server/codec/calibration_json.h"
#include "server/codec/json_parse.h"
#include "server/export/calibration_export.h"
#include "server/export/export_input.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parsed = hevcal::codec::ParseJson(hevcal::fuzz::Text(data, size));
  if (!parsed.ok()) return 0;
  const auto document = hevcal::codec::CalibrationDocumentFromJson(*parsed);
  if (!document.ok()) {
    hevcal::fuzz::CheckError(document.status());
    return 0;
  }
  const nlohmann::json canonical =
      hevcal::codec::CalibrationToJson(document->calibration, document->source, document->schedule_params);
  hevcal::fuzz::CheckDocument(canonical);
  const auto again = hevcal::codec::CalibrationDocumentFromJson(canonical);
  FUZZ_CHECK(again.ok());
  FUZZ_CHECK(hevcal::codec::CalibrationToJson(again->calibration, again->source, again->schedule_params) ==
             canonical);
  const auto input = hevcal::exports::CalibrationExportFromJson(canonical, "fuzz", 1);
  FUZZ_CHECK(input.ok());
  for (const auto format : {hevcal::exports::ExportFormat::kJson, hevcal::exports::ExportFormat::kCsv,
                            hevcal::exports::ExportFormat::kMatlab, hevcal::exports::ExportFormat::kCHeader,
                            hevcal::exports::ExportFormat::kDcm, hevcal::exports::ExportFormat::kCdfx}) {
    const auto bytes = hevcal::exports::Export(*input, format);
    FUZZ_CHECK(bytes.ok());
    FUZZ_CHECK(!bytes->empty());
  }
  return 0;
}
