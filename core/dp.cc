#include "core/dp.h"

#include <algorithm>
#include <barrier>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "core/limits.h"
#include "core/parallel.h"

namespace hevcal {
namespace {

constexpr double kInfeasibleThresholdG = 1e20;
constexpr double kGridSnap = 1e-9;
constexpr int kPollSteps = 16;
constexpr double kFixedGearTimeToleranceS = 1e-6;  // a fixed gear names the step ending within this
constexpr double kShortEventToleranceS = 1e-9;     // as the metrics count short engine-on events

// One (sub-)step of the trace.
struct StepInput {
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  double dt_s = 0.0;
  double v_start_mps = 0.0;
  double v_end_mps = 0.0;
};

// The SOC-independent part of every control of one step (see the header comment): the
// engine-off candidates, shared by every gear, are [0, on_begin[0]); gear g's engine-on
// candidates are [on_begin[g-1], on_begin[g]).
struct StepCandidates {
  std::vector<double> fuel_g;
  std::vector<double> power_w;
  std::vector<double> torque_nm;
  std::vector<int> on_begin;          // K + 1 entries
  std::vector<unsigned char> gear_ok; // K entries: the gear may be in use
  bool any = false;                   // some mechanically feasible control exists
  int off_count() const { return on_begin.front(); }
};

std::vector<StepInput> BuildSteps(const DriveCycle& cycle, double max_step_s) {
  const std::vector<double>& ts = cycle.time_s();
  const std::vector<double>& vs = cycle.speed_mps();
  std::vector<StepInput> steps;
  steps.reserve(ts.size());
  for (size_t i = 1; i < ts.size(); ++i) {
    const double t0 = ts[i - 1];
    const double interval = ts[i] - t0;
    const int nsub = std::max(1, static_cast<int>(std::ceil(interval / max_step_s - 1e-9)));
    const double h = interval / nsub;
    for (int sub = 0; sub < nsub; ++sub) {
      StepInput s;
      s.t_start_s = t0 + h * sub;
      s.t_end_s = sub + 1 == nsub ? ts[i] : s.t_start_s + h;
      s.dt_s = h;
      s.v_start_mps = vs[i - 1] + (vs[i] - vs[i - 1]) * static_cast<double>(sub) / nsub;
      s.v_end_mps = sub + 1 == nsub ? vs[i] : vs[i - 1] + (vs[i] - vs[i - 1]) * static_cast<double>(sub + 1) / nsub;
      steps.push_back(s);
    }
  }
  return steps;
}

// The engine states of the DP (see the header): 0 off; 1..locked on, that many steps into
// an event that has not yet run min_engine_on_s; locked + 1 on and free to stop. Without a
// minimum on-time there is no locked state (two states, on and off). next_on[t·count + e]
// is the state after step t run with the engine on from state e.
struct EngineStates {
  int locked = 0;
  std::vector<int> next_on;
  int count() const { return locked + 2; }
  int free_on() const { return locked + 1; }
  bool MayStop(int e) const { return e == 0 || e == free_on(); }
  int NextOn(size_t t, int e) const { return next_on[t * static_cast<size_t>(count()) + static_cast<size_t>(e)]; }
};

// Whether an event from step `first` through step t is still shorter than min_on_s (the
// metrics' tolerance: an event counts as short below min_on_s − 1e-9).
bool EventShort(const std::vector<StepInput>& steps, size_t first, size_t t, double min_on_s) {
  return steps[t].t_end_s - steps[first].t_start_s < min_on_s - kShortEventToleranceS;
}

EngineStates BuildEngineStates(const std::vector<StepInput>& steps, double min_on_s) {
  EngineStates es;
  if (min_on_s > 0) {
    for (size_t first = 0; first < steps.size(); ++first) {
      int j = 0;
      for (size_t t = first; t < steps.size() && EventShort(steps, first, t, min_on_s); ++t) ++j;
      es.locked = std::max(es.locked, j);
    }
  }
  const int count = es.count();
  es.next_on.assign(steps.size() * static_cast<size_t>(count), es.free_on());
  for (size_t t = 0; t < steps.size(); ++t) {
    for (int e = 0; e < es.free_on(); ++e) {
      // State e at step t's start: the event began e steps before (a state that cannot
      // occur this early stays free).
      if (static_cast<size_t>(e) > t) continue;
      if (EventShort(steps, t - static_cast<size_t>(e), t, min_on_s)) {
        es.next_on[t * static_cast<size_t>(count) + static_cast<size_t>(e)] = e + 1;
      }
    }
  }
  return es;
}

// The SOC grid's extent: k_down points below the initial SOC and k_up above, soc_step apart,
// within the window clipped to the battery's (whole numbers, as doubles so that a tiny step
// cannot overflow an int before the size check). Below the floor the accessories may still
// draw (core/powertrain_step.h), so the grid reaches below min(soc_min, SOC_0) by what they
// take over the whole cycle (10 % margin on the current at the table's lowest OCV).
struct SocGridSpan {
  double k_down = 0.0;
  double k_up = 0.0;
};

SocGridSpan SocGrid(const DpParams& params, const Vehicle& vehicle, const DriveCycle& cycle) {
  const BatteryModel& bat = vehicle.battery();
  const double s0 = params.initial_soc;
  const double duration_s = cycle.time_s().back() - cycle.time_s().front();
  const double lowest_ocv_v = *std::min_element(bat.spec().ocv_v.begin(), bat.spec().ocv_v.end());
  const double accessory_drop = 1.1 * vehicle.aux_power_w() / lowest_ocv_v * duration_s / bat.capacity_as();
  const double floor_lo = std::max(0.0, std::min(bat.soc_min(), s0) - accessory_drop);
  const double lo_limit = params.soc_window > 0 ? std::max(floor_lo, s0 - params.soc_window) : floor_lo;
  const double hi_limit = params.soc_window > 0 ? std::min(bat.soc_max(), s0 + params.soc_window) : bat.soc_max();
  SocGridSpan span;
  span.k_down = std::max(0.0, std::floor((s0 - lo_limit) / params.soc_step + 1e-9));
  span.k_up = std::max(0.0, std::floor((hi_limit - s0) / params.soc_step + 1e-9));
  return span;
}

// The motor torques tried in a step: the grid between the limits and 0 in traction (the
// online split's set); outside traction the grid points that absorb no more than the
// demand, the largest regeneration the motor's limit allows, and 0.
std::vector<double> MotorTorques(const Powertrain& pt, const StepDemand& d, int levels) {
  std::vector<double> tms;
  if (!d.moving) return {0.0};
  bool has_zero = false;
  auto add = [&](double tm) {
    if (tm == 0.0) {
      if (has_zero) return;
      has_zero = true;
    }
    tms.push_back(tm);
  };
  if (d.traction) {
    for (int i = 0; i < levels; ++i) add(Powertrain::CandidateTorque(d, i, levels));
    add(0.0);
    return tms;
  }
  const double regen = std::min(0.0, std::max(pt.vehicle().OutputToMotor(d.output_torque_nm), d.motor_min_torque_nm));
  for (int i = 0; i < levels; ++i) {
    const double tm = Powertrain::CandidateTorque(d, i, levels);
    if (tm >= regen && tm <= 0.0) add(tm);
  }
  add(regen);
  add(0.0);
  return tms;
}

StepCandidates BuildCandidates(const Powertrain& pt, const StepDemand& d, int gears, int levels) {
  StepCandidates c;
  c.on_begin.resize(static_cast<size_t>(gears) + 1);
  c.gear_ok.resize(static_cast<size_t>(gears));
  auto push = [&](const MechanicalPoint& m) {
    if (!m.feasible()) return;
    c.fuel_g.push_back(m.fuel_gps * d.dt_s);
    c.power_w.push_back(m.battery_power_w);
    c.torque_nm.push_back(m.motor_torque_nm);
  };
  const std::vector<double> tms = MotorTorques(pt, d, levels);
  const GearPoint first = pt.AtGear(d, 1);
  if (d.traction) {
    push(pt.Mechanical(d, first, pt.vehicle().OutputToMotor(d.output_torque_nm), false));
  } else {
    for (double tm : tms) push(pt.Mechanical(d, first, tm, false));
  }
  const size_t off_count = c.fuel_g.size();
  c.on_begin[0] = static_cast<int>(off_count);
  bool any_gear_off = false;
  bool any_on = false;
  for (int g = 1; g <= gears; ++g) {
    const GearPoint gp = g == 1 ? first : pt.AtGear(d, g);
    // Kinematic validity (not the decoupled idle outside traction): gears in use stay
    // within the engine's speed range whenever the vehicle moves.
    const bool ok = !d.moving || pt.vehicle().EngineSpeedValid(d.v_mps, g);
    c.gear_ok[static_cast<size_t>(g - 1)] = ok ? 1 : 0;
    const size_t before = c.fuel_g.size();
    if (ok) {
      any_gear_off = true;
      for (double tm : tms) push(pt.Mechanical(d, gp, tm, true));
    }
    any_on = any_on || c.fuel_g.size() > before;
    c.on_begin[static_cast<size_t>(g)] = static_cast<int>(c.fuel_g.size());
  }
  c.any = any_on || (off_count > 0 && any_gear_off);
  return c;
}

// The value function of one step and slot on the SOC grid, linear between grid points. x
// is the grid coordinate (SOC − lo) / step; bx the slot's lower feasibility boundary in
// grid coordinates (−∞: none, +∞: never feasible) and vb the value there. Below the
// boundary: infeasible. In the grid cell that holds the boundary the value runs linearly
// from (bx, vb) to the first feasible grid point, so the boundary is where it really is,
// not at the next grid point (the boundary-line method). An infeasible upper neighbour
// makes the cell infeasible (conservative; only the SOC window's top is there).
inline double Interpolate(const float* v, double x, int n, double bx, double vb) {
  if (!(x >= bx - kGridSnap)) return kDpInfeasibleG;
  if (x < -kGridSnap || x > static_cast<double>(n - 1) + kGridSnap) return kDpInfeasibleG;
  const double xc = std::clamp(x, 0.0, static_cast<double>(n - 1));
  int j = std::min(static_cast<int>(xc), n - 2);
  double f = xc - j;
  if (f > 1.0 - kGridSnap) {
    j += 1;
    f = 0.0;
  }
  const double a = v[j];
  if (f < kGridSnap) {
    if (a < kInfeasibleThresholdG) return a;
    return std::abs(x - bx) <= kGridSnap ? vb : kDpInfeasibleG;
  }
  const double b = v[j + 1];
  if (b >= kInfeasibleThresholdG) return kDpInfeasibleG;
  if (a < kInfeasibleThresholdG) return a + f * (b - a);
  if (!(bx > static_cast<double>(j) - kGridSnap)) return kDpInfeasibleG;
  const double span = static_cast<double>(j + 1) - bx;
  if (span <= kGridSnap) return b;
  return vb + std::clamp((x - bx) / span, 0.0, 1.0) * (b - vb);
}

// The value function of every step: grid values (float) and the per-slot boundaries.
struct ValueFunction {
  float* v = nullptr;            // [(t · slots + slot) · n + i]
  std::vector<double> bound;     // [t · slots + slot]: lowest feasible SOC (+∞: never)
  std::vector<double> bound_v;   // the value at it; NaN when the boundary is the grid's
                                 // lowest point, whose grid value holds it
  double lo = 0.0;
  double inv_step = 0.0;
  int n = 0;
  int slots = 0;

