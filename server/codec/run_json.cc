#include "server/codec/run_json.h"

#include <cmath>
#include <array>
#include <cstdio>

#include "core/units.h"
#include "server/codec/model_json.h"

namespace hevcal::codec {
namespace {

Json Num(double x) {
  if (!std::isfinite(x)) return nullptr;
  return RoundSignificant(x);
}

// %.10g, or empty for a non-finite value.
void AppendNumber(std::string* out, double x) {
  if (!std::isfinite(x)) return;
  if (x == 0) x = 0.0;  // no "-0"
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  *out += buf;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

}  // namespace

Json SummaryToJson(const RunSummary& s) {
  Json j = Json::object();
  for (const MetricField& f : MetricFields()) {
    const double v = f.value(s);
    if (f.unit.empty()) {
      j[std::string(f.name)] = static_cast<long long>(std::llround(v));  // counts
    } else {
      j[std::string(f.name)] = Num(v);
    }
  }
  j["valid"] = s.valid;
  if (!s.valid) j["invalid_reason"] = s.invalid_reason;
  return j;
}

Json WeightedSummaryToJson(const WeightedSummary& w) {
  return {{"ec_fuel_wh_per_km", Num(w.ec_fuel_wh_per_km)},
          {"ec_ess_wh_per_km", Num(w.ec_ess_wh_per_km)},
          {"ec_fuel_corrected_wh_per_km", Num(w.ec_fuel_corrected_wh_per_km)},
          {"vehicle_fuel_economy_mpgge", Num(w.vehicle_fuel_economy_mpgge)},
          {"engine_fuel_economy_mpg", Num(w.engine_fuel_economy_mpg)},
          {"fuel_g_per_km", Num(w.fuel_g_per_km)}};
}

RunLabels LabelsFor(const ReadyCycle& cycle, std::string calibration, std::string strategy) {
  return RunLabels{cycle.name, std::move(calibration), std::move(strategy), cycle.segment_names, cycle.weights};
}

Json SummarySchema() {
  Json properties = Json::object();
  Json required = Json::array();
  for (const MetricField& f : MetricFields()) {
    const std::string description = std::string(f.label) + (f.unit.empty() ? "" : " (" + std::string(f.unit) + ")");
    properties[std::string(f.name)] = f.unit.empty()
                                          ? Json{{"type", "integer"}, {"description", description}}
                                          : Json{{"type", {"number", "null"}}, {"description", description}};
    required.push_back(std::string(f.name));
  }
  properties["valid"] = Json{{"type", "boolean"},
                             {"description", "false when the run left the trace tolerance or a battery limit"}};
  properties["invalid_reason"] = Json{{"type", "string"}, {"description", "why the run is invalid (only when it is)"}};
  required.push_back("valid");
  return Json{{"type", "object"}, {"required", std::move(required)}, {"properties", std::move(properties)}};
}

namespace {

Json WeightedSchema() {
  Json properties = Json::object();
  for (const char* name : {"ec_fuel_wh_per_km", "ec_ess_wh_per_km", "ec_fuel_corrected_wh_per_km",
                           "vehicle_fuel_economy_mpgge", "engine_fuel_economy_mpg", "fuel_g_per_km"}) {
    properties[name] = Json{{"type", {"number", "null"}}};
  }
  return Json{{"type", "object"}, {"properties", std::move(properties)}};
}

}  // namespace

Json SimulationSummarySchema() {
  Json schema = SummarySchema();
  Json segment = SummarySchema();
  segment["properties"]["name"] = Json{{"type", "string"}};
  segment["properties"]["weight_pct"] = Json{{"type", {"number", "null"}}};
  schema["properties"]["cycle"] = Json{{"type", "string"}};
  schema["properties"]["calibration"] = Json{{"type", "string"}};
  schema["properties"]["strategy"] = Json{{"type", "string"}};
  schema["properties"]["segments"] = Json{{"type", "array"}, {"items", std::move(segment)}};
  schema["properties"]["weighted"] = WeightedSchema();
  schema["properties"]["trace_misses"] =
      Json{{"type", "array"},
           {"maxItems", kMaxListedMisses},
           {"items",
            {{"type", "object"},
             {"properties",
              {{"time_s", {{"type", {"number", "null"}}}},
               {"target_speed_kph", {{"type", {"number", "null"}}}},
               {"speed_kph", {{"type", {"number", "null"}}}},
               {"speed_error_kph", {{"type", {"number", "null"}}}},
               {"distance_short_m", {{"type", {"number", "null"}}}}}}}}};
  for (const char* key : {"cycle", "calibration", "strategy", "trace_misses"}) schema["required"].push_back(key);
  return schema;
}

Json SweepTableSchema() {
  const Json numbers{{"type", "array"}, {"items", {{"type", {"number", "null"}}}}};
  return Json{{"type", "object"},
              {"required", {"reference_column", "columns", "rows"}},
              {"properties",
               {{"reference_column", {{"type", "integer"}, {"minimum", 0}}},
                {"columns",
                 {{"type", "array"},
                  {"items",
                   {{"type", "object"},
                    {"required", {"label", "calibration", "cycle", "initial_soc_pct", "valid"}},
                    {"properties",
                     {{"label", {{"type", "string"}}},
                      {"calibration", {{"type", "string"}}},
                      {"cycle", {{"type", "string"}}},
                      {"initial_soc_pct", {{"type", {"number", "null"}}}},
                      {"valid", {{"type", "boolean"}}},
                      {"invalid_reason", {{"type", "string"}}},
                      {"weighted", WeightedSchema()}}}}}}},
                {"rows",
                 {{"type", "array"},
                  {"items",
                   {{"type", "object"},
                    {"required", {"name", "label", "unit", "values", "diff_pct"}},
                    {"properties",
                     {{"name", {{"type", "string"}}},
                      {"label", {{"type", "string"}}},
                      {"unit", {{"type", "string"}}},
                      {"values", numbers},
                      {"diff_pct", numbers}}}}}}}}}};
}

Json SimulationSummaryToJson(const SimulationResult& r, const RunLabels& labels, const MetricsParams& metrics) {
  Json j = SummaryToJson(r.summary);
  j["cycle"] = labels.cycle;
  j["calibration"] = labels.calibration;
  j["strategy"] = labels.strategy;
  if (!labels.segment_names.empty() && labels.segment_names.size() == r.segment_summaries.size()) {
    Json segs = Json::array();
    for (size_t i = 0; i < r.segment_summaries.size(); ++i) {
      Json s = SummaryToJson(r.segment_summaries[i]);
      s["name"] = labels.segment_names[i];
      s["weight_pct"] = Num(i < labels.weights.size() ? labels.weights[i] * 100.0 : 0.0);
      segs.push_back(std::move(s));
    }
    j["segments"] = std::move(segs);
    if (labels.weights.size() == r.segment_summaries.size()) {
      j["weighted"] = WeightedSummaryToJson(CombineWeighted(r.segment_summaries, labels.weights, metrics));
    }
  }
  Json misses = Json::array();
  for (size_t i = 0; i < r.misses.size() && i < kMaxListedMisses; ++i) {
    const TraceMiss& m = r.misses[i];
    misses.push_back({{"time_s", Num(m.time_s)},
                      {"target_speed_kph", Num(units::MpsToKph(m.target_speed_mps))},
                      {"speed_kph", Num(units::MpsToKph(m.speed_mps))},
                      {"speed_error_kph", Num(units::MpsToKph(m.speed_error_mps))},
                      {"distance_short_m", Num(m.distance_short_m)}});
  }
  j["trace_misses"] = std::move(misses);
  return j;
}

namespace {

constexpr TimeSeriesSignal kSignals[] = {
    {"time_s", "s", "time", "", false},
    {"target_speed_kph", "km/h", "target", "Vehicle speed", false},
    {"speed_kph", "km/h", "actual", "Vehicle speed", false},
    {"app_pct", "%", "APP", "Pedal", false},
    {"gear", "-", "gear", "Gear", true},
    {"engine_on", "-", "engine on", "", true},
    {"engine_speed_rpm", "rpm", "engine", "Shaft speeds", false},
    {"engine_torque_nm", "N·m", "engine", "Torque", false},
    {"fuel_gps", "g/s", "fuel", "", false},
    {"motor_speed_rpm", "rpm", "motor", "Shaft speeds", false},
    {"motor_torque_nm", "N·m", "motor", "Torque", false},
    {"battery_current_a", "A", "current", "Battery current", false},
    {"battery_voltage_v", "V", "voltage", "", false},
    {"soc_pct", "%", "SOC", "Battery SOC", false},
    {"friction_brake_w", "W", "friction brake", "", false},
    {"mode", "-", "mode", "", false},
};
constexpr std::size_t kNumericSignals = std::size(kSignals) - 1;  // all but mode
constexpr std::string_view kCharts[] = {"Vehicle speed", "Gear", "Battery SOC", "Torque",
                                        "Shaft speeds", "Pedal", "Battery current"};

static_assert(kNumericSignals == kTimeSeriesNumericSignals);

}  // namespace

std::array<double, kTimeSeriesNumericSignals> TimeSeriesValues(const TimeSeriesRow& r) {
  return {r.time_s,
          units::MpsToKph(r.target_speed_mps),
          units::MpsToKph(r.speed_mps),
          r.app * 100.0,
          static_cast<double>(r.gear),
          r.engine_on ? 1.0 : 0.0,
          units::RadpsToRpm(r.engine_speed_radps),
          r.engine_torque_nm,
          r.fuel_gps,
          units::RadpsToRpm(r.motor_speed_radps),
          r.motor_torque_nm,
          r.battery_current_a,
          r.battery_voltage_v,
          r.soc * 100.0,
          r.friction_brake_w};
}

namespace {

// The JSON value of numeric signal i (gear and engine_on as integer and boolean).
Json ValueJson(std::size_t i, double v) {
  if (kSignals[i].name == "gear") return static_cast<int>(v);
  if (kSignals[i].name == "engine_on") return v != 0.0;
  return Num(v);
}

}  // namespace

std::span<const TimeSeriesSignal> TimeSeriesSignals() { return kSignals; }
std::span<const std::string_view> TimeSeriesCharts() { return kCharts; }

Json TimeSeriesSignalsJson() {
  Json signals = Json::array();
  for (const TimeSeriesSignal& s : kSignals) {
    signals.push_back({{"name", s.name}, {"unit", s.unit}, {"label", s.label}, {"chart", s.chart}, {"stepped", s.stepped}});
  }
  Json charts = Json::array();
  for (const std::string_view chart : kCharts) charts.push_back(chart);
  return Json{{"signals", std::move(signals)}, {"charts", std::move(charts)}};
}

std::string TimeSeriesToCsv(std::span<const TimeSeriesRow> rows) {
  std::string out;
  for (const TimeSeriesSignal& s : kSignals) {
    if (!out.empty()) out += ',';
    out += s.name;
  }
  out += '\n';
  out.reserve(out.size() + rows.size() * 160);
  for (const TimeSeriesRow& r : rows) {
    for (double v : TimeSeriesValues(r)) {
      AppendNumber(&out, v);
      out += ',';
    }
    out += StepModeName(r.mode);
    out += '\n';
  }
  return out;
}

namespace {

// One JSON array per signal, in kSignals order.
std::vector<Json> Columns(std::span<const TimeSeriesRow> rows) {
  std::vector<Json> columns(std::size(kSignals), Json::array());
  for (const TimeSeriesRow& r : rows) {
    const auto values = TimeSeriesValues(r);
    for (std::size_t i = 0; i < values.size(); ++i) columns[i].push_back(ValueJson(i, values[i]));
    columns.back().push_back(std::string(StepModeName(r.mode)));
  }
  return columns;
}

}  // namespace

Json TimeSeriesToJson(std::span<const TimeSeriesRow> rows) {
  std::vector<Json> columns = Columns(rows);
  Json j = Json::object();
  for (std::size_t i = 0; i < columns.size(); ++i) j[std::string(kSignals[i].name)] = std::move(columns[i]);
  return j;
}

Json TimeSeriesColumnsJson(std::span<const TimeSeriesRow> rows) {
  std::vector<Json> columns = Columns(rows);
  Json signals = Json::array();
  Json data = Json::array();
  for (std::size_t i = 0; i < columns.size(); ++i) {
    signals.push_back({{"name", kSignals[i].name}, {"unit", kSignals[i].unit}});
    data.push_back(std::move(columns[i]));
  }
  return Json{{"signals", std::move(signals)}, {"data", std::move(data)}};
}

Json SweepTableToJson(const SweepTable& t) {
  Json cols = Json::array();
  for (const SweepColumn& c : t.columns) {
    Json col = {{"label", c.Label()},
                {"calibration", c.calibration},
                {"cycle", c.cycle},
                {"initial_soc_pct", Num(c.initial_soc * 100.0)},
                {"valid", c.valid()}};
    if (!c.valid()) col["invalid_reason"] = c.summary.invalid_reason;
    if (c.weighted) col["weighted"] = WeightedSummaryToJson(*c.weighted);
    cols.push_back(std::move(col));
  }
  Json rows = Json::array();
  for (const SweepRow& r : t.rows) {
    Json values = Json::array(), diffs = Json::array();
    for (double v : r.values) values.push_back(Num(v));
    for (double d : r.diff_pct) diffs.push_back(Num(d));
    rows.push_back({{"name", r.name}, {"label", r.label}, {"unit", r.unit}, {"values", values}, {"diff_pct", diffs}});
  }
  return {{"reference_column", t.reference_column}, {"columns", cols}, {"rows", rows}};
}

std::string SweepTableToCsv(const SweepTable& t) {
  std::string out = "metric,label,unit";
  for (const SweepColumn& c : t.columns) out += "," + CsvField(c.Label());
  for (const SweepColumn& c : t.columns) out += "," + CsvField(c.Label() + " diff_pct");
  out += '\n';
  for (const SweepRow& r : t.rows) {
    out += r.name + "," + CsvField(r.label) + "," + CsvField(r.unit);
    for (double v : r.values) {
      out += ',';
      AppendNumber(&out, v);
    }
    const bool ref_valid = static_cast<size_t>(t.reference_column) < t.columns.size() &&
                           t.columns[static_cast<size_t>(t.reference_column)].valid();
    for (size_t c = 0; c < r.diff_pct.size(); ++c) {
      out += ',';
      if (c < t.columns.size() && (!t.columns[c].valid() || !ref_valid)) {
        out += t.columns[c].valid() ? "invalid reference" : "invalid";
      } else {
        AppendNumber(&out, r.diff_pct[c]);
      }
    }
    out += '\n';
  }
  out += "invalid_reason,Why a run is invalid,";
  for (const SweepColumn& c : t.columns) out += "," + CsvField(c.summary.invalid_reason);
  for (size_t c = 0; c < t.columns.size(); ++c) out += ',';
  out += '\n';
  return out;
}

Json ComparisonRowToJson(const ComparisonRow& row) {
  Json j = {{"strategy", row.strategy},
            {"schedule", row.schedule},
            {"cycle", row.cycle},
            {"initial_soc_pct", Num(units::FractionToPct(row.initial_soc))}};
  for (const ComparisonColumn& c : ComparisonColumns()) j[std::string(c.name)] = Num(c.value(row));
  if (!row.dp_error.empty()) j["dp_error"] = row.dp_error;
  return j;
}

Json ComparisonTableToJson(const ComparisonTable& t, double soc_target, double soc_band) {
  Json columns = Json::array();
  for (const ComparisonColumn& c : ComparisonColumns()) {
    columns.push_back({{"name", std::string(c.name)}, {"label", std::string(c.label)}});
  }
  Json rows = Json::array();
  for (const ComparisonRow& r : t.rows) rows.push_back(ComparisonRowToJson(r));
  return {{"kind", "comparison"},
          {"soc_target_pct", Num(units::FractionToPct(soc_target))},
          {"soc_band_pct", Num(units::FractionToPct(soc_band))},
          {"dp_solves", t.dp_solves},
          {"dp_min_engine_on_s", t.dp_min_engine_on_s},
          {"columns", std::move(columns)},
          {"rows", std::move(rows)}};
}

std::string ComparisonTableToCsv(const ComparisonTable& t) {
  std::string out = "strategy,schedule,cycle,initial_soc_pct";
  for (const ComparisonColumn& c : ComparisonColumns()) out += "," + std::string(c.name);
  out += '\n';
  for (const ComparisonRow& r : t.rows) {
    out += CsvField(r.strategy) + "," + CsvField(r.schedule) + "," + CsvField(r.cycle) + ",";
    AppendNumber(&out, units::FractionToPct(r.initial_soc));
    for (const ComparisonColumn& c : ComparisonColumns()) {
      out += ',';
      AppendNumber(&out, c.value(r));
    }
    out += '\n';
  }
  return out;
}

}  // namespace hevcal::codec
