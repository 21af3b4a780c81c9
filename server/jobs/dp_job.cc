// The "dp" job: the dynamic-programming optimum of a stored cycle (core/dp.h) for a stored
// vehicle version, optionally the gap of a stored calibration to it, and optionally the
// DP-derived schedule (core/dp_schedule.h) stored as the next version of a calibration.
//
// Request: {"type": "dp", "vehicle": REF (optional when "calibration" is given: its source
//           vehicle), "cycle": CYCLE, "initial_soc_pct": 35,
//           "params": {DP params JSON, server/codec/dp_json.h},
//           "calibration": REF (optional: simulated on the same cycle and SOC for its gap
//                               to the optimum; its torque split and shift logic also drive
//                               the derived schedule),
//           "derived_calibration": "NAME" (optional), "note": "..."}
// Result:  {"summary": {DP result JSON: the optimal run's summary and "dp"},
//           "calibration": {"name", "version", "fuel_g", "final_soc_pct",
//                           "soc_corrected_fuel_g", "gap_to_dp_pct"}          (with "calibration"),
//           "derived": {"calibration": {"name", "version", "sha256", "state", "created"},
//                       "fuel_g", "final_soc_pct", "soc_corrected_fuel_g",
//                       "gap_to_dp_pct"}}                                   (with "derived_calibration")
// The derived calibration's source records the vehicle and map versions, the cycle, the
// initial SOC, the job, the DP's params and figures and its gap to the DP
// ("gap_to_dp_pct"); its schedule has no generation params (it was not generated).
// Like the sweep job it runs on the worker's thread (params.threads defaults to 1 here),
// so the worker pool keeps bounding the CPU the jobs take.
#include <chrono>
#include <utility>

#include "core/dp.h"
#include "core/dp_schedule.h"
#include "core/units.h"
#include "server/codec/calibration_json.h"
#include "server/codec/dp_json.h"
#include "server/codec/model_json.h"
#include "server/codec/schedule_json.h"
#include "server/jobs/job_inputs.h"
#include "server/jobs/job_runner.h"
#include "server/storage/calibration_repository.h"
#include "server/storage/versioned_repository.h"

namespace hevcal::jobs {
namespace {

Result<double> InitialSocPct(const Json& request) {
  HEVCAL_ASSIGN_OR_RETURN(const Json list, InitialSocPctList(request));
  if (list.size() != 1) return Status::FieldError("/initial_soc_pct", "expected one number");
  return list[0].get<double>();
}

// Fuel figures of a run against the optimum.
Json GapFigures(const RunSummary& s, const Vehicle& vehicle, double dp_corrected_g) {
  const double corrected = SocCorrectedFuelG(s, vehicle);
  return Json{{"fuel_g", codec::RoundSignificant(s.fuel_g)},
              {"final_soc_pct", codec::RoundSignificant(units::FractionToPct(s.final_soc))},
              {"soc_corrected_fuel_g", codec::RoundSignificant(corrected)},
              {"vehicle_fuel_economy_mpgge", codec::RoundSignificant(s.vehicle_fuel_economy_mpgge)},
              {"gap_to_dp_pct", codec::RoundSignificant(GapToOptimumPct(corrected, dp_corrected_g))}};
}

Result<SimulationResult> Simulate(const std::shared_ptr<const Vehicle>& vehicle, const Calibration& calibration,
                                  const SweepCycle& cycle, double initial_soc, const JobContext& context) {
  HEVCAL_ASSIGN_OR_RETURN(const Simulator sim, Simulator::Create(vehicle, calibration));
  SimulationOptions o;
  o.initial_soc = initial_soc;
  o.segments = cycle.segments;
  o.cancel = context.cancel_flag();
  return sim.Run(cycle.cycle, o);
}

class DpRunner final : public JobRunner {
 public:
  std::string_view type() const override { return "dp"; }

  Result<Json> Prepare(storage::Database& db, const Json& request) const override {
    HEVCAL_RETURN_IF_ERROR(CheckFields(request, {"type", "vehicle", "cycle", "initial_soc_pct", "params",
                                                 "calibration", "derived_calibration", "note"}));
    if (!request.contains("cycle")) return Status::FieldError("/cycle", "missing");
    HEVCAL_ASSIGN_OR_RETURN(const double soc_pct, InitialSocPct(request));
    if (const auto it = request.find("derived_calibration"); it != request.end()) {
      if (!it->is_string()) return Status::FieldError("/derived_calibration", "expected a calibration name");
      HEVCAL_RETURN_IF_ERROR(storage::ValidateResourceName(it->get<std::string>()).Prefixed("/derived_calibration"));
    }
    if (const auto it = request.find("note"); it != request.end() && !it->is_string()) {
      return Status::FieldError("/note", "expected a string");
    }
    Json inputs{{"initial_soc_pct", soc_pct}};
    Json vehicle_reference;
    if (request.contains("calibration")) {
      HEVCAL_ASSIGN_OR_RETURN(inputs["calibration"], ResolveCalibrationRef(db, request["calibration"], "/calibration"));
    }
    if (request.contains("vehicle")) {
      vehicle_reference = request["vehicle"];
    } else if (inputs.contains("calibration")) {
      HEVCAL_ASSIGN_OR_RETURN(vehicle_reference, CalibrationSourceVehicle(db, inputs["calibration"]));
    } else {
      return Status::FieldError("/vehicle", "missing (give a vehicle or a calibration)");
    }
    HEVCAL_ASSIGN_OR_RETURN(inputs["vehicle"], ResolveVehicleRef(db, vehicle_reference, "/vehicle"));
    HEVCAL_ASSIGN_OR_RETURN(inputs["cycle"], ResolveCycleRef(db, request["cycle"], "/cycle"));
    // The params are checked against the resolved vehicle now, so that a bad one is a 400.
    HEVCAL_ASSIGN_OR_RETURN(const LoadedVehicle vehicle, LoadVehicle(db, inputs["vehicle"]));
    codec::DpOptions options;
    if (const auto it = request.find("params"); it != request.end() && !it->is_null()) {
      HEVCAL_ASSIGN_OR_RETURN(options, codec::DpOptionsFromJson(*it, *vehicle.vehicle, "/params"));
    }
    DpParams check;
    check.initial_soc = units::PctToFraction(soc_pct);
    HEVCAL_RETURN_IF_ERROR(ValidateDpParams(check, *vehicle.vehicle));
    // The run's size (SOC grid, memory, work; core/limits.h) too, before it is queued.
    options.dp.initial_soc = check.initial_soc;
    HEVCAL_ASSIGN_OR_RETURN(const SweepCycle cycle, LoadCycle(db, inputs["cycle"]));
    HEVCAL_RETURN_IF_ERROR(CheckDpSize(*vehicle.vehicle, cycle.cycle, options.dp).Prefixed("/params"));
    return inputs;
  }