  const float* Layer(size_t t, int slot) const {
    return v + (t * static_cast<size_t>(slots) + static_cast<size_t>(slot)) * static_cast<size_t>(n);
  }
  double BoundX(size_t t, int slot) const {
    const double b = bound[t * static_cast<size_t>(slots) + static_cast<size_t>(slot)];
    return std::isfinite(b) ? (b - lo) * inv_step : b;
  }
  double BoundV(size_t t, int slot) const {
    const double b = bound_v[t * static_cast<size_t>(slots) + static_cast<size_t>(slot)];
    return std::isnan(b) ? static_cast<double>(Layer(t, slot)[0]) : b;
  }
  double At(size_t t, int slot, double soc) const {
    return Interpolate(Layer(t, slot), (soc - lo) * inv_step, n, BoundX(t, slot), BoundV(t, slot));
  }
};

// The lower boundaries of step t from those of step t+1 and V_{t+1} (boundary-line
// method): for each next slot (g', e'), the lowest SOC s from which one of its controls
// ends exactly at the slot's boundary b' (the control that charges most: s = b' +
// I(s)·dt/C, solved by fixed-point iteration from s = b'); then for each state (g, e) the
// lowest of those over its allowed transitions, with the cost of that control, the
// penalties and V at b'. A boundary at or below the grid's lowest point is that point
// (the window's lower edge), whose value the grid pass computes.
void StepBoundaries(const Powertrain& pt, const StepInput& s, const StepCandidates& c, const DpParams& params,
                    int gears, const EngineStates& es, ValueFunction* vf, size_t t) {
  const int states = es.count();
  const int slots = states * gears;
  const double capacity_as = pt.vehicle().battery().capacity_as();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> reach(static_cast<size_t>(slots), kInf);   // r(g', e')
  std::vector<double> reach_v(static_cast<size_t>(slots), 0.0);
  std::vector<std::pair<double, int>> order;
  for (int slot = 0; slot < slots; ++slot) {
    const int g = slot / states + 1;
    const int e = slot % states;
    if (!c.gear_ok[static_cast<size_t>(g - 1)]) continue;
    const double b_next = vf->bound[(t + 1) * static_cast<size_t>(slots) + static_cast<size_t>(slot)];
    const double v_next = vf->BoundV(t + 1, slot);
    const int k0 = e > 0 ? c.on_begin[static_cast<size_t>(g - 1)] : 0;
    const int k1 = e > 0 ? c.on_begin[static_cast<size_t>(g)] : c.off_count();
    if (k0 >= k1 || b_next == kInf || !(v_next < kInfeasibleThresholdG)) continue;
    const BatteryPoint at_next = pt.Battery(b_next, s.dt_s);
    order.clear();
    // Every candidate (its feasibility is checked where it starts, not at b'; at the
    // battery's soc_min nothing may discharge, yet from just above it may).
    for (int k = k0; k < k1; ++k) {
      const double p = c.power_w[static_cast<size_t>(k)];
      order.push_back({b_next + Powertrain::CurrentForPower(at_next, p) * s.dt_s / capacity_as, k});
    }
    std::sort(order.begin(), order.end());
    const double hi = vf->lo + static_cast<double>(vf->n - 1) / vf->inv_step;
    double& r = reach[static_cast<size_t>(slot)];
    double& rv = reach_v[static_cast<size_t>(slot)];
    for (const auto& [s_first, k] : order) {
      const double p = c.power_w[static_cast<size_t>(k)];
      double soc = s_first;
      for (int iter = 0; iter < 3 && soc > vf->lo; ++iter) {
        soc = b_next + Powertrain::CurrentForPower(pt.Battery(soc, s.dt_s), p) * s.dt_s / capacity_as;
      }
      // At or below the grid's lowest point the window edge is the boundary (below it the
      // battery window is not evaluated) — if the control is feasible there: the most
      // charging candidate may exceed the charge current limit at every SOC, and a window
      // edge claimed through it would have no feasible grid value behind it (every earlier
      // step would then be infeasible).
      const bool at_edge = soc <= vf->lo;
      if (at_edge) soc = vf->lo;
      if (soc >= r) continue;  // cannot lower what an earlier control gives
      double value = c.fuel_g[static_cast<size_t>(k)] + v_next;
      const bool feasible_here = Powertrain::BatteryPowerFeasible(pt.Battery(soc, s.dt_s), p);
      if (at_edge && feasible_here) {
        r = vf->lo;
        break;
      }
      if (!feasible_here) {
        // Infeasible where it would end exactly at b' (the floor forbids discharge at and
        // below soc_min; the power limits bind near the window's edges), the control may
        // still be allowed from a higher SOC, from where it ends above b': the lowest such
        // SOC (bisection; feasibility grows with SOC for a discharge) and the value there.
        if (!(p > 0) || soc >= hi || !Powertrain::BatteryPowerFeasible(pt.Battery(std::min(r, hi), s.dt_s), p)) continue;
        double below = soc;
        double above = std::min(r, hi);
        for (int iter = 0; iter < 30 && above - below > 1e-9; ++iter) {
          const double mid = 0.5 * (below + above);
          (Powertrain::BatteryPowerFeasible(pt.Battery(mid, s.dt_s), p) ? above : below) = mid;
        }
        const BatteryPoint at = pt.Battery(above, s.dt_s);
        value = c.fuel_g[static_cast<size_t>(k)] + vf->At(t + 1, slot, pt.SocAfter(at, p, s.dt_s));
        if (!(value < kInfeasibleThresholdG)) continue;
        soc = above;
      }
      if (soc < r) {
        r = soc;
        rv = value;
      }
    }
  }
  for (int g = 1; g <= gears; ++g) {
    for (int e = 0; e < states; ++e) {
      double best = kInf;
      double best_v = 0.0;
      const int on_next = es.NextOn(t, e);
      for (int g2 = std::max(1, g - 1); g2 <= std::min(gears, g + 1); ++g2) {
        for (int on = es.MayStop(e) ? 0 : 1; on < 2; ++on) {
          const size_t slot2 = static_cast<size_t>(states * (g2 - 1) + (on == 1 ? on_next : 0));
          const double pen = (g2 == g ? 0.0 : params.shift_penalty_g) +
                             (on == 1 && e == 0 ? params.engine_start_penalty_g : 0.0);
          if (reach[slot2] < best || (reach[slot2] == best && reach_v[slot2] + pen < best_v)) {
            best = reach[slot2];
            best_v = reach_v[slot2] + pen;
          }
        }
      }
      const size_t at = t * static_cast<size_t>(slots) + static_cast<size_t>(states * (g - 1) + e);
      if (best <= vf->lo) {
        vf->bound[at] = vf->lo;
        vf->bound_v[at] = std::numeric_limits<double>::quiet_NaN();
      } else {
        vf->bound[at] = best;
        vf->bound_v[at] = best_v;
      }
    }
  }
}

std::string StepContext(size_t t, const StepInput& s) {
  return "step " + std::to_string(t + 1) + " (t=" + FormatNumber(s.t_end_s) + " s)";
}

// The forward pass of the header comment; fills res->run, votes and objective.
Status RunForward(const Powertrain& pt, const std::vector<StepInput>& steps, const std::vector<StepCandidates>& cands,
                  const EngineStates& es, const ValueFunction& vf, const DpParams& params, DpResult* res) {
  const Vehicle& veh = pt.vehicle();
  const int gears = veh.gear_count();
  const double m_eff = veh.effective_mass_kg();
  SimulationResult& run = res->run;
  int segment_count = 0;
  for (const SegmentSpan& sp : params.segments) segment_count = std::max(segment_count, sp.segment + 1);
  run.segment_totals.resize(static_cast<size_t>(segment_count));
  run.timeseries.reserve(steps.size() + 1);
  res->votes.reserve(steps.size());

  double soc = params.initial_soc;
  int gear = params.initial_gear;
  int state = 0;  // engine state (EngineStates)
  size_t span = 0;
  {
    TimeSeriesRow r;
    r.time_s = steps.empty() ? 0.0 : steps.front().t_start_s;
    r.target_speed_mps = steps.empty() ? 0.0 : steps.front().v_start_mps;
    r.speed_mps = r.target_speed_mps;
    r.gear = gear;
    r.soc = soc;
    r.battery_voltage_v = veh.battery().Ocv(soc);
    run.timeseries.push_back(r);
  }
  for (size_t t = 0; t < steps.size(); ++t) {
    const StepInput& s = steps[t];
    const StepDemand d = pt.Demand(s.v_start_mps, s.v_end_mps, s.dt_s);
    const BatteryPoint b = pt.Battery(soc, s.dt_s);
    const StepCandidates& c = cands[t];
    double best_cost = kDpInfeasibleG;
    double best_pen = 0.0;
    int best_k = -1;
    int best_g = gear;
    int best_e = 0;
    double fallback_soc = -1.0;
    int fallback_k = -1;
    int fallback_g = gear;
    int fallback_e = 0;
    const bool engine_on = state > 0;
    for (int g2 = std::max(1, gear - 1); g2 <= std::min(gears, gear + 1); ++g2) {
      if (!c.gear_ok[static_cast<size_t>(g2 - 1)]) continue;
      for (int e2 = es.MayStop(state) ? 0 : 1; e2 < 2; ++e2) {
        const int k0 = e2 == 1 ? c.on_begin[static_cast<size_t>(g2 - 1)] : 0;
        const int k1 = e2 == 1 ? c.on_begin[static_cast<size_t>(g2)] : c.off_count();
        const double pen = (g2 == gear ? 0.0 : params.shift_penalty_g) +
                           (e2 == 1 && !engine_on ? params.engine_start_penalty_g : 0.0);
        const int slot = es.count() * (g2 - 1) + (e2 == 1 ? es.NextOn(t, state) : 0);
        for (int k = k0; k < k1; ++k) {
          const double p = c.power_w[static_cast<size_t>(k)];
          if (!Powertrain::BatteryPowerFeasible(b, p)) continue;
          const double soc_end = pt.SocAfter(b, p, s.dt_s);
          if (soc_end > fallback_soc) {
            fallback_soc = soc_end;
            fallback_k = k;
            fallback_g = g2;
            fallback_e = e2;
          }
          const double val = vf.At(t + 1, slot, soc_end);
          if (val >= kInfeasibleThresholdG) continue;
          const double cost = c.fuel_g[static_cast<size_t>(k)] + val + pen;
          if (cost < best_cost) {
            best_cost = cost;
            best_pen = pen;
            best_k = k;
            best_g = g2;
            best_e = e2;
          }
        }
      }
    }
    if (best_k < 0) {
      if (fallback_k < 0) {
        return Status::Internal(StepContext(t, s) + ": no feasible control at SOC " + FormatNumber(soc * 100) +
                                " % on the optimal trajectory");
      }
      ++res->forward_fallback_steps;
      best_k = fallback_k;
      best_g = fallback_g;
      best_e = fallback_e;
      best_pen = (best_g == gear ? 0.0 : params.shift_penalty_g) +
                 (best_e == 1 && !engine_on ? params.engine_start_penalty_g : 0.0);
    }
    const GearPoint gp = pt.AtGear(d, best_g);
    const StepOutcome o = pt.Complete(d, gp, b, pt.Mechanical(d, gp, c.torque_nm[static_cast<size_t>(best_k)], best_e == 1));
    if (!o.feasible()) {
      return Status::Internal(StepContext(t, s) + ": the optimal operating point fails the step's limits (flags " +
                              std::to_string(o.violations) + ")");
    }
    StepEvents events;
    events.time_s = s.t_start_s;
    events.gear_from = gear;
    events.gear = best_g;
    events.engine_started = o.mech.engine_on && !engine_on;
    res->objective_g += o.mech.fuel_gps * s.dt_s + best_pen;
    run.totals.Add(d, o, m_eff, s.v_start_mps, s.v_end_mps, events);
    while (span < params.segments.size() && params.segments[span].end_s <= s.t_start_s + 1e-9) ++span;
    if (span < params.segments.size() && params.segments[span].start_s <= s.t_start_s + 1e-9) {
      run.segment_totals[static_cast<size_t>(params.segments[span].segment)].Add(d, o, m_eff, s.v_start_mps,
                                                                                 s.v_end_mps, events);
    }
    const double app = d.traction ? veh.AppForTorque(d.wheel_torque_nm, d.v_mps) : 0.0;
    if (d.moving) res->votes.push_back({app, d.v_mps, soc, best_g, o.mech.engine_on, s.dt_s});
    run.timeseries.push_back(StepRow(s.t_end_s, s.v_end_mps, d, app, best_g, o));
    soc = o.soc_end;
    gear = best_g;
    state = best_e == 1 ? es.NextOn(t, state) : 0;
  }
  run.summary = Summarize(run.totals, veh, params.metrics);
  run.segment_summaries.reserve(run.segment_totals.size());
  for (const RunTotals& st : run.segment_totals) run.segment_summaries.push_back(Summarize(st, veh, params.metrics));
  return Status::Ok();
}

}  // namespace

Status ValidateDpParams(const DpParams& p, const Vehicle& vehicle) {
  const BatteryModel& bat = vehicle.battery();
  HEVCAL_RETURN_IF_ERROR(bat.CheckStartSoc(p.initial_soc, "/initial_soc_pct"));
  if (!(p.soc_step > 0 && p.soc_step <= 0.05)) return Status::FieldError("/soc_step_pct", "must be > 0 and <= 5 %");
  // Finer is never useful, and the grid's size is computed from it (dp_soc_points bounds it too).
  if (p.soc_step < 1e-6) return Status::FieldError("/soc_step_pct", "must be at least 0.0001 %");
  if (!(p.soc_window >= 0 && p.soc_window <= 1)) return Status::FieldError("/soc_window_pct", "must be from 0 to 100 %");
  if (p.motor_torque_levels < 2 || p.motor_torque_levels > 401) {
    return Status::FieldError("/motor_torque_levels", "must be from 2 to 401");
  }
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/shift_penalty_g", p.shift_penalty_g, 0, 1e6));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/engine_start_penalty_g", p.engine_start_penalty_g, 0, 1e6));
  if (p.final_soc_min.has_value() && !(*p.final_soc_min >= bat.soc_min() && *p.final_soc_min <= bat.soc_max())) {
    return Status::FieldError("/final_soc_min_pct", "must lie within the battery's window");
  }
  if (p.initial_gear < 1 || p.initial_gear > vehicle.gear_count()) {
    return Status::FieldError("/initial_gear", "must be from 1 to " + std::to_string(vehicle.gear_count()));
  }
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/max_step_s", p.max_step_s, 0, 3600, false, true));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/min_engine_on_s", p.min_engine_on_s, 0, kDpMaxMinEngineOnS));
  if (p.threads < 0 || p.threads > ActiveLimits().job_threads) {
    return ParameterOverLimit("/threads", "job_threads", 0, "(0 = all cores)");
  }
  for (size_t k = 0; k < p.fixed_gears.size(); ++k) {
    const FixedGear& f = p.fixed_gears[k];
    const std::string at = "/fixed_gears/" + std::to_string(k);
    if (f.gear < 1 || f.gear > vehicle.gear_count()) {
      return Status::FieldError(at + "/gear", "must be from 1 to " + std::to_string(vehicle.gear_count()));
    }
    if (!std::isfinite(f.t_end_s) || (k > 0 && !(f.t_end_s > p.fixed_gears[k - 1].t_end_s))) {
      return Status::FieldError(at + "/t_end_s", "must be finite and later than the one before");
    }
  }
  for (size_t k = 0; k < p.segments.size(); ++k) {
    const SegmentSpan& s = p.segments[k];
    if (s.segment < 0 || !(s.end_s > s.start_s) || (k > 0 && s.start_s < p.segments[k - 1].end_s)) {
      return Status::FieldError("/segments/" + std::to_string(k), "segments must be sorted, non-empty and disjoint");
    }
  }
  return Status::Ok();
}

