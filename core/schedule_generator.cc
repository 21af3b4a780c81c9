#include "core/schedule_generator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/limits.h"
#include "core/table.h"
#include "core/units.h"

namespace hevcal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Per (speed, gear): what the search needs that does not depend on APP or SOC.
struct GearPoint {
  bool speed_valid = false;
  double eval_radps = 0.0;     // engine speed the map is read at
  double wot_nm = 0.0;         // WOT torque at eval_radps
  double wot_wheel_nm = 0.0;   // Vehicle::EngineWotAtWheel (0 when not speed-valid)
  double out_to_engine = 0.0;  // 1 / (G_k·η_k)
};

// (v, f) strictly better than (v0, f0): fewer violations, then more fitness.
bool Better(int v, double f, int v0, double f0) { return v < v0 || (v == v0 && f > f0); }

// Everything precomputed for one vehicle and grid; one instance per GenerateSchedule call.
// Thread-compatible.
class Search {
 public:
  Search(const Vehicle& vehicle, const GenerationParams& params)
      : vehicle_(vehicle), params_(params), engine_(vehicle.engine()) {
    n_app_ = params.app.size();
    n_speed_ = params.speed_mps.size();
    gears_ = static_cast<size_t>(vehicle.gear_count());
    const Axis& torque_axis = engine_.torque_axis();
    n_torque_ = static_cast<size_t>(torque_axis.size());
    lhv_ = engine_.lhv_j_per_g();
    inv_pl_max_ = 1.0 / engine_.max_power_loss_w();

    points_.resize(n_speed_ * gears_);
    fuel_rows_.resize(n_speed_ * gears_ * n_torque_);
    t_wmax_.resize(n_speed_);
    motor_max_wheel_.resize(n_speed_);
    wheel_to_output_.resize(n_speed_);
    for (size_t i = 0; i < n_speed_; ++i) {
      const double v = params.speed_mps[i];
      motor_max_wheel_[i] = vehicle.MotorMaxAtWheel(v);
      // The same expression as Vehicle::MaxWheelTorque, so that at APP = 1 the best gear's
      // V_T compares a number with itself.
      double best = 0.0;
      for (size_t k = 0; k < gears_; ++k) {
        const int gear = static_cast<int>(k) + 1;
        GearPoint& g = points_[i * gears_ + k];
        g.speed_valid = vehicle.EngineSpeedValid(v, gear);
        g.eval_radps = vehicle.EngineEvalSpeed(v, gear);
        g.wot_nm = engine_.MaxTorque(g.eval_radps);
        g.wot_wheel_nm = vehicle.EngineWotAtWheel(v, gear);
        g.out_to_engine = 1.0 / (vehicle.gear_ratio(gear) * vehicle.gear_efficiency(gear));
        best = std::max(best, g.wot_wheel_nm);
        const Axis::Cell cw = engine_.speed_axis().Locate(g.eval_radps);
        double* row = &fuel_rows_[(i * gears_ + k) * n_torque_];
        const Table2D& fuel = engine_.fuel_table();
        for (size_t j = 0; j < n_torque_; ++j) {
          const double a = fuel.At(cw.lo, static_cast<int>(j));
          const double b = fuel.At(cw.hi, static_cast<int>(j));
          row[j] = a + cw.frac * (b - a);
        }
      }
      t_wmax_[i] = best + motor_max_wheel_[i];
      wheel_to_output_[i] = 1.0 / (vehicle.final_drive() * vehicle.final_drive_efficiency());
    }
    motor_out_.resize(n_speed_);
    motor_wheel_.resize(n_speed_);
    fitness_.resize(n_speed_ * gears_);
    violations_.resize(n_speed_ * gears_);
    dp_f_.resize(n_speed_ * gears_);
    dp_v_.resize(n_speed_ * gears_);
  }

  size_t n_app() const { return n_app_; }
  size_t n_speed() const { return n_speed_; }

