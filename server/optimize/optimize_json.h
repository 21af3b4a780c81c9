// JSON for the calibration optimizer (server/optimize/calibration_optimizer.h): the options
// that `hevcal optimize --options` and the `optimize` job take, and the report.
//
// Options JSON, every field optional (defaults of OptimizeSpec):
//   {"algorithm": "cobyla", "max_evaluations": 200, "max_abs_soc_change_pct": 0.5,
//    "k_exp_values": [1, 3, 5], "soc_dependent": true, "soc_penalty_g_per_pct": 1000,
//    "miss_penalty_g_per_s": 10, "initial_step": 0.15, "xtol_rel": 1e-4, "threads": 0,
//    "parameters": {"w2_ic_loss": {"enabled": true, "lo": 0.05, "hi": 20, "log_scale": true},
//                   ...}}
// "parameters" names any of the nine parameters; the fields given override that
// parameter's defaults. "soc_dependent" absent keeps the caller's choice (the start
// schedule's). Unknown fields are rejected.
//
// Report JSON:
//   {"kind": "optimize_report", "algorithm", "evaluations", "elapsed_s",
//    "search_results": [...], "max_abs_soc_change_pct", "soc_dependent",
//    "parameters": [{"name", "enabled", "lo", "hi", "log_scale", "start", "best"}],
//    "k_exp": {"start", "best"},
//    "start": {"objective", "soc_corrected_fuel_g", "max_abs_soc_change_pct", "feasible",
//              "runs": [{"cycle", "initial_soc_pct", "fuel_g", "final_soc_pct",
//                        "soc_corrected_fuel_g", "vehicle_fuel_economy_mpgge",
//                        "trace_miss_time_s"}]},
//    "best": {... the same ...},
//    "improvement_pct",                    (start − best) / start, SOC-corrected fuel
//    "history": [{"index", "k_exp", "values": {name: value}, "objective",
//                 "soc_corrected_fuel_g", "max_abs_soc_change_pct", "feasible"}]}
//
// Stateless functions; thread-safe.
#ifndef HEVCAL_SERVER_OPTIMIZE_OPTIMIZE_JSON_H_
#define HEVCAL_SERVER_OPTIMIZE_OPTIMIZE_JSON_H_

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/status.h"
#include "server/codec/calibration_json.h"
#include "server/optimize/calibration_optimizer.h"

namespace hevcal::optimize {

using Json = nlohmann::json;

// Reads the options into `spec` (its vehicle, start, cycles and initial SOCs are the
// caller's). `pointer` is where the object sits ("" at the root).
Status OptimizeOptionsFromJson(const Json& j, OptimizeSpec* spec, const std::string& pointer = "");
Json OptimizeOptionsToJson(const OptimizeSpec& spec);
Json OptimizeReportToJson(const OptimizeResult& r, const OptimizeSpec& spec);
// The JSON Schema of the report.
Json OptimizeReportSchema();
// The figures of one evaluation's runs ("runs" of the report).
Json RunFiguresToJson(const std::vector<RunFigures>& runs);

// Sets spec->start, spec->generation and spec->soc_dependent from a start calibration
// document: its generation params ("params" of its schedule; defaults when empty) and its
// schedule's kind. Errors point into the document ("/schedule/params/soc_sigma_pct: ...").
Status ApplyStartCalibration(const codec::CalibrationDocument& start, OptimizeSpec* spec);

// The "source" object of an optimized calibration: {"kind": "optimized", "from",
// "algorithm", "evaluations", "cycles", "initial_soc_pct", "soc_corrected_fuel_g",
// "start_soc_corrected_fuel_g", "max_abs_soc_change_pct", "feasible"} and, when the DP
// optimum's SOC-corrected fuel is given, "dp_soc_corrected_fuel_g", "gap_to_dp_pct",
// "start_gap_to_dp_pct".
Json OptimizedSource(const OptimizeResult& r, const OptimizeSpec& spec, const Json& start_source,
                     std::optional<double> dp_corrected_fuel_g);

}  // namespace hevcal::optimize

#endif  // HEVCAL_SERVER_OPTIMIZE_OPTIMIZE_JSON_H_