DpEstimate EstimateDp(const Vehicle& vehicle, const DriveCycle& cycle, const DpParams& params) {
  DpEstimate e;
  const SocGridSpan span = SocGrid(params, vehicle, cycle);
  e.soc_points = span.k_down + span.k_up + 1;
  const std::vector<double>& ts = cycle.time_s();
  for (size_t i = 1; i < ts.size(); ++i) e.steps += std::max(1.0, std::ceil((ts[i] - ts[i - 1]) / params.max_step_s - 1e-9));
  // Engine states: an upper bound on the locked ones from the shortest (sub-)step.
  double shortest_step_s = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i < ts.size(); ++i) {
    const double interval = ts[i] - ts[i - 1];
    shortest_step_s = std::min(shortest_step_s, interval / std::max(1.0, std::ceil(interval / params.max_step_s - 1e-9)));
  }
  const double locked = params.min_engine_on_s > 0 && shortest_step_s > 0 && std::isfinite(shortest_step_s)
                            ? std::ceil(params.min_engine_on_s / shortest_step_s)
                            : 0.0;
  const double slots = (locked + 2.0) * vehicle.gear_count();
  const double candidates_per_step = (vehicle.gear_count() + 1.0) * (params.motor_torque_levels + 2.0);
  // Each engine-on candidate is interpolated in every engine-on state of the next step.
  const double lookups_per_step = (vehicle.gear_count() * (locked + 1.0) + 1.0) * (params.motor_torque_levels + 2.0);
  e.memory_bytes = (e.steps + 1) * slots * e.soc_points * sizeof(float) +       // value function
                   (e.steps + 1) * slots * 2 * sizeof(double) +                   // boundaries
                   e.steps * (candidates_per_step * 3 * sizeof(double) +          // candidates
                              sizeof(StepCandidates) + sizeof(StepInput) + (slots + 1) * sizeof(int));
  e.evaluations = e.steps * e.soc_points * lookups_per_step;
  return e;
}

