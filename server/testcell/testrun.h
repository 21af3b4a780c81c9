// A measured run evaluated end to end (issue 14, items 4–5): the file decoded
// (measured_file.h), its metrics (core/measured_run.h), the simulation of the same vehicle,
// calibration, cycle and initial SOC, and the comparison (core/run_comparison.h); and the
// JSON of all of it. `hevcal testrun` runs it offline; the comparison job will run the same.
//
// Report JSON:
//   {"kind":"testrun_report","format":"csv"|"mf4","cycle","calibration","strategy",
//    "channels":[{"signal","channel","unit","guessed","samples"}],
//    "meta":{...},                                   the meta as read
//    "measured":{...},                               MeasuredSummaryToJson
//    "simulated":{...},                              the simulate summary (run_json.h)
//    "comparison":{"whole":{...},"segments":[{"name",...}]},
//    "table":{...}}                                  measured vs simulated, Table-2 style
// Measured summary: every MetricFields() key of a simulation summary (null where the
// signals do not allow it; "unmeasured" lists those), plus "soc_source" ("logged",
// "integrated_current", "initial_only" or "none"), "soc_integrated_final_pct",
// "soc_logged_minus_integrated_pct", "soc_trace_rmse_pct", "carbon_balance_fuel_economy_mpg"
// (Eq 18), "carbon_balance_difference_pct", "emissions_g" {hc,co,co2} and
// "emissions_source" ("bags" | "modal"), the driveability keys "shift_events",
// "hunting_events", "min_time_in_gear_s", "median_time_in_gear_s",
// "engine_starts_per_km", "short_engine_on_events", "measured_duration_s",
// "time_offset_s" and "time_offset_source" ("given", "first_sample" or "aligned"), and
// for composite cycles "segments" and "weighted" as a simulation summary has them. Comparison entries: "samples", "fuel_measured_g",
// "fuel_simulated_g", "fuel_diff_pct", "final_soc_measured_pct",
// "final_soc_simulated_pct", "soc_rmse_pct", "speed_rmse_kph", "app_rmse_pct",
// "gear_agreement_pct", "shifts_measured", "shifts_simulated", "shift_count_diff",
// "engine_on_time_measured_s", "engine_on_time_simulated_s", "engine_on_time_diff_s".
// Numbers are rounded to 12 significant digits; NaN is null.
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_TESTCELL_TESTRUN_H_
#define HEVCAL_SERVER_TESTCELL_TESTRUN_H_

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/composite_cycle.h"
#include "core/measured_run.h"
#include "core/run_comparison.h"
#include "core/simulator.h"
#include "core/sweep.h"
#include "core/vehicle.h"
#include "server/testcell/measured_file.h"
#include "server/testcell/testrun_meta.h"

namespace hevcal::testcell {

struct TestRunProgress {
  const std::atomic<bool>* cancel = nullptr;  // stops the simulation (kCancelled)
  std::function<void(double)> progress;       // fraction 0..1 of the simulation
};

// The cycle the run drove: its trace and, for composites, the segments (core/composite_cycle.h).
using TestRunCycle = ReadyCycle;

struct TestRunInputs {
  std::shared_ptr<const Vehicle> vehicle;
  std::optional<Calibration> calibration;   // without one there is no simulation
  TestRunCycle cycle;
  TestRunMeta meta;
  std::optional<double> initial_soc;        // fraction; overrides the measured one for the simulation
  MeasuredMetricsParams params;
  TestRunProgress control;
};

struct TestRunReport {
  DecodedFile decoded;
  MeasuredMetrics measured;
  std::optional<SimulationResult> simulated;
  std::optional<SimulationComparison> comparison;
  double simulated_initial_soc = 0.0;
};

// Errors from the file name its position and channel; errors from the meta carry its JSON
// pointer; a simulation that cannot start (an initial SOC outside the battery window) is
// "/initial_soc_pct: ...".
Result<TestRunReport> EvaluateTestRun(std::string_view file_bytes, const TestRunInputs& inputs);

Json MeasuredSummaryToJson(const MeasuredMetrics& m, const TestRunCycle& cycle, const MetricsParams& metrics = {});
Json ComparisonToJson(const SimulationComparison& c, const std::vector<std::string>& segment_names);
Json TestRunReportToJson(const TestRunReport& r, const TestRunInputs& inputs);

// The measurement on the cycle's points (MeasuredMetrics::trace) in the column layout of a
// simulated run's time series (codec/run_json.h TimeSeriesColumnsJson()): {"signals":
// [{"name","unit"}], "data": [[...]]} with time_s, target_speed_kph, speed_kph, app_pct,
// gear, engine_on, soc_pct (null where a signal was not measured).
Json MeasuredTraceColumnsJson(const MeasuredTrace& trace);
// Column JSON as CSV: a header of the signal names, one row per sample, null as empty.
std::string ColumnsJsonToCsv(const Json& series);

// A measured run given as JSON columns ({"time_s": [...], "speed [km/h]": [...], ...}:
// names as a CSV header would have them, numbers or null) as the CSV text the file
// decoder reads. Errors at "/columns/NAME[/i]".
Result<std::string> MeasuredColumnsToCsv(const Json& columns);

}  // namespace hevcal::testcell

#endif  // HEVCAL_SERVER_TESTCELL_TESTRUN_H_
