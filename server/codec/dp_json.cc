#include "server/codec/dp_json.h"

#include <cstdio>
#include <vector>

#include "core/units.h"
#include "server/codec/json_reader.h"
#include "server/codec/model_json.h"

namespace hevcal::codec {
namespace {

std::vector<double> Scaled(const std::vector<double>& v, double factor) {
  std::vector<double> out;
  out.reserve(v.size());
  for (double x : v) out.push_back(RoundSignificant(x * factor));
  return out;
}

void ReadSchedule(ObjectReader& r, DpScheduleParams* s) {
  const bool layered = r.BoolOr("soc_dependent", false);
  std::vector<double> layers = r.OptNumbers("soc_pct", units::PctToFraction);
  if (auto v = r.OptNumber("soc_target_pct")) s->soc_target = units::PctToFraction(*v);
  if (layered) {
    s->soc_layers = layers.empty() ? SocLayersAround(s->soc_target) : layers;
  } else if (!layers.empty()) {
    r.Fail("soc_pct", "given without \"soc_dependent\": true");
  }
  if (auto v = r.OptNumber("hysteresis_kph")) s->hysteresis_mps = units::KphToMps(*v);
  s->neighbour_weight = r.NumberOr("neighbour_weight", s->neighbour_weight);
  s->ev_vote_weight = r.NumberOr("ev_vote_weight", s->ev_vote_weight);
  if (r.Has("app_pct")) s->app = r.Numbers("app_pct", units::PctToFraction);
  if (r.Has("speed_kph")) s->speed_mps = r.Numbers("speed_kph", units::KphToMps);
}

}  // namespace

Result<DpOptions> DpOptionsFromJson(const Json& j, const Vehicle& vehicle, const std::string& pointer) {
  if (!j.is_object()) {
    return Status::FieldError(pointer.empty() ? "/" : pointer, "expected an object, got " + JsonTypeName(j));
  }
  ObjectReader r(j, pointer);
  DpOptions o;
  DpParams& p = o.dp;
  if (auto v = r.OptNumber("soc_step_pct")) p.soc_step = units::PctToFraction(*v);
  if (auto v = r.OptNumber("soc_window_pct")) p.soc_window = units::PctToFraction(*v);
  p.motor_torque_levels = r.OptInteger("motor_torque_levels").value_or(p.motor_torque_levels);
  p.shift_penalty_g = r.NumberOr("shift_penalty_g", p.shift_penalty_g);
  p.engine_start_penalty_g = r.NumberOr("engine_start_penalty_g", p.engine_start_penalty_g);
  if (auto v = r.OptNumber("final_soc_min_pct")) p.final_soc_min = units::PctToFraction(*v);
  p.initial_gear = r.OptInteger("initial_gear").value_or(p.initial_gear);
  p.max_step_s = r.NumberOr("max_step_s", p.max_step_s);
  p.min_engine_on_s = r.NumberOr("min_engine_on_s", p.min_engine_on_s);
  p.threads = r.OptInteger("threads").value_or(p.threads);
  r.Object("schedule", false, [&](ObjectReader& s) { ReadSchedule(s, &o.schedule); });
  HEVCAL_RETURN_IF_ERROR(r.Finish());
  // The initial SOC is the caller's; validate the rest against a SOC inside the window.
  DpParams check = p;
  check.initial_soc = vehicle.battery().soc_min();
  Status valid = ValidateDpParams(check, vehicle);
  if (valid.ok()) valid = ValidateDpScheduleParams(o.schedule).Prefixed("/schedule");
  if (!valid.ok()) return pointer.empty() ? valid : valid.Prefixed(pointer);
  return o;
}

Json DpOptionsToJson(const DpOptions& o) {
  const DpParams& p = o.dp;
  Json j = {{"soc_step_pct", RoundSignificant(units::FractionToPct(p.soc_step))},
            {"soc_window_pct", RoundSignificant(units::FractionToPct(p.soc_window))},
            {"motor_torque_levels", p.motor_torque_levels},
            {"shift_penalty_g", p.shift_penalty_g},
            {"engine_start_penalty_g", p.engine_start_penalty_g},
            {"initial_gear", p.initial_gear},
            {"max_step_s", p.max_step_s},
            {"threads", p.threads}};
  if (p.min_engine_on_s > 0) j["min_engine_on_s"] = p.min_engine_on_s;
  if (p.final_soc_min) j["final_soc_min_pct"] = RoundSignificant(units::FractionToPct(*p.final_soc_min));
  const DpScheduleParams& s = o.schedule;
  Json sj = {{"soc_dependent", !s.soc_layers.empty()},
             {"soc_target_pct", RoundSignificant(units::FractionToPct(s.soc_target))},
             {"hysteresis_kph", RoundSignificant(units::MpsToKph(s.hysteresis_mps))},
             {"neighbour_weight", s.neighbour_weight},
             {"ev_vote_weight", s.ev_vote_weight},
             {"app_pct", Scaled(s.app, 100.0)},
             {"speed_kph", Scaled(s.speed_mps, 3.6)}};
  if (!s.soc_layers.empty()) sj["soc_pct"] = Scaled(s.soc_layers, 100.0);
  j["schedule"] = sj;
  return j;
}

Json DpResultToJson(const DpResult& r, const DpParams& params, const Vehicle& vehicle, const RunLabels& labels,
                    double elapsed_s, const MetricsParams& metrics) {
  RunLabels l = labels;
  if (l.strategy.empty()) l.strategy = "dp";
  Json j = SimulationSummaryToJson(r.run, l, metrics);
  j["dp"] = {{"objective_g", RoundSignificant(r.objective_g)},
             {"value_estimate_g", RoundSignificant(r.value_estimate_g)},
             {"soc_corrected_fuel_g", RoundSignificant(SocCorrectedFuelG(r.run.summary, vehicle))},
             {"final_soc_min_pct", RoundSignificant(units::FractionToPct(r.final_soc_min))},
             {"soc_min_pct", RoundSignificant(units::FractionToPct(r.soc_lo))},
             {"soc_max_pct", RoundSignificant(units::FractionToPct(r.soc_hi))},
             {"soc_points", r.soc_points},
             {"soc_step_pct", RoundSignificant(units::FractionToPct(params.soc_step))},
             {"gears", vehicle.gear_count()},
             {"motor_torque_levels", params.motor_torque_levels},
             {"shift_penalty_g", params.shift_penalty_g},
             {"engine_start_penalty_g", params.engine_start_penalty_g},
             {"min_engine_on_s", params.min_engine_on_s},
             {"steps", r.steps},
             {"candidates", r.candidates},
             {"evaluations", r.evaluations},
             {"memory_mib", RoundSignificant(static_cast<double>(r.memory_bytes) / (1 << 20), 4)},
             {"threads", r.threads},
             {"forward_fallback_steps", r.forward_fallback_steps},
             {"elapsed_s", RoundSignificant(elapsed_s, 4)}};
  return j;
}

Json DpResultSchema() {
  Json schema = SimulationSummarySchema();
  Json dp = Json{{"type", "object"}, {"properties", Json::object()}};
  for (const char* name : {"objective_g", "value_estimate_g", "soc_corrected_fuel_g", "final_soc_min_pct", "soc_min_pct",
                           "soc_max_pct", "soc_step_pct", "shift_penalty_g", "engine_start_penalty_g", "min_engine_on_s", "memory_mib",
                           "elapsed_s"}) {
    dp["properties"][name] = Json{{"type", "number"}};
  }
  for (const char* name : {"soc_points", "gears", "motor_torque_levels", "steps", "candidates", "evaluations",
                           "threads", "forward_fallback_steps"}) {
    dp["properties"][name] = Json{{"type", "integer"}};
  }
  schema["properties"]["dp"] = std::move(dp);
  schema["required"].push_back("dp");
  return schema;
}

namespace {

std::string Pct2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

}  // namespace

Json GapDecompositionToJson(const CalibrationGapDecomposition& d, const std::string& calibration_name) {
  Json j = {{"calibration", calibration_name},
            {"fuel_g", RoundSignificant(d.run.summary.fuel_g)},
            {"final_soc_pct", RoundSignificant(units::FractionToPct(d.run.summary.final_soc))},
            {"dp_fuel_g", RoundSignificant(d.dp.run.summary.fuel_g)},
            {"gap_pct", RoundSignificant(d.gap.gap_pct)},
            {"valid", d.valid}};
  if (!d.valid) {
    j["reason"] = d.reason;
    return j;
  }
  j["dp_fixed_gears_fuel_g"] = RoundSignificant(d.held.run.summary.fuel_g);
  j["schedule_share_pct"] = RoundSignificant(d.gap.schedule_share_pct);
  j["torque_split_share_pct"] = RoundSignificant(d.gap.torque_split_share_pct);
  j["fixed_gear_steps"] = d.held.fixed_gear_steps;
  j["fixed_gears_ignored"] = d.held.fixed_gears_ignored;
  return j;
}

std::string GapDecompositionLine(const CalibrationGapDecomposition& d, const std::string& cycle_name) {
  std::string line = cycle_name + " from " + FormatNumber(units::FractionToPct(d.run.summary.initial_soc)) +
                     " %: gap to the DP " + Pct2(d.gap.gap_pct) + " %";
  if (!d.valid) return line + ", not split: " + d.reason;
  return line + " = schedule " + Pct2(d.gap.schedule_share_pct) + " % + torque split " +
         Pct2(d.gap.torque_split_share_pct) + " % (" + std::to_string(d.held.fixed_gear_steps) +
         " steps held to the calibration's gears, " + std::to_string(d.held.fixed_gears_ignored) + " left free)";
}

Json GapDecompositionSchema() {
  Json props = Json::object();
  props["calibration"] = {{"type", "string"}};
  props["valid"] = {{"type", "boolean"}};
  props["reason"] = {{"type", "string"}};
  for (const char* n : {"fuel_g", "final_soc_pct", "dp_fuel_g", "gap_pct", "dp_fixed_gears_fuel_g", "schedule_share_pct",
                        "torque_split_share_pct"}) {
    props[n] = {{"type", "number"}};
  }
  for (const char* n : {"fixed_gear_steps", "fixed_gears_ignored"}) props[n] = {{"type", "integer"}};
  return Json{{"type", "object"},
              {"required", {"calibration", "fuel_g", "final_soc_pct", "dp_fuel_g", "gap_pct", "valid"}},
              {"properties", std::move(props)}};
}

}  // namespace hevcal::codec