Status CheckDpSize(const Vehicle& vehicle, const DriveCycle& cycle, const DpParams& params) {
  HEVCAL_RETURN_IF_ERROR(ValidateDpParams(params, vehicle));
  const DpEstimate e = EstimateDp(vehicle, cycle, params);
  const char* grid_field = params.soc_window > 0 ? "/soc_step_pct" : "/soc_window_pct";
  if (e.soc_points < 2) return Status::FieldError("/soc_window_pct", "the SOC grid needs at least two points");
  const std::string hint = "; coarsen soc_step_pct, narrow soc_window_pct, lower motor_torque_levels or raise max_step_s";
  HEVCAL_RETURN_IF_ERROR(
      CheckLimit(grid_field, &Limits::dp_soc_points, e.soc_points, "SOC grid points: soc_window_pct / soc_step_pct"));
  HEVCAL_RETURN_IF_ERROR(CheckLimit(grid_field, &Limits::dp_memory_mib, std::ceil(e.memory_bytes / (1 << 20)),
                                    "estimated memory of the DP" + hint));
  return CheckLimit(grid_field, &Limits::dp_evaluations_millions, std::ceil(e.evaluations / 1e6),
                    "estimated evaluations of the DP" + hint);
}

Result<DpResult> SolveDp(const Powertrain& pt, const DriveCycle& cycle, const DpParams& params) {
  const Vehicle& veh = pt.vehicle();
  // The size is checked before anything is allocated (the steps included: a cycle's
  // intervals divided by max_step_s).
  HEVCAL_RETURN_IF_ERROR(CheckDpSize(veh, cycle, params));
  const int gears = veh.gear_count();
  const std::vector<StepInput> steps = BuildSteps(cycle, params.max_step_s);
  const EngineStates es = BuildEngineStates(steps, params.min_engine_on_s);
  const int states = es.count();
  const int slots = states * gears;  // slot (g, e) = states·(g − 1) + e

  // SOC grid anchored at the initial SOC.
  const double s0 = params.initial_soc;
  const double step = params.soc_step;
  const SocGridSpan span = SocGrid(params, veh, cycle);
  const int k_down = static_cast<int>(span.k_down);
  const int k_up = static_cast<int>(span.k_up);
  const int n = k_down + k_up + 1;
  std::vector<double> soc_grid(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) soc_grid[static_cast<size_t>(i)] = s0 + static_cast<double>(i - k_down) * step;
  const double soc_lo = soc_grid.front();
  const double inv_step = 1.0 / step;

  const size_t nsteps = steps.size();
  const size_t layer = static_cast<size_t>(slots) * static_cast<size_t>(n);
  const long long value_bytes = static_cast<long long>((nsteps + 1) * layer * sizeof(float));

  DpResult res;
  res.final_soc_min = params.final_soc_min.value_or(s0);
  res.soc_lo = soc_lo;
  res.soc_hi = soc_grid.back();
  res.soc_points = n;
  res.steps = static_cast<int>(nsteps);

  // V[t] for t = 0..N; V[N] is the terminal constraint. The backward pass writes every
  // entry of V[0..N-1], so they are left uninitialized.
  const std::unique_ptr<float[]> value_store = std::make_unique_for_overwrite<float[]>((nsteps + 1) * layer);
  ValueFunction vf;
  vf.v = value_store.get();
  vf.lo = soc_lo;
  vf.inv_step = inv_step;
  vf.n = n;
  vf.slots = slots;
  vf.bound.assign((nsteps + 1) * static_cast<size_t>(slots), std::max(res.final_soc_min, soc_lo));
  vf.bound_v.assign((nsteps + 1) * static_cast<size_t>(slots),
                    res.final_soc_min <= soc_lo ? std::numeric_limits<double>::quiet_NaN() : 0.0);
  for (int sl = 0; sl < slots; ++sl) {
    float* vn = vf.v + (nsteps * static_cast<size_t>(slots) + static_cast<size_t>(sl)) * static_cast<size_t>(n);
    for (int i = 0; i < n; ++i) {
      vn[i] = soc_grid[static_cast<size_t>(i)] >= res.final_soc_min - 1e-12 ? 0.0f : static_cast<float>(kDpInfeasibleG);
    }
  }

  std::vector<StepCandidates> cands(nsteps);
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int requested_threads =
      std::max(1, std::min(params.threads > 0 ? params.threads : static_cast<int>(hw), n / 8));
  std::atomic<bool> stop{false};
  auto report = [&](double f) {
    if (params.progress) params.progress(f);
  };
  auto cancelled = [&] { return params.cancel != nullptr && params.cancel->load(std::memory_order_relaxed); };
  // The team may be smaller than asked when the OS refuses threads (core/parallel.h);
  // phase 2 splits the grid by the size of its own team.
  int threads = 1;
  auto run_on_threads = [&](const std::function<void(int)>& fn, const std::function<void(int)>& ready) {
    RunOnThreads(requested_threads, [&](int workers) {
      threads = workers;
      if (ready) ready(workers);
    }, fn);
  };

  // Phase 1: the candidates of every step, steps handed out one at a time.
  std::atomic<size_t> next_step{0};
  std::atomic<size_t> bad_step{nsteps};
  run_on_threads([&](int w) {
    for (;;) {
      const size_t t = next_step.fetch_add(1);
      if (t >= nsteps || stop.load(std::memory_order_relaxed)) break;
      const StepInput& s = steps[t];
      cands[t] = BuildCandidates(pt, pt.Demand(s.v_start_mps, s.v_end_mps, s.dt_s), gears, params.motor_torque_levels);
      if (!cands[t].any) {
        size_t cur = bad_step.load();
        while (t < cur && !bad_step.compare_exchange_weak(cur, t)) {
        }
      }
      if (w == 0 && t % kPollSteps == 0) {
        if (cancelled()) stop = true;
        report(0.1 * static_cast<double>(t) / static_cast<double>(nsteps));
      }
    }
  }, {});
  if (stop.load()) return Status::Cancelled("dynamic programming cancelled");
  if (const size_t t = bad_step.load(); t < nsteps) {
    const StepInput& s = steps[t];
    const StepDemand d = pt.Demand(s.v_start_mps, s.v_end_mps, s.dt_s);
    return Status::FailedPrecondition(StepContext(t, s) + ": no gear, engine state and motor torque meets the " +
                                      FormatNumber(d.wheel_torque_nm) + " N·m the trace needs at the wheels at " +
                                      FormatNumber(d.v_mps * 3.6) + " km/h (the DP follows the trace exactly)");
  }
  // Fixed gears: only the named gear's controls remain on its step (see the header).
  if (!params.fixed_gears.empty()) {
    std::vector<int> fixed(nsteps, 0);
    std::vector<double> run_soc(nsteps, std::numeric_limits<double>::quiet_NaN());
    size_t next = 0;
    for (size_t t = 0; t < nsteps && next < params.fixed_gears.size(); ++t) {
      const double te = steps[t].t_end_s;
      while (next < params.fixed_gears.size() && params.fixed_gears[next].t_end_s < te - kFixedGearTimeToleranceS) ++next;
      if (next == params.fixed_gears.size()) break;
      if (std::abs(params.fixed_gears[next].t_end_s - te) > kFixedGearTimeToleranceS) continue;
      fixed[t] = params.fixed_gears[next].gear;
      run_soc[t] = params.fixed_gears[next].soc;
      ++next;
    }
    // Whether gear h can be used on step t: speed-valid, with a control of its own or an
    // engine-off one, within the battery's limits at the run's SOC when that is known.
    // Computed once per step and gear: the release pass asks for neighbours repeatedly.
    std::vector<unsigned char> usable_gear(nsteps * static_cast<size_t>(gears), 0);
    for (size_t t = 0; t < nsteps; ++t) {
      const StepCandidates& c = cands[t];
      const bool known = std::isfinite(run_soc[t]);
      const BatteryPoint b = known ? pt.Battery(run_soc[t], steps[t].dt_s) : BatteryPoint{};
      auto any = [&](int k0, int k1) {
        for (int k = k0; k < k1; ++k) {
          if (!known || Powertrain::BatteryPowerFeasible(b, c.power_w[static_cast<size_t>(k)])) return true;
        }
        return false;
      };
      const bool off = any(0, c.off_count());
      for (int h = 1; h <= gears; ++h) {
        usable_gear[t * static_cast<size_t>(gears) + static_cast<size_t>(h - 1)] =
            c.gear_ok[static_cast<size_t>(h - 1)] &&
            (off || any(c.on_begin[static_cast<size_t>(h - 1)], c.on_begin[static_cast<size_t>(h)]));
      }
    }
    auto usable = [&](size_t t, int h) {
      return h >= 1 && h <= gears && usable_gear[t * static_cast<size_t>(gears) + static_cast<size_t>(h - 1)] != 0;
    };
    fixed = ReleaseUnreachableFixedGears(std::move(fixed), usable);
    for (size_t t = 0; t < nsteps; ++t) {
      if (fixed[t] == 0) continue;
      std::vector<unsigned char>& ok = cands[t].gear_ok;
      for (int k = 1; k <= gears; ++k) {
        if (k != fixed[t]) ok[static_cast<size_t>(k - 1)] = 0;
      }
      ++res.fixed_gear_steps;
    }
    res.fixed_gears_ignored = static_cast<int>(params.fixed_gears.size()) - res.fixed_gear_steps;
  }
  // Phase 2: backward over the steps, each worker its share of the SOC grid, one barrier
  // per step. Worker 0 also computes step t's boundaries (from V_{t+1}, complete since the
  // last barrier); the others read them only in step t−1, after the next barrier.
  std::atomic<long long> evaluations{0};
  std::optional<std::barrier<>> sync;
  run_on_threads([&](int w) {
    const int i0 = n * w / threads;
    const int i1 = n * (w + 1) / threads;
    const int m = i1 - i0;
    std::vector<double> q(static_cast<size_t>(slots) * static_cast<size_t>(m));
    std::vector<BatteryPoint> bp(static_cast<size_t>(m));
    std::vector<double> x_next(static_cast<size_t>(m));
    double bp_dt = -1.0;
    long long local_evals = 0;
    for (size_t tt = nsteps; tt-- > 0;) {
      if (stop.load(std::memory_order_relaxed)) break;
      const StepInput& s = steps[tt];
      if (s.dt_s != bp_dt) {
        for (int i = 0; i < m; ++i) bp[static_cast<size_t>(i)] = pt.Battery(soc_grid[static_cast<size_t>(i0 + i)], s.dt_s);
        bp_dt = s.dt_s;
      }
      const double dt = s.dt_s;
      const StepCandidates& c = cands[tt];
      if (w == 0) StepBoundaries(pt, s, c, params, gears, es, &vf, tt);
      std::fill(q.begin(), q.end(), kDpInfeasibleG);
      // x_next: the grid coordinate every SOC point of the share reaches with battery power
      // p (−1e9, below any boundary, where the battery cannot deliver it); relax: Q of one
      // next slot from those, at stage fuel f.
      auto next_soc = [&](double p) {
        for (int i = 0; i < m; ++i) {
          const BatteryPoint& b = bp[static_cast<size_t>(i)];
          x_next[static_cast<size_t>(i)] =
              Powertrain::BatteryPowerFeasible(b, p) ? (pt.SocAfter(b, p, dt) - soc_lo) * inv_step : -1e9;
        }
      };
      auto relax = [&](int slot, double f) {
        const float* v = vf.Layer(tt + 1, slot);
        const double bx = vf.BoundX(tt + 1, slot);
        const double bv = vf.BoundV(tt + 1, slot);
        double* qq = &q[static_cast<size_t>(slot) * static_cast<size_t>(m)];
        for (int i = 0; i < m; ++i) {
          const double val = Interpolate(v, x_next[static_cast<size_t>(i)], n, bx, bv);
          if (val < kInfeasibleThresholdG) qq[i] = std::min(qq[i], f + val);
        }
      };
      // Engine off: SOC' is the same in every gear; only V_{t+1} differs.
      for (int k = 0; k < c.off_count(); ++k) {
        const double p = c.power_w[static_cast<size_t>(k)];
        const double f = c.fuel_g[static_cast<size_t>(k)];
        next_soc(p);
        local_evals += m;
        for (int g = 1; g <= gears; ++g) {
          if (c.gear_ok[static_cast<size_t>(g - 1)]) relax(states * (g - 1), f);
        }
      }
      // Engine on, gear by gear, into each engine-on state of step t+1 (one without a
      // minimum on-time; with it the locked states and the free one).
      for (int g = 1; g <= gears; ++g) {
        for (int k = c.on_begin[static_cast<size_t>(g - 1)]; k < c.on_begin[static_cast<size_t>(g)]; ++k) {
          const double p = c.power_w[static_cast<size_t>(k)];
          const double f = c.fuel_g[static_cast<size_t>(k)];
          next_soc(p);
          for (int e = 1; e < states; ++e) relax(states * (g - 1) + e, f);
          local_evals += m;
        }
      }
      // V_t: the best next gear (hold, ±1) and engine state, with their penalties; a
      // locked engine-on state cannot stop.
      for (int g = 1; g <= gears; ++g) {
        for (int e = 0; e < states; ++e) {
          float* out = vf.v + (tt * static_cast<size_t>(slots) + static_cast<size_t>(states * (g - 1) + e)) *
                                  static_cast<size_t>(n) + static_cast<size_t>(i0);
          const int on_next = es.NextOn(tt, e);
          const double start = e == 0 ? params.engine_start_penalty_g : 0.0;
          const bool may_stop = es.MayStop(e);
          for (int i = 0; i < m; ++i) {
            double best = kDpInfeasibleG;
            for (int g2 = std::max(1, g - 1); g2 <= std::min(gears, g + 1); ++g2) {
              const double shift = g2 == g ? 0.0 : params.shift_penalty_g;
              const size_t base = static_cast<size_t>(states * (g2 - 1));
              if (may_stop) {
                const double off = q[base * static_cast<size_t>(m) + static_cast<size_t>(i)];
                if (off < kInfeasibleThresholdG) best = std::min(best, off + shift);
              }
              const double on = q[(base + static_cast<size_t>(on_next)) * static_cast<size_t>(m) + static_cast<size_t>(i)];
              if (on < kInfeasibleThresholdG) best = std::min(best, on + shift + start);
            }
            out[i] = static_cast<float>(best);
          }
        }
      }
      if (w == 0 && tt % kPollSteps == 0) {
        if (cancelled()) stop = true;
        report(0.1 + 0.85 * static_cast<double>(nsteps - tt) / static_cast<double>(nsteps));
      }
      sync->arrive_and_wait();
    }
    evaluations += local_evals;
  }, [&](int workers) { sync.emplace(workers); });
  res.threads = threads;
  if (stop.load()) return Status::Cancelled("dynamic programming cancelled");
  res.evaluations = evaluations.load();
  long long candidates = 0;
  for (const StepCandidates& c : cands) candidates += static_cast<long long>(c.fuel_g.size());
  res.candidates = candidates;
  res.memory_bytes = value_bytes + candidates * static_cast<long long>(3 * sizeof(double)) +
                     static_cast<long long>(2 * vf.bound.size() * sizeof(double));

  const int start_slot = states * (params.initial_gear - 1);
  res.value_estimate_g = vf.At(0, start_slot, s0);
  if (res.value_estimate_g >= kInfeasibleThresholdG) {
    std::string where;
    for (size_t t = nsteps; t-- > 0;) {
      bool none = true;
      for (int sl = 0; sl < slots && none; ++sl) none = !(vf.bound[t * static_cast<size_t>(slots) + static_cast<size_t>(sl)] <= res.soc_hi);
      if (none) {
        where = "; from " + StepContext(t, steps[t]) + " on, no state of the grid can reach it";
        break;
      }
    }
    return Status::FailedPrecondition("no control sequence ends the cycle at SOC >= " +
                                      FormatNumber(res.final_soc_min * 100) + " % within the SOC window " +
                                      FormatNumber(soc_lo * 100) + ".." + FormatNumber(res.soc_hi * 100) + " %" +
                                      where);
  }

  // Forward: the optimal trajectory from the exact initial SOC, through the shared step.
  HEVCAL_RETURN_IF_ERROR(RunForward(pt, steps, cands, es, vf, params, &res));
  report(1.0);
  return res;
}

