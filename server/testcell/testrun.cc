#include "server/testcell/testrun.h"

#include <algorithm>
#include <cmath>

#include "server/codec/model_json.h"
#include "server/codec/run_json.h"

namespace hevcal::testcell {
namespace {

Json Num(double x) {
  if (!std::isfinite(x)) return nullptr;
  return codec::RoundSignificant(x);
}

// A core error about a signal ("/channels/soc: covers ...") names the file's channel too.
Status NameChannel(const Status& s, const DecodedFile& d) {
  const std::string pointer = s.Pointer();
  const std::string prefix = "/channels/";
  if (pointer.rfind(prefix, 0) != 0) return s;
  const std::string key = pointer.substr(prefix.size());
  for (const ChannelUse& u : d.used) {
    if (u.key == key) return Status::FieldError(pointer, "channel '" + u.channel + "' " + s.Reason());
  }
  return s;
}

Json WithUnmeasured(Json j, const MeasuredMetrics& m) {
  for (std::string_view name : m.unmeasured) {
    if (j.contains(std::string(name))) j[std::string(name)] = nullptr;
  }
  return j;
}

Json Difference(const RunDifference& d) {
  return {{"samples", d.samples},
          {"fuel_measured_g", Num(d.fuel_measured_g)},
          {"fuel_simulated_g", Num(d.fuel_simulated_g)},
          {"fuel_diff_pct", Num(d.fuel_diff_pct)},
          {"final_soc_measured_pct", Num(d.final_soc_measured * 100.0)},
          {"final_soc_simulated_pct", Num(d.final_soc_simulated * 100.0)},
          {"soc_rmse_pct", Num(d.soc_rmse * 100.0)},
          {"speed_rmse_kph", Num(d.speed_rmse_mps * 3.6)},
          {"app_rmse_pct", Num(d.app_rmse * 100.0)},
          {"gear_agreement_pct", Num(d.gear_agreement * 100.0)},
          {"shifts_measured", Num(d.shifts_measured)},
          {"shifts_simulated", Num(d.shifts_simulated)},
          {"shift_count_diff", Num(d.shift_count_diff)},
          {"engine_on_time_measured_s", Num(d.engine_on_time_measured_s)},
          {"engine_on_time_simulated_s", Num(d.engine_on_time_simulated_s)},
          {"engine_on_time_diff_s", Num(d.engine_on_time_diff_s)}};
}

}  // namespace

Result<TestRunReport> EvaluateTestRun(std::string_view file_bytes, const TestRunInputs& inputs) {
  if (inputs.vehicle == nullptr) return Status::Internal("EvaluateTestRun: no vehicle");
  TestRunReport report;
  DecodeOptions decode;
  decode.fuel_density_g_per_l = inputs.vehicle->engine().fuel().density_g_per_l;
  HEVCAL_ASSIGN_OR_RETURN(report.decoded, DecodeMeasuredFile(file_bytes, inputs.meta, decode));
  HEVCAL_ASSIGN_OR_RETURN(const Powertrain pt, Powertrain::Create(inputs.vehicle));
  auto measured = ComputeMeasuredMetrics(report.decoded.run, pt, inputs.cycle.cycle, inputs.cycle.segments, inputs.params);
  if (!measured.ok()) return NameChannel(measured.status(), report.decoded);
  report.measured = std::move(measured).value();
  if (!inputs.calibration) return report;

  const double measured_initial = report.measured.summary.initial_soc;
  if (!inputs.initial_soc && !std::isfinite(measured_initial)) {
    return Status::FieldError("/initial_soc_pct",
                              "needed for the simulation: the file logs no SOC (map channels.soc or give initial_soc_pct)");
  }
  report.simulated_initial_soc = inputs.initial_soc.value_or(measured_initial);
  HEVCAL_ASSIGN_OR_RETURN(const Simulator sim, Simulator::Create(pt, *inputs.calibration));
  SimulationOptions o;
  o.initial_soc = report.simulated_initial_soc;
  o.segments = inputs.cycle.segments;
  o.record_timeseries = true;
  o.metrics = inputs.params.metrics;
  o.cancel = inputs.control.cancel;
  o.progress = inputs.control.progress;
  HEVCAL_ASSIGN_OR_RETURN(SimulationResult simulated, sim.Run(inputs.cycle.cycle, o));
  HEVCAL_ASSIGN_OR_RETURN(SimulationComparison comparison,
                          CompareWithSimulation(report.measured, simulated, inputs.cycle.segments));
  report.simulated = std::move(simulated);
  report.comparison = std::move(comparison);
  return report;
}

Json MeasuredSummaryToJson(const MeasuredMetrics& m, const TestRunCycle& cycle, const MetricsParams& metrics) {
  Json j = WithUnmeasured(codec::SummaryToJson(m.summary), m);
  const bool initial_known =
      std::find(m.unmeasured.begin(), m.unmeasured.end(), "initial_soc_pct") == m.unmeasured.end();
  j["soc_source"] = m.soc_logged                            ? "logged"
                    : std::isfinite(m.soc_integrated_final) ? "integrated_current"
                    : initial_known                         ? "initial_only"
                                                            : "none";
  j["soc_integrated_final_pct"] = Num(m.soc_integrated_final * 100.0);
  j["soc_logged_minus_integrated_pct"] = Num(m.soc_logged_minus_integrated * 100.0);
  j["soc_trace_rmse_pct"] = Num(m.soc_trace_rmse * 100.0);
  j["carbon_balance_fuel_economy_mpg"] = Num(m.carbon_balance_fuel_economy_mpg);
  j["carbon_balance_difference_pct"] = Num(m.carbon_balance_difference_pct);
  if (m.emissions_g) {
    j["emissions_g"] = {{"hc", Num(m.emissions_g->hc_g)}, {"co", Num(m.emissions_g->co_g)}, {"co2", Num(m.emissions_g->co2_g)}};
    j["emissions_source"] = m.emissions_source;
  } else {
    j["emissions_g"] = nullptr;
    j["emissions_source"] = nullptr;
  }
  const bool gears = std::find(m.unmeasured.begin(), m.unmeasured.end(), "shifts") == m.unmeasured.end();
  const bool engine = std::find(m.unmeasured.begin(), m.unmeasured.end(), "engine_starts") == m.unmeasured.end();
  const DriveabilityMetrics& d = m.driveability;
  j["shift_events"] = gears ? Json(d.shift_events) : Json(nullptr);
  j["hunting_events"] = gears ? Json(d.hunting_events) : Json(nullptr);
  j["min_time_in_gear_s"] = gears ? Num(d.min_time_in_gear_s) : Json(nullptr);
  j["median_time_in_gear_s"] = gears ? Num(d.median_time_in_gear_s) : Json(nullptr);
  j["engine_starts_per_km"] = engine ? Num(d.engine_starts_per_km) : Json(nullptr);
  j["short_engine_on_events"] = engine ? Json(d.short_engine_on_events) : Json(nullptr);
  j["measured_duration_s"] = Num(m.measured_duration_s);
  j["time_offset_s"] = Num(m.time_offset_s);
  j["time_offset_source"] = m.time_offset_source;
  j["unmeasured"] = m.unmeasured;
  if (!cycle.segment_names.empty() && cycle.segment_names.size() == m.segment_summaries.size()) {
    Json segs = Json::array();
    for (size_t i = 0; i < m.segment_summaries.size(); ++i) {
      Json s = WithUnmeasured(codec::SummaryToJson(m.segment_summaries[i]), m);
      s["name"] = cycle.segment_names[i];
      s["weight_pct"] = Num(i < cycle.weights.size() ? cycle.weights[i] * 100.0 : 0.0);
      segs.push_back(std::move(s));
    }
    j["segments"] = std::move(segs);
    if (cycle.weights.size() == m.segment_summaries.size()) {
      j["weighted"] = codec::WeightedSummaryToJson(CombineWeighted(m.segment_summaries, cycle.weights, metrics));
    }
  }
  return j;
}

Json ComparisonToJson(const SimulationComparison& c, const std::vector<std::string>& segment_names) {
  Json segs = Json::array();
  for (size_t i = 0; i < c.segments.size(); ++i) {
    Json s = Difference(c.segments[i]);
    s["name"] = i < segment_names.size() ? segment_names[i] : "segment " + std::to_string(i + 1);
    segs.push_back(std::move(s));
  }
  return {{"whole", Difference(c.whole)}, {"segments", segs}};
}

Json TestRunReportToJson(const TestRunReport& r, const TestRunInputs& inputs) {
  Json j = Json::object();
  j["kind"] = "testrun_report";
  j["format"] = r.decoded.format;
  j["cycle"] = inputs.cycle.name;
  j["calibration"] = inputs.calibration ? Json(inputs.calibration->name) : Json(nullptr);
  j["strategy"] = inputs.calibration ? Json(std::string(StrategyName(inputs.calibration->torque_split.strategy)))
                                     : Json(nullptr);
  Json channels = Json::array();
  for (const ChannelUse& u : r.decoded.used) {
    channels.push_back({{"signal", u.key}, {"channel", u.channel}, {"unit", u.unit}, {"guessed", u.guessed},
                        {"samples", u.samples}});
  }
  j["channels"] = std::move(channels);
  j["meta"] = TestRunMetaToJson(inputs.meta);
  j["measured"] = MeasuredSummaryToJson(r.measured, inputs.cycle, inputs.params.metrics);
  if (r.simulated) {
    const codec::RunLabels labels{inputs.cycle.name, inputs.calibration->name,
                                  std::string(StrategyName(inputs.calibration->torque_split.strategy)),
                                  inputs.cycle.segment_names, inputs.cycle.weights};
    j["simulated"] = codec::SimulationSummaryToJson(*r.simulated, labels, inputs.params.metrics);
    j["comparison"] = ComparisonToJson(*r.comparison, inputs.cycle.segment_names);
    const MeasuredMetrics sim = MetricsOfSimulation(*r.simulated, inputs.params.driveability);
    const NamedMeasuredRun columns[] = {{"measured", inputs.cycle.name, &r.measured},
                                        {"simulated", inputs.cycle.name, &sim}};
    j["table"] = codec::SweepTableToJson(CompareMeasuredRuns(columns, 0));
  }
  return j;
}

Json MeasuredTraceColumnsJson(const MeasuredTrace& t) {
  const auto column = [](const std::vector<double>& values, double scale) {
    Json c = Json::array();
    for (double v : values) c.push_back(Num(v * scale));
    return c;
  };
  Json gear = Json::array();
  for (int g : t.gear) gear.push_back(g > 0 ? Json(g) : Json(nullptr));
  Json on = Json::array();
  for (uint8_t e : t.engine_on) on.push_back(e != 0);
  const bool has_app = std::any_of(t.app.begin(), t.app.end(), [](double v) { return std::isfinite(v); });
  const bool has_gear = std::any_of(t.gear.begin(), t.gear.end(), [](int g) { return g > 0; });
  Json signals = Json::array();
  Json data = Json::array();
  const auto add = [&](const char* name, const char* unit, Json values) {
    signals.push_back({{"name", name}, {"unit", unit}});
    data.push_back(std::move(values));
  };
  add("time_s", "s", column(t.time_s, 1.0));
  add("target_speed_kph", "km/h", column(t.target_mps, 3.6));
  add("speed_kph", "km/h", column(t.speed_mps, 3.6));
  add("app_pct", "%", has_app ? column(t.app, 100.0) : Json(std::vector<std::nullptr_t>(t.time_s.size(), nullptr)));
  add("gear", "-", has_gear ? std::move(gear) : Json(std::vector<std::nullptr_t>(t.time_s.size(), nullptr)));
  add("engine_on", "-", std::move(on));
  add("soc_pct", "%", column(t.soc, 100.0));
  return Json{{"signals", std::move(signals)}, {"data", std::move(data)}};
}

std::string ColumnsJsonToCsv(const Json& series) {
  const Json& signals = series.at("signals");
  const Json& data = series.at("data");
  std::string out;
  for (std::size_t i = 0; i < signals.size(); ++i) {
    if (i) out += ',';
    out += signals[i].value("name", "");
  }
  out += '\n';
  const std::size_t rows = data.empty() ? 0 : data[0].size();
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t i = 0; i < data.size(); ++i) {
      if (i) out += ',';
      const Json& v = r < data[i].size() ? data[i][r] : Json(nullptr);
      if (v.is_boolean()) {
        out += v.get<bool>() ? '1' : '0';
      } else if (!v.is_null()) {
        out += v.dump();
      }
    }
    out += '\n';
  }
  return out;
}

