#include "server/optimize/calibration_optimizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <set>
#include <thread>
#include <variant>

#include "core/dp.h"
#include "core/limits.h"
#include "core/parallel.h"
#include "core/table.h"
#include "server/optimize/local_search.h"
#include "server/optimize/search_parameters.h"

namespace hevcal::optimize {
namespace {

// The optimizer's nine parameters (DefaultOptimizeParameters); ValidateOptimizeSpec admits
// no others.
constexpr const char* kOptimizerParameters[] = {
    "w1_ev_loss",   "w2_ic_loss",    "w3_charge_sustaining",    "w4_transient",   "cs_k_norm",
    "current_saturation_a", "soc_sigma_pct", "weight_efficiency_share", "engine_off_cost",
};

bool IsOptimizerParameter(const std::string& name) {
  for (const char* p : kOptimizerParameters) {
    if (name == p) return true;
  }
  return false;
}

SearchBounds BoundsOf(const OptimizeParameter& p) { return {p.lo, p.hi, p.log_scale}; }

// What one evaluation found.
struct Outcome {
  Evaluation eval;
  std::vector<RunFigures> runs;
  double constraint_pct = 0.0;   // max |ΔSOC| − limit, % SOC
};

// Evaluates points for one search thread. Thread-compatible; one per thread.
class Evaluator {
 public:
  Evaluator(const OptimizeSpec& spec, int sweep_threads, std::vector<double> start_miss_s)
      : spec_(spec), start_miss_s_(std::move(start_miss_s)) {
    sweep_.cycles = spec.cycles;
    sweep_.initial_socs = spec.initial_socs;
    sweep_.threads = sweep_threads;
    sweep_.metrics = spec.metrics;
    sweep_.cancel = spec.cancel;
  }

  Result<Outcome> Evaluate(const std::vector<double>& values, int k_exp, CalibrationPoint* point_out = nullptr) {
    CalibrationPoint pt = ApplyParameters(spec_, values, k_exp);
    GenerationControl control;
    control.cancel = spec_.cancel;
    HEVCAL_ASSIGN_OR_RETURN(pt.calibration.schedule,
                            GenerateSchedule(*spec_.vehicle, pt.generation, spec_.soc_dependent, control));
    sweep_.calibrations.assign(1, pt.calibration);
    HEVCAL_ASSIGN_OR_RETURN(SweepTable table, RunSweep(spec_.vehicle, sweep_));
    Outcome o;
    o.eval.k_exp = k_exp;
    o.eval.values = values;
    double penalty_fuel = 0.0;
    double excess_pct = 0.0;
    for (size_t k = 0; k < table.columns.size(); ++k) {
      const SweepColumn& c = table.columns[k];
      RunFigures f;
      f.cycle = c.cycle;
      f.initial_soc = c.initial_soc;
      f.fuel_g = c.summary.fuel_g;
      f.final_soc = c.summary.final_soc;
      f.corrected_fuel_g = SocCorrectedFuelG(c.summary, *spec_.vehicle);
      f.mpgge = c.summary.vehicle_fuel_economy_mpgge;
      f.trace_miss_time_s = c.summary.trace_miss_time_s;
      const double dsoc = std::abs(f.final_soc - f.initial_soc);
      o.eval.corrected_fuel_g += f.corrected_fuel_g;
      o.eval.max_abs_soc_change = std::max(o.eval.max_abs_soc_change, dsoc);
      excess_pct += std::max(0.0, dsoc - spec_.max_abs_soc_change) * 100.0;
      const double base_miss = k < start_miss_s_.size() ? start_miss_s_[k] : f.trace_miss_time_s;
      penalty_fuel += spec_.miss_penalty_g_per_s * std::max(0.0, f.trace_miss_time_s - base_miss);
      o.runs.push_back(std::move(f));
    }
    o.eval.feasible = o.eval.max_abs_soc_change <= spec_.max_abs_soc_change + 1e-12;
    o.constraint_pct = (o.eval.max_abs_soc_change - spec_.max_abs_soc_change) * 100.0;
    o.eval.objective = o.eval.corrected_fuel_g + penalty_fuel;
    if (spec_.algorithm != "cobyla") o.eval.objective += spec_.soc_penalty_g_per_pct * excess_pct;
    if (point_out != nullptr) *point_out = std::move(pt);
    return o;
  }

