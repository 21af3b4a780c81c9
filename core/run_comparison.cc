#include "core/run_comparison.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hevcal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEps = 1e-9;

// The simulated series at one time: SOC, speed and pedal between rows; states from the
// row of the step that ends at or after t.
struct SimPoint {
  double soc = 0, speed = 0, app = 0;
  int gear = 0;
  bool engine_on = false;
};

SimPoint SimAt(const std::vector<TimeSeriesRow>& rows, double t, size_t* j) {
  while (*j + 1 < rows.size() && rows[*j].time_s < t - kEps) ++*j;
  const TimeSeriesRow& b = rows[*j];
  SimPoint p;
  p.gear = b.gear;
  p.engine_on = b.engine_on;
  if (*j == 0 || std::abs(b.time_s - t) < kEps || b.time_s < t) {
    p.soc = b.soc;
    p.speed = b.speed_mps;
    p.app = b.app;
    return p;
  }
  const TimeSeriesRow& a = rows[*j - 1];
  const double f = (t - a.time_s) / (b.time_s - a.time_s);
  p.soc = a.soc + f * (b.soc - a.soc);
  p.speed = a.speed_mps + f * (b.speed_mps - a.speed_mps);
  p.app = a.app + f * (b.app - a.app);
  return p;
}

struct Accumulator {
  int n = 0;
  double soc_sq = 0, speed_sq = 0, app_sq = 0;
  int soc_n = 0, app_n = 0, gear_n = 0, gear_same = 0;
};

double Pct(double sim, double meas) {
  if (!std::isfinite(sim) || !std::isfinite(meas)) return kNaN;
  if (meas != 0) return (sim - meas) / std::abs(meas) * 100.0;
  return sim == 0 ? 0.0 : kNaN;
}

RunDifference Finish(const Accumulator& acc, const RunSummary& m, const RunSummary& s, bool gear_measured) {
  RunDifference d;
  d.samples = acc.n;
  d.fuel_measured_g = m.fuel_g;
  d.fuel_simulated_g = s.fuel_g;
  d.fuel_diff_pct = Pct(s.fuel_g, m.fuel_g);
  d.final_soc_measured = m.final_soc;
  d.final_soc_simulated = s.final_soc;
  d.soc_rmse = acc.soc_n > 0 ? std::sqrt(acc.soc_sq / acc.soc_n) : kNaN;
  d.speed_rmse_mps = acc.n > 0 ? std::sqrt(acc.speed_sq / acc.n) : kNaN;
  d.app_rmse = acc.app_n > 0 ? std::sqrt(acc.app_sq / acc.app_n) : kNaN;
  d.gear_agreement = acc.gear_n > 0 ? static_cast<double>(acc.gear_same) / acc.gear_n : kNaN;
  d.shifts_measured = gear_measured ? m.shifts : kNaN;
  d.shifts_simulated = s.shifts;
  d.shift_count_diff = d.shifts_simulated - d.shifts_measured;
  d.engine_on_time_measured_s = m.engine_on_time_s;
  d.engine_on_time_simulated_s = s.engine_on_time_s;
  d.engine_on_time_diff_s = s.engine_on_time_s - m.engine_on_time_s;
  return d;
}

bool Unmeasured(const MeasuredMetrics& m, std::string_view name) {
  return std::find(m.unmeasured.begin(), m.unmeasured.end(), name) != m.unmeasured.end();
}

double ExtraValue(const MeasuredMetrics& m, std::string_view name) {
  const DriveabilityMetrics& d = m.driveability;
  if (name == "carbon_balance_fuel_economy_mpg") return m.carbon_balance_fuel_economy_mpg;
  if (name == "carbon_balance_difference_pct") return m.carbon_balance_difference_pct;
  if (name == "hunting_events") return Unmeasured(m, "shifts") ? kNaN : d.hunting_events;
  if (name == "min_time_in_gear_s") return Unmeasured(m, "shifts") ? kNaN : d.min_time_in_gear_s;
  if (name == "median_time_in_gear_s") return Unmeasured(m, "shifts") ? kNaN : d.median_time_in_gear_s;
  if (name == "engine_starts_per_km") return Unmeasured(m, "engine_starts") ? kNaN : d.engine_starts_per_km;
  if (name == "short_engine_on_events") return Unmeasured(m, "engine_starts") ? kNaN : d.short_engine_on_events;
  if (name == "soc_integrated_final_pct") return m.soc_integrated_final * 100.0;
  return kNaN;
}

constexpr ExtraRow kExtraRows[] = {
    {"carbon_balance_fuel_economy_mpg", "Engine Fuel Economy, carbon balance [Eq 18]", "mpg"},
    {"carbon_balance_difference_pct", "Carbon balance vs fuel flow (Table 3)", "%"},
    {"hunting_events", "Hunting events (A-B-A within 3 s)", ""},
    {"min_time_in_gear_s", "Shortest time in gear", "s"},
    {"median_time_in_gear_s", "Median time in gear", "s"},
    {"engine_starts_per_km", "Engine starts per km", "1/km"},
    {"short_engine_on_events", "Engine-on events shorter than 5 s", ""},
    {"soc_integrated_final_pct", "Final SOC from the integrated current", "%"},
};

