#include "server/codec/calibration_json.h"

#include "core/units.h"
#include "server/codec/json_reader.h"
#include "server/codec/model_json.h"
#include "server/codec/schedule_json.h"

namespace hevcal::codec {
namespace {

double Pct(double fraction) { return RoundSignificant(fraction * 100.0); }

void ReadCostFunction(ObjectReader& r, CostFunctionParams* p) {
  p->w1_ev_loss = r.NumberOr("w1_ev_loss", p->w1_ev_loss);
  p->w2_ic_loss = r.NumberOr("w2_ic_loss", p->w2_ic_loss);
  p->w3_charge_sustaining = r.NumberOr("w3_charge_sustaining", p->w3_charge_sustaining);
  p->w4_transient = r.NumberOr("w4_transient", p->w4_transient);
  p->cs_k_norm = r.NumberOr("cs_k_norm", p->cs_k_norm);
  p->cs_k_exp = r.OptInteger("cs_k_exp").value_or(p->cs_k_exp);
  p->trns_k_sat_nm = r.NumberOr("trns_k_sat_nm", p->trns_k_sat_nm);
  p->trns_k_norm_per_nm = r.NumberOr("trns_k_norm_per_nm", p->trns_k_norm_per_nm);
  p->engine_off_cost = r.NumberOr("engine_off_cost", p->engine_off_cost);
}

void ReadEcms(ObjectReader& r, EcmsParams* p) {
  p->equivalence_factor = r.NumberOr("equivalence_factor", p->equivalence_factor);
  if (auto v = r.OptNumber("soc_min_pct")) p->soc_min = units::PctToFraction(*v);
  if (auto v = r.OptNumber("soc_max_pct")) p->soc_max = units::PctToFraction(*v);
  p->penalty_exponent = r.OptInteger("penalty_exponent").value_or(p->penalty_exponent);
}

void ReadAdaptiveEcms(ObjectReader& r, AdaptiveEcmsParams* p) {
  p->equivalence_factor = r.NumberOr("equivalence_factor", p->equivalence_factor);
  p->kp_per_pct = r.NumberOr("kp_per_pct", p->kp_per_pct);
  p->kp_outside_band_per_pct = r.NumberOr("kp_outside_band_per_pct", p->kp_outside_band_per_pct);
  p->feedback_band_pct = r.NumberOr("feedback_band_pct", p->feedback_band_pct);
  p->k3_per_pct3 = r.NumberOr("k3_per_pct3", p->k3_per_pct3);
  p->ki_per_pct_s = r.NumberOr("ki_per_pct_s", p->ki_per_pct_s);
  p->s_min = r.NumberOr("s_min", p->s_min);
  p->s_max = r.NumberOr("s_max", p->s_max);
  p->start_threshold_gps = r.NumberOr("start_threshold_gps", p->start_threshold_gps);
  p->stop_threshold_gps = r.NumberOr("stop_threshold_gps", p->stop_threshold_gps);
  p->min_engine_on_s = r.NumberOr("min_engine_on_s", p->min_engine_on_s);
  p->min_engine_off_s = r.NumberOr("min_engine_off_s", p->min_engine_off_s);
  p->kinetic_energy_share = r.NumberOr("kinetic_energy_share", p->kinetic_energy_share);
  p->integral_band_pct = r.NumberOr("integral_band_pct", p->integral_band_pct);
  if (auto v = r.OptNumber("shift_gate_margin_gps")) p->shift_gate_margin_gps = *v;
}

// The strategies' JSON names and objects, in StrategyParams order.
constexpr const char* kStrategyObjects[] = {"cost_function", "ecms", "adaptive_ecms"};

}  // namespace

Json AdaptiveEcmsParamsToJson(const AdaptiveEcmsParams& a) {
  Json j = {{"equivalence_factor", a.equivalence_factor},
          {"kp_per_pct", a.kp_per_pct},
          {"kp_outside_band_per_pct", a.kp_outside_band_per_pct},
          {"feedback_band_pct", a.feedback_band_pct},
          {"k3_per_pct3", a.k3_per_pct3},
          {"ki_per_pct_s", a.ki_per_pct_s},
          {"s_min", a.s_min},
          {"s_max", a.s_max},
          {"start_threshold_gps", a.start_threshold_gps},
          {"stop_threshold_gps", a.stop_threshold_gps},
          {"min_engine_on_s", a.min_engine_on_s},
          {"min_engine_off_s", a.min_engine_off_s},
          {"kinetic_energy_share", a.kinetic_energy_share},
          {"integral_band_pct", a.integral_band_pct}};
  // Written only when on, so that documents and exports without the gate stay as they were.
  if (a.shift_gate_margin_gps) j["shift_gate_margin_gps"] = *a.shift_gate_margin_gps;
  return j;
}

Json TorqueSplitParamsToJson(const TorqueSplitParams& p) {
  Json j = {{"strategy", std::string(StrategyName(p.strategy))},
            {"soc_target_pct", Pct(p.soc_target)},
            {"motor_torque_candidates", p.motor_torque_candidates},
            {"motor_torque_refinements", p.motor_torque_refinements},
            {"min_engine_state_s", p.min_engine_state_s}};
  if (const auto* cf = std::get_if<CostFunctionParams>(&p.strategy)) {
    j["cost_function"] = {{"w1_ev_loss", cf->w1_ev_loss},
                          {"w2_ic_loss", cf->w2_ic_loss},
                          {"w3_charge_sustaining", cf->w3_charge_sustaining},
                          {"w4_transient", cf->w4_transient},
                          {"cs_k_norm", cf->cs_k_norm},
                          {"cs_k_exp", cf->cs_k_exp},
                          {"trns_k_sat_nm", cf->trns_k_sat_nm},
                          {"trns_k_norm_per_nm", cf->trns_k_norm_per_nm},
                          {"engine_off_cost", cf->engine_off_cost}};
  } else if (const auto* a = std::get_if<AdaptiveEcmsParams>(&p.strategy)) {
    j["adaptive_ecms"] = AdaptiveEcmsParamsToJson(*a);
  } else {
    const auto& e = std::get<EcmsParams>(p.strategy);
    j["ecms"] = {{"equivalence_factor", e.equivalence_factor},
                 {"soc_min_pct", Pct(e.soc_min)},
                 {"soc_max_pct", Pct(e.soc_max)},
                 {"penalty_exponent", e.penalty_exponent}};
  }
  return j;
}

Result<TorqueSplitParams> TorqueSplitParamsFromJson(const Json& j, const std::string& pointer) {
  if (!j.is_object()) {
    return Status::FieldError(pointer.empty() ? "/" : pointer, "expected an object, got " + JsonTypeName(j));
  }
  ObjectReader r(j, pointer);
  TorqueSplitParams p;
  const std::string strategy = r.StringOr("strategy", "cost_function");
  if (auto v = r.OptNumber("soc_target_pct")) p.soc_target = units::PctToFraction(*v);
  p.motor_torque_candidates = r.OptInteger("motor_torque_candidates").value_or(p.motor_torque_candidates);
  p.motor_torque_refinements = r.OptInteger("motor_torque_refinements").value_or(p.motor_torque_refinements);
  p.min_engine_state_s = r.NumberOr("min_engine_state_s", p.min_engine_state_s);
  if (strategy == "cost_function") {
    CostFunctionParams cf;
    r.Object("cost_function", false, [&](ObjectReader& o) { ReadCostFunction(o, &cf); });
    p.strategy = cf;
  } else if (strategy == "ecms") {
    EcmsParams e;
    r.Object("ecms", false, [&](ObjectReader& o) { ReadEcms(o, &e); });
    p.strategy = e;
  } else if (strategy == "adaptive_ecms") {
    AdaptiveEcmsParams a;
    a.min_engine_off_s = p.min_engine_state_s;  // documents from before the field
    r.Object("adaptive_ecms", false, [&](ObjectReader& o) { ReadAdaptiveEcms(o, &a); });
    p.strategy = a;
  } else {
    r.Fail("strategy",
           "must be \"cost_function\", \"ecms\" or \"adaptive_ecms\", got \"" + strategy + "\"");
  }
  for (const char* other : kStrategyObjects) {
    if (other != strategy && r.Has(other)) r.Fail(other, "given with strategy \"" + strategy + "\"");
  }
  HEVCAL_RETURN_IF_ERROR(r.Finish());
  const Status valid = ValidateTorqueSplitParams(p);
  if (!valid.ok()) return pointer.empty() ? valid : valid.Prefixed(pointer);
  return p;
}

Json ShiftLogicParamsToJson(const ShiftLogicParams& p) {
  return {{"min_time_in_gear_s", p.min_time_in_gear_s},
          {"kickdown_horizon_s", p.kickdown_horizon_s},
          {"upshift_torque_reserve", p.upshift_torque_reserve},
          {"first_gear_at_standstill", p.first_gear_at_standstill}};
}

Json CalibrationToJson(const Calibration& c, const Json& source, const Json& schedule_params) {
  return {{"kind", "calibration"},
          {"name", c.name},
          {"schedule", ScheduleToJson(c.schedule, schedule_params)},
          {"shift_logic", ShiftLogicParamsToJson(c.shift_logic)},
          {"torque_split", TorqueSplitParamsToJson(c.torque_split)},
          {"source", source}};
}

Result<CalibrationDocument> CalibrationDocumentFromJson(const Json& j) {
  if (!j.is_object()) return Status::FieldError("/", "expected an object, got " + JsonTypeName(j));
  const auto kind = j.find("kind");
  if (kind != j.end() && kind->is_string() && *kind == "shift_schedule") {
    HEVCAL_ASSIGN_OR_RETURN(ScheduleDocument s, ScheduleDocumentFromJson(j));
    CalibrationDocument d;
    d.calibration.schedule = std::move(s.schedule);
    d.schedule_params = std::move(s.params);
    d.source = std::move(s.source);
    return d;
  }
  // Every section is read even when another failed, so an upload lists every bad field
  // at once (issue 17): the reader's issues, then the schedule's, the torque split's and
  // the shift logic's.
  ObjectReader r(j, "");
  CalibrationDocument d;
  Status sections;
  const std::string k = r.String("kind");
  if (r.ok() && k != "calibration") r.Fail("kind", "must be \"calibration\" or \"shift_schedule\", got \"" + k + "\"");
  d.calibration.name = r.StringOr("name", "");
  const Json* schedule = r.Raw("schedule");
  if (schedule == nullptr) {
    sections.Update(Status::FieldError("/schedule", "missing"));
  } else if (auto s = ScheduleDocumentFromJson(*schedule); !s.ok()) {
    sections.Update(s.status().Prefixed("/schedule"));
  } else {
    d.calibration.schedule = std::move(s->schedule);
    d.schedule_params = std::move(s->params);
  }
  r.Object("shift_logic", false, [&](ObjectReader& o) {
    ShiftLogicParams& sl = d.calibration.shift_logic;
    sl.min_time_in_gear_s = o.NumberOr("min_time_in_gear_s", sl.min_time_in_gear_s);
    sl.kickdown_horizon_s = o.NumberOr("kickdown_horizon_s", sl.kickdown_horizon_s);
    sl.upshift_torque_reserve = o.NumberOr("upshift_torque_reserve", sl.upshift_torque_reserve);
    sl.first_gear_at_standstill = o.BoolOr("first_gear_at_standstill", sl.first_gear_at_standstill);
  });
  if (const Json* ts = r.Raw("torque_split")) {
    auto p = TorqueSplitParamsFromJson(*ts, "/torque_split");
    if (p.ok()) d.calibration.torque_split = std::move(p).value();
    else sections.Update(p.status());
  }
  if (const Json* src = r.Raw("source")) {
    if (src->is_object()) d.source = *src;
    else sections.Update(Status::FieldError("/source", "expected an object, got " + JsonTypeName(*src)));
  }
  Status all = r.Finish();
  // The shift logic's ranges, once its numbers were read.
  if (all.ok()) sections.Update(ValidateShiftLogicParams(d.calibration.shift_logic).Prefixed("/shift_logic"));
  all.Update(sections);
  HEVCAL_RETURN_IF_ERROR(all);
  return d;
}

ShapingParams ScheduleShapingParams(const CalibrationDocument& d) {
  auto p = GenerationParamsFromJson(d.schedule_params);
  return p.ok() ? p->shaping : ShapingParams{};
}

Status CheckScheduleShaping(const CalibrationDocument& d, const Vehicle& vehicle) {
  const ShapingParams shaping = ScheduleShapingParams(d);
  if (!shaping.enabled) return Status::Ok();
  return CheckShapedSchedule(d.calibration.schedule, vehicle, shaping).Prefixed("/schedule");
}

}  // namespace hevcal::codec
