#include "server/optimize/strategy_calibration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "core/dp_schedule.h"
#include "core/limits.h"
#include "core/parallel.h"
#include "core/table.h"
#include "server/optimize/search_parameters.h"

namespace hevcal::optimize {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMinReferenceFuelG = 1.0;  // gap denominators below this are noise
constexpr double kShiftExcessPerRatio = 100.0;  // shift excess in % of the paper's shifts per km
// Step 7b: the whole seconds tried around the point's minimum time in gear, relative to it
// rounded up (with the standstill rule as found; switched, the clock as found first).
constexpr double kShiftClockOffsetsS[] = {1.0, 2.0, -1.0};
// Step 7's share of max_evaluations (at most a tenth of what the scans leave), and its
// coordinate moves in the unit cube of a parameter's bounds: one step each way, then
// either bound.
constexpr int kPolishEvaluations = 60;
constexpr double kCoordinateStep = 0.1;

const char* const kScheduleNames[] = {"eq12-2d", "eq12-3d", "dp-2d", "dp-3d"};

StrategyParams DefaultStrategy(const std::string& strategy) {
  if (strategy == "ecms") return EcmsParams{};
  if (strategy == "cost_function") return CostFunctionParams{};
  return AdaptiveEcmsParams{};
}

// The schedule and shift-logic coordinates of a candidate (step 3 of the header).
std::vector<StrategyParameter> ScheduleParameters(const std::string& schedule) {
  std::vector<StrategyParameter> p = {{"hysteresis_kph", {2.0, 30.0, false}},
                                      {"min_time_in_gear_s", {1.0, 6.0, false}}};
  if (schedule.rfind("eq12", 0) == 0) p.push_back({"weight_efficiency_share", {0.0, 1.0, false}});
  if (schedule == "eq12-3d") {
    p.push_back({"current_saturation_a", {0.0, 150.0, false}});
    p.push_back({"soc_sigma_pct", {0.5, 10.0, true}});
  }
  return p;
}

// One tuning run's figures at a point.
struct RunFigures {
  double fuel_g = 0.0;
  double final_soc = 0.0;
  double gap_pct = 0.0;       // against F̂
  double miss_s = 0.0;
  int shifts = 0;
  double distance_m = 0.0;
};

struct Outcome {
  PointValue value;
  // 0: within the search's band and the shift limit; 1: within the report's band (±band)
  // and the shift limit; 2: within the report's band and the trace, above the shift limit;
  // 3: none of those.
  int level = 3;
  bool feasible = false;     // level ≤ 1: the real constraints hold
  std::vector<double> values;   // one per candidate parameter
};

// One candidate schedule with its search coordinates and start.
struct Candidate {
  std::string schedule;
  std::vector<StrategyParameter> params;
  CalibrationPoint start;
  std::vector<double> start_values;
  double start_s0 = 0.0;
  Outcome start_outcome;  // the scan's best (level 3 and no values without a scan)
};

// What every evaluation reads. Immutable once built.
struct Context {
  const CalibrateSpec* spec = nullptr;
  std::vector<RunTarget> targets;        // cycle-major
  std::vector<GearVote> votes;           // the references' trajectories
  std::vector<double> reference_miss_s;  // the paper controller's, per run
  double reference_shifts_per_km = 0.0;
};

// F̂ of the header at final SOC x.
double ReferenceFuel(const RunTarget& t, double x) {
  if (!(t.dp_hi_soc > t.dp_lo_soc)) return t.dp_lo_fuel_g;
  return t.dp_lo_fuel_g + (x - t.dp_lo_soc) * (t.dp_hi_fuel_g - t.dp_lo_fuel_g) / (t.dp_hi_soc - t.dp_lo_soc);
}

// Evaluates points of one candidate. Thread-compatible; one per search.
class PointRunner {
 public:
  PointRunner(const Context& ctx, const Candidate& candidate, int sweep_threads)
      : ctx_(ctx), candidate_(candidate) {
    const CalibrateSpec& spec = *ctx.spec;
    sweep_.cycles = spec.cycles;
    sweep_.initial_socs = spec.initial_socs;
    sweep_.threads = sweep_threads;
    sweep_.metrics = spec.metrics;
    sweep_.cancel = spec.cancel;
  }

  // The calibration of a point (schedule built).
  Result<CalibrationPoint> PointAt(const std::vector<double>& values) const {
    CalibrationPoint pt = candidate_.start;
    for (size_t i = 0; i < candidate_.params.size(); ++i) {
      HEVCAL_RETURN_IF_ERROR(SetSearchParameter(&pt, candidate_.params[i].name, values[i]));
    }
    HEVCAL_ASSIGN_OR_RETURN(pt.calibration.schedule,
                            CandidateSchedule(*ctx_.spec->vehicle, candidate_.schedule, pt.generation, ctx_.votes,
                                              ctx_.spec->cancel));
    return pt;
  }

