// Exhaustive-search shift-schedule generation (MODEL.md §2–3, the paper's Eq 10–12):
// the 2-D (APP × speed) schedule and the SOC-dependent 3-D one (APP × speed × SOC).
//
// For every grid cell (speed v_i, pedal APP_j) and gear k = 1..K:
//   demand       T_D = APP·T_W,max(v) (Vehicle::MaxWheelTorque, the pedal map of §2)
//   V_S          Vehicle::EngineSpeedValid: min_rpm ≤ N_E ≤ max_rpm; gear 1 is valid below
//                min_rpm too (launch slip)
//   V_T          WOT_W(k) + T_m,max,W ≥ T_D + max(0, −T_m,W)     (T_m = 0 in 2-D)
//   engine load  T_E = max(0, T_D − T_m,W) / (G_k·η_k·FD·η_FD), capped at WOT; evaluated
//                at Vehicle::EngineEvalSpeed (min_rpm in gear 1 below it)
//   fitness      F = W_η·η_E + W_PL·(1 − PL_E / PL_E,Max)                  (Eq 11)
//   gear         argmax_k F over V_S ∧ V_T                                  (Eq 12)
// Then each APP row is made non-decreasing in speed and turned into shift lines.
//
// Choices MODEL.md leaves open, pinned here so another implementation can match them:
// - Tie: gears are scanned from 1 up and gear k replaces the best so far when
//   F_k >= F_best in exact floating-point comparison (no epsilon), so equal fitness goes
//   to the higher gear. (Exact ties are real: e.g. an engine speed clamped at the map's
//   edge reads the same fuel in two gears.)
// - No valid gear: the lowest speed-valid gear; when no gear is speed-valid either (every
//   gear above max_rpm), the top gear K (the lowest engine speed).
// - Fuel: bilinear interpolation of fuel_gps, clamped at the map's edges in speed and in
//   torque (T_E = 0 reads the lowest torque column). η_E = T_E·ω/(ṁ_f·LHV) when T_E > 0
//   and ṁ_f > 0, else 0; PL_E = ṁ_f·LHV − T_E·ω; PL_E,Max = EngineModel::max_power_loss_w.
// - Wheel referral (MODEL.md §1): the engine load is computed at the transmission output
//   shaft, T_out = T_D/(FD·η_FD) − T_m·k_m·η_km (motoring) or − T_m·k_m/η_km (generating),
//   T_E = max(0, T_out)/(G_k·η_k) — algebraically MODEL's wheel formula. T_m,W in V_T is
//   MODEL's wheel referral: T_m·k_m·η_km·FD·η_FD motoring, T_m·k_m·FD·η_FD/η_km generating.
// - Monotone rows ("make each row non-decreasing in speed first"): MODEL.md does not say
//   how. Neither a suffix minimum nor a prefix maximum of the raw row is acceptable: on
//   the demo Camaro three raw cells of 6th gear at 125–131 kph in the 20 % row would, by a
//   suffix minimum, put 6th gear (not 8th) over 47–131 kph, and a prefix maximum raises
//   gears into cells where they cannot deliver the demand. hevcal takes, per APP row, the
//   non-decreasing gear sequence that first minimizes the summed violations and then
//   maximizes the summed fitness (dynamic programming over speed × gear, O(speeds·K)):
//   violations per (cell, gear) are 0 for V_S ∧ V_T (and for the fallback gear of a cell
//   with no valid gear), 1 for speed-valid but not torque-valid, 2 for not speed-valid;
//   invalid pairs contribute fitness 0. Sums are accumulated from the lowest speed up.
//   Ties (exactly equal sums) go to the higher gear, decided from the highest speed down
//   (the last cell takes the highest best gear, then each earlier cell the highest best
//   gear not above the next one's). A raw row that is already non-decreasing and has a
//   valid gear in every cell is returned unchanged. The stored gear_map is the monotone
//   one; SearchGearMap returns the raw Eq 12 map.
// - Upshift k→k+1 = min(v_i*, v_max(k)), where v_i* is the lowest grid speed from which
//   the monotone row stays ≥ k+1 and v_max(k) the speed at which gear k reaches max_rpm
//   (so gear k never over-speeds before the upshift fires between grid points). NaN
//   (JSON null) when the row never reaches k+1. No fitness interpolation between grid
//   points.
// - Downshift k+1→k = upshift − hysteresis, lowered to v_max(k) when gear k would exceed
//   max_rpm there, then raised to v_min(k+1) (where gear k+1 reaches min_rpm) when that is
//   still below the upshift, so that in the hysteresis band both gears stay within
//   [min_rpm, max_rpm]. NaN when the upshift is NaN. Always strictly below the upshift
//   when the hysteresis is > 0.
// - 3-D: d = SOC_layer − SOC_target; I_min = I_sat·tanh(d/σ) (positive = discharge);
//   T_m(v) = MotorModel::TorqueForElectricalPower(ω_m, I_min·V_nom) (bisection, clamped to
//   the motor's limits), T_m = 0 at standstill and exactly 0 when I_min = 0. The 2-D
//   schedule is the same computation with T_m ≡ 0, so a layer at the target SOC equals it
//   bit for bit.
// - Driveability shaping (ShapingParams, on by default; the unshaped result is kept in
//   ShiftSchedule::raw), per layer, after the monotone rows:
//   1. Islands: a 4-connected region of one gear of at most max_island_cells cells whose
//      every neighbouring cell carries one and the same other gear (the grid's edge does
//      not shelter it) takes that gear. Rows stay non-decreasing in speed.
//   2. Lines from the rows as above, then each upshift line is made non-decreasing in
//      APP by a least-squares isotonic fit (pool adjacent violators): the smallest change
//      in the L2 sense, neither always raising nor always lowering. A "never" (NaN) counts
//      as one grid step beyond the top grid speed in the fit, and a fitted value above the
//      top grid speed is "never" again: a run of nevers at high APP stays never, a hole of
//      a few nevers amid finite upshifts is filled by its neighbours rather than removing
//      the gear from every higher APP.
//   3. Pairs ordered: UP_{k+1} = max(UP_{k+1}, UP_k) at every APP (NaN stays NaN above).
//   4. Bounds: v_min(k+1) + gap ≤ UP_k ≤ v_max(k) (v_min(k+1) the speed of min_rpm in
//      gear k+1, v_max(k) that of max_rpm in gear k, gap = max(hysteresis, min_gap)).
//      These bounds rise with k, so 2–4 keep each other's properties.
//   5. Downshifts: DN_k = max(UP_k − max(hysteresis, min_gap), v_min(k+1)) — at least
//      min_gap below the upshift, non-decreasing in APP and ordered like the upshifts,
//      gear k+1 never below min_rpm above it and gear k never above max_rpm below it.
//   6. The gear map is rebuilt from the lines: gear(APP_j, v_i) = 1 + #{k : UP_k(APP_j) ≤
//      v_i}, so map and lines agree; if that leaves an island (possible only in a corner
//      of the grid), steps 1–6 repeat on the rows it changed, at most 4 times.
//   With shaping the shortest engine-speed window must hold a pair: when v_max(k) <
//   v_min(k+1) + gap the upshift sits at v_max(k) and the gap wins over min_rpm (the shift
//   logic's protection then covers the band). CheckShapedSchedule tests the properties.
// - The grids are taken as given (any strictly increasing APP in [0, 1], speeds ≥ 0, SOC
//   layers in (0, 1)); the target SOC need not be one of the layers (then no layer equals
//   the 2-D schedule).
//
// Cost: everything that does not depend on APP (engine speeds, validity, WOT, the fuel
// map's row interpolated at the engine speed, motor torque per layer) is precomputed per
// (speed, gear); the inner loop over (APP, speed, gear) does one torque-axis lookup and a
// linear interpolation and allocates nothing.
#ifndef HEVCAL_CORE_SCHEDULE_GENERATOR_H_
#define HEVCAL_CORE_SCHEDULE_GENERATOR_H_