 private:
  const OptimizeSpec& spec_;
  std::vector<double> start_miss_s_;
  SweepSpec sweep_;
};

bool Better(const Evaluation& a, const Evaluation& b) {
  if (a.feasible != b.feasible) return a.feasible;
  return a.objective < b.objective;
}

}  // namespace

std::vector<OptimizeParameter> DefaultOptimizeParameters() {
  return {
      {"w1_ev_loss", false, 0.05, 20.0, true},
      {"w2_ic_loss", true, 0.05, 20.0, true},
      {"w3_charge_sustaining", true, 0.05, 50.0, true},
      {"w4_transient", true, 0.001, 2.0, true},
      {"cs_k_norm", true, 2.0, 200.0, true},
      {"current_saturation_a", true, 0.0, 150.0, false},
      {"soc_sigma_pct", true, 0.5, 10.0, true},
      {"weight_efficiency_share", true, 0.0, 1.0, false},
      {"engine_off_cost", false, -2.0, 1.0, false},
  };
}

std::vector<double> StartValues(const OptimizeSpec& spec) {
  CalibrationPoint start{spec.start, spec.generation};
  std::vector<double> v;
  v.reserve(spec.parameters.size());
  for (const OptimizeParameter& p : spec.parameters) {
    const Result<double> value = GetSearchParameter(start, p.name);
    v.push_back(value.ok() ? *value : 0.0);
  }
  return v;
}

CalibrationPoint ApplyParameters(const OptimizeSpec& spec, const std::vector<double>& values, int k_exp) {
  CalibrationPoint pt;
  pt.calibration = spec.start;
  pt.generation = spec.generation;
  std::get<CostFunctionParams>(pt.calibration.torque_split.strategy).cs_k_exp = k_exp;
  for (size_t i = 0; i < spec.parameters.size() && i < values.size(); ++i) {
    // Validated names of the cost function and the generation: setting cannot fail.
    if (spec.parameters[i].enabled) (void)SetSearchParameter(&pt, spec.parameters[i].name, values[i]);
  }
  return pt;
}

Status ValidateOptimizeSpec(const OptimizeSpec& spec) {
  if (!spec.vehicle) return Status::InvalidArgument("optimize needs a vehicle");
  if (!std::holds_alternative<CostFunctionParams>(spec.start.torque_split.strategy)) {
    return Status::FieldError("/torque_split/strategy", "the optimizer tunes the cost-function strategy's weights");
  }
  HEVCAL_RETURN_IF_ERROR(ValidateTorqueSplitParams(spec.start.torque_split).Prefixed("/torque_split"));
  HEVCAL_RETURN_IF_ERROR(ValidateGenerationParams(spec.generation).Prefixed("/generation"));
  if (spec.cycles.empty()) return Status::FieldError("/cycles", "needs at least one cycle");
  if (spec.initial_socs.empty()) return Status::FieldError("/initial_soc_pct", "needs at least one initial SOC");
  const BatteryModel& bat = spec.vehicle->battery();
  for (size_t i = 0; i < spec.initial_socs.size(); ++i) {
    HEVCAL_RETURN_IF_ERROR(bat.CheckInWindow(spec.initial_socs[i], "/initial_soc_pct/" + std::to_string(i)));
  }
  std::set<std::string> names;
  for (size_t i = 0; i < spec.parameters.size(); ++i) {
    const OptimizeParameter& p = spec.parameters[i];
    const std::string at = "/parameters/" + p.name;
    if (!IsOptimizerParameter(p.name)) return Status::FieldError("/parameters/" + std::to_string(i), "unknown parameter '" + p.name + "'");
    if (!names.insert(p.name).second) return Status::FieldError(at, "given twice");
    if (!std::isfinite(p.lo) || !std::isfinite(p.hi) || !(p.hi > p.lo)) return Status::FieldError(at, "bounds must be finite with hi > lo");
    if (p.log_scale && !(p.lo > 0)) return Status::FieldError(at, "a log-scaled parameter needs lo > 0");
  }
  for (const OptimizeParameter& p : spec.parameters) {
    if (p.name == "weight_efficiency_share" && (p.lo < 0 || p.hi > 1)) {
      return Status::FieldError("/parameters/weight_efficiency_share", "bounds must lie in [0, 1]");
    }
  }
  for (size_t i = 0; i < spec.k_exp_values.size(); ++i) {
    const int k = spec.k_exp_values[i];
    if (k < 1 || k > 15 || k % 2 == 0) return Status::FieldError("/k_exp_values/" + std::to_string(i), "must be an odd integer from 1 to 15");
  }
  if (!IsKnownAlgorithm(spec.algorithm)) {
    return Status::FieldError("/algorithm", std::string("must be one of ") + kAlgorithmNames);
  }
  const int start_k = std::get<CostFunctionParams>(spec.start.torque_split.strategy).cs_k_exp;
  const int searches = spec.k_exp_values.empty() ? (start_k > 5 ? 4 : 3) : static_cast<int>(spec.k_exp_values.size());
  if (spec.max_evaluations < 1 + searches || spec.max_evaluations > ActiveLimits().optimizer_evaluations) {
    return ParameterOverLimit("/max_evaluations", "optimizer_evaluations", 1 + searches,
                              "(the start and one per K_exp value at least)");
  }
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/max_abs_soc_change_pct", spec.max_abs_soc_change, 0, 1));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/soc_penalty_g_per_pct", spec.soc_penalty_g_per_pct, 0, 1e9));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/miss_penalty_g_per_s", spec.miss_penalty_g_per_s, 0, 1e9));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/initial_step", spec.initial_step, 0, 1, false, true));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/xtol_rel", spec.xtol_rel, 0, 1));
  if (spec.threads < 0 || spec.threads > ActiveLimits().job_threads) {
    return ParameterOverLimit("/threads", "job_threads", 0, "(0 = all cores)");
  }
  return Status::Ok();
}

