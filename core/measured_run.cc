#include "core/measured_run.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/units.h"

namespace hevcal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr std::string_view kSignalNames[kSignalCount] = {
    "speed",        "app",          "gear",         "engine_speed",    "engine_torque",   "fuel_rate", "motor_speed",
    "motor_torque", "battery_current", "battery_voltage", "soc",        "hc",              "co",        "co2"};

std::string Pointer(Signal s) { return "/channels/" + std::string(SignalName(s)); }

Status CheckSeries(Signal s, const MeasuredSeries& m) {
  if (m.time_s.size() != m.values.size()) {
    return Status::FieldError(Pointer(s), std::to_string(m.time_s.size()) + " times for " +
                                              std::to_string(m.values.size()) + " values");
  }
  if (m.time_s.size() < 2) return Status::FieldError(Pointer(s), "needs at least 2 valid samples");
  for (size_t i = 0; i < m.time_s.size(); ++i) {
    if (!std::isfinite(m.time_s[i]) || !std::isfinite(m.values[i])) {
      return Status::FieldError(Pointer(s), "sample " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && !(m.time_s[i] > m.time_s[i - 1])) {
      return Status::FieldError(Pointer(s), "time does not increase at sample " + std::to_string(i) + " (t = " +
                                                FormatNumber(m.time_s[i]) + " s)");
    }
  }
  return Status::Ok();
}

// A series read at increasing times: linear (or hold-previous) interpolation, clamped.
class Reader {
 public:
  Reader(const MeasuredSeries& s, bool hold) : s_(s), hold_(hold) {}
  double At(double t) {
    const auto& ts = s_.time_s;
    const auto& vs = s_.values;
    if (t <= ts.front()) return vs.front();
    if (t >= ts.back()) return vs.back();
    while (j_ + 2 < ts.size() && ts[j_ + 1] <= t) ++j_;
    if (hold_) return vs[j_];
    const double f = (t - ts[j_]) / (ts[j_ + 1] - ts[j_]);
    return vs[j_] + f * (vs[j_ + 1] - vs[j_]);
  }

 private:
  const MeasuredSeries& s_;
  bool hold_;
  size_t j_ = 0;
};

double LargestInterval(const MeasuredSeries& s) {
  double g = 0;
  for (size_t i = 1; i < s.time_s.size(); ++i) g = std::max(g, s.time_s[i] - s.time_s[i - 1]);
  return g;
}

// One step's quantities, added to the whole-run and segment totals.
struct StepValues {
  double dt = 0, v_mean = 0, target_start = 0, target_end = 0, v_start = 0, v_end = 0;
  bool engine_on = false, started = false;
  double soc_start = 0, soc_end = 0;
  double fuel_gps = 0, engine_power_w = 0;
  double motor_mech_w = 0, motor_el_w = 0;
  bool traction = false;
  double ocv_current_w = 0;  // OCV·I
  double wheel_power_w = 0, road_load_w = 0, kinetic_j = 0;
  int shifted = 0;
  bool miss = false;
  double speed_error_mps = 0;
};

void AddStep(RunTotals* t, const StepValues& s) {
  if (t->steps == 0) t->initial_soc = s.soc_start;
  ++t->steps;
  t->duration_s += s.dt;
  t->distance_m += s.v_mean * s.dt;
  t->target_distance_m += 0.5 * (s.target_start + s.target_end) * s.dt;
  if (s.engine_on) {
    t->engine_on_time_s += s.dt;
    t->engine_on_distance_m += s.v_mean * s.dt;
  }
  t->soc_change += s.soc_end - s.soc_start;
  t->fuel_g += s.fuel_gps * s.dt;
  t->engine_work_j += s.engine_power_w * s.dt;
  if (s.motor_mech_w > 0) {
    t->motoring_mechanical_j += s.motor_mech_w * s.dt;
    t->motoring_electrical_j += s.motor_el_w * s.dt;
  } else if (s.motor_mech_w < 0) {
    t->generating_mechanical_j -= s.motor_mech_w * s.dt;
    t->generating_electrical_j -= s.motor_el_w * s.dt;
    if (!s.traction) t->regen_electrical_j -= s.motor_el_w * s.dt;
  }
  if (s.ocv_current_w > 0) {
    t->battery_chemical_out_j += s.ocv_current_w * s.dt;
  } else {
    t->battery_chemical_in_j -= s.ocv_current_w * s.dt;
  }
  if (s.wheel_power_w > 0) {
    t->positive_wheel_work_j += s.wheel_power_w * s.dt;
  } else {
    t->negative_wheel_work_j -= s.wheel_power_w * s.dt;
  }
  t->road_load_work_j += s.road_load_w * s.dt;
  t->kinetic_energy_change_j += s.kinetic_j;
  t->shifts += s.shifted;
  if (s.started) ++t->engine_starts;
  if (s.miss) {
    ++t->miss_steps;
    t->miss_time_s += s.dt;
  }
  t->max_speed_error_mps = std::max(t->max_speed_error_mps, s.speed_error_mps);
}

struct Availability {
  bool fuel = false, engine_state = false, engine_work = false, motor = false, soc_initial = false, soc = false,
       chemical = false, gear = false;
};

std::vector<std::string_view> Unmeasured(const Availability& a) {
  std::vector<std::string_view> u = {"energy_balance_error_pct", "friction_brake_energy_kwh", "aux_energy_kwh",
                                     "limit_violation_steps"};
  auto add = [&](std::initializer_list<std::string_view> names) {
    for (std::string_view n : names) {
      if (std::find(u.begin(), u.end(), n) == u.end()) u.push_back(n);
    }
  };
  if (!a.fuel) {
    add({"fuel_g", "fuel_l", "engine_fuel_economy_mpg", "engine_efficiency_pct", "ec_fuel_wh_per_km",
         "ec_fuel_corrected_wh_per_km", "vehicle_fuel_economy_mpgge", "vehicle_efficiency_pct", "fuel_energy_kwh"});
  }
  if (!a.engine_state) add({"engine_on_distance_km", "engine_on_time_s", "engine_starts", "engine_fuel_economy_mpg"});
  if (!a.engine_work) add({"engine_efficiency_pct", "engine_work_kwh"});
  if (!a.motor) add({"motor_discharge_efficiency_pct", "motor_charge_efficiency_pct", "regen_energy_kwh"});
  if (!a.soc_initial) add({"initial_soc_pct"});
  if (!a.soc) {
    add({"final_soc_pct", "ec_ess_wh_per_km", "ec_fuel_corrected_wh_per_km", "vehicle_fuel_economy_mpgge",
         "vehicle_efficiency_pct"});
  }
  if (!a.chemical) add({"battery_net_energy_kwh"});
  if (!a.gear) add({"shifts", "shifts_per_km"});
  return u;
}

// Sets what the signals do not allow to NaN (counts stay as computed: the codec nulls
// them by name).
void BlankUnmeasured(const Availability& a, RunSummary* s) {
  if (!a.fuel) {
    s->fuel_g = s->fuel_l = s->engine_fuel_economy_mpg = s->engine_efficiency = kNaN;
    s->ec_fuel_wh_per_km = s->ec_fuel_corrected_wh_per_km = s->vehicle_fuel_economy_mpgge = kNaN;
    s->vehicle_efficiency = s->fuel_energy_j = kNaN;
  }
  if (!a.engine_state) s->engine_on_distance_m = s->engine_on_time_s = s->engine_fuel_economy_mpg = kNaN;
  if (!a.engine_work) s->engine_efficiency = s->engine_work_j = kNaN;
  if (!a.motor) s->motor_discharge_efficiency = s->motor_charge_efficiency = s->regen_energy_j = kNaN;
  if (!a.soc_initial) s->initial_soc = kNaN;
  if (!a.soc) {
    s->final_soc = s->ec_ess_wh_per_km = s->ec_fuel_corrected_wh_per_km = kNaN;
    s->vehicle_fuel_economy_mpgge = s->vehicle_efficiency = kNaN;
  }
  if (!a.chemical) s->battery_net_chemical_j = kNaN;
  if (!a.gear) s->shifts_per_km = kNaN;
  s->energy_balance_error_pct = s->friction_brake_energy_j = s->aux_energy_j = kNaN;
}

// Mean squared speed error of the log against the cycle when the cycle starts at the
// log's time `offset`.
double AlignmentError(const MeasuredSeries& speed, const DriveCycle& cycle, double offset) {
  Reader r(speed, false);
  const std::vector<double>& ct = cycle.time_s();
  const std::vector<double>& cv = cycle.speed_mps();
  double sq = 0;
  for (size_t k = 0; k < ct.size(); ++k) {
    const double e = r.At(offset + (ct[k] - ct.front())) - cv[k];
    sq += e * e;
  }
  return sq / static_cast<double>(ct.size());
}

// The offset (see the header comment) at which the logged speed matches the cycle best.
double AlignedOffset(const MeasuredSeries& speed, const DriveCycle& cycle) {
  const double first = speed.time_s.front();
  const double last = speed.time_s.back() - cycle.duration_s();
  double best = first;
  double best_error = AlignmentError(speed, cycle, first);
  for (double o = first + 1.0; o <= last + 1e-9; o += 1.0) {
    const double e = AlignmentError(speed, cycle, o);
    if (e < best_error) {
      best_error = e;
      best = o;
    }
  }
  const double coarse = best;
  for (int k = -20; k <= 20; ++k) {
    const double o = coarse + 0.05 * k;
    if (o < first - 1e-9 || o > last + 1e-9) continue;
    const double e = AlignmentError(speed, cycle, o);
    if (e < best_error) {
      best_error = e;
      best = o;
    }
  }
  return best;
}

}  // namespace

