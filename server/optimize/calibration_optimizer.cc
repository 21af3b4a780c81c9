#include "server/optimize/calibration_optimizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <set>
#include <thread>
#include <variant>

#include <nlopt.hpp>

#include "core/dp.h"
#include "core/limits.h"
#include "core/parallel.h"
#include "core/table.h"

namespace hevcal::optimize {
namespace {

enum class Param { kW1, kW2, kW3, kW4, kKNorm, kISat, kSigma, kShare, kEngineOffCost };

struct ParamName {
  Param param;
  const char* name;
};
constexpr ParamName kParamNames[] = {
    {Param::kW1, "w1_ev_loss"},
    {Param::kW2, "w2_ic_loss"},
    {Param::kW3, "w3_charge_sustaining"},
    {Param::kW4, "w4_transient"},
    {Param::kKNorm, "cs_k_norm"},
    {Param::kISat, "current_saturation_a"},
    {Param::kSigma, "soc_sigma_pct"},
    {Param::kShare, "weight_efficiency_share"},
    {Param::kEngineOffCost, "engine_off_cost"},
};

bool FindParam(const std::string& name, Param* out) {
  for (const ParamName& p : kParamNames) {
    if (name == p.name) {
      *out = p.param;
      return true;
    }
  }
  return false;
}

Param ParamOf(const OptimizeParameter& p) {
  Param out = Param::kW1;
  FindParam(p.name, &out);  // validated before use
  return out;
}

double StartValue(const OptimizeSpec& spec, Param p) {
  const auto& cf = std::get<CostFunctionParams>(spec.start.torque_split.strategy);
  const GenerationParams& g = spec.generation;
  switch (p) {
    case Param::kW1: return cf.w1_ev_loss;
    case Param::kW2: return cf.w2_ic_loss;
    case Param::kW3: return cf.w3_charge_sustaining;
    case Param::kW4: return cf.w4_transient;
    case Param::kKNorm: return cf.cs_k_norm;
    case Param::kISat: return g.current_saturation_a;
    case Param::kSigma: return g.soc_sigma * 100.0;
    case Param::kShare: {
      const double sum = g.weight_efficiency + g.weight_power_loss;
      return sum > 0 ? g.weight_efficiency / sum : 0.5;
    }
    case Param::kEngineOffCost: return cf.engine_off_cost;
  }
  return 0.0;
}

void SetValue(CalibrationPoint* pt, Param p, double v) {
  auto& cf = std::get<CostFunctionParams>(pt->calibration.torque_split.strategy);
  GenerationParams& g = pt->generation;
  switch (p) {
    case Param::kW1: cf.w1_ev_loss = v; break;
    case Param::kW2: cf.w2_ic_loss = v; break;
    case Param::kW3: cf.w3_charge_sustaining = v; break;
    case Param::kW4: cf.w4_transient = v; break;
    case Param::kKNorm: cf.cs_k_norm = v; break;
    case Param::kISat: g.current_saturation_a = v; break;
    case Param::kSigma: g.soc_sigma = v / 100.0; break;
    case Param::kShare: {
      double sum = g.weight_efficiency + g.weight_power_loss;
      if (!(sum > 0)) sum = 1.0;
      g.weight_efficiency = v * sum;
      g.weight_power_loss = (1.0 - v) * sum;
      break;
    }
    case Param::kEngineOffCost: cf.engine_off_cost = v; break;
  }
}

double ToUnit(const OptimizeParameter& p, double v) {
  v = std::clamp(v, p.lo, p.hi);
  if (p.log_scale) return (std::log(v) - std::log(p.lo)) / (std::log(p.hi) - std::log(p.lo));
  return (v - p.lo) / (p.hi - p.lo);
}

double FromUnit(const OptimizeParameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (p.log_scale) return std::exp(std::log(p.lo) + u * (std::log(p.hi) - std::log(p.lo)));
  return p.lo + u * (p.hi - p.lo);
}

std::string ResultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "SUCCESS";
    case nlopt::STOPVAL_REACHED: return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED: return "FTOL_REACHED";
    case nlopt::XTOL_REACHED: return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED: return "MAXTIME_REACHED";
    default: return "FAILURE";
  }
}

