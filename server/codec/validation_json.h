// JSON codecs for the release-gate evidence of core/validation.h: the validation params
// (a deployment's checklist and limits) and the report.
//
// Params JSON, every field optional (defaults of ValidationParams):
//   {"checklist": [{"cycle": "eec2", "initial_soc_pct": 30}, {"cycle": "udds"}, ...],
//    "charge_sustaining_pct": 1,          % of the run's fuel energy (SAE J1711-2010)
//    "max_hunting_per_100km": 30, "max_energy_balance_error_pct": 0.5,
//    "gap_to_dp": false,                  compute the DP optimum per case (slow)
//    "trace_tolerance": {"speed_tolerance_mph": 2, "time_window_s": 1, "max_excursion_s": 2}}
// A case without initial_soc_pct starts at the calibration's target. Unknown fields are
// rejected; values are checked by ValidateValidationParams, with these pointers.
//
// Report JSON:
//   {"passed": true|false, "failures": ["udds from 35 %: charge_sustaining: ...", ...],
//    "cases": [{"cycle", "initial_soc_pct", "passed",
//               "checks": [{"name", "gated", "passed", "measured", "threshold", "unit",
//                           "detail"}],
//               "summary": {summary JSON of server/codec/run_json.h},
//               "dp_fuel_g"?, "gap_to_dp_pct"?}]}
// (a non-finite measured value is null).
//
// Stateless functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_VALIDATION_JSON_H_
#define HEVCAL_SERVER_CODEC_VALIDATION_JSON_H_

#include <nlohmann/json.hpp>

#include "core/status.h"
#include "core/validation.h"

namespace hevcal::codec {

using Json = nlohmann::json;

Result<ValidationParams> ValidationParamsFromJson(const Json& j);
Json ValidationParamsToJson(const ValidationParams& p);
Json ValidationReportToJson(const ValidationReport& r);

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_VALIDATION_JSON_H_