std::string_view SignalName(Signal s) { return kSignalNames[static_cast<int>(s)]; }

std::optional<Signal> SignalFromName(std::string_view name) {
  for (int i = 0; i < kSignalCount; ++i) {
    if (kSignalNames[i] == name) return static_cast<Signal>(i);
  }
  return std::nullopt;
}

Result<MeasuredMetrics> ComputeMeasuredMetrics(const MeasuredRun& run, const Powertrain& pt, const DriveCycle& cycle,
                                               std::span<const SegmentSpan> segments,
                                               const MeasuredMetricsParams& params) {
  const Vehicle& veh = pt.vehicle();
  const MeasuredSeries* speed = run.Get(Signal::kSpeed);
  if (speed == nullptr) return Status::FieldError("/channels/speed", "is required (the driven speed)");
  for (int i = 0; i < kSignalCount; ++i) {
    if (const MeasuredSeries* s = run.Get(static_cast<Signal>(i))) HEVCAL_RETURN_IF_ERROR(CheckSeries(static_cast<Signal>(i), *s));
  }
  if (run.initial_soc && !(*run.initial_soc >= 0 && *run.initial_soc <= 1)) {
    return Status::FieldError("/initial_soc_pct", "must be within 0-100 %");
  }
  MeasuredMetrics out;
  const double c0 = cycle.time_s().front();
  const double c1 = cycle.time_s().back();
  constexpr double kEps = 1e-9;
  double offset = speed->time_s.front();
  out.time_offset_source = "first_sample";
  if (run.time_offset_s) {
    offset = *run.time_offset_s;
    out.time_offset_source = "given";
  } else if (speed->time_s.back() - speed->time_s.front() >= (c1 - c0) + 2.0) {
    offset = AlignedOffset(*speed, cycle);
    out.time_offset_source = "aligned";
  }
  if (!std::isfinite(offset)) return Status::FieldError("/time_offset_s", "not finite");
  out.time_offset_s = offset;

  // The analysis samples: speed samples inside the cycle, on the cycle's clock.
  std::vector<double> tau;
  std::vector<double> t_meas;
  std::vector<double> v;
  for (size_t i = 0; i < speed->time_s.size(); ++i) {
    const double tc = c0 + (speed->time_s[i] - offset);
    if (tc < c0 - kEps || tc > c1 + kEps) continue;
    tau.push_back(std::clamp(tc, c0, c1));
    t_meas.push_back(speed->time_s[i]);
    v.push_back(std::max(0.0, speed->values[i]));
  }
  if (tau.size() < 2 || tau.back() - tau.front() < 0.5 * (c1 - c0)) {
    return Status::FieldError(
        "/channels/speed",
        "covers " + FormatNumber(tau.size() < 2 ? 0.0 : tau.back() - tau.front()) + " s of the cycle's " +
            FormatNumber(c1 - c0) + " s (t = " + FormatNumber(speed->time_s.front()) + "–" +
            FormatNumber(speed->time_s.back()) + " s with the cycle starting at " + FormatNumber(offset) +
            " s); check time_offset_s and the time unit");
  }
  const size_t n = tau.size();
  out.measured_duration_s = tau.back() - tau.front();

  // Every other signal on the analysis samples.
  std::array<std::vector<double>, kSignalCount> on_base;
  for (int k = 0; k < kSignalCount; ++k) {
    const Signal sig = static_cast<Signal>(k);
    const MeasuredSeries* s = run.Get(sig);
    if (s == nullptr || sig == Signal::kSpeed) continue;
    const double gap = LargestInterval(*s) + kEps;
    if (s->time_s.front() > t_meas.front() + gap || s->time_s.back() < t_meas.back() - gap) {
      return Status::FieldError(Pointer(sig), "covers t = " + FormatNumber(s->time_s.front()) + "–" +
                                                  FormatNumber(s->time_s.back()) + " s, the run needs " +
                                                  FormatNumber(t_meas.front()) + "–" + FormatNumber(t_meas.back()) +
                                                  " s");
    }
    Reader r(*s, sig == Signal::kGear);
    on_base[static_cast<size_t>(k)].resize(n);
    for (size_t i = 0; i < n; ++i) on_base[static_cast<size_t>(k)][i] = r.At(t_meas[i]);
  }
  auto has = [&](Signal s) { return !on_base[static_cast<size_t>(s)].empty(); };
  auto at = [&](Signal s, size_t i) { return on_base[static_cast<size_t>(s)][i]; };

  Availability a;
  a.fuel = has(Signal::kFuelRate);
  a.engine_state = has(Signal::kEngineSpeed) || a.fuel;
  a.engine_work = has(Signal::kEngineSpeed) && has(Signal::kEngineTorque) && a.fuel;
  const bool electrical = has(Signal::kBatteryCurrent) && has(Signal::kBatteryVoltage);
  a.motor = has(Signal::kMotorSpeed) && has(Signal::kMotorTorque) && electrical;
  a.gear = has(Signal::kGear);
  out.soc_logged = has(Signal::kSoc);

  // SOC: logged and/or coulomb-counted.
  const BatteryModel& bat = veh.battery();
  std::vector<double> soc_int;
  if (has(Signal::kBatteryCurrent) && (out.soc_logged || run.initial_soc)) {
    soc_int.resize(n);
    soc_int[0] = out.soc_logged ? at(Signal::kSoc, 0) : *run.initial_soc;
    for (size_t i = 1; i < n; ++i) {
      soc_int[i] = soc_int[i - 1] - at(Signal::kBatteryCurrent, i) * (tau[i] - tau[i - 1]) / bat.capacity_as();
    }
  }
  std::vector<double> soc;
  if (out.soc_logged) {
    soc = on_base[static_cast<size_t>(Signal::kSoc)];
  } else if (!soc_int.empty()) {
    soc = soc_int;
  }
  a.soc = !soc.empty();
  a.soc_initial = a.soc || run.initial_soc.has_value();
  a.chemical = a.soc && has(Signal::kBatteryCurrent);
  out.soc_integrated_final = soc_int.empty() ? kNaN : soc_int.back();
  out.soc_logged_minus_integrated = kNaN;
  out.soc_trace_rmse = kNaN;
  if (out.soc_logged && !soc_int.empty()) {
    out.soc_logged_minus_integrated = soc.back() - soc_int.back();
    double sq = 0;
    for (size_t i = 0; i < n; ++i) sq += (soc[i] - soc_int[i]) * (soc[i] - soc_int[i]);
    out.soc_trace_rmse = std::sqrt(sq / static_cast<double>(n));
  }

  // Engine state and gears on the samples.
  const double idle = veh.engine().idle_radps();
  std::vector<uint8_t> engine_on(n, 0);
  std::vector<int> gear(n, 0);
  for (size_t i = 0; i < n; ++i) {
    if (has(Signal::kEngineSpeed)) {
      engine_on[i] = at(Signal::kEngineSpeed, i) >= params.engine_on_fraction_of_idle * idle;
    } else if (a.fuel) {
      engine_on[i] = at(Signal::kFuelRate, i) > params.engine_on_min_fuel_gps;
    }
    if (a.gear) {
      const long g = std::lround(at(Signal::kGear, i));
      gear[i] = g >= 1 && g <= veh.gear_count() ? static_cast<int>(g) : 0;
    }
  }

  // Trace misses on the cycle's points inside the window (EPA tolerance band).
  const std::vector<double>& ct = cycle.time_s();
  const std::vector<double>& cv = cycle.speed_mps();
  std::vector<uint8_t> miss_at_sample(n, 0);
  {
    size_t j = 0;  // analysis sample at or after the cycle point
    for (size_t k = 0; k < ct.size(); ++k) {
      const double tk = ct[k];
      if (tk < tau.front() - kEps || tk > tau.back() + kEps) continue;
      while (j + 1 < n && tau[j] < tk - kEps) ++j;
      double driven;
      if (j == 0 || std::abs(tau[j] - tk) < kEps) {
        driven = v[j];
      } else {
        const double f = (tk - tau[j - 1]) / (tau[j] - tau[j - 1]);
        driven = v[j - 1] + f * (v[j] - v[j - 1]);
      }
      const double before = cycle.SpeedAt(tk - params.trace_tolerance_s);
      const double after = cycle.SpeedAt(tk + params.trace_tolerance_s);
      double lo = std::min(before, after);
      double hi = std::max(before, after);
      for (size_t m = k; m > 0 && ct[m - 1] >= tk - params.trace_tolerance_s; --m) {
        lo = std::min(lo, cv[m - 1]);
        hi = std::max(hi, cv[m - 1]);
      }
      for (size_t m = k; m < ct.size() && ct[m] <= tk + params.trace_tolerance_s; ++m) {
        lo = std::min(lo, cv[m]);
        hi = std::max(hi, cv[m]);
      }
      if (driven < lo - params.trace_tolerance_mps || driven > hi + params.trace_tolerance_mps) miss_at_sample[j] = 1;
    }
  }

  // The steps.
  const int segment_count = [&] {
    int c = 0;
    for (const SegmentSpan& s : segments) c = std::max(c, s.segment + 1);
    return c;
  }();
  RunTotals totals;
  std::vector<RunTotals> seg_totals(static_cast<size_t>(segment_count));
  DriveabilityTracker drive(params.driveability);
  drive.Add(tau[0], gear[0], engine_on[0] != 0);
  const double m_eff = veh.effective_mass_kg();
  const double aux = veh.aux_power_w();
  int last_gear = gear[0];
  size_t span = 0;
  for (size_t i = 1; i < n; ++i) {
    StepValues s;
    s.dt = tau[i] - tau[i - 1];
    s.v_start = v[i - 1];
    s.v_end = v[i];
    s.v_mean = 0.5 * (v[i - 1] + v[i]);
    s.target_start = cycle.SpeedAt(tau[i - 1]);
    s.target_end = cycle.SpeedAt(tau[i]);
    s.engine_on = engine_on[i] != 0;
    s.started = engine_on[i] != 0 && engine_on[i - 1] == 0;
    s.soc_start = a.soc ? soc[i - 1] : (run.initial_soc ? *run.initial_soc : 0.0);
    s.soc_end = a.soc ? soc[i] : s.soc_start;
    if (a.fuel) s.fuel_gps = at(Signal::kFuelRate, i);
    if (a.engine_work) s.engine_power_w = std::max(0.0, at(Signal::kEngineTorque, i) * at(Signal::kEngineSpeed, i));
    const StepDemand d = pt.Demand(v[i - 1], v[i], s.dt);
    s.traction = d.traction;
    if (a.motor) {
      s.motor_mech_w = at(Signal::kMotorTorque, i) * at(Signal::kMotorSpeed, i);
      s.motor_el_w = at(Signal::kBatteryCurrent, i) * at(Signal::kBatteryVoltage, i) - aux;
    }
    if (a.chemical) s.ocv_current_w = bat.Ocv(soc[i - 1]) * at(Signal::kBatteryCurrent, i);
    s.wheel_power_w = d.wheel_torque_nm * d.wheel_speed_radps;
    s.road_load_w = d.road_load_force_n * d.v_mps;
    s.kinetic_j = 0.5 * m_eff * (v[i] * v[i] - v[i - 1] * v[i - 1]);
    if (gear[i] > 0) {
      if (last_gear > 0) s.shifted = std::abs(gear[i] - last_gear);
      last_gear = gear[i];
    }
    s.miss = miss_at_sample[i] != 0;
    s.speed_error_mps = s.target_end - v[i];
    AddStep(&totals, s);
    drive.Add(tau[i], gear[i], engine_on[i] != 0);
    while (span < segments.size() && segments[span].end_s <= tau[i - 1] + kEps) ++span;
    if (span < segments.size() && segments[span].start_s <= tau[i - 1] + kEps) {
      AddStep(&seg_totals[static_cast<size_t>(segments[span].segment)], s);
    }
  }
  if (a.soc_initial && !a.soc) totals.initial_soc = *run.initial_soc;
  totals.fuel_energy_j = totals.fuel_g * veh.engine().lhv_j_per_g();
  for (RunTotals& t : seg_totals) t.fuel_energy_j = t.fuel_g * veh.engine().lhv_j_per_g();

  out.summary = Summarize(totals, veh, params.metrics);
  out.segment_summaries.reserve(seg_totals.size());
  for (const RunTotals& t : seg_totals) out.segment_summaries.push_back(Summarize(t, veh, params.metrics));
  out.driveability = drive.Finish(totals.distance_m);

  // The trace on the cycle's points, and SAE J2951 over them.
  {
    size_t j = 0;
    for (size_t k = 0; k < ct.size(); ++k) {
      const double tk = ct[k];
      if (tk < tau.front() - kEps || tk > tau.back() + kEps) continue;
      while (j + 1 < n && tau[j] < tk - kEps) ++j;
      const bool exact = j == 0 || std::abs(tau[j] - tk) < kEps;
      const double f = exact ? 1.0 : (tk - tau[j - 1]) / (tau[j] - tau[j - 1]);
      auto lerp = [&](const std::vector<double>& y) { return exact ? y[j] : y[j - 1] + f * (y[j] - y[j - 1]); };
      out.trace.time_s.push_back(tk);
      out.trace.target_mps.push_back(cv[k]);
      out.trace.speed_mps.push_back(lerp(v));
      out.trace.soc.push_back(a.soc ? lerp(soc) : kNaN);
      out.trace.app.push_back(has(Signal::kApp) ? lerp(on_base[static_cast<size_t>(Signal::kApp)]) : kNaN);
      // States hold over the step that ends at the sample: the sample at or after tk.
      out.trace.gear.push_back(gear[j]);
      out.trace.engine_on.push_back(engine_on[j]);
    }
    SetDriveQuality(ComputeJ2951(out.trace.time_s, out.trace.target_mps, out.trace.speed_mps, J2951RoadLoadFor(veh)),
                    &out.summary);
  }

  // Eq 18: bags when given, else modal rates.
  out.carbon_balance_fuel_economy_mpg = kNaN;
  out.carbon_balance_difference_pct = kNaN;
  if (run.bag_emissions_g) {
    out.emissions_g = run.bag_emissions_g;
    out.emissions_source = "bags";
  } else if (has(Signal::kHc) && has(Signal::kCo) && has(Signal::kCo2)) {
    EmissionTotals e;
    for (size_t i = 1; i < n; ++i) {
      const double dt = tau[i] - tau[i - 1];
      e.hc_g += at(Signal::kHc, i) * dt;
      e.co_g += at(Signal::kCo, i) * dt;
      e.co2_g += at(Signal::kCo2, i) * dt;
    }
    out.emissions_g = e;
    out.emissions_source = "modal";
  }
  if (out.emissions_g) {
    const double km = (a.engine_state ? totals.engine_on_distance_m : totals.distance_m) / 1000.0;
    const double fe = CarbonBalanceFuelEconomyMpg(out.emissions_g->hc_g, out.emissions_g->co_g, out.emissions_g->co2_g,
                                                  km, FuelCarbonGramsPerGallon(veh.engine().fuel()));
    if (fe > 0) {
      out.carbon_balance_fuel_economy_mpg = fe;
      if (a.fuel && a.engine_state && out.summary.engine_fuel_economy_mpg > 0) {
        out.carbon_balance_difference_pct = (fe - out.summary.engine_fuel_economy_mpg) / fe * 100.0;
      }
    }
  }

  out.unmeasured = Unmeasured(a);
  BlankUnmeasured(a, &out.summary);
  for (RunSummary& s : out.segment_summaries) BlankUnmeasured(a, &s);
  return out;
}

}  // namespace hevcal
