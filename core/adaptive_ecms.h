// Adaptive ECMS (issue 13): the equivalent-consumption strategy of Eq 1 with an
// equivalence factor adapted online from the SOC error, and the engine switched on and off
// by the same equivalent cost with hysteresis and dwell times. It is one of the strategies
// of core/torque_split.h (strategy "adaptive_ecms"); this header holds its parameters, the
// adaptation law and the on/off rule, so that the torque split only dispatches to them.
//
// Equivalent fuel rate of a candidate (Eq 1, without Eq 2's multiplicative penalty):
//   ṁ_eqv = ṁ_f + s(t)/Q_LHV · P_batt
// with P_batt the battery's chemical power OCV·I (losses included, positive = discharge)
// and Q_LHV the engine's fuel LHV, exactly the cost of the "ecms" strategy with p(SOC) = 1.
//
// Equivalence factor (a PI correction around s0, with a cubic term for large errors, on a
// SOC reference that makes room for the kinetic energy the brakes will give back):
//   SOC_ref(t) = SOC_target − w_kin · ½·m_eff·v(t)² / (Q·V_nom)
//   e(t)   = (SOC_ref(t) − SOC(t)) · 100                      SOC error in % SOC
//   E(t)   = Σ e·dt over the steps before t                   % SOC · s
//   s(t)   = clamp(s0 + K_p·e + K_o·dz(e) + K_3·e³ + K_i·E, s_min, s_max)
//   dz(e)  = sign(e)·max(0, |e| − b)                          the error beyond a band of ±b
// with v(t) the speed at the step's start, m_eff the vehicle's mass with its rotating
// inertia, Q the battery capacity (A·s) and V_nom its nominal voltage; w_kin is the share of
// the kinetic energy expected back through regeneration. Every drive ends at a stop, where
// SOC_ref = SOC_target: without the term the last deceleration lifts the end SOC by the
// regenerated share of ½·m·v² (about 1 % SOC from 100 km/h on the demo vehicle), which a
// causal controller cannot see coming.
// Below the target (e > 0) battery energy gets dearer, so the engine charges more and the
// motor assists less; above it cheaper. The proportional and cubic terms bring the SOC back
// from an initial SOC away from the target (K_3 acts mostly far from it, so the SOC may
// swing freely near the target, as the optimum does); K_o adds feedback only beyond ±b, a
// flat-bottomed penalty: inside the band the factor stays near s0 and the split near the
// optimum's (a near-constant equivalence factor is what the DP's co-state is), outside it
// the SOC is pulled back hard. (`hevcal calibrate` on the demo: K_p 2.8 with one gain,
// K_p 1.2 with K_o 4.0 beyond ±0.33 % with the band; eec2 from 35 % 4.6 → 3.9 % from the
// DP, every run still within ±0.5 % of the target at the end.) The integral finds, on the cycle
// being driven, the factor that sustains charge, which depends on the cycle (≈ 3.1–4.1 on
// the demo vehicle across the EPA cycles), so that s0 need not be tuned to one cycle.
// Anti-windup: E is integrated only while |e| ≤ integral_band_pct (the integral trims the
// factor near the target; a battery started far from it is brought back by the P and
// cubic terms, whose action ends when the error does, instead of by an integral that
// would then overshoot), only while s is not held at a clamp by an error of the same
// sign, and K_i·E itself is kept within [s_min − s0, s_max − s0].
//
// Causality: the decision of the step that starts at t reads SOC(t) and E(t), which sums
// the errors of the steps before it; nothing after t (tests/sim/adaptive_ecms_test.cc runs
// a cycle cut at t and compares the trajectories).
//
// Engine on/off by the same cost. Each step the cheapest engine-on candidate (J_on) and
// the engine-off point (J_off, the motor alone) are found as in core/torque_split.h. An
// engine that is off starts when J_on + start_threshold_gps < J_off (or when the motor
// alone cannot meet the demand); one that is on stops when J_off + stop_threshold_gps <
// J_on (or when no engine-on candidate is feasible). Dwell: after a start the engine
// stays on for at least min_engine_on_s (and the torque split's min_engine_state_s), after
// a stop it stays off for at least min_engine_off_s, unless the other state is the only
// feasible one. The two dwells are separate because they buy different things: the on-dwell
// is driveability (no engine-on event shorter than 5 s), the off-dwell only keeps a stop
// from being undone at once; a long off-dwell holds the engine off into a launch whose
// equivalent cost says start (on the demo vehicle's eec2, 3 s instead of 1 s costs ≈ 0.5 %
// of fuel). A calibration document without min_engine_off_s takes the torque split's
// min_engine_state_s, the off-dwell it had before the field existed. The thresholds
// price a start (fuel, wear, noise) without a horizon; together with min_engine_on_s they
// keep the engine from short on-events (driveability).
//
// Shift gate (shift_gate_margin_gps; off when absent). In traction, a shift that the
// schedule asks for (core/shift_schedule.h 4a–b; protection shifts and shifts outside
// traction always go) is taken only when the decision the torque split would take in the
// new gear costs at least the margin less than the one in the current gear, both priced
// at s0: ṁ_f + s0/Q_LHV · OCV·I. Otherwise the step stays in its gear and the shift clock
// runs on, so the schedule asks again the next step. The motor sits after the
// transmission, so the two decisions differ only in the engine's operating point: the
// gate keeps a gear the schedule would leave when leaving it buys no fuel, which is what
// makes a DP-derived map busy on the highway (7↔6↔8 on small pedal changes). Why s0 and
// not s(t): below the target s(t) is high and charging looks cheap, so a gate at s(t)
// holds the lower gear that can charge harder (on the demo vehicle from 30 %, udds went
// from 4.5 to 8.0 % from the DP with a gate at s(t), and to 4.5 % with it at s0). A gear
// outside its engine-speed window at the step's speed, or with no feasible decision, is
// priced +∞; the current gear at +∞ never holds. Causal: both prices are of the step being
// decided. (The demo's checked-in calibration from 35 %, with a 0.03 g/s gate and a 2-s
// clock: eec2 3.79 → 3.44 % from the DP, us06 4.25 → 2.68, shifts per km on eec2 4.78 →
// 4.15; `hevcal calibrate` does not search it yet.)
//
// Value types and pure functions; thread-safe.
#ifndef HEVCAL_CORE_ADAPTIVE_ECMS_H_
#define HEVCAL_CORE_ADAPTIVE_ECMS_H_

