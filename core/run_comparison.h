// Simulation against measurement, and measured runs against each other (issue 14).
//
// CompareWithSimulation: a measured run (core/measured_run.h) and a simulation of the same
// vehicle, calibration, cycle and initial SOC, run with record_timeseries. For the whole
// window and for each segment of a composite cycle:
// - fuel: measured and simulated grams and fuel_diff_pct = (simulated − measured) /
//   measured · 100 (the model's error against the measurement);
// - final SOC of each; RMSE of the SOC traces, of the speeds and of the pedal (when logged);
// - gear agreement: the share of the cycle's points with a measured gear at which the
//   simulated gear is the same;
// - shifts of each and their difference (simulated − measured), engine-on time of each
//   and its difference.
// The simulated series is read at the measured trace's points (the cycle's points): SOC,
// speed and pedal linearly between rows, gear and engine state from the row of the step
// that ends at or after the point. A point belongs to the segment whose span holds it.
// What the measurement lacks is NaN.
//
// CompareMeasuredRuns: a Table-2 style table (core/sweep.h SweepTable: one column per run,
// the rows of MetricFields() plus the carbon-balance and driveability rows, % differences
// against the reference column as BuildSweepRows defines them); a metric a run could not
// measure is NaN there.
//
// Pure functions; thread-safe.
#ifndef HEVCAL_CORE_RUN_COMPARISON_H_
#define HEVCAL_CORE_RUN_COMPARISON_H_

#include <span>
#include <string>
#include <vector>

#include "core/measured_run.h"
#include "core/simulator.h"
#include "core/status.h"
#include "core/sweep.h"

namespace hevcal {

struct RunDifference {
  int samples = 0;                      // cycle points compared
  double fuel_measured_g = 0.0;
  double fuel_simulated_g = 0.0;
  double fuel_diff_pct = 0.0;
  double final_soc_measured = 0.0;      // fractions
  double final_soc_simulated = 0.0;
  double soc_rmse = 0.0;                // fraction (0.01 = 1 % SOC)
  double speed_rmse_mps = 0.0;
  double app_rmse = 0.0;                // fraction
  double gear_agreement = 0.0;          // fraction of points
  double shifts_measured = 0.0;
  double shifts_simulated = 0.0;
  double shift_count_diff = 0.0;        // simulated − measured
  double engine_on_time_measured_s = 0.0;
  double engine_on_time_simulated_s = 0.0;
  double engine_on_time_diff_s = 0.0;   // simulated − measured
};

struct SimulationComparison {
  RunDifference whole;
  std::vector<RunDifference> segments;  // one per segment index
};

// kInvalidArgument when the simulation has no time series.
Result<SimulationComparison> CompareWithSimulation(const MeasuredMetrics& measured, const SimulationResult& simulated,
                                                   std::span<const SegmentSpan> segments);

struct NamedMeasuredRun {
  std::string name;                     // the column's label ("stock, run 4")
  std::string cycle;
  const MeasuredMetrics* metrics = nullptr;
};
// The extra rows after MetricFields(): name, label, unit.
struct ExtraRow {
  std::string_view name;
  std::string_view label;
  std::string_view unit;
};
std::span<const ExtraRow> MeasuredExtraRows();

SweepTable CompareMeasuredRuns(std::span<const NamedMeasuredRun> runs, int reference_column);

// A simulation as a column of such a table: its summary, segments and (from its time
// series, when recorded) driveability; nothing unmeasured, no carbon balance.
MeasuredMetrics MetricsOfSimulation(const SimulationResult& r, const DriveabilityParams& params = {});

}  // namespace hevcal

#endif  // HEVCAL_CORE_RUN_COMPARISON_H_
