// Codecs for simulation results: the summary JSON (CONTRACT.md: the metrics of MODEL.md §6
// under stable snake_case names with units), the per-step time series (CSV and
// column-oriented JSON) and sweep tables (JSON and CSV).
//
// Summary JSON: one flat object with every MetricFields() name at the top level
// ("initial_soc_pct", "final_soc_pct", "fuel_g", "distance_km", ..., the driveability
// metrics "forced_shifts", "hunting_events", "hunting_per_100km", "shortest_time_in_gear_s"
// and "median_time_in_gear_s" (null with fewer than two shifts), "engine_starts_per_km",
// "short_engine_on_events", the trace tolerance's "trace_out_of_tolerance_s" and
// "longest_trace_excursion_s"), "valid" (false when the run left the trace tolerance or a
// battery limit, core/metrics.h) with "invalid_reason" when false, plus "cycle",
// "calibration" and "strategy"; for composite cycles "segments" (each segment's name,
// "weight_pct" and its own metrics) and "weighted" (WeightedSummary: ec_fuel_wh_per_km,
// ec_ess_wh_per_km, ec_fuel_corrected_wh_per_km, vehicle_fuel_economy_mpgge,
// engine_fuel_economy_mpg, fuel_g_per_km); "trace_misses" lists the missed steps
// (time_s, target_speed_kph, speed_kph, speed_error_kph, distance_short_m), at most
// kMaxListedMisses of them (trace_miss_steps has the count).
// Numbers are rounded to 12 significant digits.
//
// Time-series CSV header (one row per simulated step, row 0 the initial state):
//   time_s,target_speed_kph,speed_kph,app_pct,gear,engine_on,engine_speed_rpm,
//   engine_torque_nm,fuel_gps,motor_speed_rpm,motor_torque_nm,battery_current_a,
//   battery_voltage_v,soc_pct,friction_brake_w,mode
// (mode: stop, ev, engine, assist, charge, regen, brake). The JSON form has the same
// names as arrays.
//
// Sweep table JSON: {"reference_column", "columns": [{"label", "calibration", "cycle",
// "initial_soc_pct", "valid", "invalid_reason"?, "weighted"?}], "rows": [{"name",
// "label", "unit", "values": [...], "diff_pct": [...]}]} (a NaN difference is null; every
// difference of an invalid column, and every one when the reference is invalid, is null).
// Sweep CSV: a header "metric,label,unit,<column labels>,<column labels> diff_pct", then
// one line per metric (an invalid column's differences read "invalid", and "invalid
// reference" when only the reference is), then a line "invalid_reason,..." with each
// column's reason (empty when valid).
//
// Comparison table JSON (core/comparison.h): {"kind": "comparison", "soc_target_pct",
// "soc_band_pct", "dp_solves", "columns": [{"name", "label"}], "rows": [{"strategy",
// "schedule", "cycle", "initial_soc_pct", <every ComparisonColumns() name>: number or null,
// "dp_error"?}]}. Comparison CSV: header "strategy,schedule,cycle,initial_soc_pct,<column
// names>", one line per row (an empty field for a non-finite value).
//
// Stateless functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_RUN_JSON_H_
#define HEVCAL_SERVER_CODEC_RUN_JSON_H_

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/comparison.h"
#include "core/metrics.h"
#include "core/simulator.h"
#include "core/sweep.h"

namespace hevcal::codec {

using Json = nlohmann::json;

inline constexpr size_t kMaxListedMisses = 1000;

// The metrics of one summary as a flat object.
Json SummaryToJson(const RunSummary& s);
Json WeightedSummaryToJson(const WeightedSummary& w);

struct RunLabels {
  std::string cycle;
  std::string calibration;
  std::string strategy;
  std::vector<std::string> segment_names;  // composites
  std::vector<double> weights;             // fractions, one per segment
};
// The labels of a run of `cycle` (its name, and for composites the segments).
RunLabels LabelsFor(const ReadyCycle& cycle, std::string calibration, std::string strategy);
// The summary JSON of a run (see the file comment).
Json SimulationSummaryToJson(const SimulationResult& r, const RunLabels& labels,
                             const MetricsParams& metrics = {});
// JSON Schemas of the summary (from MetricFields()) and of a sweep table.
Json SummarySchema();
Json SimulationSummarySchema();
Json SweepTableSchema();

// The time-series signals, in CSV column order: the one list the CSV, both JSON forms,
// GET /api/v1/signals and the web page's charts come from. `chart` names the chart of the
// web page that draws the signal (empty: not drawn), `label` its line there.
struct TimeSeriesSignal {
  std::string_view name;
  std::string_view unit;
  std::string_view label;
  std::string_view chart;
  bool stepped = false;  // drawn as steps (gear)
};
std::span<const TimeSeriesSignal> TimeSeriesSignals();
// The web page's charts, top to bottom (each signal's `chart` is one of them).
std::span<const std::string_view> TimeSeriesCharts();
// {"signals": [{"name", "unit", "label", "chart", "stepped"}, ...], "charts": [...]}
Json TimeSeriesSignalsJson();

// The numeric signals of a row (all of TimeSeriesSignals() but the last, "mode"), in their
// order and units: the one conversion the CSV, JSON and MDF4 (timeseries_mdf4.h) forms read.
inline constexpr std::size_t kTimeSeriesNumericSignals = 15;
std::array<double, kTimeSeriesNumericSignals> TimeSeriesValues(const TimeSeriesRow& r);

std::string TimeSeriesToCsv(std::span<const TimeSeriesRow> rows);
// {name: [values...], ...}
Json TimeSeriesToJson(std::span<const TimeSeriesRow> rows);
// {"signals": [{"name", "unit"}, ...], "data": [[...], ...]}: one column array per signal in
// the CSV's order (uPlot's data layout).
Json TimeSeriesColumnsJson(std::span<const TimeSeriesRow> rows);

Json SweepTableToJson(const SweepTable& t);
std::string SweepTableToCsv(const SweepTable& t);

// One comparison row as an object (the "rows" entries above).
Json ComparisonRowToJson(const ComparisonRow& row);
Json ComparisonTableToJson(const ComparisonTable& t, double soc_target, double soc_band);
std::string ComparisonTableToCsv(const ComparisonTable& t);

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_RUN_JSON_H_