  // Sets the motor commitment of a layer: T_m per speed from the sigmoid at `soc`.
  void SetLayer(double soc) {
    const double d = soc - params_.soc_target;
    const double i_min_a = params_.current_saturation_a * std::tanh(d / params_.soc_sigma);
    const double p_el_w = i_min_a * vehicle_.battery().nominal_v();
    for (size_t i = 0; i < n_speed_; ++i) {
      double tm = 0.0;
      if (p_el_w != 0.0) {
        const double wm = vehicle_.MotorSpeed(params_.speed_mps[i]);
        tm = vehicle_.motor().TorqueForElectricalPower(wm, p_el_w);
      }
      motor_out_[i] = vehicle_.MotorToOutput(tm);
      // MODEL.md §1's wheel referral: the motor's output-shaft torque times FD·η_FD, in
      // both directions.
      motor_wheel_[i] = motor_out_[i] * vehicle_.final_drive() * vehicle_.final_drive_efficiency();
    }
  }

  // Evaluates every gear at one cell of the current layer: fitness[k] (Eq 11; 0 where
  // not valid) and violations[k] (0 valid, 1 not torque-valid, 2 not speed-valid; the
  // fallback gear of a cell with no valid gear counts 0). Returns the Eq 12 gear.
  int EvaluateCell(size_t j, size_t i, double* fitness, int* violations) const {
    const double t_d = params_.app[j] * t_wmax_[i];
    const double t_required = t_d + std::max(0.0, -motor_wheel_[i]);
    const double t_out = std::max(0.0, t_d * wheel_to_output_[i] - motor_out_[i]);
    const double limit = motor_max_wheel_[i];
    const GearPoint* g = &points_[i * gears_];
    const double* rows = &fuel_rows_[i * gears_ * n_torque_];
    const Axis& torque_axis = engine_.torque_axis();
    int best = 0;
    double best_f = 0.0;
    int lowest_speed_valid = 0;
    for (size_t k = 0; k < gears_; ++k) {
      fitness[k] = 0.0;
      if (!g[k].speed_valid) {
        violations[k] = 2;
        continue;
      }
      if (lowest_speed_valid == 0) lowest_speed_valid = static_cast<int>(k) + 1;
      if (!(g[k].wot_wheel_nm + limit >= t_required)) {
        violations[k] = 1;
        continue;
      }
      violations[k] = 0;
      const double te = std::min(t_out * g[k].out_to_engine, g[k].wot_nm);
      const Axis::Cell ct = torque_axis.Locate(te);
      const double* row = rows + k * n_torque_;
      const double fuel_w = (row[ct.lo] + ct.frac * (row[ct.hi] - row[ct.lo])) * lhv_;
      const double p_w = te * g[k].eval_radps;
      const double eta = (te > 0 && fuel_w > 0) ? p_w / fuel_w : 0.0;
      const double f = params_.weight_efficiency * eta +
                       params_.weight_power_loss * (1.0 - (fuel_w - p_w) * inv_pl_max_);
      fitness[k] = f;
      if (best == 0 || f >= best_f) {
        best = static_cast<int>(k) + 1;
        best_f = f;
      }
    }
    if (best != 0) return best;
    const int fallback = lowest_speed_valid != 0 ? lowest_speed_valid : static_cast<int>(gears_);
    violations[fallback - 1] = 0;
    return fallback;
  }

  // Eq 12 for a whole APP row into raw[speed]; fills the row's score buffers.
  void EvaluateRow(size_t j, int* raw) {
    for (size_t i = 0; i < n_speed_; ++i) {
      raw[i] = EvaluateCell(j, i, &fitness_[i * gears_], &violations_[i * gears_]);
    }
  }

  // The monotone row of the last EvaluateRow (see the header): a non-decreasing gear
  // sequence minimizing the summed violations, then maximizing the summed fitness; ties
  // go to the higher gear, decided from the highest speed down.
  void MonotoneRow(int* out) {
    for (size_t i = 0; i < n_speed_; ++i) {
      int run_v = 0;
      double run_f = 0.0;
      bool have = false;
      for (size_t k = 0; k < gears_; ++k) {
        const size_t at = i * gears_ + k;
        if (i > 0) {
          const size_t prev = at - gears_;
          if (!have || Better(dp_v_[prev], dp_f_[prev], run_v, run_f)) {
            run_v = dp_v_[prev];
            run_f = dp_f_[prev];
            have = true;
          }
        }
        dp_v_[at] = run_v + violations_[at];
        dp_f_[at] = run_f + fitness_[at];
      }
    }
    size_t limit = gears_;  // gears 0..limit-1 allowed (0-based)
    for (size_t i = n_speed_; i-- > 0;) {
      size_t best = 0;
      for (size_t k = 1; k < limit; ++k) {
        const size_t a = i * gears_ + k;
        const size_t b = i * gears_ + best;
        if (!Better(dp_v_[b], dp_f_[b], dp_v_[a], dp_f_[a])) best = k;
      }
      out[i] = static_cast<int>(best) + 1;
      limit = best + 1;
    }
  }