  Result<Outcome> Evaluate(const std::vector<double>& values) {
    const CalibrateSpec& spec = *ctx_.spec;
    HEVCAL_ASSIGN_OR_RETURN(CalibrationPoint pt, PointAt(values));
    pt.calibration.name = candidate_.schedule;
    sweep_.calibrations.assign(1, pt.calibration);
    HEVCAL_ASSIGN_OR_RETURN(SweepTable table, RunSweep(spec.vehicle, sweep_));
    Outcome o;
    o.values = values;
    double gap_sum = 0.0;
    double miss_excess_s = 0.0;
    double soc_excess_pct = -kInf;
    double soc_excess_real_pct = -kInf;
    double shifts = 0.0;
    double distance_m = 0.0;
    for (size_t k = 0; k < table.columns.size(); ++k) {
      const RunSummary& s = table.columns[k].summary;
      const RunTarget& t = ctx_.targets[k];
      const double reference = std::max(kMinReferenceFuelG, ReferenceFuel(t, s.final_soc));
      gap_sum += (s.fuel_g / reference - 1.0) * 100.0;
      miss_excess_s += std::max(0.0, s.trace_miss_time_s - ctx_.reference_miss_s[k]);
      const double miss = std::abs(s.final_soc - t.target_soc);
      soc_excess_pct = std::max(soc_excess_pct, (miss - spec.soc_band * spec.search_band_share) * 100.0);
      soc_excess_real_pct = std::max(soc_excess_real_pct, (miss - spec.soc_band) * 100.0);
      shifts += s.shifts;
      distance_m += s.distance_m;
    }
    const double spk = distance_m > 0 ? shifts / (distance_m / 1000.0) : 0.0;
    const double shift_excess = ctx_.reference_shifts_per_km > 0
                                    ? (spk / ctx_.reference_shifts_per_km - 1.0) * kShiftExcessPerRatio
                                    : 0.0;
    // A second of trace miss beyond the paper's counts like 1 % SOC beyond the band. The
    // shifts are priced in the objective (1 % more than the paper's like 1 % of gap), not
    // constrained: a search whose constraint was the largest of the three spent itself on
    // the shifts of a DP-derived schedule (28 % above the paper's) and let the charge go.
    // (At 0.1 % of gap the search kept 6.6 % more shifts than the paper's on an 8 A·h
    // variant of the demo; the demo's and the compact's calibrations are the same at both.)
    o.value.constraint = std::max(soc_excess_pct, miss_excess_s);
    o.value.objective = gap_sum / static_cast<double>(table.columns.size()) +
                        spec.miss_penalty_pct_per_s * miss_excess_s + std::max(0.0, shift_excess);
    const bool real_band = soc_excess_real_pct <= 1e-9 && miss_excess_s <= 1e-9;
    if (o.value.constraint <= 1e-9 && shift_excess <= 1e-9) {
      o.level = 0;
    } else if (real_band) {
      o.level = shift_excess <= 1e-9 ? 1 : 2;
    } else {
      o.level = 3;
    }
    o.feasible = o.level <= 1;
    if (spec.algorithm != "cobyla") o.value.objective += spec.penalty_per_pct * std::max(0.0, o.value.constraint);
    return o;
  }

 private:
  const Context& ctx_;
  const Candidate& candidate_;
  SweepSpec sweep_;
};

// A lower level first; within levels 0 to 2 the lower objective, within level 3 the
// smaller violation.
bool Better(const Outcome& a, const Outcome& b) {
  if (a.level != b.level) return a.level < b.level;
  if (a.level == 3 && a.value.constraint != b.value.constraint) return a.value.constraint < b.value.constraint;
  return a.value.objective < b.value.objective;
}

// Step 7 takes a point that lowers the objective at no worse a level (from level 3, a
// Better one): it polishes the objective of the level the searches reached.
bool PolishTakes(const Outcome& a, const Outcome& b) {
  if (b.level == 3) return Better(a, b);
  return a.level <= b.level && a.value.objective < b.value.objective;
}

// A uniform number in [0, 1) from a 64-bit Mersenne twister, the same on every platform
// (std::uniform_real_distribution is not).
double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

int Threads(const CalibrateSpec& spec) {
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  return spec.threads > 0 ? spec.threads : static_cast<int>(hw);
}

// Steps 1 and 2: targets, references and the votes.
Status BuildReferences(const CalibrateSpec& spec, const Powertrain& pt, const Calibration& eq12_2d, Context* ctx,
                       int* dp_solves) {
  HEVCAL_ASSIGN_OR_RETURN(std::vector<ReachableEnds> reach,
                          ReachableEndSocs(spec.vehicle, eq12_2d, spec.cycles, spec.initial_socs, Threads(spec),
                                           spec.cancel));
  const BatteryModel& bat = spec.vehicle->battery();
  const size_t nsoc = spec.initial_socs.size();
  for (size_t k = 0; k < reach.size(); ++k) {
    RunTarget t;
    t.cycle = spec.cycles[k / nsoc].name;
    t.initial_soc = spec.initial_socs[k % nsoc];
    t.reachable_soc_lo = reach[k].lo;
    t.reachable_soc_hi = reach[k].hi;
    t.target_soc = std::clamp(spec.soc_target, reach[k].lo, reach[k].hi);
    t.dp_lo_soc = std::max(bat.soc_min(), t.target_soc - spec.soc_band);
    t.dp_hi_soc = std::min(bat.soc_max(), t.target_soc + spec.soc_band);
    ctx->targets.push_back(t);
  }
  // Two DPs per run, each on one thread.
  const size_t n = ctx->targets.size();
  std::vector<std::vector<GearVote>> votes(n);
  DpParams base = spec.reference_dp;
  base.threads = 1;
  base.cancel = spec.cancel;
  base.progress = nullptr;
  HEVCAL_RETURN_IF_ERROR(ParallelFor(
      2 * n, Threads(spec),
      [&](size_t task) -> Status {
        RunTarget& t = ctx->targets[task / 2];
        const bool hi = task % 2 == 1;
        const ReadyCycle& cycle = spec.cycles[task / 2 / nsoc];
        auto r = SolveDpAtEndSoc(pt, cycle, base, t.initial_soc, hi ? t.dp_hi_soc : t.dp_lo_soc, t.target_soc,
                                 kDefaultDpWindowMargin);
        if (!r.ok()) {
          return r.status().WithContext("reference DP on " + cycle.name + " from " +
                                        FormatNumber(t.initial_soc * 100.0) + " %");
        }
        if (hi) {
          t.dp_hi_fuel_g = r->run.summary.fuel_g;
        } else {
          t.dp_lo_fuel_g = r->run.summary.fuel_g;
          votes[task / 2] = std::move(r->votes);
        }
        return Status::Ok();
      },
      spec.cancel));
  *dp_solves += static_cast<int>(2 * n);
  for (auto& v : votes) ctx->votes.insert(ctx->votes.end(), v.begin(), v.end());
  return Status::Ok();
}

}  // namespace