Result<OptimizeResult> OptimizeCalibration(const OptimizeSpec& spec_in) {
  HEVCAL_RETURN_IF_ERROR(ValidateOptimizeSpec(spec_in));
  const auto t0 = std::chrono::steady_clock::now();
  OptimizeSpec spec = spec_in;
  if (!spec.soc_dependent) {
    for (OptimizeParameter& p : spec.parameters) {
      if (p.name == "current_saturation_a" || p.name == "soc_sigma_pct") p.enabled = false;
    }
  }
  const int start_k = std::get<CostFunctionParams>(spec.start.torque_split.strategy).cs_k_exp;
  std::vector<int> k_values = spec.k_exp_values;
  if (k_values.empty()) {
    k_values = {1, 3, 5};
    if (start_k > 5) k_values.push_back(start_k);
  }

  std::vector<size_t> enabled;  // indices into spec.parameters
  for (size_t i = 0; i < spec.parameters.size(); ++i) {
    if (spec.parameters[i].enabled) enabled.push_back(i);
  }
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int threads = spec.threads > 0 ? spec.threads : static_cast<int>(hw);
  const int runs = static_cast<int>(spec.cycles.size() * spec.initial_socs.size());
  const int searches = static_cast<int>(k_values.size());
  const int concurrent = std::max(1, std::min(searches, threads));
  const int sweep_threads = std::max(1, std::min(runs, threads / concurrent));

  // Evaluation 0: the start, which also fixes each run's trace-miss allowance.
  Outcome start;
  {
    Evaluator first(spec, std::max(1, std::min(runs, threads)), {});
    HEVCAL_ASSIGN_OR_RETURN(start, first.Evaluate(StartValues(spec), start_k));
    start.eval.index = 0;
  }
  std::mutex mu;
  int done = 1;
  if (spec.progress) spec.progress(done, spec.max_evaluations);
  std::vector<double> start_miss;
  for (const RunFigures& f : start.runs) start_miss.push_back(f.trace_miss_time_s);

  const std::vector<double> start_values = StartValues(spec);
  std::vector<double> x0;
  for (size_t p : enabled) x0.push_back(ToUnit(BoundsOf(spec.parameters[p]), start_values[p]));
  LocalSearchSpec ls;
  ls.algorithm = spec.algorithm;
  ls.initial_step = spec.initial_step;
  ls.xtol_rel = spec.xtol_rel;
  ls.threads = concurrent;
  ls.cancel = spec.cancel;
  const int remaining = spec.max_evaluations - 1;
  for (int s = 0; s < searches; ++s) {
    ls.starts.push_back(x0);
    ls.budgets.push_back(remaining / searches + (s < remaining % searches ? 1 : 0));
  }
  // One evaluator per search (a search evaluates on one thread at a time).
  std::vector<Evaluator> evaluators;
  evaluators.reserve(static_cast<size_t>(searches));
  for (int s = 0; s < searches; ++s) evaluators.emplace_back(spec, sweep_threads, start_miss);
  std::vector<std::vector<Outcome>> outcomes(static_cast<size_t>(searches));
  auto evaluate = [&](int s, const std::vector<double>& x) -> Result<PointValue> {
    const int k_exp = k_values[static_cast<size_t>(s)];
    Outcome o;
    if (k_exp == start.eval.k_exp && x == x0) {
      o = start;
    } else {
      std::vector<double> values = start_values;
      for (size_t i = 0; i < enabled.size(); ++i) {
        values[enabled[i]] = FromUnit(BoundsOf(spec.parameters[enabled[i]]), x[i]);
      }
      HEVCAL_ASSIGN_OR_RETURN(o, evaluators[static_cast<size_t>(s)].Evaluate(values, k_exp));
    }
    const PointValue v{o.eval.objective, o.constraint_pct};
    outcomes[static_cast<size_t>(s)].push_back(std::move(o));
    std::lock_guard<std::mutex> lock(mu);
    if (spec.progress) spec.progress(++done, spec.max_evaluations);
    return v;
  };
  auto search_results = RunLocalSearches(ls, evaluate);
  if (!search_results.ok()) {
    if (search_results.status().code() == StatusCode::kCancelled) return Status::Cancelled("optimization cancelled");
    return search_results.status();
  }

  OptimizeResult res;
  res.history.push_back(start.eval);
  const Outcome* best = &start;
  for (std::vector<Outcome>& per_search : outcomes) {
    for (Outcome& o : per_search) {
      o.eval.index = static_cast<int>(res.history.size());
      res.history.push_back(o.eval);
      if (Better(o.eval, best->eval)) best = &o;
    }
  }
  res.evaluations = static_cast<int>(res.history.size());
  res.search_results = std::move(search_results).value();
  res.start_evaluation = start.eval;
  res.start_runs = start.runs;
  res.best_evaluation = best->eval;
  res.best_runs = best->runs;
  CalibrationPoint point;
  Evaluator final_eval(spec, std::max(1, std::min(runs, threads)), start_miss);
  HEVCAL_RETURN_IF_ERROR(final_eval.Evaluate(best->eval.values, best->eval.k_exp, &point).status());
  res.best = std::move(point.calibration);
  res.best_generation = point.generation;
  res.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

Result<double> DpOptimumCorrectedFuelG(const std::shared_ptr<const Vehicle>& vehicle,
                                       const std::vector<ReadyCycle>& cycles, const std::vector<double>& initial_socs,
                                       const DpParams& base) {
  HEVCAL_ASSIGN_OR_RETURN(Powertrain pt, Powertrain::Create(vehicle));
  double total = 0.0;
  for (const ReadyCycle& c : cycles) {
    for (double soc : initial_socs) {
      DpParams p = base;
      p.initial_soc = soc;
      p.segments = c.segments;
      auto r = SolveDp(pt, c.cycle, p);
      if (!r.ok()) return r.status().WithContext("DP on " + c.name);
      total += SocCorrectedFuelG(r->run.summary, *vehicle);
    }
  }
  return total;
}

}  // namespace hevcal::optimize
