#include "core/simulator.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace hevcal {
namespace {

constexpr int kCancelCheckSteps = 64;

// The vehicle gets what the powertrain has (step 4 of the header comment): solves the end
// speed so that the motion matches the largest deliverable torque, and returns the
// operating point. `d` and `g` are updated to the driven motion.
StepOutcome Deliver(const Powertrain& pt, int gear, const BatteryPoint& b, StepDemand* d, GearPoint* g) {
  const Vehicle& veh = pt.vehicle();
  const double v_start = d->v_start_mps;
  const double dt = d->dt_s;
  const double m_eff = veh.effective_mass_kg();
  Powertrain::MaxDelivery md = pt.MaxOutput(*d, *g, b);
  for (int iter = 0; iter < 60; ++iter) {
    const double tol = 1e-9 * std::max(1.0, std::abs(d->output_torque_nm));
    if (d->output_torque_nm <= md.output_torque_nm + tol) break;
    const double force_n = veh.OutputToWheel(md.output_torque_nm) / veh.wheel_radius_m();
    double u = d->v_end_mps;
    for (int k = 0; k < 60; ++k) {
      const double next = std::max(0.0, v_start + dt * (force_n - veh.RoadLoadForce(0.5 * (v_start + u))) / m_eff);
      const bool done = std::abs(next - u) < 1e-13;
      u = next;
      if (done) break;
    }
    const bool converged = std::abs(u - d->v_end_mps) < 1e-11;
    *d = pt.Demand(v_start, u, dt);
    *g = pt.AtGear(*d, gear);
    md = pt.MaxOutput(*d, *g, b);
    if (converged) break;
  }
  return pt.Complete(*d, *g, b, pt.Mechanical(*d, *g, md.motor_torque_nm, md.engine_on));
}

}  // namespace

TimeSeriesRow StepRow(double time_s, double target_speed_mps, const StepDemand& d, double app, int gear,
                      const StepOutcome& o) {
  TimeSeriesRow r;
  r.time_s = time_s;
  r.target_speed_mps = target_speed_mps;
  r.speed_mps = d.v_end_mps;
  r.app = app;
  r.gear = gear;
  r.engine_on = o.mech.engine_on;
  r.engine_speed_radps = o.mech.engine_speed_radps;
  r.engine_torque_nm = o.mech.engine_torque_nm;
  r.fuel_gps = o.mech.fuel_gps;
  r.motor_speed_radps = d.motor_speed_radps;
  r.motor_torque_nm = o.mech.motor_torque_nm;
  r.battery_current_a = o.battery_current_a;
  r.battery_voltage_v = o.battery_voltage_v;
  r.soc = o.soc_end;
  r.friction_brake_w = o.friction_brake_w;
  r.mode = ClassifyMode(d, o.mech);
  return r;
}

Result<Simulator> Simulator::Create(std::shared_ptr<const Vehicle> vehicle, const Calibration& calibration) {
  HEVCAL_ASSIGN_OR_RETURN(Powertrain pt, Powertrain::Create(std::move(vehicle)));
  return Create(pt, calibration);
}

Result<Simulator> Simulator::Create(const Powertrain& powertrain, const Calibration& calibration) {
  Simulator s;
  s.calibration_ = calibration;
  auto lookup = ShiftLookup::Create(calibration.schedule);
  if (!lookup.ok()) return lookup.status().Prefixed("/schedule");
  if (lookup->gears() != powertrain.vehicle().gear_count()) {
    return Status::FieldError("/schedule/gears", "schedule has " + std::to_string(lookup->gears()) +
                                                     " gears, the vehicle " +
                                                     std::to_string(powertrain.vehicle().gear_count()));
  }
  s.lookup_ = std::make_shared<const ShiftLookup>(std::move(lookup).value());
  HEVCAL_RETURN_IF_ERROR(ValidateShiftLogicParams(calibration.shift_logic).Prefixed("/shift_logic"));
  auto split = TorqueSplit::Create(powertrain, calibration.torque_split);
  if (!split.ok()) return split.status().Prefixed("/torque_split");
  s.split_ = std::move(split).value();
  return s;
}

