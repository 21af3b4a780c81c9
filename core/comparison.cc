#include "core/comparison.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <tuple>

#include "core/parallel.h"

namespace hevcal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kNothingG = 0.01;  // fuel below this is "nothing" for the gap

// A constant-s ECMS with no dwell and no hysteresis: the extreme runs of the header.
TorqueSplitParams ExtremeSplit(const TorqueSplitParams& base, double s) {
  TorqueSplitParams p = base;
  AdaptiveEcmsParams a;
  a.equivalence_factor = s;
  a.kp_per_pct = 0.0;
  a.k3_per_pct3 = 0.0;
  a.ki_per_pct_s = 0.0;
  a.s_min = 0.0;
  a.s_max = kMaxChargeEquivalenceFactor;
  a.start_threshold_gps = 0.0;
  a.stop_threshold_gps = 0.0;
  a.min_engine_on_s = 0.0;
  p.strategy = a;
  p.min_engine_state_s = 0.0;
  return p;
}

// Gear 1 everywhere, never an upshift: with the simulator's protection shifts the engine
// runs in the lowest gear that does not over-speed, at its highest allowed speed and power.
ShiftSchedule LowestGearSchedule(int gears, double soc) {
  ShiftSchedule s;
  s.gears = gears;
  s.app = {0.0, 1.0};
  s.speed_mps = {0.0, 100.0};
  s.soc = {soc};
  s.gear_map = {{{1, 1}, {1, 1}}};
  const std::vector<std::vector<double>> never(static_cast<size_t>(gears - 1), std::vector<double>(2, kNaN));
  s.upshift_mps = {never};
  s.downshift_mps = {never};
  return s;
}

// The DP key of a row: cycle, initial SOC, final SOC (exact doubles).
using DpKey = std::tuple<size_t, double, double>;

double Pct(double fraction) { return fraction * 100.0; }

constexpr ComparisonColumn kColumns[] = {
    {"fuel_g", "Fuel (g)", [](const ComparisonRow& r) { return r.summary.fuel_g; }},
    {"soc_corrected_fuel_g", "SOC-corrected fuel (g)", [](const ComparisonRow& r) { return r.soc_corrected_fuel_g; }},
    {"final_soc_pct", "Final SOC (%)", [](const ComparisonRow& r) { return Pct(r.summary.final_soc); }},
    {"cs_target_soc_pct", "Charge-sustaining target (%)", [](const ComparisonRow& r) { return Pct(r.cs_target_soc); }},
    {"reachable_soc_lo_pct", "Lowest reachable end SOC (%)", [](const ComparisonRow& r) { return Pct(r.reachable_soc_lo); }},
    {"reachable_soc_hi_pct", "Highest reachable end SOC (%)", [](const ComparisonRow& r) { return Pct(r.reachable_soc_hi); }},
    {"charge_sustaining", "Charge sustaining", [](const ComparisonRow& r) { return r.charge_sustaining ? 1.0 : 0.0; }},
    {"dp_same_end_soc_fuel_g", "DP at the same end SOC (g)", [](const ComparisonRow& r) { return r.dp_fuel_g; }},
    {"dp_final_soc_pct", "DP final SOC (%)", [](const ComparisonRow& r) { return Pct(r.dp_final_soc); }},
    {"gap_same_end_soc_pct", "Gap at the same end SOC (%)", [](const ComparisonRow& r) { return r.gap_pct; }},
    {"gap_same_end_soc_g", "Gap at the same end SOC (g)", [](const ComparisonRow& r) { return r.gap_g; }},
    {"vehicle_fuel_economy_mpgge", "Vehicle fuel economy (mpgge)",
     [](const ComparisonRow& r) { return r.summary.vehicle_fuel_economy_mpgge; }},
    {"distance_km", "Distance (km)", [](const ComparisonRow& r) { return r.summary.distance_m / 1000.0; }},
    {"shifts_per_km", "Shifts per km", [](const ComparisonRow& r) { return r.summary.shifts_per_km; }},
    {"engine_starts", "Engine starts", [](const ComparisonRow& r) { return static_cast<double>(r.summary.engine_starts); }},
    {"trace_miss_time_s", "Trace-miss time (s)", [](const ComparisonRow& r) { return r.summary.trace_miss_time_s; }},
    {"energy_balance_error_pct", "Energy balance error (%)",
     [](const ComparisonRow& r) { return r.summary.energy_balance_error_pct; }},
};

}  // namespace

