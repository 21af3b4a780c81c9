#include "core/torque_split.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace hevcal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double IntPow(double x, int n) {
  double r = 1.0;
  for (int i = 0; i < n; ++i) r *= x;
  return r;
}

Status CheckFinite(std::string_view pointer, double v) {
  if (!std::isfinite(v)) return Status::FieldError(pointer, "not finite");
  return Status::Ok();
}

Status CheckOddExponent(std::string_view pointer, int k) {
  if (k < 1 || k > 15) return Status::FieldError(pointer, "must be an odd integer from 1 to 15");
  if (k % 2 == 0) return Status::FieldError(pointer, "must be odd (an even exponent cannot tell charging from discharging)");
  return Status::Ok();
}

// The paper's cost function, Eq 3–9, for one step.
struct CostFunctionCost {
  const LossTables* tables;
  const CostFunctionParams* p;
  double cs_per_nm;        // W3·((SOC_t − SOC)·K_norm)^K_exp / T_m,max
  double previous_te_nm;

  double operator()(const StepDemand& d, const GearPoint& g, const BatteryPoint& /*b*/,
                    const MechanicalPoint& m) const {
    const Table2D& ev = tables->pl_ev();
    double c = p->w1_ev_loss * ev.Eval(d.motor_speed_cell, ev.y().Locate(m.motor_torque_nm));
    if (m.engine_on) {
      const Table2D& ic = tables->pl_ic();
      c += p->w2_ic_loss * ic.Eval(g.engine_speed_cell, ic.y().Locate(m.engine_torque_nm));
    } else {
      c += p->w2_ic_loss * tables->pl_ic_engine_off() + p->engine_off_cost;
    }
    c += cs_per_nm * m.motor_torque_nm;
    const double te = m.engine_on ? m.engine_torque_nm : 0.0;
    const double dt = std::clamp(te - previous_te_nm, -p->trns_k_sat_nm, p->trns_k_sat_nm) * p->trns_k_norm_per_nm;
    c += p->w4_transient * dt * dt;
    return c;
  }
};

// ECMS, Eq 1–2: equivalent fuel rate in g/s.
struct EcmsCost {
  double s_over_lhv;       // s / Q_LHV, g/J
  double penalty;          // p(SOC)

  double operator()(const StepDemand& /*d*/, const GearPoint& /*g*/, const BatteryPoint& b,
                    const MechanicalPoint& m) const {
    const double i = Powertrain::CurrentForPower(b, m.battery_power_w);
    return m.fuel_gps + s_over_lhv * b.ocv_v * i * penalty;
  }
};

// SOC_ref of the adaptive ECMS at the start of step d.
double AdaptiveReference(const AdaptiveEcmsParams& a, const TorqueSplitParams& params, const Powertrain& pt,
                         const StepDemand& d) {
  const Vehicle& v = pt.vehicle();
  return SocReference(a, params.soc_target, d.v_start_mps, v.effective_mass_kg(), v.battery().capacity_as(),
                      v.battery().nominal_v());
}

// Builds the step's cost functor for the configured strategy and hands it to fn (one
// std::visit-like branch per step, none per candidate).
template <typename Fn>
auto WithCost(const TorqueSplitParams& params, const LossTables& tables, const Powertrain& pt, const StepDemand& d,
              const BatteryPoint& b, const ControllerState& state, Fn&& fn) {
  if (const auto* cf = std::get_if<CostFunctionParams>(&params.strategy)) {
    const double dev = (params.soc_target - b.soc) * cf->cs_k_norm;
    const double cs = d.motor_max_torque_nm > 0
                          ? cf->w3_charge_sustaining * IntPow(dev, cf->cs_k_exp) / d.motor_max_torque_nm
                          : 0.0;
    return fn(CostFunctionCost{&tables, cf, cs, state.previous_engine_torque_nm});
  }
  if (const auto* a = std::get_if<AdaptiveEcmsParams>(&params.strategy)) {
    const double s = EquivalenceFactor(*a, state.equivalence, b.soc, AdaptiveReference(*a, params, pt, d));
    return fn(EcmsCost{s / pt.vehicle().engine().lhv_j_per_g(), 1.0});
  }
  const auto& e = std::get<EcmsParams>(params.strategy);
  const double x = (b.soc - params.soc_target) / ((e.soc_max - e.soc_min) / 2.0);
  return fn(EcmsCost{e.equivalence_factor / pt.vehicle().engine().lhv_j_per_g(), 1.0 - IntPow(x, e.penalty_exponent)});
}

}  // namespace

