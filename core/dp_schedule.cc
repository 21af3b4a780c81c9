#include "core/dp_schedule.h"

#include <algorithm>
#include <limits>

#include "core/limits.h"

namespace hevcal {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// Scores of a map, [app][speed][gear − 1] flattened.
struct CellScores {
  size_t n_app = 0;
  size_t n_speed = 0;
  int gears = 0;
  std::vector<double> v;
  CellScores(size_t a, size_t s, int k) : n_app(a), n_speed(s), gears(k), v(a * s * static_cast<size_t>(k), 0.0) {}
  double* cell(size_t a, size_t s) { return &v[(a * n_speed + s) * static_cast<size_t>(gears)]; }
  const double* cell(size_t a, size_t s) const { return &v[(a * n_speed + s) * static_cast<size_t>(gears)]; }
};

size_t Nearest(const std::vector<double>& grid, double x) {
  const auto it = std::lower_bound(grid.begin(), grid.end(), x);
  if (it == grid.begin()) return 0;
  if (it == grid.end()) return grid.size() - 1;
  const size_t hi = static_cast<size_t>(it - grid.begin());
  return x - grid[hi - 1] <= grid[hi] - x ? hi - 1 : hi;
}

CellScores Smooth(const CellScores& votes, double neighbour_weight) {
  CellScores out(votes.n_app, votes.n_speed, votes.gears);
  const long na = static_cast<long>(votes.n_app);
  const long ns = static_cast<long>(votes.n_speed);
  for (long a = 0; a < na; ++a) {
    for (long s = 0; s < ns; ++s) {
      double* o = out.cell(static_cast<size_t>(a), static_cast<size_t>(s));
      for (long da = -1; da <= 1; ++da) {
        for (long ds = -1; ds <= 1; ++ds) {
          const long a2 = a + da;
          const long s2 = s + ds;
          if (a2 < 0 || a2 >= na || s2 < 0 || s2 >= ns) continue;
          const double w = da == 0 && ds == 0 ? 1.0 : neighbour_weight;
          const double* in = votes.cell(static_cast<size_t>(a2), static_cast<size_t>(s2));
          for (int k = 0; k < votes.gears; ++k) o[k] += w * in[k];
        }
      }
    }
  }
  return out;
}

// Step 3 of the header comment: the majority gear of every scored cell, the others filled
// from `fallback` when given, else from the nearest scored cell of the row / nearest row.
std::vector<std::vector<int>> MajorityFill(const CellScores& sc, const std::vector<std::vector<int>>* fallback) {
  std::vector<std::vector<int>> gear(sc.n_app, std::vector<int>(sc.n_speed, 0));
  std::vector<char> row_scored(sc.n_app, 0);
  for (size_t a = 0; a < sc.n_app; ++a) {
    for (size_t s = 0; s < sc.n_speed; ++s) {
      const double* c = sc.cell(a, s);
      int best = 0;
      double best_score = 0.0;
      for (int k = 0; k < sc.gears; ++k) {
        if (c[k] > 0.0 && c[k] >= best_score) {
          best_score = c[k];
          best = k + 1;
        }
      }
      gear[a][s] = best;
      if (best > 0) row_scored[a] = 1;
    }
  }
  const std::vector<std::vector<int>> majority = gear;
  for (size_t a = 0; a < sc.n_app; ++a) {
    for (size_t s = 0; s < sc.n_speed; ++s) {
      if (majority[a][s] > 0) continue;
      if (fallback != nullptr) {
        gear[a][s] = (*fallback)[a][s];
        continue;
      }
      if (!row_scored[a]) continue;
      for (size_t d = 1; d < sc.n_speed; ++d) {
        if (s + d < sc.n_speed && majority[a][s + d] > 0) {
          gear[a][s] = majority[a][s + d];
          break;
        }
        if (s >= d && majority[a][s - d] > 0) {
          gear[a][s] = majority[a][s - d];
          break;
        }
      }
    }
  }
  if (fallback == nullptr) {
    const std::vector<std::vector<int>> rows = gear;
    for (size_t a = 0; a < sc.n_app; ++a) {
      if (row_scored[a]) continue;
      for (size_t d = 1; d < sc.n_app; ++d) {
        if (a + d < sc.n_app && row_scored[a + d]) {
          gear[a] = rows[a + d];
          break;
        }
        if (a >= d && row_scored[a - d]) {
          gear[a] = rows[a - d];
          break;
        }
      }
    }
  }
  return gear;
}

// Step 4: the non-decreasing, speed-valid row that maximizes the summed scores.
std::vector<int> MonotoneRow(const Vehicle& vehicle, const std::vector<double>& speed_mps, const CellScores& sc,
                             size_t a, const std::vector<int>& prior, double bonus) {
  const int K = sc.gears;
  const size_t ns = sc.n_speed;
  std::vector<double> best(ns * static_cast<size_t>(K), kNegInf);
  std::vector<int> arg(ns * static_cast<size_t>(K), 0);  // best previous gear for (s, g)
  auto idx = [K](size_t s, int g) { return s * static_cast<size_t>(K) + static_cast<size_t>(g - 1); };
  for (size_t s = 0; s < ns; ++s) {
    bool any = false;
    for (int g = 1; g <= K; ++g) any = any || vehicle.EngineSpeedValid(speed_mps[s], g);
    const double* c = sc.cell(a, s);
    double run_best = kNegInf;
    int run_arg = 0;
    for (int g = 1; g <= K; ++g) {
      if (s > 0 && best[idx(s - 1, g)] >= run_best) {  // prefix max over g' <= g, ties to the higher g'
        run_best = best[idx(s - 1, g)];
        run_arg = g;
      }
      if (any && !vehicle.EngineSpeedValid(speed_mps[s], g)) continue;
      const double own = c[g - 1] + (g == prior[s] ? bonus : 0.0);
      if (s == 0) {
        best[idx(s, g)] = own;
      } else if (run_best > kNegInf) {
        best[idx(s, g)] = own + run_best;
        arg[idx(s, g)] = run_arg;
      }
    }
  }
  std::vector<int> row(ns, 1);
  int g_last = 1;
  double top = kNegInf;
  for (int g = 1; g <= K; ++g) {
    if (best[idx(ns - 1, g)] > kNegInf && best[idx(ns - 1, g)] >= top) {
      top = best[idx(ns - 1, g)];
      g_last = g;
    }
  }
  row[ns - 1] = g_last;
  for (size_t s = ns - 1; s > 0; --s) row[s - 1] = std::max(1, arg[idx(s, row[s])]);
  return row;
}

std::vector<std::vector<int>> BuildMap(const Vehicle& vehicle, const DpScheduleParams& p, const CellScores& votes,
                                       const std::vector<std::vector<int>>* fallback) {
  const CellScores sc = Smooth(votes, p.neighbour_weight);
  const std::vector<std::vector<int>> prior = MajorityFill(sc, fallback);
  const double top = *std::max_element(sc.v.begin(), sc.v.end());
  const double bonus = 1e-9 * (top > 0 ? top : 1.0);
  std::vector<std::vector<int>> map;
  map.reserve(sc.n_app);
  for (size_t a = 0; a < sc.n_app; ++a) map.push_back(MonotoneRow(vehicle, p.speed_mps, sc, a, prior[a], bonus));
  return map;
}

}  // namespace