 private:
  const Vehicle& vehicle_;
  const GenerationParams& params_;
  const EngineModel& engine_;
  size_t n_app_ = 0;
  size_t n_speed_ = 0;
  size_t gears_ = 0;
  size_t n_torque_ = 0;
  double lhv_ = 0.0;
  double inv_pl_max_ = 0.0;
  std::vector<GearPoint> points_;     // [speed][gear]
  std::vector<double> fuel_rows_;     // [speed][gear][torque breakpoint], g/s
  std::vector<double> t_wmax_;        // [speed] T_W,max
  std::vector<double> motor_max_wheel_;
  std::vector<double> wheel_to_output_;
  std::vector<double> motor_out_;     // [speed] T_m at the output shaft, current layer
  std::vector<double> motor_wheel_;   // [speed] T_m,W, current layer
  std::vector<double> fitness_;       // [speed][gear], current row
  std::vector<int> violations_;       // [speed][gear], current row
  std::vector<double> dp_f_;          // [speed][gear] best summed fitness up to here
  std::vector<int> dp_v_;             // [speed][gear] least summed violations up to here
};

Status CheckGrid(std::string_view pointer, const std::vector<double>& points, double lo, double hi,
                 bool hi_inclusive) {
  HEVCAL_ASSIGN_OR_RETURN(Axis axis, Axis::Create(pointer, points));
  (void)axis;
  return CheckRange(pointer, points, lo, hi, true, hi_inclusive);
}

// Speed (m/s) at which gear k turns the engine at `engine_radps`.
double SpeedAtEngine(const Vehicle& vehicle, int k, double engine_radps) {
  return vehicle.SpeedAtEngineSpeed(engine_radps, k);
}

using LayerMap = std::vector<std::vector<int>>;        // [app][speed]
using LayerLines = std::vector<std::vector<double>>;   // [pair][app], NaN = never

// Least-squares non-decreasing fit by pooling adjacent violators. A NaN (never) reads as
// `never_mps` (just beyond the speed grid) for the fit; a fitted value above `top_mps`
// (the grid's top speed) is never again.
void IsotonicNonDecreasing(std::vector<double>* y, double top_mps, double never_mps) {
  struct Block {
    double sum = 0.0;
    int count = 0;
    double Mean() const { return sum / count; }
  };
  std::vector<Block> blocks;
  blocks.reserve(y->size());
  for (double x : *y) {
    blocks.push_back({std::isnan(x) ? never_mps : x, 1});
    while (blocks.size() >= 2 && blocks[blocks.size() - 2].Mean() > blocks.back().Mean()) {
      const Block b = blocks.back();
      blocks.pop_back();
      blocks.back().sum += b.sum;
      blocks.back().count += b.count;
    }
  }
  size_t i = 0;
  for (const Block& b : blocks) {
    const double m = b.Mean() > top_mps ? kNaN : b.Mean();
    for (int c = 0; c < b.count; ++c) (*y)[i++] = m;
  }
}