std::string_view StrategyName(const StrategyParams& s) {
  if (std::holds_alternative<CostFunctionParams>(s)) return "cost_function";
  if (std::holds_alternative<AdaptiveEcmsParams>(s)) return "adaptive_ecms";
  return "ecms";
}

Status ValidateTorqueSplitParams(const TorqueSplitParams& p) {
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/soc_target_pct", p.soc_target, 0, 1, false, false));
  if (p.motor_torque_candidates < 2 || p.motor_torque_candidates > 1001) {
    return Status::FieldError("/motor_torque_candidates", "must be from 2 to 1001");
  }
  if (p.motor_torque_refinements < 0 || p.motor_torque_refinements > 20) {
    return Status::FieldError("/motor_torque_refinements", "must be from 0 to 20");
  }
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/min_engine_state_s", p.min_engine_state_s, 0, 3600));
  if (const auto* cf = std::get_if<CostFunctionParams>(&p.strategy)) {
    HEVCAL_RETURN_IF_ERROR(CheckFinite("/cost_function/w1_ev_loss", cf->w1_ev_loss));
    HEVCAL_RETURN_IF_ERROR(CheckFinite("/cost_function/w2_ic_loss", cf->w2_ic_loss));
    HEVCAL_RETURN_IF_ERROR(CheckFinite("/cost_function/w3_charge_sustaining", cf->w3_charge_sustaining));
    HEVCAL_RETURN_IF_ERROR(CheckFinite("/cost_function/w4_transient", cf->w4_transient));
    HEVCAL_RETURN_IF_ERROR(CheckScalar("/cost_function/cs_k_norm", cf->cs_k_norm, 0, 1e6));
    HEVCAL_RETURN_IF_ERROR(CheckOddExponent("/cost_function/cs_k_exp", cf->cs_k_exp));
    HEVCAL_RETURN_IF_ERROR(CheckScalar("/cost_function/trns_k_sat_nm", cf->trns_k_sat_nm, 0, 1e5, false, true));
    HEVCAL_RETURN_IF_ERROR(CheckScalar("/cost_function/trns_k_norm_per_nm", cf->trns_k_norm_per_nm, 0, 1e3));
    HEVCAL_RETURN_IF_ERROR(CheckFinite("/cost_function/engine_off_cost", cf->engine_off_cost));
  } else if (const auto* a = std::get_if<AdaptiveEcmsParams>(&p.strategy)) {
    HEVCAL_RETURN_IF_ERROR(ValidateAdaptiveEcmsParams(*a));
  } else {
    const auto& e = std::get<EcmsParams>(p.strategy);
    HEVCAL_RETURN_IF_ERROR(CheckScalar("/ecms/equivalence_factor", e.equivalence_factor, 0, 100));
    HEVCAL_RETURN_IF_ERROR(CheckScalar("/ecms/soc_min_pct", e.soc_min, 0, 1));
    HEVCAL_RETURN_IF_ERROR(CheckScalar("/ecms/soc_max_pct", e.soc_max, 0, 1));
    if (!(e.soc_max > e.soc_min)) return Status::FieldError("/ecms/soc_max_pct", "must be > soc_min_pct");
    HEVCAL_RETURN_IF_ERROR(CheckOddExponent("/ecms/penalty_exponent", e.penalty_exponent));
  }
  return Status::Ok();
}