  Result<Json> Run(const JobContext& context) const override {
    const Json& request = context.request();
    const Json& inputs = context.inputs();
    storage::Database& db = context.db();
    HEVCAL_ASSIGN_OR_RETURN(const LoadedVehicle vehicle, LoadVehicle(db, inputs.at("vehicle")));
    HEVCAL_ASSIGN_OR_RETURN(const SweepCycle cycle, LoadCycle(db, inputs.at("cycle")));
    codec::DpOptions options;
    options.dp.threads = 1;
    if (const auto it = request.find("params"); it != request.end() && !it->is_null()) {
      HEVCAL_ASSIGN_OR_RETURN(options, codec::DpOptionsFromJson(*it, *vehicle.vehicle, "/params"));
      if (!it->contains("threads")) options.dp.threads = 1;
    }
    const double soc_pct = inputs.at("initial_soc_pct").get<double>();
    options.dp.initial_soc = units::PctToFraction(soc_pct);
    options.dp.segments = cycle.segments;
    options.dp.cancel = context.cancel_flag();
    const bool more = inputs.contains("calibration") || request.contains("derived_calibration");
    const double dp_share = more ? 0.8 : 0.99;
    options.dp.progress = [&context, dp_share](double f) { context.ReportProgress(dp_share * f); };

    const auto t0 = std::chrono::steady_clock::now();
    HEVCAL_ASSIGN_OR_RETURN(const Powertrain powertrain, Powertrain::Create(vehicle.vehicle));
    HEVCAL_ASSIGN_OR_RETURN(const DpResult dp, SolveDp(powertrain, cycle.cycle, options.dp));
    const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const codec::RunLabels labels{cycle.name, "dp-optimum", "dp", cycle.segment_names, cycle.weights};
    Json result{{"summary", codec::DpResultToJson(dp, options.dp, *vehicle.vehicle, labels, elapsed_s)}};
    const double dp_corrected = SocCorrectedFuelG(dp.run.summary, *vehicle.vehicle);

    Calibration online;
    if (inputs.contains("calibration")) {
      HEVCAL_ASSIGN_OR_RETURN(online, LoadCalibration(db, inputs["calibration"]));
      HEVCAL_ASSIGN_OR_RETURN(const SimulationResult run,
                              Simulate(vehicle.vehicle, online, cycle, options.dp.initial_soc, context));
      Json figures = GapFigures(run.summary, *vehicle.vehicle, dp_corrected);
      figures["name"] = inputs["calibration"]["name"];
      figures["version"] = inputs["calibration"]["version"];
      result["calibration"] = std::move(figures);
      context.ReportProgress(0.9);
    }
    if (const auto it = request.find("derived_calibration"); it != request.end()) {
      HEVCAL_ASSIGN_OR_RETURN(const ShiftSchedule schedule,
                              DpDerivedSchedule(*vehicle.vehicle, dp.votes, options.schedule));
      Calibration derived = online;
      derived.name = it->get<std::string>();
      derived.schedule = schedule;
      HEVCAL_ASSIGN_OR_RETURN(const SimulationResult run,
                              Simulate(vehicle.vehicle, derived, cycle, options.dp.initial_soc, context));
      Json figures = GapFigures(run.summary, *vehicle.vehicle, dp_corrected);
      Json source = vehicle.maps;
      source["kind"] = "dp_derived";
      source["vehicle"] = inputs["vehicle"];
      source["cycle"] = inputs["cycle"];
      source["initial_soc_pct"] = soc_pct;
      source["job_id"] = context.job_id();
      if (inputs.contains("calibration")) source["torque_split_from"] = inputs["calibration"];
      source["dp_fuel_g"] = codec::RoundSignificant(dp.run.summary.fuel_g);
      source["dp_soc_corrected_fuel_g"] = codec::RoundSignificant(dp_corrected);
      source["gap_to_dp_pct"] = figures["gap_to_dp_pct"];
      source["dp_params"] = codec::DpOptionsToJson(options);
      const Json document = codec::CalibrationToJson(derived, source);
      HEVCAL_ASSIGN_OR_RETURN(figures["calibration"], PutJobCalibration(db, context.job_id(), context.created_by(),
                                                                        derived.name, document,
                                                                        request.value("note", "")));
      result["derived"] = std::move(figures);
    }
    return result;
  }
};

}  // namespace

std::unique_ptr<JobRunner> MakeDpRunner() { return std::make_unique<DpRunner>(); }

}  // namespace hevcal::jobs