double DiffPct(double v, double r) {
  if (r != 0) return (v - r) / std::abs(r) * 100.0;
  return v == 0 ? 0.0 : kNaN;
}

}  // namespace

std::span<const ExtraRow> MeasuredExtraRows() { return kExtraRows; }

Result<SimulationComparison> CompareWithSimulation(const MeasuredMetrics& measured, const SimulationResult& simulated,
                                                   std::span<const SegmentSpan> segments) {
  const std::vector<TimeSeriesRow>& rows = simulated.timeseries;
  if (rows.empty()) return Status::InvalidArgument("the simulation has no time series (run it with record_timeseries)");
  const MeasuredTrace& tr = measured.trace;
  const bool gear_measured = !Unmeasured(measured, "shifts");
  int segment_count = 0;
  for (const SegmentSpan& s : segments) segment_count = std::max(segment_count, s.segment + 1);
  Accumulator whole;
  std::vector<Accumulator> seg(static_cast<size_t>(segment_count));
  size_t j = 0;
  size_t span = 0;
  for (size_t k = 0; k < tr.time_s.size(); ++k) {
    const double t = tr.time_s[k];
    const SimPoint p = SimAt(rows, t, &j);
    auto add = [&](Accumulator& a) {
      ++a.n;
      a.speed_sq += (p.speed - tr.speed_mps[k]) * (p.speed - tr.speed_mps[k]);
      if (std::isfinite(tr.soc[k])) {
        ++a.soc_n;
        a.soc_sq += (p.soc - tr.soc[k]) * (p.soc - tr.soc[k]);
      }
      if (std::isfinite(tr.app[k])) {
        ++a.app_n;
        a.app_sq += (p.app - tr.app[k]) * (p.app - tr.app[k]);
      }
      if (tr.gear[k] > 0) {
        ++a.gear_n;
        a.gear_same += p.gear == tr.gear[k] ? 1 : 0;
      }
    };
    add(whole);
    while (span < segments.size() && segments[span].end_s <= t - kEps) ++span;
    if (span < segments.size() && segments[span].start_s <= t + kEps) add(seg[static_cast<size_t>(segments[span].segment)]);
  }
  SimulationComparison c;
  c.whole = Finish(whole, measured.summary, simulated.summary, gear_measured);
  for (size_t k = 0; k < seg.size(); ++k) {
    const RunSummary empty;
    const RunSummary& m = k < measured.segment_summaries.size() ? measured.segment_summaries[k] : empty;
    const RunSummary& s = k < simulated.segment_summaries.size() ? simulated.segment_summaries[k] : empty;
    c.segments.push_back(Finish(seg[k], m, s, gear_measured));
  }
  return c;
}

MeasuredMetrics MetricsOfSimulation(const SimulationResult& r, const DriveabilityParams& params) {
  MeasuredMetrics m;
  m.summary = r.summary;
  m.segment_summaries = r.segment_summaries;
  m.soc_logged = true;
  m.soc_integrated_final = kNaN;
  m.soc_logged_minus_integrated = kNaN;
  m.soc_trace_rmse = kNaN;
  m.carbon_balance_fuel_economy_mpg = kNaN;
  m.carbon_balance_difference_pct = kNaN;
  m.measured_duration_s = r.summary.duration_s;
  DriveabilityTracker t(params);
  for (const TimeSeriesRow& row : r.timeseries) t.Add(row.time_s, row.gear, row.engine_on);
  m.driveability = t.Finish(r.summary.distance_m);
  if (r.timeseries.empty()) {
    m.driveability.min_time_in_gear_s = m.driveability.median_time_in_gear_s = kNaN;
    m.driveability.engine_starts = r.summary.engine_starts;
  }
  return m;
}

SweepTable CompareMeasuredRuns(std::span<const NamedMeasuredRun> runs, int reference_column) {
  SweepTable t;
  t.reference_column = reference_column;
  for (const NamedMeasuredRun& r : runs) {
    SweepColumn c;
    c.calibration = r.name;
    c.cycle = r.cycle;
    c.initial_soc = r.metrics->summary.initial_soc;
    c.summary = r.metrics->summary;
    t.columns.push_back(std::move(c));
  }
  BuildSweepRows(&t);
  for (const ExtraRow& e : kExtraRows) {
    SweepRow row;
    row.name = std::string(e.name);
    row.label = std::string(e.label);
    row.unit = std::string(e.unit);
    for (const NamedMeasuredRun& r : runs) row.values.push_back(ExtraValue(*r.metrics, e.name));
    t.rows.push_back(std::move(row));
  }
  const size_t ref = static_cast<size_t>(reference_column);
  for (SweepRow& row : t.rows) {
    for (size_t c = 0; c < runs.size(); ++c) {
      if (Unmeasured(*runs[c].metrics, row.name)) row.values[c] = kNaN;
    }
    row.diff_pct.clear();
    const double r = ref < row.values.size() ? row.values[ref] : kNaN;
    for (double v : row.values) row.diff_pct.push_back(DiffPct(v, r));
  }
  return t;
}

}  // namespace hevcal