std::span<const ComparisonColumn> ComparisonColumns() { return kColumns; }

bool TouchesNarrowedWindow(const DpResult& r, const BatteryModel& battery, double soc_step) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const TimeSeriesRow& row : r.run.timeseries) {
    lo = std::min(lo, row.soc);
    hi = std::max(hi, row.soc);
  }
  // Not only at the edge: near it the DP cannot charge (or discharge) as it would, so an
  // optimum the window bounds keeps away from it (compact vehicle, eec2: 0.4 % below a
  // 39 % edge, where the battery's window lets it reach 43.8 %).
  const double edge = std::max(2.0 * soc_step, kNarrowedWindowEdge);
  const bool low = r.soc_lo > battery.soc_min() + soc_step && lo <= r.soc_lo + edge;
  const bool high = r.soc_hi < battery.soc_max() - soc_step && hi >= r.soc_hi - edge;
  return low || high;
}

Result<DpResult> SolveDpAtEndSoc(const Powertrain& powertrain, const ReadyCycle& cycle, const DpParams& base,
                                 double initial_soc, double final_soc, double soc_target, double window_margin) {
  DpParams p = base;
  p.initial_soc = initial_soc;
  p.final_soc_min = final_soc;
  p.segments = cycle.segments;
  p.soc_window = std::max(std::abs(final_soc - initial_soc), std::abs(soc_target - initial_soc)) + window_margin;
  auto r = SolveDp(powertrain, cycle.cycle, p);
  const bool failed = !r.ok() && r.status().code() == StatusCode::kFailedPrecondition;
  if (p.soc_window > 0 &&
      (failed || (r.ok() && TouchesNarrowedWindow(*r, powertrain.vehicle().battery(), p.soc_step)))) {
    // A small pack can need a wider swing than the margin allows: the battery's window.
    // (An optimum that runs along the margin's edge is the window's, not the model's.)
    p.soc_window = 0.0;
    auto wide = SolveDp(powertrain, cycle.cycle, p);
    if (failed || wide.ok()) return wide;
  }
  return r;
}

Result<CalibrationGapDecomposition> DecomposeCalibrationGap(const Powertrain& powertrain,
                                                            const Calibration& calibration, const ReadyCycle& cycle,
                                                            const DpParams& dp) {
  CalibrationGapDecomposition out;
  HEVCAL_ASSIGN_OR_RETURN(const Simulator sim, Simulator::Create(powertrain.vehicle_ptr(), calibration));
  SimulationOptions so;
  so.initial_soc = dp.initial_soc;
  so.segments = cycle.segments;
  so.record_timeseries = true;
  so.cancel = dp.cancel;
  HEVCAL_ASSIGN_OR_RETURN(out.run, sim.Run(cycle.cycle, so));
  const BatteryModel& bat = powertrain.vehicle().battery();
  DpParams p = dp;
  p.final_soc_min = std::clamp(out.run.summary.final_soc, bat.soc_min(), bat.soc_max());
  p.segments = cycle.segments;
  p.fixed_gears.clear();
  if (dp.progress) p.progress = [&dp](double f) { dp.progress(0.5 * f); };
  HEVCAL_ASSIGN_OR_RETURN(out.dp, SolveDp(powertrain, cycle.cycle, p));
  const double run_g = out.run.summary.fuel_g;
  const double dp_g = out.dp.run.summary.fuel_g;
  out.gap.gap_pct = GapToOptimumPct(run_g, dp_g);
  p.fixed_gears = EngineOnGears(out.run);
  if (dp.progress) p.progress = [&dp](double f) { dp.progress(0.5 + 0.5 * f); };
  auto held = SolveDp(powertrain, cycle.cycle, p);
  if (!held.ok()) {
    if (held.status().code() != StatusCode::kFailedPrecondition) return held.status();
    out.reason = "the DP held to the calibration's gears found no solution (" + held.status().message() + ")";
    return out;
  }
  out.held = std::move(held).value();
  const double held_g = out.held.run.summary.fuel_g;
  if (held_g > run_g + kGapDecompositionTolerance * dp_g) {
    out.reason = "the DP held to the calibration's gears burns " + FormatNumber(held_g) + " g, more than the run's " +
                 FormatNumber(run_g) + " g: its grid lost the optimum there";
    return out;
  }
  out.valid = true;
  out.gap = DecomposeGap(run_g, held_g, dp_g);
  return out;
}

