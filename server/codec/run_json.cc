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

std::string TimeSeriesToCsv(std::span<const TimeSeriesRow> rows) {
  std::string out =
      "time_s,target_speed_kph,speed_kph,app_pct,gear,engine_on,engine_speed_rpm,engine_torque_nm,fuel_gps,"
      "motor_speed_rpm,motor_torque_nm,battery_current_a,battery_voltage_v,soc_pct,friction_brake_w,mode\n";
  out.reserve(out.size() + rows.size() * 160);
  for (const TimeSeriesRow& r : rows) {
    const double values[] = {r.time_s,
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
    for (double v : values) {
      AppendNumber(&out, v);
      out += ',';
    }
    out += StepModeName(r.mode);
    out += '\n';
  }
  return out;
}

Json TimeSeriesToJson(std::span<const TimeSeriesRow> rows) {
  Json t = Json::array(), vt = Json::array(), v = Json::array(), app = Json::array(), gear = Json::array(),
       on = Json::array(), we = Json::array(), te = Json::array(), fuel = Json::array(), wm = Json::array(),
       tm = Json::array(), cur = Json::array(), volt = Json::array(), soc = Json::array(), brake = Json::array(),
       mode = Json::array();
  for (const TimeSeriesRow& r : rows) {
    t.push_back(Num(r.time_s));
    vt.push_back(Num(units::MpsToKph(r.target_speed_mps)));
    v.push_back(Num(units::MpsToKph(r.speed_mps)));
    app.push_back(Num(r.app * 100.0));
    gear.push_back(r.gear);
    on.push_back(r.engine_on);
    we.push_back(Num(units::RadpsToRpm(r.engine_speed_radps)));
    te.push_back(Num(r.engine_torque_nm));
    fuel.push_back(Num(r.fuel_gps));
    wm.push_back(Num(units::RadpsToRpm(r.motor_speed_radps)));
    tm.push_back(Num(r.motor_torque_nm));
    cur.push_back(Num(r.battery_current_a));
    volt.push_back(Num(r.battery_voltage_v));
    soc.push_back(Num(r.soc * 100.0));
    brake.push_back(Num(r.friction_brake_w));
    mode.push_back(std::string(StepModeName(r.mode)));
  }
  return {{"time_s", t},           {"target_speed_kph", vt},  {"speed_kph", v},           {"app_pct", app},
          {"gear", gear},          {"engine_on", on},         {"engine_speed_rpm", we},   {"engine_torque_nm", te},
          {"fuel_gps", fuel},      {"motor_speed_rpm", wm},   {"motor_torque_nm", tm},    {"battery_current_a", cur},
          {"battery_voltage_v", volt}, {"soc_pct", soc},      {"friction_brake_w", brake}, {"mode", mode}};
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

}  // namespace hevcal::codec