// The islands of a layer map (see the header): regions of at most max_cells cells whose
// neighbours all carry one other gear take that gear. Marks the rows it changes.
void RemoveIslands(LayerMap* map, int max_cells, std::vector<char>* changed_rows) {
  const int rows = static_cast<int>(map->size());
  if (rows == 0 || max_cells <= 0) return;
  const int cols = static_cast<int>((*map)[0].size());
  std::vector<int> label(static_cast<size_t>(rows * cols));
  std::vector<int> cells;
  std::vector<int> stack;
  for (int pass = 0; pass < 16; ++pass) {
    bool any = false;
    std::fill(label.begin(), label.end(), -1);
    int next = 0;
    for (int start = 0; start < rows * cols; ++start) {
      if (label[static_cast<size_t>(start)] >= 0) continue;
      const int gear = (*map)[static_cast<size_t>(start / cols)][static_cast<size_t>(start % cols)];
      cells.clear();
      stack.assign(1, start);
      label[static_cast<size_t>(start)] = next;
      int neighbour = 0;  // 0 none yet, -1 several
      while (!stack.empty()) {
        const int c = stack.back();
        stack.pop_back();
        cells.push_back(c);
        const int r = c / cols;
        const int q = c % cols;
        const int nb[4][2] = {{r - 1, q}, {r + 1, q}, {r, q - 1}, {r, q + 1}};
        for (const auto& n : nb) {
          if (n[0] < 0 || n[0] >= rows || n[1] < 0 || n[1] >= cols) continue;
          const int id = n[0] * cols + n[1];
          const int g = (*map)[static_cast<size_t>(n[0])][static_cast<size_t>(n[1])];
          if (g == gear) {
            if (label[static_cast<size_t>(id)] < 0) {
              label[static_cast<size_t>(id)] = next;
              stack.push_back(id);
            }
          } else if (neighbour == 0) {
            neighbour = g;
          } else if (neighbour != g) {
            neighbour = -1;
          }
        }
      }
      ++next;
      if (neighbour > 0 && static_cast<int>(cells.size()) <= max_cells) {
        for (int c : cells) {
          (*map)[static_cast<size_t>(c / cols)][static_cast<size_t>(c % cols)] = neighbour;
          (*changed_rows)[static_cast<size_t>(c / cols)] = 1;
        }
        any = true;
      }
    }
    if (!any) return;
  }
}

bool HasIsland(const LayerMap& map, int max_cells) {
  LayerMap copy = map;
  std::vector<char> changed(map.size(), 0);
  RemoveIslands(&copy, max_cells, &changed);
  return std::find(changed.begin(), changed.end(), 1) != changed.end();
}

// Steps 2–5 of the header's shaping on the upshift lines of one layer; writes the
// downshift lines.
void ShapeLines(const Vehicle& vehicle, const GenerationParams& params, LayerLines* up, LayerLines* dn) {
  const ShapingParams& sp = params.shaping;
  const int gears = vehicle.gear_count();
  const double gap = std::max(params.hysteresis_mps, sp.min_gap_mps);
  if (sp.monotone_in_app) {
    const std::vector<double>& v = params.speed_mps;
    const double top = v.back();
    const double never = top + (v.size() > 1 ? top - v[v.size() - 2] : 1.0);
    for (auto& line : *up) IsotonicNonDecreasing(&line, top, never);
  }
  const size_t n_app = up->empty() ? 0 : (*up)[0].size();
  if (sp.ordered_pairs) {
    for (size_t k = 1; k < up->size(); ++k) {
      for (size_t j = 0; j < n_app; ++j) {
        const double below = (*up)[k - 1][j];
        double& x = (*up)[k][j];
        if (std::isnan(below)) {
          x = kNaN;
        } else if (!std::isnan(x)) {
          x = std::max(x, below);
        }
      }
    }
  }
  dn->assign(up->size(), std::vector<double>(n_app, kNaN));
  for (int k = 1; k < gears; ++k) {
    const double v_min_next = SpeedAtEngine(vehicle, k + 1, vehicle.engine().min_radps());
    const double v_max_k = SpeedAtEngine(vehicle, k, vehicle.engine().max_radps());
    for (size_t j = 0; j < n_app; ++j) {
      double& u = (*up)[static_cast<size_t>(k - 1)][j];
      if (std::isnan(u)) continue;
      u = std::min(std::max(u, v_min_next + gap), v_max_k);
      (*dn)[static_cast<size_t>(k - 1)][j] = std::max(u - gap, std::min(v_min_next, u - sp.min_gap_mps));
    }
  }
}

// Step 6: the gear map the lines imply on the speed grid.
LayerMap MapFromLines(const LayerLines& up, const std::vector<double>& speed_mps, size_t n_app) {
  LayerMap map(n_app, std::vector<int>(speed_mps.size(), 1));
  for (size_t j = 0; j < n_app; ++j) {
    for (size_t i = 0; i < speed_mps.size(); ++i) {
      int g = 1;
      for (const auto& line : up) {
        if (!std::isnan(line[j]) && line[j] <= speed_mps[i]) ++g;
      }
      map[j][i] = g;
    }
  }
  return map;
}

