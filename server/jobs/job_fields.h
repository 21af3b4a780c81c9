// The value types the job requests, inputs and results are declared with
// (codec/struct_json.h), shared by the job types: references, resolved versions, names,
// initial-SOC lists, the generation and torque-split parameters, and a stored calibration.
//
// Free functions returning value types; thread-safe.
#ifndef HEVCAL_SERVER_JOBS_JOB_FIELDS_H_
#define HEVCAL_SERVER_JOBS_JOB_FIELDS_H_

#include <optional>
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

// The vehicle a job runs a calibration on (issue 12): the request's `requested`, or, when it
// names none, the vehicle version the calibration was made for (its source's "vehicle").
// A vehicle other than the calibration's needs `allow_other` (else a field error at
// `pointer` saying so, pointing at allow_other_vehicle); `mismatch` then names both
// ("calibration 'p3-demo' v1 was made for p3-camaro-demo v1; run on p3-heavy v1"). A
// vehicle whose gear count is not the calibration schedule's is a field error at `pointer`.
// A calibration whose source names no vehicle needs `requested` (field error at `pointer`)
// and has no mismatch.
struct RunVehicle {
  ResolvedVersion vehicle;
  std::string mismatch;  // empty: the calibration's own vehicle
};
Result<RunVehicle> ResolveRunVehicle(service::Catalog& catalog, storage::Database& db,
                                     const ResolvedVersion& calibration,
                                     const std::optional<VersionReference>& requested, bool allow_other,
                                     const std::string& pointer = "/vehicle");
// The request member "allow_other_vehicle" (documented once for every job type).
inline constexpr const char* kAllowOtherVehicleDoc =
    "run on a vehicle other than the one the calibration was made for (its source's vehicle version); the "
    "run records the mismatch. Default false: another vehicle is a 400";

// The references of a request's list (`field`: "/cycles", "/calibrations"), each resolved
// to a stored version; naming one twice is a field error at the second ("/cycles/2: names
// cycle 'udds' twice"; a calibration version twice).
Result<std::vector<ResolvedCycle>> ResolveCycleList(service::Catalog& catalog, storage::Database& db,
                                                    const std::vector<VersionReference>& references,
                                                    const std::string& field);
Result<std::vector<ResolvedVersion>> ResolveCalibrationList(service::Catalog& catalog, storage::Database& db,
                                                            const std::vector<VersionReference>& references,
                                                            const std::string& field);
// The cycles laid out to run (Catalog::Ready), in order.
Result<std::vector<ReadyCycle>> ReadyCycles(service::Catalog& catalog, storage::Database& db,
                                            const std::vector<ResolvedCycle>& cycles);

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
