// Sensitivity sweep (the paper's §4.4 and Tables C1/C2, generalized): every combination of
// calibration × cycle × initial SOC is simulated, in parallel on a pool of std::threads,
// into one Table-1 style table with the % difference of every column against a chosen
// reference column.
//
// Columns are ordered calibration-major, then cycle, then initial SOC (the order of the
// spec's lists). Rows are the metrics of MetricFields() (core/metrics.h) in their report
// units. diff_pct = (value − reference) / |reference| · 100; 0 when both are 0; NaN when
// only the reference is 0, and NaN in every row of an invalid column and of every column
// when the reference is invalid (RunSummary::valid: the run left the trace tolerance or a
// battery limit; it is shown as invalid, never as a % difference). Runs are independent: one Simulator per calibration is built
// once and shared read-only by the workers; each run keeps its state on its own stack.
// A failing run fails the sweep with that run's error (naming the column); the cancel
// flag is polled between runs and by each run; progress(done, total) is called after each
// finished run from the worker that finished it, one call at a time.
//
// RunSweep is thread-safe (it only reads its arguments).
#ifndef HEVCAL_CORE_SWEEP_H_
#define HEVCAL_CORE_SWEEP_H_

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/composite_cycle.h"
#include "core/drive_cycle.h"
#include "core/metrics.h"
#include "core/simulator.h"
#include "core/status.h"
#include "core/vehicle.h"

namespace hevcal {

struct SweepSpec {
  std::vector<Calibration> calibrations;  // names unique
  std::vector<ReadyCycle> cycles;         // names unique
  std::vector<double> initial_socs;       // fractions
  int reference_column = 0;
  int threads = 0;                        // 0 = std::thread::hardware_concurrency()
  MetricsParams metrics;
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(int done, int total)> progress;
};

struct SweepColumn {
  std::string calibration;
  std::string cycle;
  double initial_soc = 0.0;
  RunSummary summary;
  std::optional<WeightedSummary> weighted;  // composites only
  std::string Label() const;                // "3d / eec2 / 35 %"
  bool valid() const { return summary.valid; }
};

struct SweepRow {
  std::string name;                         // MetricField::name
  std::string label;
  std::string unit;
  std::vector<double> values;               // one per column
  std::vector<double> diff_pct;             // against the reference column
};

struct SweepTable {
  std::vector<SweepColumn> columns;
  int reference_column = 0;
  std::vector<SweepRow> rows;
};

Result<SweepTable> RunSweep(const std::shared_ptr<const Vehicle>& vehicle, const SweepSpec& spec);

// Fills `rows` of a table from its columns (used by RunSweep; exposed for tests and for
// tables assembled from stored runs).
void BuildSweepRows(SweepTable* table);

}  // namespace hevcal

#endif  // HEVCAL_CORE_SWEEP_H_