Result<std::string> MeasuredColumnsToCsv(const Json& columns) {
  if (!columns.is_object() || columns.empty()) {
    return Status::FieldError("/columns", "expected an object of columns ({\"time_s\": [...], \"speed [km/h]\": [...]})");
  }
  std::vector<std::pair<std::string, const Json*>> cols;
  std::size_t rows = 0;
  for (auto it = columns.begin(); it != columns.end(); ++it) {
    const std::string pointer = "/columns/" + it.key();
    if (!it->is_array()) return Status::FieldError(pointer, "expected an array of numbers");
    if (it.key().find_first_of(",\"\r\n") != std::string::npos) {
      return Status::FieldError(pointer, "a column name may not hold a comma, a quote or a line break");
    }
    if (!cols.empty() && it->size() != rows) {
      return Status::FieldError(pointer, std::to_string(it->size()) + " values, but '" + cols.front().first + "' has " +
                                             std::to_string(rows));
    }
    rows = it->size();
    for (std::size_t i = 0; i < it->size(); ++i) {
      const Json& v = (*it)[i];
      if (!v.is_null() && !v.is_number()) {
        return Status::FieldError(pointer + "/" + std::to_string(i), "expected a number or null");
      }
    }
    cols.emplace_back(it.key(), &*it);
  }
  std::string out;
  for (std::size_t c = 0; c < cols.size(); ++c) {
    if (c) out += ',';
    out += cols[c].first;
  }
  out += '\n';
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (c) out += ',';
      const Json& v = (*cols[c].second)[r];
      if (!v.is_null()) out += v.dump();
    }
    out += '\n';
  }
  return out;
}

}  // namespace hevcal::testcell