Status ValidateDpScheduleParams(const DpScheduleParams& p) {
  HEVCAL_RETURN_IF_ERROR(Axis::Create("/app_pct", p.app).status());
  HEVCAL_RETURN_IF_ERROR(CheckRange("/app_pct", p.app, 0, 1));
  HEVCAL_RETURN_IF_ERROR(Axis::Create("/speed_kph", p.speed_mps).status());
  HEVCAL_RETURN_IF_ERROR(CheckRange("/speed_kph", p.speed_mps, 0, 200));
  if (!p.soc_layers.empty()) {
    HEVCAL_RETURN_IF_ERROR(Axis::Create("/soc_pct", p.soc_layers).status());
    HEVCAL_RETURN_IF_ERROR(CheckRange("/soc_pct", p.soc_layers, 0, 1, false, false));
  }
  HEVCAL_RETURN_IF_ERROR(CheckScheduleSize(std::max<std::size_t>(1, p.soc_layers.size()), p.app.size(), p.speed_mps.size()));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/soc_target_pct", p.soc_target, 0, 1, false, false));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/hysteresis_kph", p.hysteresis_mps, 0, 100));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/neighbour_weight", p.neighbour_weight, 0, 1));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/ev_vote_weight", p.ev_vote_weight, 0, 1));
  if (!p.fill_map.empty()) {
    if (p.fill_map.size() != p.app.size()) return Status::FieldError("/fill_map", "needs one row per app_pct point");
    for (size_t a = 0; a < p.fill_map.size(); ++a) {
      if (p.fill_map[a].size() != p.speed_mps.size()) {
        return Status::FieldError("/fill_map/" + std::to_string(a), "needs one gear per speed_kph point");
      }
    }
  }
  return Status::Ok();
}