#include <optional>

#include "core/status.h"

namespace hevcal {

// Parameters of the adaptive ECMS (JSON names of the "adaptive_ecms" object in brackets).
// Plain data.
struct AdaptiveEcmsParams {
  double equivalence_factor = 3.5;     // s0, dimensionless [equivalence_factor]
  double kp_per_pct = 1.0;             // K_p, per % SOC of error [kp_per_pct]
  double kp_outside_band_per_pct = 0.0;  // K_o, per % SOC beyond the band, ≥ 0 [kp_outside_band_per_pct]
  double feedback_band_pct = 0.0;      // b, % SOC, ≥ 0 [feedback_band_pct]
  double k3_per_pct3 = 0.0;            // K_3, per (% SOC)³ [k3_per_pct3]
  double ki_per_pct_s = 0.0005;        // K_i, per % SOC · s [ki_per_pct_s]
  double s_min = 0.0;                  // lower clamp of s, ≥ 0 [s_min]
  double s_max = 10.0;                 // upper clamp of s, > s_min [s_max]
  double start_threshold_gps = 0.1;    // a start must save this much, g/s, ≥ 0 [start_threshold_gps]
  double stop_threshold_gps = 0.05;    // a stop must save this much, g/s, ≥ 0 [stop_threshold_gps]
  double min_engine_on_s = 5.0;        // least time on after a start, s, ≥ 0 [min_engine_on_s]
  double min_engine_off_s = 3.0;       // least time off after a stop, s, ≥ 0 [min_engine_off_s]
  double kinetic_energy_share = 0.5;   // w_kin, 0..1 [kinetic_energy_share]
  double integral_band_pct = 1.0;      // |e| within which E integrates, % SOC, > 0 [integral_band_pct]
  // The shift gate's margin, g/s, ≥ 0; none: no gate [shift_gate_margin_gps].
  std::optional<double> shift_gate_margin_gps = std::nullopt;
};

// Field errors use the JSON names ("/adaptive_ecms/s_max: must be > s_min").
Status ValidateAdaptiveEcmsParams(const AdaptiveEcmsParams& p);

// The adaptation's memory, part of the torque split's per-run ControllerState.
// Thread-compatible.
struct EquivalenceState {
  double soc_error_integral_pct_s = 0.0;  // E
};

// SOC_ref(t) (fractions) at speed v_mps for a vehicle of effective mass m_eff_kg with a
// battery of capacity_as and nominal_v.
double SocReference(const AdaptiveEcmsParams& p, double soc_target, double v_mps, double m_eff_kg,
                    double capacity_as, double nominal_v);

// s(t) for a step that starts at `soc` with the reference `soc_ref` (fractions).
double EquivalenceFactor(const AdaptiveEcmsParams& p, const EquivalenceState& state, double soc, double soc_ref);

// Adds the error of a step of dt_s that started at `soc` (reference `soc_ref`) to E
// (anti-windup as above).
void AdvanceEquivalence(const AdaptiveEcmsParams& p, double soc, double soc_ref, double dt_s,
                        EquivalenceState* state);

// The on/off rule above for unlocked steps: whether the engine runs this step, given the
// current state and the cheapest feasible cost of each state (+∞ when none is feasible).
bool ChooseEngineOn(const AdaptiveEcmsParams& p, bool engine_on, double on_cost, double off_cost);

}  // namespace hevcal

#endif  // HEVCAL_CORE_ADAPTIVE_ECMS_H_
