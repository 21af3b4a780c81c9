// The "simulate" job: one drive-cycle simulation (core/simulator.h) of a stored
// calibration version on a stored vehicle version, stored as a run with its time series.
//
// Request: {"type": "simulate", "vehicle": REF (optional: the calibration's source
//           vehicle), "calibration": REF, "cycle": "udds" | {"name","version"} | "eec" |
//           "eec2", "initial_soc_pct": 35, "timeseries": true}
// Result:  {"run_id": 42, "summary": {summary JSON, server/codec/run_json.h}}
#include <span>
#include <utility>

#include "core/simulator.h"
#include "core/units.h"
#include "server/codec/run_json.h"
#include "server/jobs/job_inputs.h"
#include "server/jobs/job_runner.h"
#include "server/storage/calibration_repository.h"
#include "server/storage/run_repository.h"
#include "server/storage/versioned_repository.h"

namespace hevcal::jobs {
namespace {

constexpr double kDefaultInitialSocPct = 35.0;

// The time-series CSV columns, in order, with their units.
constexpr std::pair<const char*, const char*> kSignals[] = {
    {"time_s", "s"},          {"target_speed_kph", "km/h"}, {"speed_kph", "km/h"},
    {"app_pct", "%"},         {"gear", "-"},                {"engine_on", "-"},
    {"engine_speed_rpm", "rpm"}, {"engine_torque_nm", "N·m"}, {"fuel_gps", "g/s"},
    {"motor_speed_rpm", "rpm"}, {"motor_torque_nm", "N·m"},  {"battery_current_a", "A"},
    {"battery_voltage_v", "V"}, {"soc_pct", "%"},            {"friction_brake_w", "W"},
    {"mode", "-"}};

// {"signals": [{"name", "unit"}, ...], "data": [[...], ...]}: one column array per signal
// in the CSV's order (uPlot's data layout), from the codec's name -> array object.
Json TimeSeriesColumns(std::span<const TimeSeriesRow> rows) {
  Json by_name = codec::TimeSeriesToJson(rows);
  Json signals = Json::array();
  Json data = Json::array();
  for (const auto& [name, unit] : kSignals) {
    signals.push_back({{"name", name}, {"unit", unit}});
    data.push_back(std::move(by_name[name]));
  }
  return Json{{"signals", std::move(signals)}, {"data", std::move(data)}};
}

Result<double> InitialSocPct(const Json& request) {
  const auto it = request.find("initial_soc_pct");
  if (it == request.end() || it->is_null()) return kDefaultInitialSocPct;
  if (!it->is_number() || !(it->get<double>() > 0 && it->get<double>() < 100)) {
    return Status::FieldError("/initial_soc_pct", "expected a number between 0 and 100 (exclusive)");
  }
  return it->get<double>();
}

class SimulateRunner final : public JobRunner {
 public:
  std::string_view type() const override { return "simulate"; }

  Result<Json> Prepare(storage::Database& db, const Json& request) const override {
    HEVCAL_RETURN_IF_ERROR(
        CheckFields(request, {"type", "vehicle", "calibration", "cycle", "initial_soc_pct", "timeseries"}));
    if (!request.contains("calibration")) return Status::FieldError("/calibration", "missing");
    if (!request.contains("cycle")) return Status::FieldError("/cycle", "missing");
    HEVCAL_ASSIGN_OR_RETURN(const double soc_pct, InitialSocPct(request));
    if (request.contains("timeseries") && !request["timeseries"].is_boolean()) {
      return Status::FieldError("/timeseries", "expected true or false");
    }
    HEVCAL_ASSIGN_OR_RETURN(const Json calibration,
                            ResolveCalibrationRef(db, request["calibration"], "/calibration"));
    Json vehicle_reference;
    if (request.contains("vehicle")) {
      vehicle_reference = request["vehicle"];
    } else {
      HEVCAL_ASSIGN_OR_RETURN(vehicle_reference, CalibrationSourceVehicle(db, calibration));
    }
    HEVCAL_ASSIGN_OR_RETURN(const Json vehicle, ResolveVehicleRef(db, vehicle_reference, "/vehicle"));
    HEVCAL_ASSIGN_OR_RETURN(const Json cycle, ResolveCycleRef(db, request["cycle"], "/cycle"));
    HEVCAL_RETURN_IF_ERROR(CheckInitialSocWindow(db, vehicle, soc_pct));
    return Json{{"vehicle", vehicle}, {"calibration", calibration}, {"cycle", cycle}, {"initial_soc_pct", soc_pct}};
  }

  Result<Json> Run(const JobContext& context) const override {
    const Json& inputs = context.inputs();
    storage::Database& db = context.db();
    HEVCAL_ASSIGN_OR_RETURN(const LoadedVehicle vehicle, LoadVehicle(db, inputs.at("vehicle")));
    HEVCAL_ASSIGN_OR_RETURN(const Calibration calibration, LoadCalibration(db, inputs.at("calibration")));
    HEVCAL_ASSIGN_OR_RETURN(const SweepCycle cycle, LoadCycle(db, inputs.at("cycle")));
    HEVCAL_ASSIGN_OR_RETURN(const Simulator simulator, Simulator::Create(vehicle.vehicle, calibration));
    const double soc_pct = inputs.at("initial_soc_pct").get<double>();
    const bool timeseries = context.request().value("timeseries", true);

    SimulationOptions options;
    options.initial_soc = units::PctToFraction(soc_pct);
    options.record_timeseries = timeseries;
    options.segments = cycle.segments;
    options.cancel = context.cancel_flag();
    options.progress = [&context](double fraction) { context.ReportProgress(0.98 * fraction); };
    HEVCAL_ASSIGN_OR_RETURN(const SimulationResult result, simulator.Run(cycle.cycle, options));

    codec::RunLabels labels;
    labels.cycle = cycle.name;
    labels.calibration = calibration.name;
    labels.strategy = std::string(StrategyName(calibration.torque_split.strategy));
    labels.segment_names = cycle.segment_names;
    labels.weights = cycle.weights;
    const Json summary = codec::SimulationSummaryToJson(result, labels);

    storage::RunRecord run;
    run.job_id = context.job_id();
    run.vehicle_name = inputs["vehicle"]["name"].get<std::string>();
    run.vehicle_version = inputs["vehicle"]["version"].get<std::int64_t>();
    run.calibration_name = inputs["calibration"]["name"].get<std::string>();
    run.calibration_version = inputs["calibration"]["version"].get<std::int64_t>();
    run.cycle = cycle.name;
    run.cycle_inputs = inputs["cycle"].dump();
    run.initial_soc_pct = soc_pct;
    run.summary = summary.dump();
    run.created_by = context.created_by();
    const std::string csv = timeseries ? codec::TimeSeriesToCsv(result.timeseries) : std::string();
    const std::string json = TimeSeriesColumns(timeseries ? std::span<const TimeSeriesRow>(result.timeseries)
                                                                  : std::span<const TimeSeriesRow>()).dump();
    HEVCAL_ASSIGN_OR_RETURN(const std::int64_t run_id, storage::InsertRun(db, run, csv, json));
    return Json{{"run_id", run_id}, {"summary", summary}};
  }
};

}  // namespace

std::unique_ptr<JobRunner> MakeSimulateRunner() { return std::make_unique<SimulateRunner>(); }

}  // namespace hevcal::jobs
