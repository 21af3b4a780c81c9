// Bounded derivative-free local searches with NLopt, several at once: the machinery that
// the calibration optimizer (calibration_optimizer.h) and the strategy calibration
// (strategy_calibration.h) share.
//
// Every search runs in the unit cube [0, 1]^dim (callers scale their coordinates with
// ToUnit/FromUnit, log-scaled where a coordinate spans orders of magnitude) from its own
// start point with its own evaluation budget. Algorithms: "cobyla" (the default; takes the
// evaluation's constraint as an inequality constraint, feasible when ≤ 0), "sbplx",
// "neldermead", "bobyqa" (no constraints: the caller adds a penalty to the objective).
// COBYLA asks for the constraint at the point whose objective it just asked for; each point
// is evaluated once. A dimension of 0 evaluates the start once ("NO_PARAMETERS").
//
// Searches run concurrently on up to `threads` std::threads (at least one, the caller's);
// evaluate(search, x) is called from those threads — never concurrently for one search.
// An evaluation error stops every search and is returned; a kCancelled error, or the
// cancel flag, stops them and RunLocalSearches returns kCancelled. NLopt's C++ wrapper
// reports through exceptions; they are caught here and become Status or a result name.
//
// RunLocalSearches is thread-safe (it only reads its arguments).
#ifndef HEVCAL_SERVER_OPTIMIZE_LOCAL_SEARCH_H_
#define HEVCAL_SERVER_OPTIMIZE_LOCAL_SEARCH_H_

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "core/status.h"

namespace hevcal::optimize {

// One coordinate's bounds, in the caller's units. Plain data.
struct SearchBounds {
  double lo = 0.0;
  double hi = 1.0;
  bool log_scale = false;  // needs lo > 0
};
// v clamped to the bounds and mapped to [0, 1] (log-linearly when log_scale), and back.
double ToUnit(const SearchBounds& b, double v);
double FromUnit(const SearchBounds& b, double u);

// Whether `name` is one of the algorithms above.
bool IsKnownAlgorithm(const std::string& name);
inline constexpr const char* kAlgorithmNames = "cobyla, sbplx, neldermead, bobyqa";

// What one evaluation found.
struct PointValue {
  double objective = 0.0;    // minimized
  double constraint = 0.0;   // feasible when ≤ 0 (COBYLA only)
};

// Plain data.
struct LocalSearchSpec {
  std::string algorithm = "cobyla";
  std::vector<std::vector<double>> starts;  // one per search, each in [0, 1]^dim
  std::vector<int> budgets;                 // evaluations per search (≥ 1), one per start
  double initial_step = 0.15;               // in unit coordinates
  double xtol_rel = 1e-4;
  int threads = 1;                          // searches run at once
  const std::atomic<bool>* cancel = nullptr;
};

using PointEvaluator = std::function<Result<PointValue>(int search, const std::vector<double>& x)>;

// NLopt's result per search: "SUCCESS", "XTOL_REACHED", "FTOL_REACHED",
// "MAXEVAL_REACHED", "ROUNDOFF_LIMITED", "FORCED_STOP", "NO_PARAMETERS", "FAILURE".
Result<std::vector<std::string>> RunLocalSearches(const LocalSearchSpec& spec, const PointEvaluator& evaluate);

}  // namespace hevcal::optimize

#endif  // HEVCAL_SERVER_OPTIMIZE_LOCAL_SEARCH_H_
