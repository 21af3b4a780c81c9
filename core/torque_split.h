// Online torque split (MODEL.md §4): the paper's cost-function strategy (Eq 3–9) and ECMS
// (Eq 1–2) behind one interface, on top of the shared powertrain step.
//
// Offline tables (LossTables), built once per vehicle:
// - PL_EV(ω_m, T_m) = |I·V − T·ω| + I²·R (Eq 4) on the motor map's grid, with the electrical
//   power of Eq 5–6 and the equivalent circuit at the battery table's mean OCV and mean R
//   (mean discharge R for discharge, mean charge R for charge). Where the power is beyond
//   that circuit (negative discriminant) the current is the circuit's maximum-power
//   current OCV/(2R), so the table stays finite (such points are infeasible at run time).
// - PL_IC(ω_e, T_e) = |PL_E − PL_E,at max efficiency| (Eq 7) on the engine map's grid.
// Each is normalized by its largest value on its grid. The engine-off candidate costs
// PL_IC = PL_E,at max efficiency / max (MODEL.md §4).
//
// Each step (Decide), for the scheduled gear:
// - Traction: candidates T_m evenly spaced between the motor's limits at ω_m
//   (motor_torque_candidates, default 41) plus T_m = 0 with the engine on, and the
//   engine-off point (the motor alone). Infeasible candidates (engine, motor, battery or SOC
//   limits; see core/powertrain_step.h) are rejected; the cheapest feasible one wins.
//   With motor_torque_refinements = k > 0 (default 0, MODEL.md's evenly spaced set), the
//   cheapest engine-on candidate of that grid is refined by k halvings of its spacing Δ:
//   for h = Δ/2, Δ/4, …, Δ/2^k, T_m* − h and T_m* + h are tried (within the motor's
//   limits) and T_m* moves to the cheaper feasible one — at most 2k more candidates for
//   the resolution of a grid 2^k times finer. The grid keeps the search global (the cost
//   need not be convex in T_m); the halvings only place the winner within its cell
//   (tests/core/torque_split_test.cc). On the demo vehicle's checked-in adaptive-ECMS
//   calibration, 4 halvings take eec2 from 35 % from 3.79 to 3.58 % from the DP (161 evenly
//   spaced candidates: 3.55 %); searches retuned with them did not end better on the test
//   vehicles (server/optimize/strategy_calibration.h), so `hevcal calibrate` keeps 0 unless
//   asked.
// - Braking, coasting and standstill: the motor regenerates what its generating limit and
//   the battery window allow (Powertrain::RegenTorque), the friction brakes take the rest;
//   the strategy only chooses engine on (T_E = 0) or off.
// - Engine on/off dwell: after a change the engine keeps its state for min_engine_state_s
//   (default 3 s), unless no candidate in that state is feasible (then the other state is
//   allowed: the engine starts when the motor alone cannot meet the demand).
//
// Cost function (Eq 3): P = W1·PL_EV + W2·PL_IC + W3·CS + W4·Trns with
//   CS   = ((SOC_target − SOC)·K_norm)^K_exp · T_m / T_m,max(ω_m)            (Eq 8)
//   Trns = (sat(T_E − T_E,prev, ±K_sat)·K_norm,T)²                            (Eq 9)
// Eq 8 is printed with (SOC − SOC_target) in the paper; with that sign a battery below
// target would make discharging cheap and run away from the target. hevcal uses the sign
// that sustains charge (below target charging is cheap, above target discharging is
// cheap); tests/core/torque_split_test.cc shows both directions. T_m,max is the motor's
// motoring limit at the step's motor speed (the term is 0 when that limit is 0). T_E,prev
// is the previous step's engine torque (0 when the engine was off). engine_off_cost is an
// extra, calibratable cost of the engine-off candidate (default 0: MODEL.md as written).
//
// ECMS (Eq 1–2): minimize ṁ_eqv = ṁ_f + s/Q_LHV · P_batt · p(SOC) with
//   p(SOC) = 1 − ((SOC − SOC_target) / ((SOC_max − SOC_min)/2))^a,
// P_batt the battery's chemical power OCV·I (losses included), Q_LHV the engine's fuel
// LHV, s the equivalence factor; SOC_min/SOC_max are the strategy's own penalty window
// (defaults 30/40 %, the paper's sensitivity range), a odd (default 3) so that p > 1 below
// target (battery energy dear) and p < 1 above it (battery energy cheap).
//
// Adaptive ECMS (core/adaptive_ecms.h): the ECMS cost with p(SOC) = 1 and an equivalence
// factor s(t) adapted from the SOC error (PI with a cubic term); the engine state is chosen
// by comparing the cheapest engine-on and engine-off costs with start/stop thresholds, and
// the engine stays on for at least min_engine_on_s after a start and off for min_engine_off_s
// after a stop (the adaptive ECMS's own dwells; min_engine_state_s is still a floor for the on-dwell).
// The adaptation's integral lives in ControllerState and advances in Commit, with the SOC
// the step started from.
//
// TorqueSplit is immutable after Create(); safe to share across threads. The per-run
// state (ControllerState) belongs to the caller.
#ifndef HEVCAL_CORE_TORQUE_SPLIT_H_
#define HEVCAL_CORE_TORQUE_SPLIT_H_