bool IsCandidateSchedule(const std::string& name) {
  for (const char* s : kScheduleNames) {
    if (name == s) return true;
  }
  return false;
}

Result<ShiftSchedule> CandidateSchedule(const Vehicle& vehicle, const std::string& name,
                                        const GenerationParams& generation, std::span<const GearVote> votes,
                                        const std::atomic<bool>* cancel) {
  GenerationControl control;
  control.cancel = cancel;
  if (name == "eq12-2d" || name == "eq12-3d") return GenerateSchedule(vehicle, generation, name == "eq12-3d", control);
  if (name != "dp-2d" && name != "dp-3d") return Status::FieldError("/schedule", "unknown schedule \"" + name + "\"");
  HEVCAL_ASSIGN_OR_RETURN(ShiftSchedule fill, GenerateSchedule(vehicle, generation, false, control));
  DpScheduleParams p;
  p.app = generation.app;
  p.speed_mps = generation.speed_mps;
  p.soc_target = generation.soc_target;
  p.hysteresis_mps = generation.hysteresis_mps;
  p.fill_map = std::move(fill.gear_map.front());
  if (name == "dp-3d") p.soc_layers = generation.soc_layers;
  return DpDerivedSchedule(vehicle, votes, p);
}

Result<std::vector<GearVote>> TargetDpVotes(const std::shared_ptr<const Vehicle>& vehicle,
                                            const std::vector<ReadyCycle>& cycles, double soc_target,
                                            const DpParams& dp, int threads, const std::atomic<bool>* cancel) {
  HEVCAL_ASSIGN_OR_RETURN(Powertrain pt, Powertrain::Create(vehicle));
  std::vector<std::vector<GearVote>> votes(cycles.size());
  DpParams base = dp;
  base.threads = 1;
  base.cancel = cancel;
  base.progress = nullptr;
  HEVCAL_RETURN_IF_ERROR(ParallelFor(
      cycles.size(), threads,
      [&](size_t i) -> Status {
        auto r = SolveDpAtEndSoc(pt, cycles[i], base, soc_target, soc_target, soc_target, kDefaultDpWindowMargin);
        if (!r.ok()) return r.status().WithContext("DP on " + cycles[i].name);
        votes[i] = std::move(r->votes);
        return Status::Ok();
      },
      cancel));
  std::vector<GearVote> all;
  for (auto& v : votes) all.insert(all.end(), v.begin(), v.end());
  return all;
}

DpParams CoarseDpParams() {
  DpParams p;
  p.soc_step = 0.002;
  p.motor_torque_levels = 21;
  return p;
}

bool SchedulesNeedVotes(const std::vector<std::string>& schedules) {
  for (const std::string& s : schedules) {
    if (s.rfind("dp-", 0) == 0) return true;
  }
  return false;
}

Status CheckStrategiesAndSchedules(const std::vector<std::string>& strategies,
                                   const std::vector<std::string>& schedules) {
  std::vector<FieldIssue> issues;
  std::set<std::string> seen;
  for (size_t i = 0; i < strategies.size(); ++i) {
    const std::string name = StrategyFromName(strategies[i]);
    if (name.empty()) {
      issues.push_back({"/strategies/" + std::to_string(i),
                        "must be aecms, ecms or cost (or adaptive_ecms, cost_function), got \"" + strategies[i] + "\""});
    } else if (!seen.insert(name).second) {
      issues.push_back({"/strategies/" + std::to_string(i), "names strategy " + name + " twice"});
    }
  }
  seen.clear();
  for (size_t i = 0; i < schedules.size(); ++i) {
    if (!IsCandidateSchedule(schedules[i])) {
      issues.push_back({"/schedules/" + std::to_string(i),
                        "must be eq12-2d, eq12-3d, dp-2d or dp-3d, got \"" + schedules[i] + "\""});
    } else if (!seen.insert(schedules[i]).second) {
      issues.push_back({"/schedules/" + std::to_string(i), "names schedule " + schedules[i] + " twice"});
    }
  }
  return issues.empty() ? Status::Ok() : Status::FieldErrors(std::move(issues));
}

