#include "core/motor.h"

#include <cmath>
#include <tuple>
#include <utility>

namespace hevcal {

Result<MotorModel> MotorModel::Create(MotorSpec spec) {
  HEVCAL_ASSIGN_OR_RETURN(Axis speed, Axis::Create("/speed_rpm", spec.speed_radps));
  HEVCAL_ASSIGN_OR_RETURN(Axis torque, Axis::Create("/torque_nm", spec.torque_nm));
  if (speed.size() < 2) return Status::FieldError("/speed_rpm", "needs at least 2 breakpoints");
  if (torque.size() < 2) return Status::FieldError("/torque_nm", "needs at least 2 breakpoints");
  if (speed.front() < 0) return Status::FieldError("/speed_rpm/0", "must be >= 0");
  HEVCAL_ASSIGN_OR_RETURN(Table2D eff, Table2D::Create("/efficiency", speed, torque, spec.efficiency));
  HEVCAL_RETURN_IF_ERROR(CheckRange2D("/efficiency", spec.efficiency, 0, 1, false, true));
  HEVCAL_ASSIGN_OR_RETURN(Table1D max, Table1D::Create("/max_torque_nm", speed, spec.max_torque_nm));
  HEVCAL_RETURN_IF_ERROR(CheckRange("/max_torque_nm", spec.max_torque_nm, 0, 1e9, false, true));
  if (spec.min_torque_nm.empty()) {
    for (double t : spec.max_torque_nm) spec.min_torque_nm.push_back(-t);
  }
  HEVCAL_ASSIGN_OR_RETURN(Table1D min, Table1D::Create("/min_torque_nm", speed, spec.min_torque_nm));
  HEVCAL_RETURN_IF_ERROR(CheckRange("/min_torque_nm", spec.min_torque_nm, -1e9, 0, true, false));
  HEVCAL_RETURN_IF_ERROR(CheckPositive("/max_rpm", spec.max_radps));

  MotorModel m;
  m.spec_ = std::move(spec);
  m.eff_ = std::move(eff);
  m.max_ = std::move(max);
  m.min_ = std::move(min);
  return m;
}

double MotorModel::TorqueForElectricalPower(double w, double p_w) const {
  if (!(w > 0)) return 0.0;
  // ElectricalPower with the speed located once (the same arithmetic: Table2D::Eval(x, y)
  // is Eval(Locate(x), Locate(y))); this is on the simulator's per-step path.
  const Axis::Cell speed = eff_.x().Locate(w);
  auto power = [&](double t) {
    const double p = t * w;
    const double eta = eff_.Eval(speed, eff_.y().Locate(t));
    return p >= 0 ? p / eta : p * eta;
  };
  const double lo0 = MinTorque(w);
  const double hi0 = MaxTorque(w);
  const double p_lo0 = power(lo0);
  const double p_hi0 = power(hi0);
  if (p_w <= p_lo0) return lo0;
  if (p_w >= p_hi0) return hi0;
  // The result is the bisection's below, to 1e-9 N·m; which half each of its ~40 steps keeps
  // is decided by power(mid) < p_w. Away from the root that is mid's side of it, so an
  // estimate of the root (Illinois regula falsi to convergence, a few evaluations) decides
  // those steps and only a step within kNear of it evaluates. The final bracket is checked:
  // P_el is monotone in T, so if its two ends are on their sides of p_w, so was every step
  // that moved them, and the result is the plain bisection's bit for bit; if not, the plain
  // one runs (tests/core/components_test.cc compares them).
  constexpr double kNear = 1e-10;  // N·m; P_el moves ~ω·1e-10 W over it, far above rounding
  double a = lo0, fa = p_lo0 - p_w, b = hi0, fb = p_hi0 - p_w;
  double root = 0.5 * (a + b);
  int side = 0;
  for (int i = 0; i < 100; ++i) {
    const double c = (a * fb - b * fa) / (fb - fa);
    if (!(c > a && c < b)) break;
    const double step = std::abs(c - root);
    root = c;
    const double fc = power(c) - p_w;
    if (fc == 0 || step < 1e-12) break;
    if (fc < 0) {
      a = c, fa = fc;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = c, fb = fc;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  auto bisect = [&](bool guided) {
    double lo = lo0;
    double hi = hi0;
    for (int i = 0; i < 60 && hi - lo > 1e-9; ++i) {
      const double mid = 0.5 * (lo + hi);
      const bool below = guided && mid < root - kNear   ? true
                         : guided && mid > root + kNear ? false
                                                        : power(mid) < p_w;
      if (below) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return std::pair{lo, hi};
  };
  auto [lo, hi] = bisect(true);
  if ((lo != lo0 && !(power(lo) < p_w)) || (hi != hi0 && power(hi) < p_w)) std::tie(lo, hi) = bisect(false);
  return 0.5 * (lo + hi);
}

}  // namespace hevcal
