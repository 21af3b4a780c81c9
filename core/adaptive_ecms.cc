#include "core/adaptive_ecms.h"

#include <algorithm>
#include <cmath>

#include "core/table.h"

namespace hevcal {

Status ValidateAdaptiveEcmsParams(const AdaptiveEcmsParams& p) {
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/adaptive_ecms/s_min", p.s_min, 0, 100));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/adaptive_ecms/s_max", p.s_max, 0, 100));
  if (!(p.s_max > p.s_min)) return Status::FieldError("/adaptive_ecms/s_max", "must be > s_min");
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/adaptive_ecms/equivalence_factor", p.equivalence_factor, p.s_min, p.s_max));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/adaptive_ecms/kp_per_pct", p.kp_per_pct, 0, 100));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/adaptive_ecms/kp_outside_band_per_pct", p.kp_outside_band_per_pct, 0, 100));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/adaptive_ecms/feedback_band_pct", p.feedback_band_pct, 0, 100));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/adaptive_ecms/k3_per_pct3", p.k3_per_pct3, 0, 100));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/adaptive_ecms/ki_per_pct_s", p.ki_per_pct_s, 0, 10));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/adaptive_ecms/start_threshold_gps", p.start_threshold_gps, 0, 100));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/adaptive_ecms/stop_threshold_gps", p.stop_threshold_gps, 0, 100));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/adaptive_ecms/min_engine_on_s", p.min_engine_on_s, 0, 3600));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/adaptive_ecms/min_engine_off_s", p.min_engine_off_s, 0, 3600));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/adaptive_ecms/kinetic_energy_share", p.kinetic_energy_share, 0, 1));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/adaptive_ecms/integral_band_pct", p.integral_band_pct, 0, 100, false, true));
  if (p.shift_gate_margin_gps) {
    HEVCAL_RETURN_IF_ERROR(CheckScalar("/adaptive_ecms/shift_gate_margin_gps", *p.shift_gate_margin_gps, 0, 100));
  }
  return Status::Ok();
}

namespace {

double Unclamped(const AdaptiveEcmsParams& p, const EquivalenceState& state, double e_pct) {
  const double beyond = std::max(0.0, std::abs(e_pct) - p.feedback_band_pct);
  return p.equivalence_factor + p.kp_per_pct * e_pct + p.kp_outside_band_per_pct * std::copysign(beyond, e_pct) +
         p.k3_per_pct3 * e_pct * e_pct * e_pct + p.ki_per_pct_s * state.soc_error_integral_pct_s;
}

}  // namespace

double SocReference(const AdaptiveEcmsParams& p, double soc_target, double v_mps, double m_eff_kg,
                    double capacity_as, double nominal_v) {
  return soc_target - p.kinetic_energy_share * 0.5 * m_eff_kg * v_mps * v_mps / (capacity_as * nominal_v);
}

double EquivalenceFactor(const AdaptiveEcmsParams& p, const EquivalenceState& state, double soc, double soc_ref) {
  const double e_pct = (soc_ref - soc) * 100.0;
  return std::clamp(Unclamped(p, state, e_pct), p.s_min, p.s_max);
}

void AdvanceEquivalence(const AdaptiveEcmsParams& p, double soc, double soc_ref, double dt_s,
                        EquivalenceState* state) {
  if (p.ki_per_pct_s <= 0) return;
  const double e_pct = (soc_ref - soc) * 100.0;
  if (std::abs(e_pct) > p.integral_band_pct) return;
  const double s = Unclamped(p, *state, e_pct);
  // Conditional integration: not while the clamp holds s against this error's direction.
  if ((s >= p.s_max && e_pct > 0) || (s <= p.s_min && e_pct < 0)) return;
  const double lo = (p.s_min - p.equivalence_factor) / p.ki_per_pct_s;
  const double hi = (p.s_max - p.equivalence_factor) / p.ki_per_pct_s;
  state->soc_error_integral_pct_s = std::clamp(state->soc_error_integral_pct_s + e_pct * dt_s, lo, hi);
}

bool ChooseEngineOn(const AdaptiveEcmsParams& p, bool engine_on, double on_cost, double off_cost) {
  if (!std::isfinite(off_cost)) return std::isfinite(on_cost) || engine_on;
  if (!std::isfinite(on_cost)) return false;
  if (engine_on) return !(off_cost + p.stop_threshold_gps < on_cost);
  return on_cost + p.start_threshold_gps < off_cost;
}

}  // namespace hevcal
