#include "core/sweep.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "core/limits.h"
#include "core/parallel.h"

namespace hevcal {

std::string SweepColumn::Label() const {
  std::ostringstream os;
  os << calibration << " / " << cycle << " / " << initial_soc * 100.0 << " %";
  return os.str();
}

void BuildSweepRows(SweepTable* table) {
  table->rows.clear();
  const size_t n = table->columns.size();
  const size_t ref = static_cast<size_t>(table->reference_column);
  for (const MetricField& f : MetricFields()) {
    SweepRow row;
    row.name = std::string(f.name);
    row.label = std::string(f.label);
    row.unit = std::string(f.unit);
    row.values.reserve(n);
    for (const SweepColumn& c : table->columns) row.values.push_back(f.value(c.summary));
    const double r = ref < n ? row.values[ref] : 0.0;
    const bool ref_valid = ref < n && table->columns[ref].valid();
    for (size_t c = 0; c < n; ++c) {
      const double v = row.values[c];
      if (!ref_valid || !table->columns[c].valid()) {
        row.diff_pct.push_back(std::numeric_limits<double>::quiet_NaN());
      } else if (r != 0) {
        row.diff_pct.push_back((v - r) / std::abs(r) * 100.0);
      } else {
        row.diff_pct.push_back(v == 0 ? 0.0 : std::numeric_limits<double>::quiet_NaN());
      }
    }
    table->rows.push_back(std::move(row));
  }
}

Result<SweepTable> RunSweep(const std::shared_ptr<const Vehicle>& vehicle, const SweepSpec& spec) {
  if (spec.calibrations.empty()) return Status::FieldError("/calibrations", "needs at least one calibration");
  if (spec.cycles.empty()) return Status::FieldError("/cycles", "needs at least one cycle");
  if (spec.initial_socs.empty()) return Status::FieldError("/initial_soc_pct", "needs at least one initial SOC");
  std::set<std::string> names;
  for (size_t i = 0; i < spec.calibrations.size(); ++i) {
    if (!names.insert(spec.calibrations[i].name).second) {
      return Status::FieldError("/calibrations/" + std::to_string(i), "duplicate name '" + spec.calibrations[i].name + "'");
    }
  }
  names.clear();
  for (size_t i = 0; i < spec.cycles.size(); ++i) {
    if (!names.insert(spec.cycles[i].name).second) {
      return Status::FieldError("/cycles/" + std::to_string(i), "duplicate name '" + spec.cycles[i].name + "'");
    }
  }
  const size_t total = spec.calibrations.size() * spec.cycles.size() * spec.initial_socs.size();
  HEVCAL_RETURN_IF_ERROR(CheckLimit("/", &Limits::sweep_columns, static_cast<double>(total)));
  if (spec.reference_column < 0 || static_cast<size_t>(spec.reference_column) >= total) {
    return Status::FieldError("/reference_column", "must be from 0 to " + std::to_string(total - 1));
  }
  HEVCAL_ASSIGN_OR_RETURN(Powertrain pt, Powertrain::Create(vehicle));
  std::vector<Simulator> sims;
  sims.reserve(spec.calibrations.size());
  for (size_t i = 0; i < spec.calibrations.size(); ++i) {
    auto s = Simulator::Create(pt, spec.calibrations[i]);
    if (!s.ok()) return s.status().Prefixed("/calibrations/" + std::to_string(i));
    sims.push_back(std::move(s).value());
  }

  SweepTable table;
  table.reference_column = spec.reference_column;
  table.columns.resize(total);
  const size_t per_cal = spec.cycles.size() * spec.initial_socs.size();
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mu;
  Status first_error;
  int done = 0;

  auto worker = [&] {
    for (;;) {
      if (failed.load(std::memory_order_relaxed)) return;
      if (spec.cancel != nullptr && spec.cancel->load(std::memory_order_relaxed)) {
        std::lock_guard<std::mutex> lock(mu);
        if (first_error.ok()) first_error = Status::Cancelled("sweep cancelled");
        failed = true;
        return;
      }
      const size_t k = next.fetch_add(1);
      if (k >= total) return;
      const size_t ci = k / per_cal;
      const size_t yi = (k % per_cal) / spec.initial_socs.size();
      const size_t si = k % spec.initial_socs.size();
      const ReadyCycle& cyc = spec.cycles[yi];
      SimulationOptions o;
      o.initial_soc = spec.initial_socs[si];
      o.metrics = spec.metrics;
      o.segments = cyc.segments;
      o.cancel = spec.cancel;
      auto r = sims[ci].Run(cyc.cycle, o);
      SweepColumn& col = table.columns[k];
      col.calibration = spec.calibrations[ci].name;
      col.cycle = cyc.name;
      col.initial_soc = o.initial_soc;
      if (!r.ok()) {
        std::lock_guard<std::mutex> lock(mu);
        if (first_error.ok()) first_error = r.status().WithContext("sweep column " + col.Label());
        failed = true;
        return;
      }
      col.summary = r->summary;
      if (!cyc.weights.empty() && r->segment_summaries.size() == cyc.weights.size()) {
        col.weighted = CombineWeighted(r->segment_summaries, cyc.weights, spec.metrics);
      }
      if (spec.progress) {
        std::lock_guard<std::mutex> lock(mu);
        spec.progress(++done, static_cast<int>(total));
      }
    }
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const size_t threads = std::min(total, static_cast<size_t>(spec.threads > 0 ? static_cast<unsigned>(spec.threads) : hw));
  RunOnThreads(static_cast<int>(threads), {}, [&](int) { worker(); });
  if (!first_error.ok()) return first_error;
  BuildSweepRows(&table);
  return table;
}

}  // namespace hevcal