double SocCorrectedFuelG(const RunSummary& s, const Vehicle& vehicle) {
  const double wh = (s.ec_fuel_corrected_wh_per_km + s.ec_ess_wh_per_km) * s.distance_m / 1000.0;
  return wh * 3600.0 / vehicle.engine().lhv_j_per_g();
}

double GapToOptimumPct(double corrected_fuel_g, double optimum_corrected_fuel_g) {
  if (!(optimum_corrected_fuel_g > 0)) return 0.0;
  return (corrected_fuel_g / optimum_corrected_fuel_g - 1.0) * 100.0;
}

GapDecomposition DecomposeGap(double run_fuel_g, double fixed_gears_dp_fuel_g, double dp_fuel_g) {
  GapDecomposition g;
  if (!(dp_fuel_g > 0)) return g;
  g.gap_pct = GapToOptimumPct(run_fuel_g, dp_fuel_g);
  g.schedule_share_pct = GapToOptimumPct(fixed_gears_dp_fuel_g, dp_fuel_g);
  g.torque_split_share_pct = (run_fuel_g - fixed_gears_dp_fuel_g) / dp_fuel_g * 100.0;
  return g;
}

std::vector<int> ReleaseUnreachableFixedGears(std::vector<int> fixed, const std::function<bool(size_t, int)>& usable) {
  const size_t n = fixed.size();
  for (size_t t = 0; t < n; ++t) {
    if (fixed[t] > 0 && !usable(t, fixed[t])) fixed[t] = 0;
  }
  auto reachable = [&](size_t t, int g) {
    if (fixed[t] > 0) return std::abs(fixed[t] - g) <= 1;
    return usable(t, g - 1) || usable(t, g) || usable(t, g + 1);
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t t = 0; t < n; ++t) {
      if (fixed[t] == 0) continue;
      if ((t > 0 && !reachable(t - 1, fixed[t])) || (t + 1 < n && !reachable(t + 1, fixed[t]))) {
        fixed[t] = 0;
        changed = true;
      }
    }
  }
  return fixed;
}

std::vector<FixedGear> EngineOnGears(const SimulationResult& run) {
  std::vector<FixedGear> out;
  for (size_t i = 1; i < run.timeseries.size(); ++i) {
    const TimeSeriesRow& r = run.timeseries[i];
    if (r.engine_on) out.push_back({r.time_s, r.gear, run.timeseries[i - 1].soc});
  }
  return out;
}

}  // namespace hevcal