Result<LossTables> LossTables::Create(const Vehicle& vehicle) {
  const MotorModel& motor = vehicle.motor();
  const BatteryModel& bat = vehicle.battery();
  const EngineModel& engine = vehicle.engine();

  // PL_EV on the motor grid (Eq 4) with the mean circuit.
  const Axis& mw = motor.efficiency_table().x();
  const Axis& mt = motor.efficiency_table().y();
  const double ocv = bat.mean_ocv_v();
  std::vector<std::vector<double>> ev(static_cast<size_t>(mw.size()), std::vector<double>(static_cast<size_t>(mt.size())));
  double ev_max = 0.0;
  for (int i = 0; i < mw.size(); ++i) {
    for (int j = 0; j < mt.size(); ++j) {
      const double w = mw[i];
      const double t = mt[j];
      const double p = motor.ElectricalPower(w, t);
      const double r = p > 0 ? bat.mean_r_discharge_ohm() : bat.mean_r_charge_ohm();
      const double disc = ocv * ocv - 4.0 * r * p;
      const double cur = disc >= 0 ? 2.0 * p / (ocv + std::sqrt(disc)) : ocv / (2.0 * r);
      const double v = ocv - cur * r;
      const double loss = std::abs(cur * v - t * w) + cur * cur * r;
      ev[static_cast<size_t>(i)][static_cast<size_t>(j)] = loss;
      ev_max = std::max(ev_max, loss);
    }
  }
  // PL_IC on the engine grid (Eq 7).
  const Axis& ew = engine.speed_axis();
  const Axis& et = engine.torque_axis();
  const double pl_best = engine.best_efficiency_power_loss_w();
  std::vector<std::vector<double>> ic(static_cast<size_t>(ew.size()), std::vector<double>(static_cast<size_t>(et.size())));
  double ic_max = 0.0;
  for (int i = 0; i < ew.size(); ++i) {
    for (int j = 0; j < et.size(); ++j) {
      const double loss = std::abs(engine.PowerLoss(ew[i], et[j]) - pl_best);
      ic[static_cast<size_t>(i)][static_cast<size_t>(j)] = loss;
      ic_max = std::max(ic_max, loss);
    }
  }
  if (!(ev_max > 0)) return Status::FieldError("/motor/efficiency", "PL_EV table has no loss anywhere");
  if (!(ic_max > 0)) return Status::FieldError("/engine/fuel_gps", "PL_IC table is zero everywhere");
  for (auto& row : ev) {
    for (double& x : row) x /= ev_max;
  }
  for (auto& row : ic) {
    for (double& x : row) x /= ic_max;
  }
  LossTables t;
  HEVCAL_ASSIGN_OR_RETURN(t.pl_ev_, Table2D::Create("/pl_ev", mw, mt, ev));
  HEVCAL_ASSIGN_OR_RETURN(t.pl_ic_, Table2D::Create("/pl_ic", ew, et, ic));
  t.pl_ev_max_w_ = ev_max;
  t.pl_ic_max_w_ = ic_max;
  t.pl_ic_off_ = pl_best / ic_max;
  return t;
}

Result<TorqueSplit> TorqueSplit::Create(const Powertrain& powertrain, TorqueSplitParams params) {
  HEVCAL_RETURN_IF_ERROR(ValidateTorqueSplitParams(params));
  TorqueSplit ts;
  HEVCAL_ASSIGN_OR_RETURN(ts.tables_, LossTables::Create(powertrain.vehicle()));
  ts.powertrain_ = powertrain;
  ts.params_ = params;
  return ts;
}

template <typename CostFn>
SplitDecision TorqueSplit::Search(const StepDemand& d, const GearPoint& g, const BatteryPoint& b, bool allow_on,
                                  bool allow_off, const CostFn& cost) const {
  SplitDecision best;
  best.cost = kInf;
  auto consider = [&](const MechanicalPoint& m) {
    if (!m.feasible() || !Powertrain::BatteryPowerFeasible(b, m.battery_power_w)) return;
    const double c = cost(d, g, b, m);
    if (c < best.cost) {
      best.cost = c;
      best.mech = m;
      best.found = true;
    }
  };
  const Powertrain& pt = powertrain_;
  if (!d.traction) {
    const double tm = pt.RegenTorque(d, b);
    if (allow_on) consider(pt.Mechanical(d, g, tm, true));
    if (allow_off) consider(pt.Mechanical(d, g, tm, false));
    return best;
  }
  if (allow_on && g.engine_speed_valid) {
    const int n = params_.motor_torque_candidates;
    const double span = d.motor_max_torque_nm - d.motor_min_torque_nm;
    if (span > 0) {
      // Only the candidates that keep 0 ≤ T_E ≤ WOT can be feasible; the torque balance is
      // monotone in T_m, so they form one window of indices.
      const Vehicle& veh = pt.vehicle();
      const double tm_te_zero = veh.OutputToMotor(d.output_torque_nm);
      const double tm_te_wot = veh.OutputToMotor(d.output_torque_nm - g.engine_max_torque_nm * g.engine_to_output);
      const double step = span / static_cast<double>(n - 1);
      const int i0 = std::max(0, static_cast<int>(std::ceil((tm_te_wot - d.motor_min_torque_nm) / step)) - 1);
      const int i1 = std::min(n - 1, static_cast<int>(std::floor((tm_te_zero - d.motor_min_torque_nm) / step)) + 1);
      for (int i = i0; i <= i1; ++i) consider(pt.Mechanical(d, g, Powertrain::CandidateTorque(d, i, n), true));
      if (best.found) {
        double h = step;
        for (int k = 0; k < params_.motor_torque_refinements; ++k) {
          h /= 2.0;
          const double centre = best.mech.motor_torque_nm;
          for (const double tm : {centre - h, centre + h}) {
            if (tm >= d.motor_min_torque_nm && tm <= d.motor_max_torque_nm) consider(pt.Mechanical(d, g, tm, true));
          }
        }
      }
    }
    consider(pt.Mechanical(d, g, 0.0, true));
  }
  if (allow_off) consider(pt.EngineOff(d, b));
  return best;
}