// Shapes one layer in place: `map` (the monotone rows) and `up` (their upshift lines) in,
// the shaped map and lines out.
void ShapeLayer(const Vehicle& vehicle, const GenerationParams& params, LayerMap* map, LayerLines* up,
                LayerLines* dn) {
  const ShapingParams& sp = params.shaping;
  const size_t n_app = map->size();
  for (int iteration = 0; iteration < 4; ++iteration) {
    std::vector<char> changed(n_app, 0);
    RemoveIslands(map, sp.max_island_cells, &changed);
    for (size_t j = 0; j < n_app; ++j) {
      if (!changed[j]) continue;
      const RowShiftLines lines = LinesFromGearRow(vehicle, params.speed_mps, (*map)[j], params.hysteresis_mps);
      for (size_t k = 0; k < up->size(); ++k) (*up)[k][j] = lines.up_mps[k];
    }
    ShapeLines(vehicle, params, up, dn);
    *map = MapFromLines(*up, params.speed_mps, n_app);
    if (!HasIsland(*map, sp.max_island_cells)) return;
  }
}

}  // namespace

std::vector<double> UniformGrid(double lo, double hi, double step) {
  std::vector<double> out;
  if (!(step > 0) || !(hi >= lo)) return out;
  const double n = std::floor((hi - lo) / step + 1e-9);
  for (int i = 0; i <= static_cast<int>(n); ++i) out.push_back(lo + step * i);
  return out;
}

std::vector<double> DefaultAppGrid() {
  std::vector<double> out = UniformGrid(0.0, 100.0, 2.0);
  for (double& x : out) x = units::PctToFraction(x);
  return out;
}

std::vector<double> SocLayersAround(double soc_target) {
  std::vector<double> layers;
  // In % and back, so that 35 % gives exactly the literals 0.30, 0.32, ... of the default.
  for (double offset_pct : {-5.0, -3.0, -1.0, 0.0, 1.0, 3.0, 5.0}) {
    layers.push_back((soc_target * 100.0 + offset_pct) / 100.0);
  }
  return layers;
}

void MoveSocTarget(GenerationParams* p, double soc_target) {
  if (p->soc_layers == SocLayersAround(p->soc_target)) p->soc_layers = SocLayersAround(soc_target);
  p->soc_target = soc_target;
}

std::vector<double> DefaultSpeedGrid() {
  std::vector<double> out = UniformGrid(0.0, 131.25, 3.125);
  for (double& x : out) x = units::KphToMps(x);
  return out;
}

Status ValidateGenerationParams(const GenerationParams& p) {
  // Every field is checked: a form with several wrong parameters hears of all of them.
  Status status;
  status.Update(CheckGrid("/app_pct", p.app, 0.0, 1.0, true));
  status.Update(CheckGrid("/speed_kph", p.speed_mps, 0.0, 200.0, true));
  const Status efficiency = CheckScalar("/weight_efficiency", p.weight_efficiency, 0, 1e6);
  const Status power_loss = CheckScalar("/weight_power_loss", p.weight_power_loss, 0, 1e6);
  status.Update(efficiency);
  status.Update(power_loss);
  if (efficiency.ok() && power_loss.ok() && !(p.weight_efficiency + p.weight_power_loss > 0)) {
    status.Update(Status::FieldError("/weight_efficiency", "weight_efficiency + weight_power_loss must be > 0"));
  }
  status.Update(CheckScalar("/hysteresis_kph", p.hysteresis_mps, 0, 100));
  status.Update(CheckGrid("/soc_pct", p.soc_layers, 0.0, 1.0, true));
  status.Update(CheckScheduleSize(1, p.app.size(), p.speed_mps.size()));
  status.Update(CheckLimit("/soc_pct", &Limits::soc_layers, static_cast<double>(p.soc_layers.size())));
  status.Update(CheckScalar("/soc_target_pct", p.soc_target, 0, 1, false, false));
  status.Update(CheckScalar("/current_saturation_a", p.current_saturation_a, 0, 1e4));
  status.Update(CheckScalar("/soc_sigma_pct", p.soc_sigma, 0, 1, false, true));
  status.Update(CheckScalar("/shaping/min_gap_kph", p.shaping.min_gap_mps, 0, 100));
  if (p.shaping.max_island_cells < 0 || p.shaping.max_island_cells > 10000) {
    status.Update(Status::FieldError("/shaping/max_island_cells", "must be from 0 to 10000"));
  }
  return status;
}