Result<ShiftSchedule> DpDerivedSchedule(const Vehicle& vehicle, std::span<const GearVote> votes,
                                        const DpScheduleParams& p) {
  HEVCAL_RETURN_IF_ERROR(ValidateDpScheduleParams(p));
  const int K = vehicle.gear_count();
  const size_t na = p.app.size();
  const size_t ns = p.speed_mps.size();
  const size_t layers = p.soc_layers.empty() ? 1 : p.soc_layers.size();
  CellScores all(na, ns, K);
  std::vector<CellScores> by_layer(p.soc_layers.empty() ? 0 : layers, CellScores(na, ns, K));
  double total = 0.0;
  for (const GearVote& v : votes) {
    if (v.gear < 1 || v.gear > K) return Status::FieldError("/votes", "gear " + std::to_string(v.gear) + " is outside 1.." + std::to_string(K));
    const double w = v.dt_s * (v.engine_on ? 1.0 : p.ev_vote_weight);
    if (!(w > 0)) continue;
    const size_t a = Nearest(p.app, v.app);
    const size_t s = Nearest(p.speed_mps, v.speed_mps);
    all.cell(a, s)[v.gear - 1] += w;
    if (!by_layer.empty()) by_layer[Nearest(p.soc_layers, v.soc)].cell(a, s)[v.gear - 1] += w;
    total += w;
  }
  if (!(total > 0)) return Status::FailedPrecondition("the trajectory has no moving step to take gears from");

  ShiftSchedule sched;
  sched.soc_dependent = !p.soc_layers.empty();
  sched.gears = K;
  sched.app = p.app;
  sched.speed_mps = p.speed_mps;
  sched.soc = p.soc_layers.empty() ? std::vector<double>{p.soc_target} : p.soc_layers;
  const std::vector<std::vector<int>> map2d = BuildMap(vehicle, p, all, p.fill_map.empty() ? nullptr : &p.fill_map);
  const size_t pairs = static_cast<size_t>(K - 1);
  sched.upshift_mps.assign(layers, std::vector<std::vector<double>>(pairs, std::vector<double>(na)));
  sched.downshift_mps = sched.upshift_mps;
  sched.gear_map.resize(layers);
  for (size_t l = 0; l < layers; ++l) {
    const std::vector<std::vector<int>> map = by_layer.empty() ? map2d : BuildMap(vehicle, p, by_layer[l], &map2d);
    for (size_t a = 0; a < na; ++a) {
      RowShiftLines lines = LinesFromGearRow(vehicle, p.speed_mps, map[a], p.hysteresis_mps);
      for (size_t k = 0; k < pairs; ++k) {
        sched.upshift_mps[l][k][a] = lines.up_mps[k];
        sched.downshift_mps[l][k][a] = lines.dn_mps[k];
      }
      sched.gear_map[l].push_back(std::move(lines.gears));
    }
  }
  HEVCAL_RETURN_IF_ERROR(ValidateShiftSchedule(sched));
  return sched;
}

}  // namespace hevcal
