// Hand edits of a calibration (POST /api/v1/calibrations/{name}/versions/{v}/edits): the
// strict parse, the edit request read against a small schedule
// (codec::EditRequestFromJson), the edits applied and checked with the default shaping
// (ApplyScheduleEdits), and the applied-edits record the new version's source keeps. An
// edited schedule the checks let through must still be a valid schedule.
#include "core/schedule_edit.h"
#include "server/codec/calibration_json.h"
#include "server/codec/json_parse.h"
#include "server/codec/schedule_edit_json.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/tiny_calibration.h"

namespace {

const hevcal::ShiftSchedule& Schedule() {
  static const hevcal::ShiftSchedule schedule = [] {
    auto document = hevcal::codec::CalibrationDocumentFromJson(nlohmann::json::parse(hevcal::fuzz::kTinyCalibration));
    FUZZ_CHECK(document.ok());
    return document->calibration.schedule;
  }();
  return schedule;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parsed = hevcal::codec::ParseJson(hevcal::fuzz::Text(data, size));
  if (!parsed.ok()) return 0;
  const auto request = hevcal::codec::EditRequestFromJson(*parsed, Schedule());
  if (!request.ok()) {
    hevcal::fuzz::CheckError(request.status());
    return 0;
  }
  FUZZ_CHECK(!request->edits.empty());
  const auto edited = hevcal::ApplyScheduleEdits(Schedule(), request->edits, nullptr, hevcal::ShapingParams{});
  if (!edited.ok()) {
    hevcal::fuzz::CheckError(edited.status());
    return 0;
  }
  FUZZ_CHECK(edited->applied.size() == request->edits.size());
  FUZZ_CHECK(hevcal::ValidateShiftSchedule(edited->schedule).ok());
  hevcal::fuzz::CheckDocument(hevcal::codec::AppliedEditsToJson(request->edits, edited->applied, Schedule()));
  return 0;
}