#include <atomic>
#include <compare>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/shift_schedule.h"
#include "core/status.h"
#include "core/vehicle.h"

namespace hevcal {

// Evenly spaced points lo, lo + step, ..., up to hi (hi included when it falls on the
// grid to within 1e-9 of a step). Points are computed as lo + i·step, not accumulated.
std::vector<double> UniformGrid(double lo, double hi, double step);
// The default grids, built in the external units and converted as the params codec
// converts them (pct / 100, kph / 3.6), so a default and its JSON echo are the same
// doubles: APP 0..100 % step 2 % (51), speed 0..131.25 kph step 3.125 kph (43).
std::vector<double> DefaultAppGrid();
std::vector<double> DefaultSpeedGrid();
// The default SOC layers of a 3-D schedule around soc_target (fractions): −5, −3, −1, 0,
// +1, +3 and +5 % SOC from it, so that a schedule generated for another SOC target (a
// battery whose window is 40–75 %, a target of 55 %) has its layers where the battery
// runs. GenerationParams' default is SocLayersAround(0.35): 30, 32, 34, 35, 36, 38, 40 %.
std::vector<double> SocLayersAround(double soc_target);

// Driveability shaping (see the header comment); JSON names of the params' "shaping"
// object in brackets. Plain data.
struct ShapingParams {
  bool enabled = true;                   // false: the unshaped schedule of MODEL.md §3 [enabled]
  bool monotone_in_app = true;           // lines non-decreasing in APP [monotone_in_app]
  bool ordered_pairs = true;             // UP_k ≤ UP_{k+1}, DN_k ≤ DN_{k+1} [ordered_pairs]
  double min_gap_mps = 5.0 / 3.6;        // UP_k − DN_k ≥ this, m/s, ≥ 0; default MODEL.md's
                                         // 5 kph hysteresis [min_gap_kph]
  int max_island_cells = 4;              // islands up to this size are removed, 0..10000;
                                         // 0 = keep islands [max_island_cells]
};

// Generation parameters (JSON names in the schedule's "params" object in brackets).
// Plain data; thread-compatible.
struct GenerationParams {
  // Pedal grid, fractions 0..1, strictly increasing [app_pct]. Default 0..100 % step 2 %
  // (51 points).
  std::vector<double> app = DefaultAppGrid();
  // Vehicle speed grid, m/s, strictly increasing, ≥ 0 [speed_kph]. Default 0..131.25 kph
  // step 3.125 kph (43 points).
  std::vector<double> speed_mps = DefaultSpeedGrid();
  double weight_efficiency = 0.5;        // W_η of Eq 11, ≥ 0 [weight_efficiency]
  double weight_power_loss = 0.5;        // W_PL of Eq 11, ≥ 0 [weight_power_loss]
  double hysteresis_mps = 5.0 / 3.6;     // upshift − downshift, m/s, ≥ 0 [hysteresis_kph], 5 kph
  // SOC layers of the 3-D schedule, fractions, strictly increasing [soc_pct]. Default
  // 30, 32, 34, 35, 36, 38, 40 % (SocLayersAround(soc_target) for the default target; a
  // params document that sets soc_target_pct without soc_pct gets the layers around it).
  std::vector<double> soc_layers = {0.30, 0.32, 0.34, 0.35, 0.36, 0.38, 0.40};
  double soc_target = 0.35;              // SOC_target, fraction [soc_target_pct], 35 %
  double current_saturation_a = 45.0;    // I_sat of the sigmoid, A, ≥ 0 [current_saturation_a]
  double soc_sigma = 0.025;              // σ of the sigmoid, fraction, > 0 [soc_sigma_pct], 2.5 %
  ShapingParams shaping;                 // driveability shaping [shaping]
};

// Sets p's SOC target; the SOC layers move with it while they are the defaults around the
// old target (SocLayersAround), layers chosen otherwise stay. Every place that sets a
// generation's target goes through it: the params codec, calibrate, compare.
void MoveSocTarget(GenerationParams* p, double soc_target);

// Checks every field; messages name the params JSON field ("/app_pct: ..."). The limits
// (core/limits.h) per axis, on the SOC layers and on the cells of one layer are part of it.
Status ValidateGenerationParams(const GenerationParams& p);
// ValidateGenerationParams plus the limit on the cells of the schedule it would generate
// (layers × APP × speed: one layer when not soc_dependent). GenerateSchedule runs it; job
// requests run it at submit.
Status CheckGenerationSize(const GenerationParams& params, bool soc_dependent);

// Progress and cancellation for long runs (the HTTP job queue). Either member may be
// empty. `progress` receives the fraction done, 0..1, from the calling thread, at most
// once per APP row of each layer; `cancel` is polled as often — when it reads true the
// generation stops and returns StatusCode::kCancelled.
struct GenerationControl {
  std::function<void(double fraction)> progress;
  const std::atomic<bool>* cancel = nullptr;
};

// Generates a schedule for `vehicle`: a 2-D schedule (one layer, at soc_target, with
// soc_dependent = false) when `soc_dependent` is false, else one layer per
// params.soc_layers. The result passes ValidateShiftSchedule. Errors: invalid params
// (kInvalidArgument, pointer to the params field), cancelled (kCancelled).
// Thread-safe: it reads `vehicle` only, so several generations may share one vehicle.
Result<ShiftSchedule> GenerateSchedule(const Vehicle& vehicle, const GenerationParams& params,
                                       bool soc_dependent = false, const GenerationControl& control = {});

// Checks the shaping properties of a schedule's lines and map for `vehicle` (shapes those
// of a schedule that passed ValidateShiftSchedule; another gear count is a field error at
// "/gears"): every gear-map cell and both gears at each end of every hysteresis band keep
// the engine within [min_rpm, max_rpm] (gear 1 below min_rpm: launch), and, each only when
// `shaping` asks for it, upshift and downshift lines non-decreasing in APP; pairs ordered;
// UP_k − DN_k ≥ min_gap; no island of at most max_island_cells cells in the gear map. The
// first failure is a field error naming the layer, pair and APP ("/upshift_kph/3/1/20:
// upshift 2→3 falls from 31.25 kph at 38 % APP to 28.1 kph at 40 %"). Lines are compared
// with a tolerance of 1e-9 m/s and engine speeds with 1e-9 relative, so a schedule read
// back from its JSON (12 significant digits) passes.
Status CheckShapedSchedule(const ShiftSchedule& schedule, const Vehicle& vehicle, const ShapingParams& shaping);

// A value of a schedule: a gear-map cell (a = APP index, b = speed index) or a point of a
// shift line (a = pair index k-1 of the pair k ↔ k+1, b = APP index), in SOC layer `layer`.
struct SchedulePoint {
  enum class Of { kGearMap, kUpshift, kDownshift };
  Of of = Of::kGearMap;
  size_t layer = 0;
  size_t a = 0;
  size_t b = 0;
  friend auto operator<=>(const SchedulePoint&, const SchedulePoint&) = default;
};

// One failure of a shaping property (what CheckShapedSchedule reports, as data).
struct ShapingViolation {
  enum class Kind {
    kCellEngineSpeed,  // a gear-map cell outside the engine's speed range
    kLineEngineSpeed,  // a line point where gear k or k+1 leaves it
    kFallsInApp,       // points: {this APP, the APP below}
    kPairsOutOfOrder,  // points: {pair k, pair k-1}, same APP
    kNeverMismatch,    // points: {downshift, upshift}: one is never, the other not
    kGapTooSmall,      // points: {downshift, upshift}: closer than min_gap
    kIsland,           // an island cell
  };
  Kind kind = Kind::kCellEngineSpeed;
  std::string pointer;                // into the schedule JSON ("/upshift_kph/0/1/20")
  std::string message;                // CheckShapedSchedule's words
  std::vector<SchedulePoint> points;  // the values involved; the first is the pointer's
  double engine_rpm = 0.0;            // engine-speed kinds: the speed out of range
  int island_of = 0;                  // kIsland: the gear around it
};

// Every failure CheckShapedSchedule would find, in the order it looks (per layer: engine
// speeds per APP row, then lines falling in APP and out of order, then up/down pairs,
// then islands). `vehicle` null skips the engine-speed checks; its gear count must be the
// schedule's.
std::vector<ShapingViolation> FindShapingViolations(const ShiftSchedule& schedule, const Vehicle* vehicle,
                                                   const ShapingParams& shaping);

// The raw Eq 12 gear map of one layer, [app][speed] (before rows are made monotone), at
// battery SOC `soc` (fraction; soc == params.soc_target gives the 2-D search). For
// reports and tests.
Result<std::vector<std::vector<int>>> SearchGearMap(const Vehicle& vehicle, const GenerationParams& params,
                                                    double soc);

// The row → shift lines step, exposed for the baseline and DP-derived schedules: a
// gear-map row [speed] (gears 1..K) is turned into the upshift/downshift speeds of every
// pair k → k+1 (m/s, NaN = never), index k-1, by the rules above. A row that is not
// non-decreasing is first made so by a suffix minimum (gear[i] = min over i' >= i; no
// fitness is known here), which keeps "the lowest speed from which the row stays >= k+1".
struct RowShiftLines {
  std::vector<int> gears;       // the monotone row
  std::vector<double> up_mps;   // K-1 values
  std::vector<double> dn_mps;   // K-1 values
};
RowShiftLines LinesFromGearRow(const Vehicle& vehicle, const std::vector<double>& speed_mps,
                               const std::vector<int>& raw_row, double hysteresis_mps);

}  // namespace hevcal

#endif  // HEVCAL_CORE_SCHEDULE_GENERATOR_H_