#include <limits>
#include <string_view>
#include <variant>

#include "core/adaptive_ecms.h"
#include "core/powertrain_step.h"
#include "core/status.h"
#include "core/table.h"
#include "core/vehicle.h"

namespace hevcal {

// The paper's cost-function strategy (Eq 3–9). Weights are dimensionless.
struct CostFunctionParams {
  double w1_ev_loss = 1.0;             // W1, on normalized PL_EV
  double w2_ic_loss = 1.0;             // W2, on normalized PL_IC
  double w3_charge_sustaining = 2.0;   // W3, on CS (Eq 8)
  double w4_transient = 0.05;          // W4, on Trns (Eq 9)
  double cs_k_norm = 20.0;             // K_norm of Eq 8, on the SOC deviation as a fraction (20: ±1 at ±5 % SOC)
  int cs_k_exp = 3;                    // K_exp of Eq 8, odd, ≥ 1
  double trns_k_sat_nm = 50.0;         // K_sat of Eq 9, N·m
  double trns_k_norm_per_nm = 0.02;    // K_norm of Eq 9, per N·m (0.02: 1 at saturation)
  double engine_off_cost = 0.0;        // added to the engine-off candidate's cost
};

// ECMS (Eq 1–2).
struct EcmsParams {
  double equivalence_factor = 4.25;    // s, dimensionless (4.25 keeps eec2 with the demo car and
                                       // its shaped schedules within 1.2 % of 35 % from 30, 35 and 40 %)
  double soc_min = 0.30;               // SOC_min of Eq 2, fraction
  double soc_max = 0.40;               // SOC_max of Eq 2, fraction
  int penalty_exponent = 3;            // a of Eq 2, odd, ≥ 1
};

using StrategyParams = std::variant<CostFunctionParams, EcmsParams, AdaptiveEcmsParams>;
// "cost_function" | "ecms" | "adaptive_ecms".
std::string_view StrategyName(const StrategyParams& s);

struct TorqueSplitParams {
  StrategyParams strategy = CostFunctionParams{};
  double soc_target = 0.35;            // fraction (JSON soc_target_pct)
  int motor_torque_candidates = 41;    // evenly spaced between the motor's limits, ≥ 2
  int motor_torque_refinements = 0;    // halvings of their spacing around the best engine-on one, 0..20
  double min_engine_state_s = 3.0;     // engine on/off dwell, s
};

// Field errors use the JSON names of server/codec/calibration_json.h
// ("/cost_function/cs_k_exp: must be odd").
Status ValidateTorqueSplitParams(const TorqueSplitParams& p);

// The offline normalized loss tables. Immutable after Create(); safe to share across
// threads.
class LossTables {
 public:
  static Result<LossTables> Create(const Vehicle& vehicle);
  LossTables() = default;

