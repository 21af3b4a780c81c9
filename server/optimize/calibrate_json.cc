#include "server/optimize/calibrate_json.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "server/codec/model_json.h"
#include "server/codec/run_json.h"

namespace hevcal::optimize {
namespace {

Json Num(double x) {
  if (!std::isfinite(x)) return nullptr;
  return codec::RoundSignificant(x);
}

Json Pct(double fraction) { return Num(units::FractionToPct(fraction)); }

Json CycleNames(const CalibrateSpec& spec) {
  Json names = Json::array();
  for (const ReadyCycle& c : spec.cycles) names.push_back(c.name);
  return names;
}

Json SocList(const CalibrateSpec& spec) {
  Json socs = Json::array();
  for (double s : spec.initial_socs) socs.push_back(Pct(s));
  return socs;
}

// Events per km over distance_m (0 without distance).
double PerKm(double events, double distance_m) { return distance_m > 0 ? events / (distance_m / 1000.0) : 0.0; }

}  // namespace

ReportSummary SummarizeReport(const ComparisonTable& report) {
  ReportSummary s;
  double gap_sum = 0.0;
  int gaps = 0;
  double shifts = 0.0;
  double distance_m = 0.0;
  for (const ComparisonRow& row : report.rows) {
    ++s.runs;
    if (row.charge_sustaining) ++s.charge_sustaining_runs;
    if (std::isfinite(row.gap_pct)) {
      gap_sum += row.gap_pct;
      s.max_gap_pct = gaps == 0 ? row.gap_pct : std::max(s.max_gap_pct, row.gap_pct);
      ++gaps;
    }
    shifts += row.summary.shifts;
    distance_m += row.summary.distance_m;
  }
  s.mean_gap_pct = gaps > 0 ? gap_sum / gaps : 0.0;
  s.shifts_per_km = PerKm(shifts, distance_m);
  return s;
}

Json CalibrateReportToJson(const CalibrateResult& r, const CalibrateSpec& spec) {
  Json params = Json::array();
  for (size_t i = 0; i < r.parameters.size(); ++i) {
    const StrategyParameter& p = r.parameters[i];
    params.push_back({{"name", p.name},
                      {"lo", Num(p.bounds.lo)},
                      {"hi", Num(p.bounds.hi)},
                      {"log_scale", p.bounds.log_scale},
                      {"value", Num(i < r.values.size() ? r.values[i] : NAN)}});
  }
  Json candidates = Json::array();
  for (const CandidateResult& c : r.candidates) {
    candidates.push_back({{"schedule", c.schedule},
                          {"evaluations", c.evaluations},
                          {"objective_pct", Num(c.best_objective)},
                          {"constraint", Num(c.best_constraint)},
                          {"feasible", c.feasible},
                          {"start_equivalence_factor", Num(c.start_s0)},
                          {"search_result", c.search_result}});
  }
  Json targets = Json::array();
  for (const RunTarget& t : r.targets) {
    targets.push_back({{"cycle", t.cycle},
                       {"initial_soc_pct", Pct(t.initial_soc)},
                       {"target_soc_pct", Pct(t.target_soc)},
                       {"reachable_soc_lo_pct", Pct(t.reachable_soc_lo)},
                       {"reachable_soc_hi_pct", Pct(t.reachable_soc_hi)},
                       {"dp_lo_soc_pct", Pct(t.dp_lo_soc)},
                       {"dp_lo_fuel_g", Num(t.dp_lo_fuel_g)},
                       {"dp_hi_soc_pct", Pct(t.dp_hi_soc)},
                       {"dp_hi_fuel_g", Num(t.dp_hi_fuel_g)},
                       {"paper_shifts_per_km", Num(PerKm(t.paper_shifts, t.paper_distance_m))},
                       {"paper_trace_miss_s", Num(t.paper_trace_miss_s)}});
  }
  // Per cycle, over its initial SOCs: the calibration's shifts per km and the paper's.
  Json by_cycle = Json::array();
  for (const ReadyCycle& c : spec.cycles) {
    double shifts = 0.0;
    double distance_m = 0.0;
    double paper_shifts = 0.0;
    double paper_distance_m = 0.0;
    for (const ComparisonRow& row : r.report.rows) {
      if (row.cycle != c.name) continue;
      shifts += row.summary.shifts;
      distance_m += row.summary.distance_m;
    }
    for (const RunTarget& t : r.targets) {
      if (t.cycle != c.name) continue;
      paper_shifts += t.paper_shifts;
      paper_distance_m += t.paper_distance_m;
    }
    by_cycle.push_back({{"cycle", c.name},
                        {"shifts_per_km", Num(PerKm(shifts, distance_m))},
                        {"paper_shifts_per_km", Num(PerKm(paper_shifts, paper_distance_m))}});
  }
  Json restarts = Json::array();
  for (const RestartResult& x : r.restarts) {
    restarts.push_back({{"seed", x.seed}, {"objective_pct", Num(x.objective)}, {"level", x.level}});
  }
  const ReportSummary s = SummarizeReport(r.report);
  Json runs = Json::array();
  for (const ComparisonRow& row : r.report.rows) runs.push_back(codec::ComparisonRowToJson(row));
  return {{"kind", "calibrate_report"},
          {"strategy", spec.strategy},
          {"schedule", r.schedule},
          {"feasible", r.feasible},
          {"objective_pct", Num(r.objective)},
          {"constraint", Num(r.constraint)},
          {"level", r.level},
          {"search_objective_pct", Num(r.search_objective)},
          {"search_level", r.search_level},
          {"seed", r.seed},
          {"restarts", std::move(restarts)},
          {"evaluations", r.evaluations},
          {"dp_solves", r.dp_solves},
          {"elapsed_s", Num(r.elapsed_s)},
          {"reference_shifts_per_km", Num(r.reference_shifts_per_km)},
          {"soc_target_pct", Pct(spec.soc_target)},
          {"soc_band_pct", Pct(spec.soc_band)},
          {"cycles", CycleNames(spec)},
          {"initial_soc_pct", SocList(spec)},
          {"parameters", std::move(params)},
          {"candidates", std::move(candidates)},
          {"targets", std::move(targets)},
          {"summary",
           {{"runs", s.runs},
            {"charge_sustaining_runs", s.charge_sustaining_runs},
            {"mean_gap_same_end_soc_pct", Num(s.mean_gap_pct)},
            {"max_gap_same_end_soc_pct", Num(s.max_gap_pct)},
            {"shifts_per_km", Num(s.shifts_per_km)},
            {"shifts_by_cycle", std::move(by_cycle)}}},
          {"runs", std::move(runs)}};
}

Json CalibratedSource(const CalibrateResult& r, const CalibrateSpec& spec, const std::string& vehicle_name) {
  const ReportSummary s = SummarizeReport(r.report);
  return {{"kind", "calibrated"},
          {"vehicle", vehicle_name},
          {"strategy", spec.strategy},
          {"schedule", r.schedule},
          {"cycles", CycleNames(spec)},
          {"initial_soc_pct", SocList(spec)},
          {"soc_target_pct", Pct(spec.soc_target)},
          {"seed", r.seed},
          {"evaluations", r.evaluations},
          {"mean_gap_same_end_soc_pct", Num(s.mean_gap_pct)},
          {"max_gap_same_end_soc_pct", Num(s.max_gap_pct)},
          {"charge_sustaining_runs", s.charge_sustaining_runs},
          {"runs", s.runs}};
}

}  // namespace hevcal::optimize