bool AlgorithmFor(const std::string& name, nlopt::algorithm* out) {
  if (name == "sbplx") {
    *out = nlopt::LN_SBPLX;
  } else if (name == "neldermead") {
    *out = nlopt::LN_NELDERMEAD;
  } else if (name == "bobyqa") {
    *out = nlopt::LN_BOBYQA;
  } else if (name == "cobyla") {
    *out = nlopt::LN_COBYLA;
  } else {
    return false;
  }
  return true;
}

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

// State shared by the searches.
struct Shared {
  const OptimizeSpec* spec = nullptr;
  std::vector<size_t> enabled;           // indices into spec->parameters
  std::mutex mu;
  std::vector<std::pair<std::pair<int, int>, Outcome>> outcomes;  // ((search, local index), outcome)
  Status first_error;
  std::atomic<bool> failed{false};
  std::atomic<int> done{0};
  int total = 0;
  Outcome start;                         // evaluation 0

  void Record(int search, int local, const Outcome& o) {
    std::lock_guard<std::mutex> lock(mu);
    outcomes.push_back({{search, local}, o});
    const int d = ++done;
    if (spec->progress) spec->progress(d, total);
  }
  void Fail(const Status& s) {
    std::lock_guard<std::mutex> lock(mu);
    if (first_error.ok()) first_error = s;
    failed = true;
  }
};

// One local search (one K_exp value).
struct Search {
  Shared* shared = nullptr;
  Evaluator* evaluator = nullptr;
  nlopt::opt* opt = nullptr;
  int id = 0;
  int k_exp = 3;
  int local = 0;
  std::vector<double> x0;                // the start point, scaled
  std::vector<double> last_x;
  Outcome last;
  bool has_last = false;

  std::vector<double> Values(const double* x) const {
    std::vector<double> values = StartValues(*shared->spec);
    for (size_t i = 0; i < shared->enabled.size(); ++i) {
      const size_t p = shared->enabled[i];
      values[p] = FromUnit(shared->spec->parameters[p], x[i]);
    }
    return values;
  }

  // Evaluates x once (NLopt asks COBYLA's constraint at the point it just evaluated).
  const Outcome* At(unsigned n, const double* x) {
    if (has_last && std::equal(x, x + n, last_x.begin(), last_x.end())) return &last;
    const OptimizeSpec& spec = *shared->spec;
    if (shared->failed.load() || (spec.cancel != nullptr && spec.cancel->load(std::memory_order_relaxed))) {
      if (opt != nullptr) opt->force_stop();
      return nullptr;
    }
    const bool at_start = k_exp == shared->start.eval.k_exp && std::equal(x, x + n, x0.begin(), x0.end());
    Result<Outcome> o = at_start ? Result<Outcome>(shared->start) : evaluator->Evaluate(Values(x), k_exp);
    if (!o.ok()) {
      if (o.status().code() != StatusCode::kCancelled) shared->Fail(o.status());
      if (opt != nullptr) opt->force_stop();
      return nullptr;
    }
    last_x.assign(x, x + n);
    last = std::move(o).value();
    has_last = true;
    shared->Record(id, local++, last);
    return &last;
  }

  static double Objective(unsigned n, const double* x, double* /*grad*/, void* data) {
    const Outcome* o = static_cast<Search*>(data)->At(n, x);
    return o != nullptr ? o->eval.objective : std::numeric_limits<double>::max();
  }
  static double Constraint(unsigned n, const double* x, double* /*grad*/, void* data) {
    const Outcome* o = static_cast<Search*>(data)->At(n, x);
    return o != nullptr ? o->constraint_pct : 0.0;
  }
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
  std::vector<double> v;
  v.reserve(spec.parameters.size());
  for (const OptimizeParameter& p : spec.parameters) v.push_back(StartValue(spec, ParamOf(p)));
  return v;
}