Result<SimulationResult> Simulator::Run(const DriveCycle& cycle, const SimulationOptions& opt) const {
  const Powertrain& pt = split_.powertrain();
  const Vehicle& veh = pt.vehicle();
  const BatteryModel& bat = veh.battery();
  HEVCAL_RETURN_IF_ERROR(bat.CheckStartSoc(opt.initial_soc, "/initial_soc_pct"));
  if (!(opt.max_step_s > 0) || !std::isfinite(opt.max_step_s)) return Status::FieldError("/max_step_s", "must be > 0");
  const int gears = veh.gear_count();
  if (opt.initial_gear < 1 || opt.initial_gear > gears) {
    return Status::FieldError("/initial_gear", "must be from 1 to " + std::to_string(gears));
  }
  int segment_count = 0;
  for (size_t k = 0; k < opt.segments.size(); ++k) {
    const SegmentSpan& s = opt.segments[k];
    if (s.segment < 0 || !(s.end_s > s.start_s) || (k > 0 && s.start_s < opt.segments[k - 1].end_s)) {
      return Status::FieldError("/segments/" + std::to_string(k), "segments must be sorted, non-empty and disjoint");
    }
    segment_count = std::max(segment_count, s.segment + 1);
  }

  const std::vector<double>& ts = cycle.time_s();
  const std::vector<double>& vs = cycle.speed_mps();
  const size_t n = ts.size();
  const double m_eff = veh.effective_mass_kg();

  SimulationResult res;
  res.segment_totals.resize(static_cast<size_t>(segment_count));
  std::vector<double> driven(n);
  driven[0] = vs[0];

  const std::vector<GearSpeedWindow> windows = GearSpeedWindows(veh);
  ShiftLogic logic(lookup_.get(), calibration_.shift_logic, windows, opt.initial_gear);
  const auto* adaptive = std::get_if<AdaptiveEcmsParams>(&calibration_.torque_split.strategy);
  const bool gate = adaptive != nullptr && adaptive->shift_gate_margin_gps.has_value();
  ControllerState ctrl;
  double soc = opt.initial_soc;
  double v = vs[0];
  double target_distance_m = 0.0;
  double distance_m = 0.0;
  size_t span = 0;
  long step = 0;
  if (opt.record_timeseries) {
    res.timeseries.reserve(n);
    TimeSeriesRow r;
    r.time_s = ts[0];
    r.target_speed_mps = vs[0];
    r.speed_mps = v;
    r.gear = opt.initial_gear;
    r.soc = soc;
    r.battery_voltage_v = bat.Ocv(soc);
    res.timeseries.push_back(r);
  }

  for (size_t i = 1; i < n; ++i) {
    const double t0 = ts[i - 1];
    const double interval = ts[i] - t0;
    const int nsub = std::max(1, static_cast<int>(std::ceil(interval / opt.max_step_s - 1e-9)));
    const double h = interval / nsub;
    for (int sub = 0; sub < nsub; ++sub) {
      ++step;
      if (opt.cancel != nullptr && step % kCancelCheckSteps == 0 && opt.cancel->load(std::memory_order_relaxed)) {
        return Status::Cancelled("simulation cancelled at t=" + FormatNumber(t0) + " s");
      }
      if (opt.progress && opt.progress_interval_steps > 0 && step % opt.progress_interval_steps == 0) {
        opt.progress(static_cast<double>(i - 1) / static_cast<double>(n - 1));
      }
      const double ta = t0 + h * sub;
      const double tb = sub + 1 == nsub ? ts[i] : ta + h;
      const double vt_a = vs[i - 1] + (vs[i] - vs[i - 1]) * static_cast<double>(sub) / nsub;
      const double vt_b = sub + 1 == nsub ? vs[i] : vs[i - 1] + (vs[i] - vs[i - 1]) * static_cast<double>(sub + 1) / nsub;

      StepDemand d = pt.Demand(v, vt_b, h);
      const double app = d.traction ? veh.AppForTorque(d.wheel_torque_nm, d.v_mps) : 0.0;
      const BatteryPoint b = pt.Battery(soc, h);
      TorqueReach reach;
      if (d.traction) {
        const int k = logic.gear();
        // The battery as the kickdown counts on it: what it could sustain over the horizon.
        const double horizon_s = calibration_.shift_logic.kickdown_horizon_s;
        const BatteryPoint bh = horizon_s > h ? pt.Battery(soc, horizon_s) : b;
        const Powertrain::MaxDelivery motor = pt.MaxMotorOutput(d, bh);  // none at rest
        auto max_out = [&](int gear) {
          if (gear < 1 || gear > gears || !d.moving) return 0.0;
          return Powertrain::WithEngine(motor, pt.AtGear(d, gear)).output_torque_nm;
        };
        reach.known = true;
        reach.demand_nm = d.output_torque_nm;
        reach.lower_nm = max_out(k - 1);
        reach.current_nm = max_out(k);
        reach.higher_nm = max_out(k + 1);
      }
      ShiftInput in;
      in.v_mps = d.v_mps;
      in.app = app;
      in.soc = soc;
      in.dt_s = h;
      in.traction = d.traction;
      in.braking = d.moving && !d.traction && d.accel_mps2 < 0;
      in.reach = reach;
      ShiftDecision shift = logic.Update(in);
      GearPoint g = pt.AtGear(d, shift.gear);
      // The adaptive ECMS's shift gate (core/adaptive_ecms.h): a schedule shift in traction
      // that buys no fuel at s0 is held. The gate decides the split in the gear it keeps.
      std::optional<SplitDecision> gated;
      if (gate && d.traction && d.moving && !shift.forced && shift.gear != shift.from) {
        const auto in_window = [&](int k) {
          const GearSpeedWindow& w = windows[static_cast<size_t>(k - 1)];
          return d.v_mps >= w.min_mps && d.v_mps <= w.max_mps;
        };
        if (in_window(shift.from)) {
          const GearPoint from = pt.AtGear(d, shift.from);
          SplitDecision in_gate;
          const bool priced = in_window(shift.gear);
          if (!priced || split_.HoldsShift(d, from, g, b, ctrl, &in_gate)) {
            logic.Hold();
            shift.gear = shift.from;
            g = from;
          }
          if (priced) gated = in_gate;
        }
      }
      const int gear = shift.gear;

      const SplitDecision dec = gated ? *gated : split_.Decide(d, g, b, ctrl);
      StepOutcome o;
      if (dec.found) {
        o = pt.Complete(d, g, b, dec.mech);
      } else if (d.traction) {
        o = Deliver(pt, gear, b, &d, &g);
      } else {
        o = pt.Complete(d, g, b, pt.Mechanical(d, g, pt.RegenTorque(d, b), ctrl.engine_on && g.engine_speed_valid));
      }
      StepEvents events;
      events.time_s = ta;
      events.gear_from = shift.from;
      events.gear = gear;
      events.forced_shift = shift.forced;
      events.engine_started = o.mech.engine_on && !ctrl.engine_on;
      split_.Commit(d, o, &ctrl);
      soc = o.soc_end;
      v = d.v_end_mps;

      res.totals.Add(d, o, m_eff, vt_a, vt_b, events);
      while (span < opt.segments.size() && opt.segments[span].end_s <= ta + 1e-9) ++span;
      if (span < opt.segments.size() && opt.segments[span].start_s <= ta + 1e-9) {
        res.segment_totals[static_cast<size_t>(opt.segments[span].segment)].Add(d, o, m_eff, vt_a, vt_b, events);
      }
      target_distance_m += 0.5 * (vt_a + vt_b) * h;
      distance_m += d.v_mps * h;
      if (vt_b - v > 1e-6) {
        res.misses.push_back({tb, vt_b, v, vt_b - v, target_distance_m - distance_m});
      }
      if (opt.record_timeseries) res.timeseries.push_back(StepRow(tb, vt_b, d, app, gear, o));
    }
    driven[i] = v;
  }

  const std::vector<TraceExcursion> excursions = TraceExcursions(ts, vs, driven, opt.metrics.trace_tolerance);
  res.totals.AddTraceExcursions(excursions, ts.front(), ts.back(), opt.metrics.trace_tolerance);
  for (const SegmentSpan& sp : opt.segments) {
    res.segment_totals[static_cast<size_t>(sp.segment)].AddTraceExcursions(excursions, sp.start_s, sp.end_s,
                                                                           opt.metrics.trace_tolerance);
  }
  res.summary = Summarize(res.totals, veh, opt.metrics);
  if (opt.compute_drive_quality && res.totals.miss_steps > 0) {
    const DriveQuality q = ComputeJ2951(ts, vs, driven, J2951RoadLoadFor(veh));
    res.summary.j2951_er_pct = q.er_pct;
    res.summary.j2951_dr_pct = q.dr_pct;
    res.summary.j2951_eer_pct = q.eer_pct;
    res.summary.j2951_ascr_pct = q.ascr_pct;
    res.summary.j2951_iwr_pct = q.iwr_pct;
    res.summary.j2951_rmsse_mps = q.rmsse_mps;
  }
  res.segment_summaries.reserve(res.segment_totals.size());
  for (const RunTotals& t : res.segment_totals) res.segment_summaries.push_back(Summarize(t, veh, opt.metrics));
  if (opt.progress) opt.progress(1.0);
  return res;
}

}  // namespace hevcal