Result<std::vector<ReachableEnds>> ReachableEndSocs(const std::shared_ptr<const Vehicle>& vehicle,
                                                    const Calibration& calibration,
                                                    const std::vector<ReadyCycle>& cycles,
                                                    const std::vector<double>& initial_socs, int threads,
                                                    const std::atomic<bool>* cancel) {
  SweepSpec sweep;
  sweep.cycles = cycles;
  sweep.initial_socs = initial_socs;
  sweep.threads = threads;
  sweep.cancel = cancel;
  for (bool lowest : {false, true}) {
    for (double s : {0.0, kMaxChargeEquivalenceFactor}) {
      Calibration c = calibration;
      c.name = std::string(s > 0 ? "most charging" : "most discharging") + (lowest ? ", lowest gear" : "");
      if (lowest) c.schedule = LowestGearSchedule(vehicle->gear_count(), calibration.torque_split.soc_target);
      c.torque_split = ExtremeSplit(c.torque_split, s);
      sweep.calibrations.push_back(std::move(c));
    }
  }
  HEVCAL_ASSIGN_OR_RETURN(SweepTable table, RunSweep(vehicle, sweep));
  const size_t n = cycles.size() * initial_socs.size();
  std::vector<ReachableEnds> out(n);
  for (size_t k = 0; k < n; ++k) {
    double lo = 1.0;
    double hi = 0.0;
    for (size_t c = 0; c < 4; ++c) {
      const double end = table.columns[c * n + k].summary.final_soc;
      lo = std::min(lo, end);
      hi = std::max(hi, end);
    }
    out[k] = {lo, hi};
  }
  return out;
}

