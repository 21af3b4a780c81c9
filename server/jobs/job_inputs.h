// Resolving a job request's references to stored versions (at submit time) and loading
// them again on the worker (at run time), shared by the generate, simulate and sweep
// runners.
//
// References in a request:
//   vehicle      "p3-demo" | {"name": "p3-demo", "version": 2}         version absent = latest
//   calibration  "p3-cal" | {"name": "p3-cal", "version": 3 | "latest" | "released"}
//   cycle        "udds" | {"name": "udds", "version": 2} | "eec" | "eec2"
// A composite (eec, eec2) resolves every stored cycle it is built from (udds, hwfet,
// us06) to its latest version. A reference to something that is not stored is a field
// error (400) naming it ("/cycle: composite 'eec' needs the stored cycle 'hwfet', which
// does not exist; upload it with POST /api/v1/cycles/hwfet").
//
// Resolved forms (stored in the job's `inputs`):
//   vehicle / calibration  {"name", "version", "sha256"}
//   cycle                  {"name", "version", "sha256"} or
//                          {"name": "eec", "composite": true, "cycles": [{"name","version","sha256"}, ...]}
//
// Free functions; thread-compatible (they use the given Database).
#ifndef HEVCAL_SERVER_JOBS_JOB_INPUTS_H_
#define HEVCAL_SERVER_JOBS_JOB_INPUTS_H_

#include <memory>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/simulator.h"
#include "core/status.h"
#include "core/sweep.h"
#include "core/vehicle.h"
#include "server/codec/calibration_json.h"
#include "server/storage/database.h"

namespace hevcal::jobs {

using Json = nlohmann::json;

// `pointer` locates the reference in the request ("/vehicle").
Result<Json> ResolveVehicleRef(storage::Database& db, const Json& reference, const std::string& pointer);
Result<Json> ResolveCalibrationRef(storage::Database& db, const Json& reference, const std::string& pointer);
Result<Json> ResolveCycleRef(storage::Database& db, const Json& reference, const std::string& pointer);

// The resolved vehicle with its pinned maps, as a model (plus the map versions used, for a
// calibration's source: {"engine": {"name","version"}, "motor": .., "battery": ..}).
struct LoadedVehicle {
  std::shared_ptr<const Vehicle> vehicle;
  Json maps = Json::object();
};
Result<LoadedVehicle> LoadVehicle(storage::Database& db, const Json& resolved);
Result<Calibration> LoadCalibration(storage::Database& db, const Json& resolved);
// A plain cycle or a composite laid out on one timeline with its segments.
Result<SweepCycle> LoadCycle(storage::Database& db, const Json& resolved);

// The calibration document of a resolved calibration: the calibration (named by its
// RefLabel) with its schedule's generation params and its source.
Result<codec::CalibrationDocument> LoadCalibrationDocument(storage::Database& db, const Json& resolved);

// The vehicle reference {"name"[, "version"]} a resolved calibration's source names
// (what it was generated for); a field error at `pointer` when it names none.
Result<Json> CalibrationSourceVehicle(storage::Database& db, const Json& resolved_calibration,
                                      const std::string& pointer = "/vehicle");

// "initial_soc_pct" of a request: absent = [35], a number, or a non-empty array of
// numbers in (0, 100); the list as given.
Result<Json> InitialSocPctList(const Json& request);

// OK when every initial SOC (`soc_pct`, percent: a number, or an array as
// InitialSocPctList returns) lies inside the battery window of the resolved vehicle; else
// a field error at /initial_soc_pct[/i] naming the window, so that a run that cannot start
// is refused at submit (400) instead of becoming a failed job.
Status CheckInitialSocWindow(storage::Database& db, const Json& resolved_vehicle, const Json& soc_pct);

// Stores a calibration JSON document as the next version of `name`, made by job `job_id`
// (its source is the document's "source"); returns {"name", "version", "sha256", "state",
// "created"} (created = false when that content was already stored).
Result<Json> PutJobCalibration(storage::Database& db, std::int64_t job_id, const std::string& created_by,
                               const std::string& name, const Json& document, const std::string& note);

// "name v3" for labels and summaries.
std::string RefLabel(const Json& resolved);

// Rejects members of `body` other than `allowed` ("/foo: unknown field").
Status CheckFields(const Json& body, std::initializer_list<std::string_view> allowed);

}  // namespace hevcal::jobs

#endif  // HEVCAL_SERVER_JOBS_JOB_INPUTS_H_