Result<std::vector<ComparisonEntry>> StrategyScheduleEntries(const Vehicle& vehicle,
                                                             const std::vector<std::string>& strategies,
                                                             const std::vector<std::string>& schedules,
                                                             double soc_target, std::span<const GearVote> votes,
                                                             const std::atomic<bool>* cancel) {
  HEVCAL_RETURN_IF_ERROR(CheckStrategiesAndSchedules(strategies, schedules));
  GenerationParams generation;
  MoveSocTarget(&generation, soc_target);
  std::vector<ComparisonEntry> entries;
  if (strategies.empty()) return entries;
  for (const std::string& schedule : schedules) {
    HEVCAL_ASSIGN_OR_RETURN(const ShiftSchedule s, CandidateSchedule(vehicle, schedule, generation, votes, cancel));
    for (const std::string& name : strategies) {
      const std::string strategy = StrategyFromName(name);
      ComparisonEntry e;
      e.strategy = strategy;
      e.schedule = schedule;
      e.calibration.name = strategy + "/" + schedule;
      e.calibration.schedule = s;
      e.calibration.torque_split.soc_target = soc_target;
      e.calibration.torque_split.strategy = DefaultStrategy(strategy);
      entries.push_back(std::move(e));
    }
  }
  return entries;
}

std::string StrategyFromName(const std::string& name) {
  if (name == "aecms" || name == "adaptive_ecms") return "adaptive_ecms";
  if (name == "ecms") return "ecms";
  if (name == "cost" || name == "cost_function") return "cost_function";
  return "";
}

std::vector<StrategyParameter> StrategySearchBounds(const std::string& strategy) {
  if (strategy == "adaptive_ecms") {
    return {{"equivalence_factor", {0.5, 8.0, false}}, {"kp_per_pct", {0.05, 5.0, true}},
            {"k3_per_pct3", {1e-4, 0.2, true}},        {"ki_per_pct_s", {1e-5, 0.01, true}},
            {"start_threshold_gps", {0.0, 0.5, false}}, {"stop_threshold_gps", {0.0, 0.5, false}},
            {"kinetic_energy_share", {0.0, 1.0, false}}, {"integral_band_pct", {0.2, 5.0, true}},
            {"kp_outside_band_per_pct", {0.0, 6.0, false}}, {"feedback_band_pct", {0.0, 1.0, false}}};
  }
  if (strategy == "ecms") return {{"equivalence_factor", {0.5, 8.0, false}}};
  if (strategy == "cost_function") {
    return {{"w2_ic_loss", {0.05, 20.0, true}},  {"w3_charge_sustaining", {0.05, 50.0, true}},
            {"w4_transient", {0.001, 2.0, true}}, {"cs_k_norm", {2.0, 200.0, true}},
            {"engine_off_cost", {-2.0, 1.0, false}}};
  }
  return {};
}

Status ValidateCalibrateSpec(const CalibrateSpec& spec) {
  if (!spec.vehicle) return Status::InvalidArgument("calibrate needs a vehicle");
  if (StrategySearchBounds(spec.strategy).empty()) {
    return Status::FieldError("/strategy", "must be adaptive_ecms, ecms or cost_function, got \"" + spec.strategy + "\"");
  }
  if (spec.cycles.empty()) return Status::FieldError("/cycles", "needs at least one cycle");
  if (spec.initial_socs.empty()) return Status::FieldError("/initial_soc_pct", "needs at least one initial SOC");
  const BatteryModel& bat = spec.vehicle->battery();
  for (size_t i = 0; i < spec.initial_socs.size(); ++i) {
    HEVCAL_RETURN_IF_ERROR(bat.CheckInWindow(spec.initial_socs[i], "/initial_soc_pct/" + std::to_string(i)));
  }
  HEVCAL_RETURN_IF_ERROR(bat.CheckInWindow(spec.soc_target, "/soc_target_pct"));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/soc_band_pct", spec.soc_band, 0, 0.1, false, true));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/search_band_share", spec.search_band_share, 0, 1, false, true));
  if (spec.schedules.empty()) return Status::FieldError("/schedules", "needs at least one schedule");
  std::set<std::string> seen;
  for (size_t i = 0; i < spec.schedules.size(); ++i) {
    if (!IsCandidateSchedule(spec.schedules[i])) {
      return Status::FieldError("/schedules/" + std::to_string(i),
                                "must be eq12-2d, eq12-3d, dp-2d or dp-3d, got \"" + spec.schedules[i] + "\"");
    }
    if (!seen.insert(spec.schedules[i]).second) return Status::FieldError("/schedules/" + std::to_string(i), "given twice");
  }
  HEVCAL_RETURN_IF_ERROR(ValidateGenerationParams(spec.generation).Prefixed("/generation"));
  TorqueSplitParams ts = spec.torque_split;
  ts.strategy = DefaultStrategy(spec.strategy);
  HEVCAL_RETURN_IF_ERROR(ValidateTorqueSplitParams(ts).Prefixed("/torque_split"));
  for (const auto& [dp, pointer] : {std::pair{&spec.dp, "/dp"}, std::pair{&spec.reference_dp, "/reference_dp"}}) {
    DpParams probe = *dp;
    probe.initial_soc = spec.initial_socs.front();
    HEVCAL_RETURN_IF_ERROR(ValidateDpParams(probe, *spec.vehicle).Prefixed(pointer));
  }
  for (size_t i = 0; i < spec.s_scan_values.size(); ++i) {
    HEVCAL_RETURN_IF_ERROR(CheckScalar("/s_scan_values/" + std::to_string(i), spec.s_scan_values[i], 0.5, 8.0));
  }
  if (!IsKnownAlgorithm(spec.algorithm)) {
    return Status::FieldError("/algorithm", std::string("must be one of ") + kAlgorithmNames);
  }
  const int scans = spec.strategy == "cost_function" ? 1 : std::max<int>(1, static_cast<int>(spec.s_scan_values.size()));
  const int minimum = static_cast<int>(spec.schedules.size()) * (scans + 1);
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/min_engine_off_s", spec.min_engine_off_s, 0, 3600));
  {
    TorqueSplitParams refined;  // the torque split's rule, at the spec's own field
    refined.motor_torque_refinements = spec.motor_torque_refinements;
    HEVCAL_RETURN_IF_ERROR(ValidateTorqueSplitParams(refined));
  }
  if (spec.samples_per_candidate < 0) return Status::FieldError("/samples_per_candidate", "must be ≥ 0");
  if (spec.seed < 0) return Status::FieldError("/seed", "must be ≥ 0");
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/sample_s0_share", spec.sample_s0_share, 0, 1, true, false));
  if (spec.continued_searches < 1) return Status::FieldError("/continued_searches", "must be ≥ 1");
  if (spec.max_evaluations < minimum || spec.max_evaluations > ActiveLimits().optimizer_evaluations) {
    return ParameterOverLimit("/max_evaluations", "optimizer_evaluations", minimum);
  }
  if (spec.restarts < 1 || spec.restarts > 16) return Status::FieldError("/restarts", "must be from 1 to 16");
  if (static_cast<std::int64_t>(spec.restarts) * spec.max_evaluations > ActiveLimits().optimizer_evaluations) {
    return Status::FieldError("/restarts", "times max_evaluations is over the limit optimizer_evaluations (" +
                                               std::to_string(ActiveLimits().optimizer_evaluations) + ")");
  }
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/miss_penalty_pct_per_s", spec.miss_penalty_pct_per_s, 0, 1e6));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/penalty_per_pct", spec.penalty_per_pct, 0, 1e9));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/initial_step", spec.initial_step, 0, 1, false, true));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/xtol_rel", spec.xtol_rel, 0, 1));
  if (spec.threads < 0 || spec.threads > ActiveLimits().job_threads) {
    return ParameterOverLimit("/threads", "job_threads", 0, "(0 = all cores)");
  }
  return Status::Ok();
}