RowShiftLines LinesFromGearRow(const Vehicle& vehicle, const std::vector<double>& speed_mps,
                               const std::vector<int>& raw_row, double hysteresis_mps) {
  const int gears = vehicle.gear_count();
  RowShiftLines out;
  out.gears = raw_row;
  for (size_t i = out.gears.size(); i-- > 1;) {
    out.gears[i - 1] = std::min(out.gears[i - 1], out.gears[i]);
  }
  out.up_mps.assign(static_cast<size_t>(gears - 1), kNaN);
  out.dn_mps.assign(static_cast<size_t>(gears - 1), kNaN);
  const double max_radps = vehicle.engine().max_radps();
  const double min_radps = vehicle.engine().min_radps();
  size_t i = 0;
  for (int k = 1; k < gears; ++k) {
    // The row is monotone, so the first index with gear ≥ k+1 is where it stays ≥ k+1.
    while (i < out.gears.size() && out.gears[i] < k + 1) ++i;
    if (i == out.gears.size()) break;
    const double v_max_k = SpeedAtEngine(vehicle, k, max_radps);
    const double v_min_next = SpeedAtEngine(vehicle, k + 1, min_radps);
    const double up = std::min(speed_mps[i], v_max_k);
    double dn = std::min(up - hysteresis_mps, v_max_k);
    if (dn < v_min_next && v_min_next < up) dn = v_min_next;
    out.up_mps[static_cast<size_t>(k - 1)] = up;
    out.dn_mps[static_cast<size_t>(k - 1)] = dn;
  }
  return out;
}

Result<std::vector<std::vector<int>>> SearchGearMap(const Vehicle& vehicle, const GenerationParams& params,
                                                    double soc) {
  HEVCAL_RETURN_IF_ERROR(ValidateGenerationParams(params));
  Search search(vehicle, params);
  search.SetLayer(soc);
  std::vector<std::vector<int>> map(search.n_app(), std::vector<int>(search.n_speed()));
  for (size_t j = 0; j < search.n_app(); ++j) search.EvaluateRow(j, map[j].data());
  return map;
}

Status CheckGenerationSize(const GenerationParams& params, bool soc_dependent) {
  HEVCAL_RETURN_IF_ERROR(ValidateGenerationParams(params));
  return CheckScheduleSize(soc_dependent ? params.soc_layers.size() : 1, params.app.size(), params.speed_mps.size());
}

Result<ShiftSchedule> GenerateSchedule(const Vehicle& vehicle, const GenerationParams& params,
                                       bool soc_dependent, const GenerationControl& control) {
  HEVCAL_RETURN_IF_ERROR(CheckGenerationSize(params, soc_dependent));
  Search search(vehicle, params);
  ShiftSchedule s;
  s.soc_dependent = soc_dependent;
  s.gears = vehicle.gear_count();
  s.app = params.app;
  s.speed_mps = params.speed_mps;
  s.soc = soc_dependent ? params.soc_layers : std::vector<double>{params.soc_target};
  const size_t layers = s.soc.size();
  const size_t pairs = static_cast<size_t>(s.gears - 1);
  s.gear_map.assign(layers, {});
  s.upshift_mps.assign(layers, LayerLines(pairs, std::vector<double>(search.n_app())));
  s.downshift_mps = s.upshift_mps;
  RawSchedule raw_schedule;
  raw_schedule.gear_map.assign(layers, {});
  std::vector<int> raw(search.n_speed());
  const double total_rows = static_cast<double>(layers * search.n_app());
  for (size_t l = 0; l < layers; ++l) {
    search.SetLayer(soc_dependent ? s.soc[l] : params.soc_target);
    s.gear_map[l].reserve(search.n_app());
    raw_schedule.gear_map[l].reserve(search.n_app());
    for (size_t j = 0; j < search.n_app(); ++j) {
      if (control.cancel != nullptr && control.cancel->load(std::memory_order_relaxed)) {
        return Status::Cancelled("schedule generation cancelled");
      }
      search.EvaluateRow(j, raw.data());
      raw_schedule.gear_map[l].push_back(raw);
      search.MonotoneRow(raw.data());
      RowShiftLines lines = LinesFromGearRow(vehicle, params.speed_mps, raw, params.hysteresis_mps);
      for (size_t k = 0; k < pairs; ++k) {
        s.upshift_mps[l][k][j] = lines.up_mps[k];
        s.downshift_mps[l][k][j] = lines.dn_mps[k];
      }
      s.gear_map[l].push_back(std::move(lines.gears));
      if (control.progress) control.progress(static_cast<double>(l * search.n_app() + j + 1) / total_rows);
    }
  }
  raw_schedule.upshift_mps = s.upshift_mps;
  raw_schedule.downshift_mps = s.downshift_mps;
  if (params.shaping.enabled) {
    for (size_t l = 0; l < layers; ++l) ShapeLayer(vehicle, params, &s.gear_map[l], &s.upshift_mps[l], &s.downshift_mps[l]);
  }
  s.raw = std::move(raw_schedule);
  return s;
}

