#include "server/codec/run_json.h"

#include <cmath>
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

using Kind = TimeSeriesColumn::Kind;

constexpr TimeSeriesColumn kTimeSeriesColumns[] = {
    {"time_s", "s", Kind::kNumber, [](const TimeSeriesRow& r) { return r.time_s; }},
    {"target_speed_kph", "km/h", Kind::kNumber, [](const TimeSeriesRow& r) { return units::MpsToKph(r.target_speed_mps); }},
    {"speed_kph", "km/h", Kind::kNumber, [](const TimeSeriesRow& r) { return units::MpsToKph(r.speed_mps); }},
    {"app_pct", "%", Kind::kNumber, [](const TimeSeriesRow& r) { return r.app * 100.0; }},
    {"gear", "", Kind::kInteger, [](const TimeSeriesRow& r) { return static_cast<double>(r.gear); }},
    {"engine_on", "", Kind::kBool, [](const TimeSeriesRow& r) { return r.engine_on ? 1.0 : 0.0; }},
    {"engine_speed_rpm", "rpm", Kind::kNumber, [](const TimeSeriesRow& r) { return units::RadpsToRpm(r.engine_speed_radps); }},
    {"engine_torque_nm", "N·m", Kind::kNumber, [](const TimeSeriesRow& r) { return r.engine_torque_nm; }},
    {"fuel_gps", "g/s", Kind::kNumber, [](const TimeSeriesRow& r) { return r.fuel_gps; }},
    {"motor_speed_rpm", "rpm", Kind::kNumber, [](const TimeSeriesRow& r) { return units::RadpsToRpm(r.motor_speed_radps); }},
    {"motor_torque_nm", "N·m", Kind::kNumber, [](const TimeSeriesRow& r) { return r.motor_torque_nm; }},
    {"battery_current_a", "A", Kind::kNumber, [](const TimeSeriesRow& r) { return r.battery_current_a; }},
    {"battery_voltage_v", "V", Kind::kNumber, [](const TimeSeriesRow& r) { return r.battery_voltage_v; }},
    {"soc_pct", "%", Kind::kNumber, [](const TimeSeriesRow& r) { return r.soc * 100.0; }},
    {"friction_brake_w", "W", Kind::kNumber, [](const TimeSeriesRow& r) { return r.friction_brake_w; }},
};

}  // namespace

std::span<const TimeSeriesColumn> TimeSeriesColumns() { return kTimeSeriesColumns; }

std::string TimeSeriesToCsv(std::span<const TimeSeriesRow> rows) {
  std::string out;
  for (const TimeSeriesColumn& c : kTimeSeriesColumns) {
    out += c.name;
    out += ',';
  }
  out += "mode\n";
  out.reserve(out.size() + rows.size() * 160);
  for (const TimeSeriesRow& r : rows) {
    for (const TimeSeriesColumn& c : kTimeSeriesColumns) {
      AppendNumber(&out, c.value(r));
      out += ',';
    }
    out += StepModeName(r.mode);
    out += '\n';
  }
  return out;
}

Json TimeSeriesToJson(std::span<const TimeSeriesRow> rows) {
  Json j = Json::object();
  for (const TimeSeriesColumn& c : kTimeSeriesColumns) {
    Json column = Json::array();
    for (const TimeSeriesRow& r : rows) {
      switch (c.kind) {
        case Kind::kNumber:
          column.push_back(Num(c.value(r)));
          break;
        case Kind::kInteger:
          column.push_back(static_cast<long long>(std::llround(c.value(r))));
          break;
        case Kind::kBool:
          column.push_back(c.value(r) != 0.0);
          break;
      }
    }
    j[std::string(c.name)] = std::move(column);
  }
  Json mode = Json::array();
  for (const TimeSeriesRow& r : rows) mode.push_back(std::string(StepModeName(r.mode)));
  j["mode"] = std::move(mode);
  return j;
}

Json SweepTableToJson(const SweepTable& t) {
  Json cols = Json::array();
  for (const SweepColumn& c : t.columns) {
    Json col = {{"label", c.Label()},
                {"calibration", c.calibration},
                {"cycle", c.cycle},
                {"initial_soc_pct", Num(c.initial_soc * 100.0)}};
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
    for (double d : r.diff_pct) {
      out += ',';
      AppendNumber(&out, d);
    }
    out += '\n';
  }
  return out;
}

}  // namespace hevcal::codec