Result<CalibrateResult> CalibrateStrategy(const CalibrateSpec& spec_in) {
  HEVCAL_RETURN_IF_ERROR(ValidateCalibrateSpec(spec_in));
  const auto t0 = std::chrono::steady_clock::now();
  CalibrateSpec spec = spec_in;
  MoveSocTarget(&spec.generation, spec.soc_target);  // the 3-D layers follow unless chosen
  spec.torque_split.soc_target = spec.soc_target;
  const int threads = Threads(spec);
  HEVCAL_ASSIGN_OR_RETURN(Powertrain pt, Powertrain::Create(spec.vehicle));
  CalibrateResult res;

  // The paper's controller on its two Eq 12 schedules: the fill map, the reachability
  // runs' schedule, and the driveability and trace-miss references.
  Calibration paper_2d;
  paper_2d.name = "paper 2-D";
  paper_2d.shift_logic = spec.shift_logic;
  paper_2d.torque_split = spec.torque_split;
  paper_2d.torque_split.strategy = CostFunctionParams{};
  HEVCAL_ASSIGN_OR_RETURN(paper_2d.schedule, GenerateSchedule(*spec.vehicle, spec.generation, false));
  Calibration paper_3d = paper_2d;
  paper_3d.name = "paper 3-D";
  HEVCAL_ASSIGN_OR_RETURN(paper_3d.schedule, GenerateSchedule(*spec.vehicle, spec.generation, true));

  Context ctx;
  ctx.spec = &spec;
  HEVCAL_RETURN_IF_ERROR(BuildReferences(spec, pt, paper_2d, &ctx, &res.dp_solves));
  {
    SweepSpec ref;
    ref.calibrations = {paper_3d};
    ref.cycles = spec.cycles;
    ref.initial_socs = spec.initial_socs;
    ref.threads = threads;
    ref.metrics = spec.metrics;
    ref.cancel = spec.cancel;
    HEVCAL_ASSIGN_OR_RETURN(SweepTable t, RunSweep(spec.vehicle, ref));
    double shifts = 0.0;
    double distance_m = 0.0;
    for (size_t k = 0; k < t.columns.size(); ++k) {
      const SweepColumn& c = t.columns[k];
      ctx.reference_miss_s.push_back(c.summary.trace_miss_time_s);
      ctx.targets[k].paper_shifts = c.summary.shifts;
      ctx.targets[k].paper_distance_m = c.summary.distance_m;
      ctx.targets[k].paper_trace_miss_s = c.summary.trace_miss_time_s;
      shifts += c.summary.shifts;
      distance_m += c.summary.distance_m;
    }
    ctx.reference_shifts_per_km = distance_m > 0 ? shifts / (distance_m / 1000.0) : 0.0;
  }
  res.reference_shifts_per_km = ctx.reference_shifts_per_km;

  // Candidates and their starts.
  std::vector<Candidate> candidates;
  for (const std::string& schedule : spec.schedules) {
    Candidate c;
    c.schedule = schedule;
    c.params = StrategySearchBounds(spec.strategy);
    for (StrategyParameter& p : ScheduleParameters(schedule)) c.params.push_back(std::move(p));
    c.start.calibration.shift_logic = spec.shift_logic;
    c.start.calibration.torque_split = spec.torque_split;
    c.start.calibration.torque_split.strategy = DefaultStrategy(spec.strategy);
    c.start.calibration.torque_split.motor_torque_refinements = spec.motor_torque_refinements;
    if (auto* a = std::get_if<AdaptiveEcmsParams>(&c.start.calibration.torque_split.strategy)) {
      a->min_engine_off_s = spec.min_engine_off_s;
    }
    c.start.generation = spec.generation;
    for (const StrategyParameter& p : c.params) {
      HEVCAL_ASSIGN_OR_RETURN(double v, GetSearchParameter(c.start, p.name));
      c.start_values.push_back(std::clamp(v, p.bounds.lo, p.bounds.hi));
    }
    candidates.push_back(std::move(c));
  }
  const int ncand = static_cast<int>(candidates.size());
  const int concurrent = std::max(1, std::min(ncand, threads));
  const int sweep_threads = std::max(1, threads / concurrent);
  const bool scan = spec.strategy != "cost_function" && !spec.s_scan_values.empty();
  const int scans = scan ? static_cast<int>(spec.s_scan_values.size()) : 0;
  // Step 7 keeps its share of the budget as far as every candidate keeps a scan and a search;
  // the samples of step 4 take at most half of what the scans leave of the rest.
  const int polish_budget = std::min(kPolishEvaluations, (spec.max_evaluations - ncand * (scans + 1)) / 10);
  const int search_evaluations = spec.max_evaluations - polish_budget;
  const int samples = std::max(
      0, std::min(spec.samples_per_candidate, (search_evaluations - ncand * (scans + 1)) / (2 * ncand)));
  const int budget_total = search_evaluations - ncand * (scans + samples);

  std::mutex mu;
  int done = 0;
  const int total = spec.restarts * spec.max_evaluations - (spec.restarts - 1) * ncand * scans;
  auto tick = [&] {
    std::lock_guard<std::mutex> lock(mu);
    ++done;
    if (spec.progress) spec.progress(std::min(done, total), total);
  };
  std::vector<PointRunner> runners;
  runners.reserve(candidates.size());
  for (const Candidate& c : candidates) runners.emplace_back(ctx, c, sweep_threads);

  // The s0 scan, one candidate per task.
  if (scan) {
    HEVCAL_RETURN_IF_ERROR(ParallelFor(
        candidates.size(), concurrent,
        [&](size_t ci) -> Status {
          Candidate& c = candidates[ci];
          const size_t s_index = 0;  // equivalence_factor is the first strategy parameter
          Outcome best;
          bool have = false;
          for (double s0 : spec.s_scan_values) {
            std::vector<double> values = c.start_values;
            values[s_index] = s0;
            HEVCAL_ASSIGN_OR_RETURN(Outcome o, runners[ci].Evaluate(values));
            tick();
            if (!have || Better(o, best)) {
              best = o;
              have = true;
            }
          }
          c.start_values = best.values;
          c.start_s0 = best.values[s_index];
          c.start_outcome = best;
          return Status::Ok();
        },
        spec.cancel));
  }

  // Steps 4 (samples) to 7, once per restart (spec.restarts), each from its own seed and with
  // the budget of one search; the s0 scan above is shared, and counts in the first. The best
  // restart by step 6's order is the result.
  std::vector<std::vector<double>> scan_starts;
  for (const Candidate& c : candidates) scan_starts.push_back(c.start_values);
  auto attempt = [&](int restart) -> Result<CalibrateResult> {
    CalibrateResult att;
    const int budget = spec.max_evaluations - (restart == 0 ? 0 : ncand * scans);
    for (size_t ci = 0; ci < candidates.size(); ++ci) candidates[ci].start_values = scan_starts[ci];
    // The samples: uniform in the candidate's unit cube (log-scaled where flagged), s0 within
    // ±sample_s0_share of the scan's best; a fixed seed per candidate and restart (from
    // spec.seed), so the same spec draws the same points on any machine. The best of the
    // scan's and the samples' points starts the search; every sample counts in the choice.
    std::vector<std::vector<Outcome>> outcomes(candidates.size());
    if (samples > 0) {
      HEVCAL_RETURN_IF_ERROR(ParallelFor(
          candidates.size(), concurrent,
          [&](size_t ci) -> Status {
            Candidate& c = candidates[ci];
            const std::uint64_t seed = static_cast<std::uint64_t>(spec.seed + restart);
            std::mt19937_64 rng(0x68657663616cULL + ci + seed * 7919ULL);  // "hevcal"
            Outcome best = c.start_outcome;
            for (int k = 0; k < samples; ++k) {
              std::vector<double> values;
              if (!scan && k == 0) values = c.start_values;  // no scan: the start is the first point
              for (size_t p = values.size(); p < c.params.size(); ++p) {
                const double u = Uniform(rng);
                if (p == 0 && scan) {
                  const double lo = std::max(c.params[p].bounds.lo, c.start_s0 * (1.0 - spec.sample_s0_share));
                  const double hi = std::min(c.params[p].bounds.hi, c.start_s0 * (1.0 + spec.sample_s0_share));
                  values.push_back(lo + u * (hi - lo));
                } else {
                  values.push_back(FromUnit(c.params[p].bounds, u));
                }
              }
              HEVCAL_ASSIGN_OR_RETURN(Outcome o, runners[ci].Evaluate(values));
              tick();
              if (best.values.empty() || Better(o, best)) best = o;
              outcomes[ci].push_back(std::move(o));
            }
            c.start_values = best.values;
            return Status::Ok();
          },
          spec.cancel));
    }

    // The searches, in two rounds: every candidate gets a share of the budget, then the best
    // continued_searches of them continue from their best points with the rest (a smaller
    // first step), so that the evaluations go where the schedule is promising.
    std::vector<std::string> search_results(candidates.size(), "NOT_CONTINUED");
    auto run_round = [&](const std::vector<size_t>& which, const std::vector<std::vector<double>>& starts_unit,
                         int total, double step) -> Status {
      LocalSearchSpec ls;
      ls.algorithm = spec.algorithm;
      ls.initial_step = step;
      ls.xtol_rel = spec.xtol_rel;
      ls.threads = concurrent;
      ls.cancel = spec.cancel;
      ls.starts = starts_unit;
      const int n = static_cast<int>(which.size());
      for (int i = 0; i < n; ++i) ls.budgets.push_back(std::max(1, total / n + (i < total % n ? 1 : 0)));
      auto evaluate = [&](int si, const std::vector<double>& x) -> Result<PointValue> {
        const size_t ci = which[static_cast<size_t>(si)];
        const Candidate& c = candidates[ci];
        std::vector<double> values;
        for (size_t p = 0; p < c.params.size(); ++p) values.push_back(FromUnit(c.params[p].bounds, x[p]));
        HEVCAL_ASSIGN_OR_RETURN(Outcome o, runners[ci].Evaluate(values));
        const PointValue v = o.value;
        outcomes[ci].push_back(std::move(o));
        tick();
        return v;
      };
      auto r = RunLocalSearches(ls, evaluate);
      if (!r.ok()) {
        if (r.status().code() == StatusCode::kCancelled) return Status::Cancelled("calibration cancelled");
        return r.status();
      }
      for (size_t i = 0; i < which.size(); ++i) search_results[which[i]] = (*r)[i];
      return Status::Ok();
    };
    auto unit = [&](size_t ci, const std::vector<double>& values) {
      std::vector<double> x;
      const Candidate& c = candidates[ci];
      for (size_t p = 0; p < c.params.size(); ++p) x.push_back(ToUnit(c.params[p].bounds, values[p]));
      return x;
    };
    auto best_of = [&](size_t ci) -> const Outcome* {
      const Outcome* b = nullptr;
      for (const Outcome& o : outcomes[ci]) {
        if (b == nullptr || Better(o, *b)) b = &o;
      }
      return b;
    };
    // The round structure depends on continued_searches, never on the thread count: the same
    // spec gives the same calibration on any machine.
    const int continued = spec.continued_searches;  // ≥ 1 (ValidateCalibrateSpec)
    const bool two_rounds = ncand > continued;
    const int round1 = two_rounds ? budget_total * 2 / 5 : budget_total;
    {
      std::vector<size_t> all;
      std::vector<std::vector<double>> starts;
      for (size_t ci = 0; ci < candidates.size(); ++ci) {
        all.push_back(ci);
        starts.push_back(unit(ci, candidates[ci].start_values));
      }
      HEVCAL_RETURN_IF_ERROR(run_round(all, starts, round1, spec.initial_step));
    }
    if (two_rounds) {
      std::vector<size_t> order;
      for (size_t ci = 0; ci < candidates.size(); ++ci) {
        if (best_of(ci) != nullptr) order.push_back(ci);
      }
      std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return Better(*best_of(a), *best_of(b)); });
      order.resize(std::min(order.size(), static_cast<size_t>(continued)));
      std::vector<std::vector<double>> starts;
      for (size_t ci : order) starts.push_back(unit(ci, best_of(ci)->values));
      HEVCAL_RETURN_IF_ERROR(run_round(order, starts, budget_total - round1, spec.initial_step * 0.5));
    }

    // The best of every candidate, then the best of all.
    int best_candidate = -1;
    const Outcome* best = nullptr;
    for (size_t ci = 0; ci < candidates.size(); ++ci) {
      const Outcome* cand_best = best_of(ci);
      CandidateResult cr;
      cr.schedule = candidates[ci].schedule;
      cr.evaluations = static_cast<int>(outcomes[ci].size()) + (restart == 0 ? scans : 0);
      cr.start_s0 = candidates[ci].start_s0;
      cr.search_result = search_results[ci];
      if (cand_best != nullptr) {
        cr.best_objective = cand_best->value.objective;
        cr.best_constraint = cand_best->value.constraint;
        cr.feasible = cand_best->feasible;
        if (best == nullptr || Better(*cand_best, *best)) {
          best = cand_best;
          best_candidate = static_cast<int>(ci);
        }
      }
      att.evaluations += cr.evaluations;
      att.candidates.push_back(std::move(cr));
    }
    if (best == nullptr) return Status::Internal("calibrate: no evaluation");
    const size_t bi = static_cast<size_t>(best_candidate);
    const Candidate& chosen = candidates[bi];

    // Step 7: the polish of the winner (header): a, coordinate moves; b, the shift logic (its
    // clock at whole seconds next to it, and the standstill rule switched, with the clock as
    // found and at those whole seconds). A point is taken by PolishTakes.
    Outcome final_outcome = *best;
    att.search_objective = best->value.objective;
    att.search_level = best->level;
    // Whether the point was taken (false once the budget is spent).
    auto try_point = [&](PointRunner* runner, const std::vector<double>& values) -> Result<bool> {
      if (att.evaluations >= budget) return false;
      HEVCAL_ASSIGN_OR_RETURN(Outcome o, runner->Evaluate(values));
      tick();
      ++att.candidates[bi].evaluations;
      ++att.evaluations;
      if (!PolishTakes(o, final_outcome)) return false;
      final_outcome = std::move(o);
      return true;
    };
    // 7a: one pass of coordinate moves, each parameter in turn from the point so far.
    for (size_t p = 0; p < chosen.params.size(); ++p) {
      const SearchBounds& b = chosen.params[p].bounds;
      const double u = ToUnit(b, final_outcome.values[p]);
      for (const double target : {u - kCoordinateStep, u + kCoordinateStep, 0.0, 1.0}) {
        if (target < 0.0 || target > 1.0 || std::abs(target - u) < 1e-9) continue;
        std::vector<double> values = final_outcome.values;
        values[p] = FromUnit(b, target);
        HEVCAL_RETURN_IF_ERROR(try_point(&runners[bi], values).status());
      }
    }
    // 7b: the shift logic.
    Candidate switched = chosen;
    ShiftLogicParams& switched_logic = switched.start.calibration.shift_logic;
    switched_logic.first_gear_at_standstill = !switched_logic.first_gear_at_standstill;
    PointRunner switched_runner(ctx, switched, threads);
    const std::vector<double> base = final_outcome.values;
    PointRunner* final_runner = &runners[bi];
    const auto clock = std::find_if(chosen.params.begin(), chosen.params.end(),
                                    [](const StrategyParameter& p) { return p.name == "min_time_in_gear_s"; });
    const size_t ci_clock = static_cast<size_t>(clock - chosen.params.begin());
    for (PointRunner* runner : {&runners[bi], &switched_runner}) {
      std::vector<std::vector<double>> points;
      if (runner == &switched_runner) points.push_back(base);
      if (clock != chosen.params.end()) {
        const double whole = std::ceil(base[ci_clock] - 1e-9);
        for (const double offset : kShiftClockOffsetsS) {
          if (whole + offset < clock->bounds.lo) continue;
          points.push_back(base);
          points.back()[ci_clock] = whole + offset;
        }
      }
      for (const std::vector<double>& values : points) {
        HEVCAL_ASSIGN_OR_RETURN(const bool taken, try_point(runner, values));
        if (taken) final_runner = runner;
      }
    }
    att.candidates[bi].best_objective = final_outcome.value.objective;
    att.candidates[bi].best_constraint = final_outcome.value.constraint;
    att.candidates[bi].feasible = final_outcome.feasible;

    HEVCAL_ASSIGN_OR_RETURN(CalibrationPoint point, final_runner->PointAt(final_outcome.values));
    att.calibration = std::move(point.calibration);
    att.calibration.name = "calibrated";
    att.schedule = chosen.schedule;
    att.generation = point.generation;
    att.parameters = chosen.params;
    att.values = final_outcome.values;
    att.objective = final_outcome.value.objective;
    att.constraint = final_outcome.value.constraint;
    att.feasible = final_outcome.feasible;
    att.level = final_outcome.level;
    return att;
  };
  std::vector<CalibrateResult> attempts;
  for (int restart = 0; restart < spec.restarts; ++restart) {
    HEVCAL_ASSIGN_OR_RETURN(CalibrateResult a, attempt(restart));
    attempts.push_back(std::move(a));
  }
  // The best restart (step 6's order on its final point; the first of equals).
  auto end_of = [](const CalibrateResult& a) {
    Outcome o;
    o.level = a.level;
    o.value.objective = a.objective;
    o.value.constraint = a.constraint;
    return o;
  };
  size_t winner = 0;
  int evaluations = 0;
  std::vector<RestartResult> restarts;
  for (size_t k = 0; k < attempts.size(); ++k) {
    if (Better(end_of(attempts[k]), end_of(attempts[winner]))) winner = k;
    evaluations += attempts[k].evaluations;
    restarts.push_back({spec.seed + static_cast<int>(k), attempts[k].objective, attempts[k].level});
  }
  const double reference_shifts_per_km = res.reference_shifts_per_km;
  const int dp_solves = res.dp_solves;
  res = std::move(attempts[winner]);
  res.reference_shifts_per_km = reference_shifts_per_km;
  res.dp_solves = dp_solves;
  res.evaluations = evaluations;
  res.restarts = std::move(restarts);
  res.seed = spec.seed + static_cast<int>(winner);
  res.targets = ctx.targets;

  // The report: every tuning run with the exact DP at its end SOC.
  ComparisonSpec cmp;
  cmp.entries.push_back({spec.strategy, res.schedule, res.calibration});
  cmp.cycles = spec.cycles;
  cmp.initial_socs = spec.initial_socs;
  cmp.soc_target = spec.soc_target;
  cmp.soc_band = spec.soc_band;
  cmp.dp = spec.dp;
  cmp.threads = threads;
  cmp.metrics = spec.metrics;
  cmp.cancel = spec.cancel;
  HEVCAL_ASSIGN_OR_RETURN(res.report, RunComparison(spec.vehicle, cmp));
  res.dp_solves += res.report.dp_solves;
  res.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace hevcal::optimize