template <typename CostFn>
SplitDecision TorqueSplit::DecideWith(const StepDemand& d, const GearPoint& g, const BatteryPoint& b,
                                      const ControllerState& state, const CostFn& cost) const {
  const auto* adaptive = std::get_if<AdaptiveEcmsParams>(&params_.strategy);
  if (adaptive == nullptr) {
    const bool locked = state.engine_state_time_s < params_.min_engine_state_s;
    SplitDecision r = Search(d, g, b, !locked || state.engine_on, !locked || !state.engine_on, cost);
    if (!r.found && locked) r = Search(d, g, b, true, true, cost);
    return r;
  }
  // Adaptive ECMS: each state's cheapest candidate, then the on/off rule with its
  // thresholds; the dwell holds the current state while either is feasible.
  const double dwell_s = state.engine_on ? std::max(params_.min_engine_state_s, adaptive->min_engine_on_s)
                                         : adaptive->min_engine_off_s;
  const SplitDecision on = Search(d, g, b, true, false, cost);
  const SplitDecision off = Search(d, g, b, false, true, cost);
  const SplitDecision& current = state.engine_on ? on : off;
  if (state.engine_state_time_s < dwell_s && current.found) return current;
  const bool run = ChooseEngineOn(*adaptive, state.engine_on, on.found ? on.cost : kInf, off.found ? off.cost : kInf);
  return run ? on : off;
}

SplitDecision TorqueSplit::Decide(const StepDemand& d, const GearPoint& g, const BatteryPoint& b,
                                  const ControllerState& state) const {
  return WithCost(params_, tables_, powertrain_, d, b, state,
                  [&](const auto& cost) { return DecideWith(d, g, b, state, cost); });
}

double TorqueSplit::Cost(const StepDemand& d, const GearPoint& g, const BatteryPoint& b, const ControllerState& state,
                         const MechanicalPoint& m) const {
  return WithCost(params_, tables_, powertrain_, d, b, state, [&](const auto& cost) { return cost(d, g, b, m); });
}

bool TorqueSplit::HoldsShift(const StepDemand& d, const GearPoint& from, const GearPoint& to, const BatteryPoint& b,
                             const ControllerState& state, SplitDecision* decision) const {
  const auto* a = std::get_if<AdaptiveEcmsParams>(&params_.strategy);
  if (a == nullptr || !a->shift_gate_margin_gps) return false;
  const EcmsCost at_s0{a->equivalence_factor / powertrain_.vehicle().engine().lhv_j_per_g(), 1.0};
  const SplitDecision in_from = Decide(d, from, b, state);
  const SplitDecision in_to = Decide(d, to, b, state);
  const double keep = in_from.found ? at_s0(d, from, b, in_from.mech) : kInf;
  const double leave = in_to.found ? at_s0(d, to, b, in_to.mech) : kInf;
  const bool held = std::isfinite(keep) && keep <= leave + *a->shift_gate_margin_gps;
  if (decision != nullptr) *decision = held ? in_from : in_to;
  return held;
}

double TorqueSplit::SocReferenceAt(const StepDemand& d) const {
  if (const auto* a = std::get_if<AdaptiveEcmsParams>(&params_.strategy)) {
    return AdaptiveReference(*a, params_, powertrain_, d);
  }
  return params_.soc_target;
}

double TorqueSplit::EquivalenceFactorAt(const StepDemand& d, const ControllerState& state, double soc) const {
  if (const auto* a = std::get_if<AdaptiveEcmsParams>(&params_.strategy)) {
    return EquivalenceFactor(*a, state.equivalence, soc, AdaptiveReference(*a, params_, powertrain_, d));
  }
  return 0.0;
}

void TorqueSplit::Commit(const StepDemand& d, const StepOutcome& outcome, ControllerState* state) const {
  const MechanicalPoint& chosen = outcome.mech;
  const double dt_s = d.dt_s;
  if (const auto* a = std::get_if<AdaptiveEcmsParams>(&params_.strategy)) {
    AdvanceEquivalence(*a, outcome.soc_start, AdaptiveReference(*a, params_, powertrain_, d), dt_s,
                       &state->equivalence);
  }
  if (chosen.engine_on != state->engine_on) {
    state->engine_on = chosen.engine_on;
    state->engine_state_time_s = dt_s;
  } else {
    state->engine_state_time_s += dt_s;
  }
  state->previous_engine_torque_nm = chosen.engine_on ? chosen.engine_torque_nm : 0.0;
}

}  // namespace hevcal
