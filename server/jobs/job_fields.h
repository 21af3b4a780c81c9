// The value types the job requests, inputs and results are declared with
// (codec/struct_json.h), shared by the job types: references, resolved versions, names,
// initial-SOC lists, the generation and torque-split parameters, and a stored calibration.
//
// Free functions returning value types; thread-safe.
#ifndef HEVCAL_SERVER_JOBS_JOB_FIELDS_H_
#define HEVCAL_SERVER_JOBS_JOB_FIELDS_H_

#include <string>
#include <vector>

#include "core/schedule_generator.h"
#include "core/simulator.h"
#include "core/torque_split.h"
#include "server/codec/reference_json.h"
#include "server/codec/struct_json.h"
#include "server/service/catalog.h"
#include "server/storage/calibration_repository.h"

namespace hevcal::jobs {

using Json = nlohmann::json;
using codec::ResolvedCycle;
using codec::ResolvedVersion;
using codec::VersionReference;

// "name" | {"name", "version"} (calibrations also "released").
codec::ValueType<VersionReference> ReferenceType(bool allow_released = false);
codec::ValueType<ResolvedVersion> ResolvedVersionType();
codec::ValueType<ResolvedCycle> ResolvedCycleType();
// A resource name (a URL path segment); `wrong_type` when not a string.
codec::ValueType<std::string> NameType(std::string wrong_type);
// "initial_soc_pct": a number or a non-empty array of numbers in (0, 100); the list.
codec::ValueType<std::vector<double>> SocListType();
// Generation params (codec/schedule_json.h), torque split (codec/calibration_json.h),
// shift logic {"min_time_in_gear_s"}.
codec::ValueType<GenerationParams> GenerationParamsType();
codec::ValueType<TorqueSplitParams> TorqueSplitType();
codec::ValueType<ShiftLogicParams> ShiftLogicType();

// What a job stored as a calibration version: {"name", "version", "sha256", "state", "created"}.
struct StoredCalibration {
  std::string name;
  std::int64_t version = 0;
  std::string sha256;
  std::string state;
  bool created = false;
};
StoredCalibration StoredCalibrationOf(const storage::CalibrationPut& put);
const codec::StructCodec<StoredCalibration>& StoredCalibrationCodec();

// Stores a calibration JSON document as the next version of `name`, made by job `job_id`
// (its source is the document's "source").
Result<StoredCalibration> PutJobCalibration(service::Catalog& catalog, storage::Database& db, std::int64_t job_id,
                                            const std::string& created_by, const std::string& name,
                                            const Json& document, const std::string& note);

}  // namespace hevcal::jobs

#endif  // HEVCAL_SERVER_JOBS_JOB_FIELDS_H_