Result<ComparisonTable> RunComparison(const std::shared_ptr<const Vehicle>& vehicle, const ComparisonSpec& spec) {
  if (spec.entries.empty()) return Status::FieldError("/entries", "needs at least one calibration");
  if (spec.cycles.empty()) return Status::FieldError("/cycles", "needs at least one cycle");
  if (spec.initial_socs.empty()) return Status::FieldError("/initial_soc_pct", "needs at least one initial SOC");
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/soc_target_pct", spec.soc_target, 0, 1, false, false));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/soc_band_pct", spec.soc_band, 0, 1));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/dp_window_margin_pct", spec.dp_window_margin, 0, 1));
  const BatteryModel& bat = vehicle->battery();
  for (size_t i = 0; i < spec.initial_socs.size(); ++i) {
    HEVCAL_RETURN_IF_ERROR(bat.CheckInWindow(spec.initial_socs[i], "/initial_soc_pct/" + std::to_string(i)));
  }
  {
    DpParams probe = spec.dp;
    probe.initial_soc = spec.initial_socs.front();
    HEVCAL_RETURN_IF_ERROR(ValidateDpParams(probe, *vehicle).Prefixed("/dp"));
  }
  HEVCAL_ASSIGN_OR_RETURN(Powertrain pt, Powertrain::Create(vehicle));
  for (size_t e = 0; e < spec.entries.size(); ++e) {
    const Status s = Simulator::Create(pt, spec.entries[e].calibration).status();
    if (!s.ok()) return s.Prefixed("/entries/" + std::to_string(e) + "/calibration");
  }

  // Every entry in one sweep, then each entry's extreme runs.
  const size_t entries = spec.entries.size();
  const size_t per_entry = spec.cycles.size() * spec.initial_socs.size();
  SweepSpec sweep;
  sweep.cycles = spec.cycles;
  sweep.initial_socs = spec.initial_socs;
  sweep.threads = spec.threads;
  sweep.metrics = spec.metrics;
  sweep.cancel = spec.cancel;
  for (size_t e = 0; e < entries; ++e) {
    Calibration c = spec.entries[e].calibration;
    c.name = "entry " + std::to_string(e);
    sweep.calibrations.push_back(c);
  }
  std::mutex mu;
  int done = 0;
  int total = static_cast<int>(5 * entries * per_entry);
  if (spec.progress) {
    sweep.progress = [&](int d, int) {
      std::lock_guard<std::mutex> lock(mu);
      done = d;
      spec.progress(done, total);
    };
  }
  HEVCAL_ASSIGN_OR_RETURN(SweepTable table, RunSweep(vehicle, sweep));
  std::vector<std::vector<ReachableEnds>> reach(entries);
  for (size_t e = 0; e < entries; ++e) {
    HEVCAL_ASSIGN_OR_RETURN(reach[e], ReachableEndSocs(vehicle, spec.entries[e].calibration, spec.cycles,
                                                       spec.initial_socs, spec.threads, spec.cancel));
    if (spec.progress) {
      std::lock_guard<std::mutex> lock(mu);
      done += static_cast<int>(4 * per_entry);
      spec.progress(done, total);
    }
  }

  ComparisonTable out;
  out.rows.resize(entries * per_entry);
  std::map<DpKey, size_t> dp_index;
  std::vector<DpKey> dp_keys;
  std::vector<size_t> row_dp(out.rows.size());
  for (size_t e = 0; e < entries; ++e) {
    for (size_t k = 0; k < per_entry; ++k) {
      const SweepColumn& col = table.columns[e * per_entry + k];
      const double lo = reach[e][k].lo;
      const double hi = reach[e][k].hi;
      ComparisonRow& row = out.rows[e * per_entry + k];
      row.strategy = spec.entries[e].strategy;
      row.schedule = spec.entries[e].schedule;
      row.cycle = col.cycle;
      row.initial_soc = col.initial_soc;
      row.summary = col.summary;
      row.soc_corrected_fuel_g = SocCorrectedFuelG(col.summary, *vehicle);
      row.reachable_soc_lo = std::min(lo, hi);
      row.reachable_soc_hi = std::max(lo, hi);
      row.cs_target_soc = std::clamp(spec.soc_target, row.reachable_soc_lo, row.reachable_soc_hi);
      row.charge_sustaining = std::abs(col.summary.final_soc - row.cs_target_soc) <= spec.soc_band + 1e-12;
      const DpKey key{k / spec.initial_socs.size(), col.initial_soc, col.summary.final_soc};
      auto [it, inserted] = dp_index.emplace(key, dp_keys.size());
      if (inserted) dp_keys.push_back(key);
      row_dp[e * per_entry + k] = it->second;
    }
  }
  out.dp_solves = static_cast<int>(dp_keys.size());
  out.dp_min_engine_on_s = spec.dp.min_engine_on_s;
  total = static_cast<int>(5 * entries * per_entry + dp_keys.size());
  done = static_cast<int>(5 * entries * per_entry);

  struct DpOutcome {
    double fuel_g = kNaN;
    double final_soc = kNaN;
    std::string error;
  };
  std::vector<DpOutcome> dps(dp_keys.size());
  DpParams base = spec.dp;
  base.threads = 1;
  base.cancel = spec.cancel;
  base.progress = nullptr;
  const Status solved = ParallelFor(
      dp_keys.size(), spec.threads,
      [&](size_t i) -> Status {
        const auto& [cycle, initial, final_soc] = dp_keys[i];
        auto r = SolveDpAtEndSoc(pt, spec.cycles[cycle], base, initial, final_soc, spec.soc_target,
                                 spec.dp_window_margin);
        if (!r.ok()) {
          if (r.status().code() == StatusCode::kCancelled) return r.status();
          dps[i].error = r.status().message();
        } else {
          dps[i].fuel_g = r->run.summary.fuel_g;
          dps[i].final_soc = r->run.summary.final_soc;
        }
        if (spec.progress) {
          std::lock_guard<std::mutex> lock(mu);
          spec.progress(++done, total);
        }
        return Status::Ok();
      },
      spec.cancel);
  HEVCAL_RETURN_IF_ERROR(solved);
  for (size_t i = 0; i < out.rows.size(); ++i) {
    ComparisonRow& row = out.rows[i];
    const DpOutcome& d = dps[row_dp[i]];
    row.dp_fuel_g = d.fuel_g;
    row.dp_final_soc = d.final_soc;
    row.dp_error = d.error;
    row.gap_g = row.summary.fuel_g - d.fuel_g;
    if (!d.error.empty()) {
      row.gap_pct = kNaN;
    } else if (row.summary.fuel_g < kNothingG && d.fuel_g < kNothingG) {
      row.gap_pct = 0.0;
    } else {
      row.gap_pct = GapToOptimumPct(row.summary.fuel_g, d.fuel_g);
    }
  }
  return out;
}

}  // namespace hevcal
