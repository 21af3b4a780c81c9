// Measured runs (issue 14): what a test cell logged on a drive cycle, as SI series on their
// own time bases, and the metrics of a run summary computed from it (MODEL.md §6: the
// paper's Table 1 rows, Eq 13–17, and the carbon balance of Eq 18 as in its Table 3).
//
// Time alignment and window: the cycle's t = 0 is the measurement's time time_offset_s.
// Without one: the first speed sample, unless the speed log is longer than the cycle by
// at least 2 s (a logger started before the trace), in which case the offset is the one
// whose speed trace best matches the cycle (least mean squared speed error at the cycle's
// points, 1 s steps over every offset that keeps the cycle inside the log, then ±1 s in
// 0.05 s steps). The analysis runs over the speed samples inside
// [0, cycle duration] on the cycle's clock; every other signal is interpolated onto them
// (linearly; gear by holding the previous sample) and must cover that window (an edge gap
// of up to one of its own sample intervals is held). A measurement that covers less than
// half of the cycle is refused.
//
// Integration follows hevcal's own time-series convention (a sample carries the step that
// ends at its time), so a simulated run exported and read back gives the simulation's
// numbers: speed and SOC are point values (distance by the trapezoid rule, v̄ = mean of
// the two samples); rates and powers (fuel rate, torques × speeds, current × voltage,
// modal emissions) hold over the interval (t_{i−1}, t_i] that ends at their sample
// (rectangle rule); states (gear, engine on) likewise. On 10 Hz data the two rules differ
// by half a sample at the run's ends.
//
// Definitions (the simulation's, MODEL.md §6, where a measured signal allows):
// - Engine on: engine speed ≥ engine_on_fraction_of_idle × idle speed; without an engine
//   speed, fuel rate > engine_on_min_fuel_gps.
// - Engine work: Σ max(0, T_e·ω_e)·dt. Motor: P_m = T_m·ω_m; electrical P_el = V·I − the
//   vehicle's aux_power_w (the accessories' share of the battery terminal power, as the
//   model draws it); a step motors when P_m > 0 and generates when P_m < 0 (motor
//   efficiencies as MODEL.md §6); regeneration = generating while the motion needs no
//   traction.
// - Wheel work, traction, road load and target distance from the driven speed and the
//   vehicle (core/powertrain_step.h Demand()), as the simulator computes them.
// - SOC: the logged SOC when there is one (initial = at t = 0, final = at the window's
//   end); else coulomb counting from initial_soc (soc_i = soc_{i−1} − I_i·dt/capacity),
//   which is also computed when both are logged and reported as the difference. Battery
//   chemical energy Σ OCV(soc_{i−1})·I_i·dt with the vehicle's OCV curve.
// - Shifts: |Δgear| summed over valid gears (1..K; anything else is "no gear").
// - Trace misses: cycle points where the driven speed lies outside the EPA tolerance
//   band (the target's min/max within ±trace_tolerance_s, widened by
//   ±trace_tolerance_mps); the largest shortfall is target − driven over all samples.
// - SAE J2951 (core/metrics.h ComputeJ2951) of the driven speed (interpolated onto the
//   cycle's points) against the cycle, with the vehicle's road load.
// - Eq 18 with the engine-on distance (the paper's Table 3), from bag totals when given,
//   else from modal HC, CO and CO₂ rates integrated over the window; the fuel's carbon per
//   gallon from its carbon mass fraction and density. The difference to Eq 17 is
//   (FE_CB − FE_17)/FE_CB, as the paper's Table 3 reports it.
// - What the signals given do not allow is NaN in the summary and named in
//   MeasuredMetrics::unmeasured (MetricFields names): energy balance, friction-brake and
//   accessory energy always; the rest by missing signal.
//
// Value types and a pure function; thread-safe.
#ifndef HEVCAL_CORE_MEASURED_RUN_H_
#define HEVCAL_CORE_MEASURED_RUN_H_

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/driveability.h"
#include "core/drive_cycle.h"
#include "core/metrics.h"
#include "core/powertrain_step.h"
#include "core/simulator.h"
#include "core/status.h"

