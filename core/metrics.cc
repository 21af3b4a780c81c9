#include "core/metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/units.h"

namespace hevcal {
namespace {

double Ratio(double num, double den) { return den > 0 ? num / den : 0.0; }

// Linear resampling of (t, v) at t0 + k·step.
std::vector<double> Resample(std::span<const double> t, std::span<const double> v, double step) {
  const double t0 = t.front();
  const size_t n = static_cast<size_t>(std::floor((t.back() - t0) / step + 1e-9)) + 1;
  std::vector<double> out(n);
  size_t j = 0;
  for (size_t k = 0; k < n; ++k) {
    const double tk = t0 + step * static_cast<double>(k);
    while (j + 2 < t.size() && t[j + 1] < tk) ++j;
    if (tk <= t[j]) {
      out[k] = v[j];
    } else if (tk >= t[j + 1]) {
      out[k] = v[j + 1];
    } else {
      const double f = (tk - t[j]) / (t[j + 1] - t[j]);
      out[k] = v[j] + f * (v[j + 1] - v[j]);
    }
  }
  return out;
}

// Centred 5-point moving average, the window shortened at the ends.
std::vector<double> Smooth5(const std::vector<double>& v) {
  const long n = static_cast<long>(v.size());
  std::vector<double> out(v.size());
  for (long i = 0; i < n; ++i) {
    const long lo = std::max(0L, i - 2);
    const long hi = std::min(n - 1, i + 2);
    double s = 0;
    for (long k = lo; k <= hi; ++k) s += v[static_cast<size_t>(k)];
    out[static_cast<size_t>(i)] = s / static_cast<double>(hi - lo + 1);
  }
  return out;
}

struct TraceEnergy {
  double distance_m = 0.0;
  double cycle_energy_j = 0.0;
  double abs_speed_change_mps = 0.0;
  double inertial_work_j = 0.0;
};

TraceEnergy Energies(const std::vector<double>& v, double step, const J2951RoadLoad& rl) {
  TraceEnergy e;
  const size_t n = v.size();
  for (size_t i = 0; i < n; ++i) {
    double a = 0.0;
    if (n >= 2) {
      if (i == 0) {
        a = (v[1] - v[0]) / step;
      } else if (i + 1 == n) {
        a = (v[n - 1] - v[n - 2]) / step;
      } else {
        a = (v[i + 1] - v[i - 1]) / (2.0 * step);
      }
    }
    const double d = v[i] * step;
    const double f_rl = rl.a_n + rl.b_n_per_mps * v[i] + rl.c_n_per_mps2 * v[i] * v[i];
    const double f_i = rl.equivalent_mass_kg * a;
    e.distance_m += d;
    e.cycle_energy_j += std::max(0.0, f_rl + f_i) * d;
    e.abs_speed_change_mps += std::abs(a) * step;
    if (f_i >= 0) e.inertial_work_j += f_i * d;
  }
  return e;
}

double PctChange(double driven, double target) { return target != 0 ? (driven - target) / target * 100.0 : 0.0; }

}  // namespace

void RunTotals::Add(const StepDemand& d, const StepOutcome& o, double effective_mass_kg, double target_v_start_mps,
                    double target_v_end_mps, const StepEvents& events) {
  const double dt = d.dt_s;
  const bool gap = std::abs(events.time_s - last_end_s_) > 1e-9 * std::max(1.0, std::abs(events.time_s));
  if (gap) {
    gap_since_shift_ = true;
    engine_on_since_s_ = -1.0;
    engine_was_on_ = o.mech.engine_on && !events.engine_started;
  }
  last_end_s_ = events.time_s + dt;
  if (events.gear != events.gear_from) {
    shift_records.push_back({events.time_s, events.gear_from, events.gear, gap_since_shift_});
    gap_since_shift_ = false;
    if (events.forced_shift) ++forced_shifts;
  }
  if (o.mech.engine_on && !engine_was_on_) {
    engine_on_since_s_ = events.time_s;
  } else if (!o.mech.engine_on && engine_was_on_) {
    if (engine_on_since_s_ >= 0.0) engine_on_periods_s.push_back(events.time_s - engine_on_since_s_);
    engine_on_since_s_ = -1.0;
  }
  engine_was_on_ = o.mech.engine_on;
  const int shifted = events.shifts();
  const bool started = events.engine_started;
  if (steps == 0) initial_soc = o.soc_start;
  ++steps;
  duration_s += dt;
  distance_m += d.v_mps * dt;
  target_distance_m += 0.5 * (target_v_start_mps + target_v_end_mps) * dt;
  if (o.mech.engine_on) {
    engine_on_time_s += dt;
    engine_on_distance_m += d.v_mps * dt;
  }
  soc_change += o.soc_end - o.soc_start;
  fuel_g += o.mech.fuel_gps * dt;
  fuel_energy_j += o.fuel_power_w * dt;
  engine_work_j += o.engine_power_w * dt;
  engine_loss_j += o.engine_loss_w * dt;
  launch_slip_loss_j += o.launch_slip_loss_w * dt;
  gearbox_loss_j += o.gearbox_loss_w * dt;
  motor_loss_j += o.motor_loss_w * dt;
  motor_ratio_loss_j += o.motor_ratio_loss_w * dt;
  final_drive_loss_j += o.final_drive_loss_w * dt;
  if (o.motor_mechanical_w > 0) {
    motoring_mechanical_j += o.motor_mechanical_w * dt;
    motoring_electrical_j += o.mech.motor_electrical_w * dt;
  } else if (o.motor_mechanical_w < 0) {
    generating_mechanical_j -= o.motor_mechanical_w * dt;
    generating_electrical_j -= o.mech.motor_electrical_w * dt;
    if (!d.traction) regen_electrical_j -= o.mech.motor_electrical_w * dt;
  }
  const double chem = o.battery_chemical_w * dt;
  if (chem > 0) {
    battery_chemical_out_j += chem;
  } else {
    battery_chemical_in_j -= chem;
  }
  battery_loss_j += o.battery_loss_w * dt;
  aux_j += o.aux_w * dt;
  friction_brake_j += o.friction_brake_w * dt;
  const double wheel = o.wheel_power_w * dt;
  if (wheel > 0) {
    positive_wheel_work_j += wheel;
  } else {
    negative_wheel_work_j -= wheel;
  }
  road_load_work_j += d.road_load_force_n * d.v_mps * dt;
  kinetic_energy_change_j += 0.5 * effective_mass_kg * (d.v_end_mps * d.v_end_mps - d.v_start_mps * d.v_start_mps);
  shifts += shifted;
  if (started) ++engine_starts;
  const double err = target_v_end_mps - d.v_end_mps;
  if (err > 1e-6) {
    ++miss_steps;
    miss_time_s += dt;
  }
  max_speed_error_mps = std::max(max_speed_error_mps, err);
  if (!o.feasible()) ++limit_violation_steps;
}

void RunTotals::AddTraceExcursions(std::span<const TraceExcursion> excursions, double from_s, double to_s,
                                   const TraceToleranceParams& params) {
  for (const TraceExcursion& e : excursions) {
    const double a = std::max(e.start_s, from_s);
    const double b = std::min(e.end_s, to_s);
    if (!(b > a)) continue;
    trace_out_of_tolerance_s += b - a;
    longest_trace_excursion_s = std::max(longest_trace_excursion_s, b - a);
    if (b - a >= params.max_excursion_s - 1e-9) {
      if (long_trace_excursions == 0) first_long_excursion_s = a;
      ++long_trace_excursions;
    }
  }
}

std::vector<TraceExcursion> TraceExcursions(std::span<const double> time_s, std::span<const double> target_mps,
                                            std::span<const double> driven_mps, const TraceToleranceParams& params) {
  std::vector<TraceExcursion> out;
  const size_t n = time_s.size();
  if (n == 0 || target_mps.size() != n || driven_mps.size() != n) return out;
  // The trace's speed at time t (linear between points, clamped at the ends).
  auto target_at = [&](double t, size_t hint) {
    size_t j = hint;
    while (j > 0 && time_s[j] > t) --j;
    while (j + 1 < n && time_s[j + 1] <= t) ++j;
    if (j + 1 >= n || t <= time_s[j]) return target_mps[j];
    const double f = (t - time_s[j]) / (time_s[j + 1] - time_s[j]);
    return target_mps[j] + f * (target_mps[j + 1] - target_mps[j]);
  };
  // Exceedance at sample i: how far the driven speed lies outside the band (> 0 outside).
  std::vector<double> e(n);
  size_t lo = 0;
  for (size_t i = 0; i < n; ++i) {
    const double t0 = time_s[i] - params.time_window_s;
    const double t1 = time_s[i] + params.time_window_s;
    while (lo < n && time_s[lo] < t0) ++lo;
    double vmin = std::min(target_at(t0, i), target_at(t1, i));
    double vmax = std::max(target_at(t0, i), target_at(t1, i));
    for (size_t j = lo; j < n && time_s[j] <= t1; ++j) {
      vmin = std::min(vmin, target_mps[j]);
      vmax = std::max(vmax, target_mps[j]);
    }
    const double below = (vmin - params.speed_tolerance_mps) - driven_mps[i];
    const double above = driven_mps[i] - (vmax + params.speed_tolerance_mps);
    e[i] = std::max(below, above);
  }
  // Where the exceedance crosses zero between samples i and i+1 (linear).
  auto crossing = [&](size_t i) {
    const double a = e[i];
    const double b = e[i + 1];
    const double f = a == b ? 0.5 : a / (a - b);
    return time_s[i] + std::clamp(f, 0.0, 1.0) * (time_s[i + 1] - time_s[i]);
  };
  for (size_t i = 0; i < n;) {
    if (!(e[i] > 0)) {
      ++i;
      continue;
    }
    TraceExcursion x;
    x.start_s = i == 0 ? time_s[0] : crossing(i - 1);
    size_t j = i;
    while (j < n && e[j] > 0) {
      x.max_error_mps = std::max(x.max_error_mps, e[j]);
      ++j;
    }
    x.end_s = j == n ? time_s[n - 1] : crossing(j - 1);
    out.push_back(x);
    i = j;
  }
  return out;
}

double EnergyBalanceErrorPct(const RunTotals& t) {
  const double sources = t.fuel_energy_j + t.battery_chemical_out_j - t.battery_chemical_in_j;
  const double sinks = t.engine_loss_j + t.launch_slip_loss_j + t.gearbox_loss_j + t.motor_loss_j +
                       t.motor_ratio_loss_j + t.final_drive_loss_j + t.battery_loss_j + t.aux_j +
                       t.friction_brake_j + t.road_load_work_j + t.kinetic_energy_change_j;
  const double scale = t.fuel_energy_j + t.battery_chemical_out_j + std::max(0.0, -t.kinetic_energy_change_j);
  return scale > 0 ? (sources - sinks) / scale * 100.0 : 0.0;
}

RunSummary Summarize(const RunTotals& t, const Vehicle& vehicle, const MetricsParams& params) {
  const BatteryModel& bat = vehicle.battery();
  const FuelProperties& fuel = vehicle.engine().fuel();
  RunSummary s;
  s.initial_soc = t.initial_soc;
  s.final_soc = t.initial_soc + t.soc_change;
  s.fuel_g = t.fuel_g;
  s.fuel_l = t.fuel_g / fuel.density_g_per_l;
  s.duration_s = t.duration_s;
  s.distance_m = t.distance_m;
  s.target_distance_m = t.target_distance_m;
  s.engine_on_distance_m = t.engine_on_distance_m;
  s.engine_on_time_s = t.engine_on_time_s;
  const double fuel_gal = s.fuel_l / units::kLitersPerUsGallon;
  s.engine_fuel_economy_mpg = Ratio(t.engine_on_distance_m / units::kMetersPerMile, fuel_gal);
  s.engine_efficiency = Ratio(t.engine_work_j, t.fuel_energy_j);
  s.motor_discharge_efficiency = Ratio(t.motoring_mechanical_j, t.motoring_electrical_j);
  s.motor_charge_efficiency = Ratio(t.generating_electrical_j, t.generating_mechanical_j);
  const double km = t.distance_m / 1000.0;
  const double ess_wh = (s.initial_soc - s.final_soc) * bat.capacity_ah() * bat.nominal_v();
  s.ec_ess_wh_per_km = Ratio(ess_wh, km);
  s.ec_fuel_wh_per_km = Ratio(t.fuel_g * fuel.lhv_j_per_g / units::kJoulesPerWh, km);
  s.ec_fuel_corrected_wh_per_km = s.ec_fuel_wh_per_km + params.ess_correction_factor * s.ec_ess_wh_per_km;
  const double total_wh_per_km = s.ec_fuel_corrected_wh_per_km + s.ec_ess_wh_per_km;
  s.vehicle_fuel_economy_mpgge =
      total_wh_per_km > 0 ? params.lhv_gasoline_wh_per_gal / total_wh_per_km * 1000.0 / units::kMetersPerMile : 0.0;
  s.vehicle_efficiency = Ratio(t.positive_wheel_work_j, t.fuel_energy_j + ess_wh * units::kJoulesPerWh);
  s.shifts = t.shifts;
  s.shifts_per_km = Ratio(t.shifts, km);
  s.engine_starts = t.engine_starts;
  s.energy_balance_error_pct = EnergyBalanceErrorPct(t);
  s.fuel_energy_j = t.fuel_energy_j;
  s.engine_work_j = t.engine_work_j;
  s.battery_net_chemical_j = t.battery_chemical_out_j - t.battery_chemical_in_j;
  s.positive_wheel_work_j = t.positive_wheel_work_j;
  s.regen_energy_j = t.regen_electrical_j;
  s.friction_brake_energy_j = t.friction_brake_j;
  s.aux_energy_j = t.aux_j;
  s.trace_miss_steps = t.miss_steps;
  s.trace_miss_time_s = t.miss_time_s;
  s.max_speed_error_mps = t.max_speed_error_mps;
  s.distance_short_m = std::max(0.0, t.target_distance_m - t.distance_m);
  s.limit_violation_steps = t.limit_violation_steps;

  s.forced_shifts = t.forced_shifts;
  std::vector<double> in_gear;
  in_gear.reserve(t.shift_records.size());
  for (size_t i = 1; i < t.shift_records.size(); ++i) {
    const ShiftRecord& a = t.shift_records[i - 1];
    const ShiftRecord& b = t.shift_records[i];
    if (b.after_gap) continue;
    in_gear.push_back(b.time_s - a.time_s);
    if (b.to == a.from && b.from == a.to && b.time_s - a.time_s <= params.hunting_window_s + 1e-9) ++s.hunting_events;
  }
  if (in_gear.empty()) {
    s.shortest_time_in_gear_s = std::numeric_limits<double>::quiet_NaN();
    s.median_time_in_gear_s = std::numeric_limits<double>::quiet_NaN();
  } else {
    s.shortest_time_in_gear_s = *std::min_element(in_gear.begin(), in_gear.end());
    std::sort(in_gear.begin(), in_gear.end());
    const size_t m = in_gear.size() / 2;
    s.median_time_in_gear_s = in_gear.size() % 2 == 1 ? in_gear[m] : 0.5 * (in_gear[m - 1] + in_gear[m]);
  }
  s.hunting_per_100km = Ratio(s.hunting_events * 100.0, km);
  s.engine_starts_per_km = Ratio(t.engine_starts, km);
  for (double p : t.engine_on_periods_s) {
    if (p < params.short_engine_on_s - 1e-9) ++s.short_engine_on_events;
  }

  s.trace_out_of_tolerance_s = t.trace_out_of_tolerance_s;
  s.longest_trace_excursion_s = t.longest_trace_excursion_s;
  const TraceToleranceParams& tol = params.trace_tolerance;
  if (t.long_trace_excursions > 0) {
    s.valid = false;
    s.invalid_reason = "the driven speed left the trace tolerance (" +
                       FormatNumber(units::MpsToMph(tol.speed_tolerance_mps)) + " mph within " +
                       FormatNumber(tol.time_window_s) + " s) for " + FormatNumber(t.longest_trace_excursion_s) +
                       " s at most (" + std::to_string(t.long_trace_excursions) + " excursion" +
                       (t.long_trace_excursions == 1 ? "" : "s") + " of " + FormatNumber(tol.max_excursion_s) +
                       " s or longer, the first at t = " + FormatNumber(t.first_long_excursion_s) + " s; " +
                       FormatNumber(t.trace_out_of_tolerance_s) + " s outside in all)";
  }
  if (t.limit_violation_steps > 0) {
    s.valid = false;
    if (!s.invalid_reason.empty()) s.invalid_reason += "; ";
    s.invalid_reason += std::to_string(t.limit_violation_steps) + " step" +
                        (t.limit_violation_steps == 1 ? "" : "s") + " ran outside a battery limit";
  }
  return s;
}

J2951RoadLoad J2951RoadLoadFor(const Vehicle& vehicle) {
  const VehicleSpec& s = vehicle.spec();
  J2951RoadLoad rl;
  if (s.f0_n) {
    rl.a_n = *s.f0_n;
    rl.b_n_per_mps = *s.f1_n_per_mps;
    rl.c_n_per_mps2 = *s.f2_n_per_mps2;
  } else {
    rl.a_n = s.mass_kg * units::kGravityMps2 * *s.crr;
    rl.c_n_per_mps2 = 0.5 * s.air_density_kg_per_m3 * *s.cd * *s.frontal_area_m2;
  }
  rl.equivalent_mass_kg = 1.015 * s.mass_kg;
  return rl;
}

DriveQuality ComputeJ2951(std::span<const double> time_s, std::span<const double> target_mps,
                          std::span<const double> driven_mps, const J2951RoadLoad& road_load) {
  DriveQuality q;
  if (time_s.size() < 2 || target_mps.size() != time_s.size() || driven_mps.size() != time_s.size()) return q;
  constexpr double kStep = 0.1;
  auto prepare = [&](std::span<const double> v) {
    std::vector<double> r = Smooth5(Smooth5(Resample(time_s, v, kStep)));
    for (double& x : r) {
      if (x <= 0.03) x = 0.0;
    }
    return r;
  };
  const std::vector<double> vt = prepare(target_mps);
  const std::vector<double> vd = prepare(driven_mps);
  const TraceEnergy et = Energies(vt, kStep, road_load);
  const TraceEnergy ed = Energies(vd, kStep, road_load);
  q.er_pct = PctChange(ed.cycle_energy_j, et.cycle_energy_j);
  q.dr_pct = PctChange(ed.distance_m, et.distance_m);
  q.eer_pct = (1.0 - (1.0 + q.dr_pct / 100.0) / (1.0 + q.er_pct / 100.0)) * 100.0;
  q.ascr_pct = PctChange(ed.abs_speed_change_mps, et.abs_speed_change_mps);
  q.iwr_pct = PctChange(ed.inertial_work_j, et.inertial_work_j);
  double sq = 0;
  for (size_t i = 0; i < vt.size(); ++i) sq += (vd[i] - vt[i]) * (vd[i] - vt[i]);
  q.rmsse_mps = std::sqrt(sq / static_cast<double>(vt.size()));
  return q;
}

void SetDriveQuality(const DriveQuality& q, RunSummary* s) {
  s->j2951_er_pct = q.er_pct;
  s->j2951_dr_pct = q.dr_pct;
  s->j2951_eer_pct = q.eer_pct;
  s->j2951_ascr_pct = q.ascr_pct;
  s->j2951_iwr_pct = q.iwr_pct;
  s->j2951_rmsse_mps = q.rmsse_mps;
}

double CarbonBalanceFuelEconomyMpg(double hc_g, double co_g, double co2_g, double distance_km,
                                   double fuel_carbon_g_per_gal, double hc_carbon_fraction) {
  const double carbon_g = hc_carbon_fraction * hc_g + 0.429 * co_g + 0.273 * co2_g;
  const double miles = distance_km * 1000.0 / units::kMetersPerMile;
  if (!(carbon_g > 0) || !(miles > 0)) return 0.0;
  return fuel_carbon_g_per_gal / (carbon_g / miles);
}

double FuelCarbonGramsPerGallon(const FuelProperties& fuel) {
  return fuel.carbon_mass_fraction * fuel.density_g_per_l * units::kLitersPerUsGallon;
}

WeightedSummary CombineWeighted(std::span<const RunSummary> segments, std::span<const double> weights,
                                const MetricsParams& params) {
  WeightedSummary w;
  double total_w = 0;
  for (double x : weights) total_w += x;
  if (!(total_w > 0) || segments.size() != weights.size()) return w;
  double gal_per_mile = 0;
  for (size_t i = 0; i < segments.size(); ++i) {
    const RunSummary& s = segments[i];
    const double wi = weights[i] / total_w;
    w.ec_fuel_wh_per_km += wi * s.ec_fuel_wh_per_km;
    w.ec_ess_wh_per_km += wi * s.ec_ess_wh_per_km;
    w.ec_fuel_corrected_wh_per_km += wi * s.ec_fuel_corrected_wh_per_km;
    w.fuel_g_per_km += wi * Ratio(s.fuel_g, s.distance_m / 1000.0);
    gal_per_mile += wi * (s.engine_fuel_economy_mpg > 0 ? 1.0 / s.engine_fuel_economy_mpg : 0.0);
  }
  const double total = w.ec_fuel_corrected_wh_per_km + w.ec_ess_wh_per_km;
  w.vehicle_fuel_economy_mpgge =
      total > 0 ? params.lhv_gasoline_wh_per_gal / total * 1000.0 / units::kMetersPerMile : 0.0;
  w.engine_fuel_economy_mpg = gal_per_mile > 0 ? 1.0 / gal_per_mile : 0.0;
  return w;
}

namespace {

constexpr double kJPerKwh = 3.6e6;

const std::array<MetricField, 49> kFields = {{
    {"initial_soc_pct", "Initial SOC", "%", [](const RunSummary& s) { return s.initial_soc * 100.0; }},
    {"final_soc_pct", "Final SOC", "%", [](const RunSummary& s) { return s.final_soc * 100.0; }},
    {"fuel_g", "Fuel", "g", [](const RunSummary& s) { return s.fuel_g; }},
    {"fuel_l", "Fuel volume", "L", [](const RunSummary& s) { return s.fuel_l; }},
    {"distance_km", "Distance", "km", [](const RunSummary& s) { return s.distance_m / 1000.0; }},
    {"target_distance_km", "Target distance", "km", [](const RunSummary& s) { return s.target_distance_m / 1000.0; }},
    {"engine_on_distance_km", "Engine-on distance", "km",
     [](const RunSummary& s) { return s.engine_on_distance_m / 1000.0; }},
    {"duration_s", "Duration", "s", [](const RunSummary& s) { return s.duration_s; }},
    {"engine_on_time_s", "Engine-on time", "s", [](const RunSummary& s) { return s.engine_on_time_s; }},
    {"engine_fuel_economy_mpg", "Engine Fuel Economy [Eq 17]", "mpg",
     [](const RunSummary& s) { return s.engine_fuel_economy_mpg; }},
    {"engine_efficiency_pct", "Engine Efficiency", "%", [](const RunSummary& s) { return s.engine_efficiency * 100.0; }},
    {"motor_discharge_efficiency_pct", "Motor Discharge Efficiency", "%",
     [](const RunSummary& s) { return s.motor_discharge_efficiency * 100.0; }},
    {"motor_charge_efficiency_pct", "Motor Charge Efficiency", "%",
     [](const RunSummary& s) { return s.motor_charge_efficiency * 100.0; }},
    {"ec_ess_wh_per_km", "ESS Energy Consumption [Eq 13]", "Wh/km", [](const RunSummary& s) { return s.ec_ess_wh_per_km; }},
    {"ec_fuel_wh_per_km", "Fuel Energy Consumption [Eq 14]", "Wh/km",
     [](const RunSummary& s) { return s.ec_fuel_wh_per_km; }},
    {"ec_fuel_corrected_wh_per_km", "SOC-corrected Fuel Energy Consumption [Eq 15]", "Wh/km",
     [](const RunSummary& s) { return s.ec_fuel_corrected_wh_per_km; }},
    {"vehicle_fuel_economy_mpgge", "Vehicle Fuel Economy [Eq 16]", "mpgge",
     [](const RunSummary& s) { return s.vehicle_fuel_economy_mpgge; }},
    {"vehicle_efficiency_pct", "Vehicle Efficiency", "%", [](const RunSummary& s) { return s.vehicle_efficiency * 100.0; }},
    {"shifts", "Shifts", "", [](const RunSummary& s) { return static_cast<double>(s.shifts); }},
    {"shifts_per_km", "Shifts per km", "1/km", [](const RunSummary& s) { return s.shifts_per_km; }},
    {"engine_starts", "Engine starts", "", [](const RunSummary& s) { return static_cast<double>(s.engine_starts); }},
    {"engine_starts_per_km", "Engine starts per km", "1/km", [](const RunSummary& s) { return s.engine_starts_per_km; }},
    {"short_engine_on_events", "Short engine-on events (< 5 s by default)", "",
     [](const RunSummary& s) { return static_cast<double>(s.short_engine_on_events); }},
    {"forced_shifts", "Forced (protection) shifts", "",
     [](const RunSummary& s) { return static_cast<double>(s.forced_shifts); }},
    {"hunting_events", "Hunting events (A-B-A within 3 s by default)", "",
     [](const RunSummary& s) { return static_cast<double>(s.hunting_events); }},
    {"hunting_per_100km", "Hunting events per 100 km", "1/100 km", [](const RunSummary& s) { return s.hunting_per_100km; }},
    {"shortest_time_in_gear_s", "Shortest time in gear", "s", [](const RunSummary& s) { return s.shortest_time_in_gear_s; }},
    {"median_time_in_gear_s", "Median time in gear", "s", [](const RunSummary& s) { return s.median_time_in_gear_s; }},
    {"energy_balance_error_pct", "Energy balance error", "%",
     [](const RunSummary& s) { return s.energy_balance_error_pct; }},
    {"fuel_energy_kwh", "Fuel energy", "kWh", [](const RunSummary& s) { return s.fuel_energy_j / kJPerKwh; }},
    {"engine_work_kwh", "Engine work", "kWh", [](const RunSummary& s) { return s.engine_work_j / kJPerKwh; }},
    {"battery_net_energy_kwh", "Battery net chemical energy out", "kWh",
     [](const RunSummary& s) { return s.battery_net_chemical_j / kJPerKwh; }},
    {"positive_wheel_work_kwh", "Positive wheel work", "kWh",
     [](const RunSummary& s) { return s.positive_wheel_work_j / kJPerKwh; }},
    {"regen_energy_kwh", "Regenerated energy", "kWh", [](const RunSummary& s) { return s.regen_energy_j / kJPerKwh; }},
    {"friction_brake_energy_kwh", "Friction brake energy", "kWh",
     [](const RunSummary& s) { return s.friction_brake_energy_j / kJPerKwh; }},
    {"aux_energy_kwh", "Accessory energy", "kWh", [](const RunSummary& s) { return s.aux_energy_j / kJPerKwh; }},
    {"trace_miss_steps", "Trace-miss steps", "", [](const RunSummary& s) { return static_cast<double>(s.trace_miss_steps); }},
    {"trace_miss_time_s", "Trace-miss time", "s", [](const RunSummary& s) { return s.trace_miss_time_s; }},
    {"max_speed_error_kph", "Largest speed shortfall", "km/h",
     [](const RunSummary& s) { return units::MpsToKph(s.max_speed_error_mps); }},
    {"distance_short_m", "Distance short of the trace", "m", [](const RunSummary& s) { return s.distance_short_m; }},
    {"limit_violation_steps", "Steps outside a battery limit", "",
     [](const RunSummary& s) { return static_cast<double>(s.limit_violation_steps); }},
    {"trace_out_of_tolerance_s", "Time outside the trace tolerance", "s",
     [](const RunSummary& s) { return s.trace_out_of_tolerance_s; }},
    {"longest_trace_excursion_s", "Longest excursion from the trace tolerance", "s",
     [](const RunSummary& s) { return s.longest_trace_excursion_s; }},
    {"j2951_er_pct", "J2951 Energy Rating (ER)", "%", [](const RunSummary& s) { return s.j2951_er_pct; }},
    {"j2951_dr_pct", "J2951 Distance Rating (DR)", "%", [](const RunSummary& s) { return s.j2951_dr_pct; }},
    {"j2951_eer_pct", "J2951 Energy Economy Rating (EER)", "%", [](const RunSummary& s) { return s.j2951_eer_pct; }},
    {"j2951_ascr_pct", "J2951 Absolute Speed Change Rating (ASCR)", "%",
     [](const RunSummary& s) { return s.j2951_ascr_pct; }},
    {"j2951_iwr_pct", "J2951 Inertial Work Rating (IWR)", "%", [](const RunSummary& s) { return s.j2951_iwr_pct; }},
    {"j2951_rmsse_kph", "J2951 RMS speed error (RMSSE)", "km/h",
     [](const RunSummary& s) { return units::MpsToKph(s.j2951_rmsse_mps); }},
}};

}  // namespace

std::span<const MetricField> MetricFields() { return kFields; }

const MetricField* FindMetricField(std::string_view name) {
  for (const MetricField& f : kFields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

}  // namespace hevcal
