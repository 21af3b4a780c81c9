// JSON for the strategy calibration (strategy_calibration.h): what `hevcal calibrate`
// writes (and a later calibrate job will store), the report and the calibration's source.
//
// Report JSON:
//   {"kind": "calibrate_report", "strategy", "schedule", "feasible", "objective_pct"
//    (the mean estimated gap the search minimized), "constraint", "evaluations",
//    "dp_solves", "elapsed_s", "reference_shifts_per_km", "soc_target_pct", "soc_band_pct",
//    "cycles": [...], "initial_soc_pct": [...],
//    "parameters": [{"name", "lo", "hi", "log_scale", "value"}],
//    "candidates": [{"schedule", "evaluations", "objective_pct", "constraint", "feasible",
//                    "start_equivalence_factor", "search_result"}],
//    "targets": [{"cycle", "initial_soc_pct", "target_soc_pct", "reachable_soc_lo_pct",
//                 "reachable_soc_hi_pct", "dp_lo_soc_pct", "dp_lo_fuel_g", "dp_hi_soc_pct",
//                 "dp_hi_fuel_g"}],
//    "summary": {"runs", "charge_sustaining_runs", "mean_gap_same_end_soc_pct",
//                "max_gap_same_end_soc_pct", "shifts_per_km"},
//    "runs": [comparison rows, server/codec/run_json.h]}
// Source JSON (the calibration's "source"): {"kind": "calibrated", "vehicle", "strategy",
//   "schedule", "cycles", "initial_soc_pct", "soc_target_pct", "evaluations",
//   "mean_gap_same_end_soc_pct", "max_gap_same_end_soc_pct", "charge_sustaining_runs",
//   "runs"}.
//
// Stateless functions; thread-safe.
#ifndef HEVCAL_SERVER_OPTIMIZE_CALIBRATE_JSON_H_
#define HEVCAL_SERVER_OPTIMIZE_CALIBRATE_JSON_H_

#include <string>

#include <nlohmann/json.hpp>

#include "server/optimize/strategy_calibration.h"

namespace hevcal::optimize {

using Json = nlohmann::json;

// Over the report's runs: how many sustain charge, the mean and largest gap, shifts per km
// over all of them.
struct ReportSummary {
  int runs = 0;
  int charge_sustaining_runs = 0;
  double mean_gap_pct = 0.0;
  double max_gap_pct = 0.0;
  double shifts_per_km = 0.0;
};
ReportSummary SummarizeReport(const ComparisonTable& report);

Json CalibrateReportToJson(const CalibrateResult& r, const CalibrateSpec& spec);
Json CalibratedSource(const CalibrateResult& r, const CalibrateSpec& spec, const std::string& vehicle_name);

}  // namespace hevcal::optimize

#endif  // HEVCAL_SERVER_OPTIMIZE_CALIBRATE_JSON_H_