std::vector<ShapingViolation> FindShapingViolations(const ShiftSchedule& s, const Vehicle* vehicle,
                                                   const ShapingParams& shaping) {
  constexpr double kTol = 1e-9;
  using Of = SchedulePoint::Of;
  using Kind = ShapingViolation::Kind;
  auto kph = [](double v) { return std::isnan(v) ? std::string("never") : FormatNumber(units::MpsToKph(v)) + " km/h"; };
  auto app = [&](size_t j) { return FormatNumber(units::FractionToPct(s.app[j])) + " % APP"; };
  auto pair = [](size_t k) { return std::to_string(k + 1) + "→" + std::to_string(k + 2); };
  auto later = [](double a, double b) {  // b < a, NaN = +∞
    if (std::isnan(b)) return false;
    return std::isnan(a) || b < a - kTol;
  };
  auto at = [](std::string_view field, size_t l, size_t a, size_t b) {
    return std::string(field) + std::to_string(l) + "/" + std::to_string(a) + "/" + std::to_string(b);
  };
  std::vector<ShapingViolation> out;
  auto add = [&](Kind kind, std::string pointer, std::string message, std::vector<SchedulePoint> points) {
    out.push_back({kind, std::move(pointer), std::move(message), std::move(points), 0.0});
  };
  const double lo = vehicle ? vehicle->engine().min_radps() * (1 - 1e-9) : 0.0;  // survives the JSON round trip
  const double hi = vehicle ? vehicle->engine().max_radps() * (1 + 1e-9) : 0.0;
  for (size_t l = 0; l < s.soc.size(); ++l) {
    for (size_t j = 0; j < s.app.size() && vehicle != nullptr; ++j) {
      for (size_t i = 0; i < s.speed_mps.size(); ++i) {
        const int g = s.gear_map[l][j][i];
        const double w = vehicle->EngineSpeed(s.speed_mps[i], g);
        if (w > hi || (g > 1 && w < lo)) {
          add(Kind::kCellEngineSpeed, at("/gear_map/", l, j, i),
              "gear " + std::to_string(g) + " at " + app(j) + ", " + kph(s.speed_mps[i]) + " turns the engine at " +
                  FormatNumber(units::RadpsToRpm(w)) + " rpm, outside its speed range",
              {{Of::kGearMap, l, j, i}});
          out.back().engine_rpm = units::RadpsToRpm(w);
        }
      }
      for (size_t k = 0; k < s.upshift_mps[l].size(); ++k) {
        const int gear = static_cast<int>(k) + 1;
        for (const bool is_up : {true, false}) {
          const double v = (is_up ? s.upshift_mps : s.downshift_mps)[l][k][j];
          if (std::isnan(v)) continue;
          const double w_low = vehicle->EngineSpeed(v, gear);
          const double w_high = vehicle->EngineSpeed(v, gear + 1);
          if (w_low > hi || w_high < lo) {
            add(Kind::kLineEngineSpeed, at(is_up ? "/upshift_kph/" : "/downshift_kph/", l, k, j),
                std::string(is_up ? "upshift " : "downshift ") + pair(k) + " at " + kph(v) + " (" + app(j) +
                    ") leaves the engine's speed range in gear " + std::to_string(gear) + " or " +
                    std::to_string(gear + 1),
                {{is_up ? Of::kUpshift : Of::kDownshift, l, k, j}});
            out.back().engine_rpm = units::RadpsToRpm(w_low > hi ? w_low : w_high);
          }
        }
      }
    }
    for (const auto* lines : {&s.upshift_mps, &s.downshift_mps}) {
      const bool is_up = lines == &s.upshift_mps;
      const Of of = is_up ? Of::kUpshift : Of::kDownshift;
      const std::string field = is_up ? "/upshift_kph/" : "/downshift_kph/";
      const std::string what = is_up ? "upshift " : "downshift ";
      const LayerLines& layer = (*lines)[l];
      for (size_t k = 0; k < layer.size(); ++k) {
        for (size_t j = 0; j < s.app.size(); ++j) {
          if (shaping.monotone_in_app && j > 0 && later(layer[k][j - 1], layer[k][j])) {
            add(Kind::kFallsInApp, at(field, l, k, j),
                what + pair(k) + " falls from " + kph(layer[k][j - 1]) + " at " + app(j - 1) + " to " +
                    kph(layer[k][j]) + " at " + app(j),
                {{of, l, k, j}, {of, l, k, j - 1}});
          }
          if (shaping.ordered_pairs && k > 0 && later(layer[k - 1][j], layer[k][j])) {
            add(Kind::kPairsOutOfOrder, at(field, l, k, j),
                what + pair(k) + " at " + kph(layer[k][j]) + " comes before " + what + pair(k - 1) + " at " +
                    kph(layer[k - 1][j]) + " (" + app(j) + ")",
                {{of, l, k, j}, {of, l, k - 1, j}});
          }
        }
      }
    }
    for (size_t k = 0; k < s.upshift_mps[l].size(); ++k) {
      for (size_t j = 0; j < s.app.size(); ++j) {
        const double up = s.upshift_mps[l][k][j];
        const double dn = s.downshift_mps[l][k][j];
        const std::vector<SchedulePoint> both = {{Of::kDownshift, l, k, j}, {Of::kUpshift, l, k, j}};
        if (std::isnan(up) != std::isnan(dn)) {
          add(Kind::kNeverMismatch, at("/downshift_kph/", l, k, j),
              "pair " + pair(k) + " at " + app(j) + ": upshift " + kph(up) + " but downshift " + kph(dn), both);
        } else if (!std::isnan(up) && up - dn < shaping.min_gap_mps - kTol) {
          add(Kind::kGapTooSmall, at("/downshift_kph/", l, k, j),
              "pair " + pair(k) + " at " + app(j) + ": downshift " + kph(dn) + " is only " +
                  FormatNumber(units::MpsToKph(up - dn)) + " km/h below the upshift " + kph(up) + " (min_gap_kph " +
                  FormatNumber(units::MpsToKph(shaping.min_gap_mps)) + ")",
              both);
        }
      }
    }
    if (shaping.max_island_cells > 0) {
      LayerMap copy = s.gear_map[l];
      std::vector<char> changed(copy.size(), 0);
      RemoveIslands(&copy, shaping.max_island_cells, &changed);
      for (size_t j = 0; j < copy.size(); ++j) {
        if (!changed[j]) continue;
        for (size_t i = 0; i < copy[j].size(); ++i) {
          if (copy[j][i] != s.gear_map[l][j][i]) {
            add(Kind::kIsland, at("/gear_map/", l, j, i),
                "gear " + std::to_string(s.gear_map[l][j][i]) + " at " + app(j) + ", " + kph(s.speed_mps[i]) +
                    " is an island of at most " + std::to_string(shaping.max_island_cells) + " cells inside gear " +
                    std::to_string(copy[j][i]),
                {{Of::kGearMap, l, j, i}});
            out.back().island_of = copy[j][i];
          }
        }
      }
    }
  }
  return out;
}

Status CheckShapedSchedule(const ShiftSchedule& s, const Vehicle& vehicle, const ShapingParams& shaping) {
  if (s.gears != vehicle.gear_count()) {
    return Status::FieldError("/gears", "the schedule has " + std::to_string(s.gears) + " gears, the vehicle " +
                                            std::to_string(vehicle.gear_count()));
  }
  const std::vector<ShapingViolation> found = FindShapingViolations(s, &vehicle, shaping);
  if (found.empty()) return Status::Ok();
  return Status::FieldError(found.front().pointer, found.front().message);
}

}  // namespace hevcal