  // Normalized PL_EV on the motor map's grid (same axes as its efficiency table).
  const Table2D& pl_ev() const { return pl_ev_; }
  // Normalized PL_IC on the engine map's grid (same axes as its fuel table).
  const Table2D& pl_ic() const { return pl_ic_; }
  double pl_ic_engine_off() const { return pl_ic_off_; }
  double pl_ev_max_w() const { return pl_ev_max_w_; }
  double pl_ic_max_w() const { return pl_ic_max_w_; }

 private:
  Table2D pl_ev_;
  Table2D pl_ic_;
  double pl_ic_off_ = 0.0;
  double pl_ev_max_w_ = 0.0;
  double pl_ic_max_w_ = 0.0;
};

// Per-run controller state, owned by the caller. Thread-compatible.
struct ControllerState {
  bool engine_on = false;
  double engine_state_time_s = std::numeric_limits<double>::infinity();  // since last change
  double previous_engine_torque_nm = 0.0;
  EquivalenceState equivalence;            // adaptive ECMS only
};

struct SplitDecision {
  MechanicalPoint mech;        // the chosen operating point (meaningful when found)
  bool found = false;          // a feasible candidate exists
  double cost = 0.0;
};

class TorqueSplit {
 public:
  static Result<TorqueSplit> Create(const Powertrain& powertrain, TorqueSplitParams params);
  TorqueSplit() = default;

  SplitDecision Decide(const StepDemand& d, const GearPoint& g, const BatteryPoint& b,
                       const ControllerState& state) const;
  // After the step `d` that ran `outcome` (its mech and soc_start are read): advances the
  // dwell clock, remembers the engine torque and advances the adaptive ECMS's integral.
  void Commit(const StepDemand& d, const StepOutcome& outcome, ControllerState* state) const;
  // The adaptive ECMS's SOC reference and equivalence factor s(t) at the start of step d
  // from SOC `soc` (for reports and tests; the target and 0 for the other strategies).
  double SocReferenceAt(const StepDemand& d) const;
  double EquivalenceFactorAt(const StepDemand& d, const ControllerState& state, double soc) const;

  // The cost of one operating point under the configured strategy (what Decide minimizes).
  double Cost(const StepDemand& d, const GearPoint& g, const BatteryPoint& b, const ControllerState& state,
              const MechanicalPoint& m) const;

  // The adaptive ECMS's shift gate (core/adaptive_ecms.h): whether the step's shift from
  // `from` to `to` is held, given the gear points of both. False for the other strategies
  // and without a margin. With a gate, `decision` (when given) receives Decide's result in
  // the gear the step runs in (`from` when held, `to` otherwise), which the gate computed.
  bool HoldsShift(const StepDemand& d, const GearPoint& from, const GearPoint& to, const BatteryPoint& b,
                  const ControllerState& state, SplitDecision* decision = nullptr) const;

  const TorqueSplitParams& params() const { return params_; }
  const LossTables& tables() const { return tables_; }
  const Powertrain& powertrain() const { return powertrain_; }

 private:
  template <typename CostFn>
  SplitDecision Search(const StepDemand& d, const GearPoint& g, const BatteryPoint& b, bool allow_on,
                       bool allow_off, const CostFn& cost) const;
  template <typename CostFn>
  SplitDecision DecideWith(const StepDemand& d, const GearPoint& g, const BatteryPoint& b,
                           const ControllerState& state, const CostFn& cost) const;

  Powertrain powertrain_;
  TorqueSplitParams params_;
  LossTables tables_;
};

}  // namespace hevcal

#endif  // HEVCAL_CORE_TORQUE_SPLIT_H_
