#include "server/optimize/local_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include <nlopt.hpp>

#include "core/parallel.h"

namespace hevcal::optimize {
namespace {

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

// State shared by the searches.
struct Shared {
  const LocalSearchSpec* spec = nullptr;
  const PointEvaluator* evaluate = nullptr;
  std::mutex mu;
  Status first_error;
  std::atomic<bool> failed{false};
  std::atomic<bool> cancelled{false};

  void Fail(const Status& s) {
    std::lock_guard<std::mutex> lock(mu);
    if (first_error.ok()) first_error = s;
    failed = true;
  }
  bool Stopping() const {
    return failed.load() || cancelled.load() ||
           (spec->cancel != nullptr && spec->cancel->load(std::memory_order_relaxed));
  }
};

// One running search: evaluates each point once.
struct Search {
  Shared* shared = nullptr;
  nlopt::opt* opt = nullptr;
  int id = 0;
  std::vector<double> last_x;
  PointValue last;
  bool has_last = false;

  const PointValue* At(unsigned n, const double* x) {
    if (has_last && std::equal(x, x + n, last_x.begin(), last_x.end())) return &last;
    if (shared->Stopping()) {
      if (opt != nullptr) opt->force_stop();
      return nullptr;
    }
    std::vector<double> point(x, x + n);
    Result<PointValue> v = (*shared->evaluate)(id, point);
    if (!v.ok()) {
      if (v.status().code() == StatusCode::kCancelled) {
        shared->cancelled = true;
      } else {
        shared->Fail(v.status());
      }
      if (opt != nullptr) opt->force_stop();
      return nullptr;
    }
    last_x = std::move(point);
    last = *v;
    has_last = true;
    return &last;
  }

  static double Objective(unsigned n, const double* x, double* /*grad*/, void* data) {
    const PointValue* v = static_cast<Search*>(data)->At(n, x);
    return v != nullptr ? v->objective : std::numeric_limits<double>::max();
  }
  static double Constraint(unsigned n, const double* x, double* /*grad*/, void* data) {
    const PointValue* v = static_cast<Search*>(data)->At(n, x);
    return v != nullptr ? v->constraint : 0.0;
  }
};

}  // namespace

double ToUnit(const SearchBounds& b, double v) {
  v = std::clamp(v, b.lo, b.hi);
  if (b.log_scale) return (std::log(v) - std::log(b.lo)) / (std::log(b.hi) - std::log(b.lo));
  return (v - b.lo) / (b.hi - b.lo);
}

double FromUnit(const SearchBounds& b, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (b.log_scale) return std::exp(std::log(b.lo) + u * (std::log(b.hi) - std::log(b.lo)));
  return b.lo + u * (b.hi - b.lo);
}

bool IsKnownAlgorithm(const std::string& name) {
  nlopt::algorithm unused;
  return AlgorithmFor(name, &unused);
}

Result<std::vector<std::string>> RunLocalSearches(const LocalSearchSpec& spec, const PointEvaluator& evaluate) {
  nlopt::algorithm algo;
  if (!AlgorithmFor(spec.algorithm, &algo)) {
    return Status::FieldError("/algorithm", std::string("must be one of ") + kAlgorithmNames);
  }
  if (spec.budgets.size() != spec.starts.size()) return Status::InvalidArgument("one budget per search start");
  const int searches = static_cast<int>(spec.starts.size());
  Shared shared;
  shared.spec = &spec;
  shared.evaluate = &evaluate;
  std::vector<std::string> results(static_cast<size_t>(searches));
  std::atomic<int> next{0};
  auto worker = [&] {
    for (;;) {
      const int s = next.fetch_add(1);
      if (s >= searches || shared.Stopping()) return;
      Search search;
      search.shared = &shared;
      search.id = s;
      std::vector<double> x = spec.starts[static_cast<size_t>(s)];
      const unsigned dim = static_cast<unsigned>(x.size());
      if (dim == 0) {
        search.At(0, nullptr);
        results[static_cast<size_t>(s)] = "NO_PARAMETERS";
        continue;
      }
      try {
        nlopt::opt opt(algo, dim);
        search.opt = &opt;
        opt.set_lower_bounds(std::vector<double>(dim, 0.0));
        opt.set_upper_bounds(std::vector<double>(dim, 1.0));
        opt.set_min_objective(&Search::Objective, &search);
        if (spec.algorithm == "cobyla") opt.add_inequality_constraint(&Search::Constraint, &search, 1e-6);
        opt.set_maxeval(std::max(1, spec.budgets[static_cast<size_t>(s)]));
        opt.set_xtol_rel(spec.xtol_rel);
        opt.set_initial_step(spec.initial_step);
        double f = 0.0;
        results[static_cast<size_t>(s)] = ResultName(opt.optimize(x, f));
      } catch (const nlopt::forced_stop&) {
        results[static_cast<size_t>(s)] = "FORCED_STOP";
      } catch (const nlopt::roundoff_limited&) {
        results[static_cast<size_t>(s)] = "ROUNDOFF_LIMITED";
      } catch (const std::exception& e) {
        shared.Fail(Status::Internal(std::string("NLopt: ") + e.what()));
        return;
      }
    }
  };
  const int concurrent = std::max(1, std::min(searches, spec.threads));
  RunOnThreads(concurrent, {}, [&](int) { worker(); });  // a refused thread never ends the process
  if (!shared.first_error.ok()) return shared.first_error;
  if (shared.cancelled.load() || (spec.cancel != nullptr && spec.cancel->load())) {
    return Status::Cancelled("search cancelled");
  }
  return results;
}

}  // namespace hevcal::optimize