namespace hevcal {

// The canonical signals of a measured run, in the SI units of core/.
enum class Signal : int {
  kSpeed = 0,       // m/s
  kApp,             // fraction 0..1
  kGear,            // gear number
  kEngineSpeed,     // rad/s
  kEngineTorque,    // N·m
  kFuelRate,        // g/s
  kMotorSpeed,      // rad/s
  kMotorTorque,     // N·m
  kBatteryCurrent,  // A, positive = discharge
  kBatteryVoltage,  // V
  kSoc,             // fraction 0..1
  kHc,              // g/s (modal)
  kCo,              // g/s
  kCo2,             // g/s
};
inline constexpr int kSignalCount = 14;

// "speed", "app", "gear", "engine_speed", ..., "hc", "co", "co2": the names of the channel
// mapping (meta "channels"), indexed by Signal.
std::string_view SignalName(Signal s);
std::optional<Signal> SignalFromName(std::string_view name);

struct MeasuredSeries {
  std::vector<double> time_s;  // strictly increasing, on the measurement's clock
  std::vector<double> values;  // finite, SI
};

struct EmissionTotals {
  double hc_g = 0.0;
  double co_g = 0.0;
  double co2_g = 0.0;
};

struct MeasuredRun {
  std::array<std::optional<MeasuredSeries>, kSignalCount> series;
  std::optional<double> initial_soc;             // fraction; needed when SOC is not logged
  std::optional<double> time_offset_s;           // measurement time at the cycle's t = 0
  std::optional<EmissionTotals> bag_emissions_g;

  const MeasuredSeries* Get(Signal s) const {
    const auto& x = series[static_cast<size_t>(s)];
    return x ? &*x : nullptr;
  }
};

struct MeasuredMetricsParams {
  MetricsParams metrics;
  DriveabilityParams driveability;
  double engine_on_fraction_of_idle = 0.5;
  double engine_on_min_fuel_gps = 0.01;
  double trace_tolerance_mps = 0.894;  // 2 mph
  double trace_tolerance_s = 1.0;
};

// The measurement on the cycle's points (for comparisons and plots). NaN / 0 where a
// signal is missing.
struct MeasuredTrace {
  std::vector<double> time_s;        // the cycle's time points inside the window
  std::vector<double> target_mps;
  std::vector<double> speed_mps;
  std::vector<double> soc;           // logged, else integrated
  std::vector<double> app;
  std::vector<int> gear;             // 0 = no gear / not logged
  std::vector<uint8_t> engine_on;
};

struct MeasuredMetrics {
  RunSummary summary;                        // whole window
  std::vector<RunSummary> segment_summaries; // one per segment index of `segments`
  DriveabilityMetrics driveability;          // whole window
  std::vector<std::string_view> unmeasured;  // MetricField names that are NaN for lack of a signal
  bool soc_logged = false;
  double soc_integrated_final = 0.0;         // fraction; NaN without battery current
  double soc_logged_minus_integrated = 0.0;  // final, fraction; NaN unless both
  double soc_trace_rmse = 0.0;               // logged vs integrated, fraction; NaN unless both
  std::optional<EmissionTotals> emissions_g; // what Eq 18 used
  std::string emissions_source;              // "bags" | "modal" | ""
  double carbon_balance_fuel_economy_mpg = 0.0;  // Eq 18; NaN without emissions
  double carbon_balance_difference_pct = 0.0;    // (Eq 18 − Eq 17) / Eq 18 · 100
  double measured_duration_s = 0.0;          // the analysis window
  double time_offset_s = 0.0;
  std::string time_offset_source;            // "given" | "first_sample" | "aligned"
  MeasuredTrace trace;
};

// `segments` as SimulationOptions::segments (may be empty); `segment_count` the number of
// segment indexes they use.
Result<MeasuredMetrics> ComputeMeasuredMetrics(const MeasuredRun& run, const Powertrain& powertrain,
                                               const DriveCycle& cycle, std::span<const SegmentSpan> segments,
                                               const MeasuredMetricsParams& params = {});

}  // namespace hevcal

#endif  // HEVCAL_CORE_MEASURED_RUN_H_