CalibrationPoint ApplyParameters(const OptimizeSpec& spec, const std::vector<double>& values, int k_exp) {
  CalibrationPoint pt;
  pt.calibration = spec.start;
  pt.generation = spec.generation;
  std::get<CostFunctionParams>(pt.calibration.torque_split.strategy).cs_k_exp = k_exp;
  for (size_t i = 0; i < spec.parameters.size() && i < values.size(); ++i) {
    if (spec.parameters[i].enabled) SetValue(&pt, ParamOf(spec.parameters[i]), values[i]);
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
    Param unused;
    if (!FindParam(p.name, &unused)) return Status::FieldError("/parameters/" + std::to_string(i), "unknown parameter '" + p.name + "'");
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
  nlopt::algorithm algo;
  if (!AlgorithmFor(spec.algorithm, &algo)) {
    return Status::FieldError("/algorithm", "must be one of cobyla, sbplx, neldermead, bobyqa");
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

  Shared shared;
  shared.spec = &spec;
  for (size_t i = 0; i < spec.parameters.size(); ++i) {
    if (spec.parameters[i].enabled) shared.enabled.push_back(i);
  }
  shared.total = spec.max_evaluations;
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int threads = spec.threads > 0 ? spec.threads : static_cast<int>(hw);
  const int runs = static_cast<int>(spec.cycles.size() * spec.initial_socs.size());
  const int searches = static_cast<int>(k_values.size());
  const int concurrent = std::max(1, std::min(searches, threads));
  const int sweep_threads = std::max(1, std::min(runs, threads / concurrent));

  // Evaluation 0: the start, which also fixes each run's trace-miss allowance.
  {
    Evaluator first(spec, std::max(1, std::min(runs, threads)), {});
    HEVCAL_ASSIGN_OR_RETURN(shared.start, first.Evaluate(StartValues(spec), start_k));
    shared.start.eval.index = 0;
    shared.done = 1;
    if (spec.progress) spec.progress(1, shared.total);
  }
  std::vector<double> start_miss;
  for (const RunFigures& f : shared.start.runs) start_miss.push_back(f.trace_miss_time_s);

  const int remaining = spec.max_evaluations - 1;
  std::vector<std::string> search_results(static_cast<size_t>(searches));
  std::atomic<int> next{0};
  nlopt::algorithm algo = nlopt::LN_SBPLX;
  AlgorithmFor(spec.algorithm, &algo);
  auto worker = [&] {
    Evaluator evaluator(spec, sweep_threads, start_miss);
    for (;;) {
      const int s = next.fetch_add(1);
      if (s >= searches || shared.failed.load()) return;
      const int budget = remaining / searches + (s < remaining % searches ? 1 : 0);
      Search search;
      search.shared = &shared;
      search.evaluator = &evaluator;
      search.id = s;
      search.k_exp = k_values[static_cast<size_t>(s)];
      const unsigned dim = static_cast<unsigned>(shared.enabled.size());
      std::vector<double> x;
      const std::vector<double> start_values = StartValues(spec);
      for (size_t p : shared.enabled) x.push_back(ToUnit(spec.parameters[p], start_values[p]));
      search.x0 = x;
      if (dim == 0) {
        search.At(0, nullptr);
        search_results[static_cast<size_t>(s)] = "NO_PARAMETERS";
        continue;
      }
      try {
        nlopt::opt opt(algo, dim);
        search.opt = &opt;
        opt.set_lower_bounds(std::vector<double>(dim, 0.0));
        opt.set_upper_bounds(std::vector<double>(dim, 1.0));
        opt.set_min_objective(&Search::Objective, &search);
        if (spec.algorithm == "cobyla") opt.add_inequality_constraint(&Search::Constraint, &search, 1e-6);
        opt.set_maxeval(budget);
        opt.set_xtol_rel(spec.xtol_rel);
        opt.set_initial_step(spec.initial_step);
        double f = 0.0;
        search_results[static_cast<size_t>(s)] = ResultName(opt.optimize(x, f));
      } catch (const nlopt::forced_stop&) {
        search_results[static_cast<size_t>(s)] = "FORCED_STOP";
      } catch (const nlopt::roundoff_limited&) {
        search_results[static_cast<size_t>(s)] = "ROUNDOFF_LIMITED";
      } catch (const std::exception& e) {
        shared.Fail(Status::Internal(std::string("NLopt: ") + e.what()));
        return;
      }
    }
  };
  RunOnThreads(concurrent, {}, [&](int) { worker(); });
  if (!shared.first_error.ok()) return shared.first_error;
  if (spec.cancel != nullptr && spec.cancel->load()) return Status::Cancelled("optimization cancelled");

  OptimizeResult res;
  std::sort(shared.outcomes.begin(), shared.outcomes.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  res.history.push_back(shared.start.eval);
  const Outcome* best = &shared.start;
  for (auto& [key, o] : shared.outcomes) {
    o.eval.index = static_cast<int>(res.history.size());
    res.history.push_back(o.eval);
    if (Better(o.eval, best->eval)) best = &o;
  }
  res.evaluations = static_cast<int>(res.history.size());
  res.search_results = std::move(search_results);
  res.start_evaluation = shared.start.eval;
  res.start_runs = shared.start.runs;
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
