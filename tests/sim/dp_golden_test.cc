// Every calibration against the best possible (issue 7): on eec2 from 35 % SOC, the DP
// optimum, the DP-derived schedule, the optimized calibrations, the 3-D and 2-D schedules
// and the conventional baseline — fuel, final SOC, SOC-corrected fuel and mpgge, and the
// gap to the DP two ways — checked against tests/sim/golden/dp_comparison.json with the
// tolerances below; the table is README.md's "How far from the optimum" section.
//
// Two gaps, because a rule-based run does not end at the DP's SOC:
// - SOC-corrected: on the Eq 16 consumption (core/dp.h SocCorrectedFuelG), which credits
//   battery energy at (1 + c) = 1.25 Wh of fuel per Wh — far less than the ≈ 4 Wh of fuel
//   it costs to put it there, so a run that ends below its start looks better than it is
//   (and the optimizer's |ΔSOC| ≤ 0.5 % leaves room for that);
// - at the same end SOC: against the DP held to SOC_N ≥ that run's final SOC (fuel against
//   fuel, both ending with the same energy), the honest one.
// DP resolution: 0.1 % SOC steps and 41 motor torques, the benchmark's, over ±6 % around
// 35 % (121 points; the window never binds on eec2: ±15 % gives the same trajectory).
//
// The optimized calibrations are checked in (tests/sim/golden/optimized*.json, made by the
// optimizer with default options — 200 evaluations on eec2 from the generated 3-D
// calibration — and with engine_off_cost switched on as well), so this test only
// simulates them. Regenerate deliberately: HEVCAL_REGENERATE_GOLDEN=1 re-runs both
// searches, rewrites the calibrations, the JSON and the Markdown table
// (tests/sim/golden/dp_comparison.md, pasted into README.md), and the test then passes
// trivially; review the diff before committing it.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/baseline_schedule.h"
#include "core/dp.h"
#include "core/dp_schedule.h"
#include "server/codec/calibration_json.h"
#include "server/codec/schedule_json.h"
#include "server/optimize/calibration_optimizer.h"
#include "tests/sim/sim_fixture.h"

namespace hevcal {
namespace {

using Json = nlohmann::json;

const std::string kGolden = std::string(HEVCAL_SOURCE_DIR) + "/tests/sim/golden/";

// Metric → (absolute tolerance, relative tolerance); a value passes within either.
const std::map<std::string, std::pair<double, double>>& Tolerances() {
  static const std::map<std::string, std::pair<double, double>> kTol = {
      {"fuel_g", {0.0, 0.005}},
      {"final_soc_pct", {0.05, 0.0}},
      {"soc_corrected_fuel_g", {0.0, 0.005}},
      {"vehicle_fuel_economy_mpgge", {0.0, 0.005}},
      {"gap_to_dp_pct", {0.5, 0.0}},
      {"dp_same_end_soc_fuel_g", {0.0, 0.005}},
      {"gap_same_end_soc_pct", {0.5, 0.0}},
  };
  return kTol;
}

DpParams GoldenDp(const ResolvedComposite& eec2) {
  DpParams p;
  p.initial_soc = 0.35;
  p.soc_window = 0.06;
  p.segments = eec2.spans;
  return p;
}

const Powertrain& DemoPowertrain() {
  static const Powertrain* pt = new Powertrain(Powertrain::Create(testing::DemoVehicle()).value());
  return *pt;
}

DpResult SolveOrThrow(const DriveCycle& cycle, const DpParams& p) {
  auto r = SolveDp(DemoPowertrain(), cycle, p);
  if (!r.ok()) throw std::runtime_error(r.status().ToString());
  return std::move(r).value();
}

// The optimizer's calibration for the table: checked in, or searched anew when
// regenerating. `engine_off` also switches engine_off_cost on.
Calibration OptimizedCalibration(const ResolvedComposite& eec2, bool engine_off) {
  const std::string path = kGolden + (engine_off ? "optimized_engine_off_calibration.json" : "optimized_calibration.json");
  if (testing::RegeneratingCalibrations()) {
    optimize::OptimizeSpec spec;
    spec.vehicle = testing::DemoVehicle();
    spec.start = testing::GeneratedCalibration(true);
    spec.cycles.push_back({"eec2", eec2.cycle, eec2.spans, eec2.segment_names, eec2.weights});
    for (optimize::OptimizeParameter& p : spec.parameters) {
      if (p.name == "engine_off_cost") p.enabled = engine_off;
    }
    auto r = optimize::OptimizeCalibration(spec);
    if (!r.ok()) throw std::runtime_error(r.status().ToString());
    Calibration best = r->best;
    best.name = engine_off ? "optimized + engine-off cost" : "optimized";
    const Json source = {{"kind", "optimized"},
                         {"from", "generated 3-D calibration, default parameters"},
                         {"cycles", {"eec2"}},
                         {"initial_soc_pct", {35}},
                         {"evaluations", r->evaluations},
                         {"engine_off_cost_searched", engine_off}};
    std::ofstream(path) << codec::CalibrationToJson(best, source, codec::GenerationParamsToJson(r->best_generation)).dump(1)
                        << "\n";
  }
  std::ifstream in(path);
  if (!in) throw std::runtime_error("missing " + path + " (run once with HEVCAL_REGENERATE_GOLDEN=1)");
  auto doc = codec::CalibrationDocumentFromJson(Json::parse(in));
  if (!doc.ok()) throw std::runtime_error(path + ": " + doc.status().ToString());
  return std::move(doc->calibration);
}

struct Row {
  std::string label;
  RunSummary summary;
  bool is_dp = false;
};

std::vector<Row> RunRows(const ResolvedComposite& eec2, const DpResult& dp) {
  const auto vehicle = testing::DemoVehicle();
  std::vector<Calibration> cals;
  auto derived = DpDerivedSchedule(*vehicle, dp.votes, DpScheduleParams{});
  if (!derived.ok()) throw std::runtime_error(derived.status().ToString());
  Calibration d;
  d.name = "DP-derived schedule (2-D)";
  d.schedule = *derived;
  cals.push_back(d);
  cals.push_back(OptimizedCalibration(eec2, false));
  cals.back().name = "Optimized (paper's parameters)";
  cals.push_back(OptimizedCalibration(eec2, true));
  cals.back().name = "Optimized + engine-off cost";
  cals.push_back(testing::GeneratedCalibration(true));
  cals.back().name = "SOC dependent (3-D)";
  cals.push_back(testing::GeneratedCalibration(false));
  cals.back().name = "SOC independent (2-D)";
  Calibration base;
  base.name = "Baseline";
  base.schedule = BaselineSchedule(*vehicle, BaselineParams{}).value();
  cals.push_back(base);
  std::vector<Row> rows{{"DP optimum", dp.run.summary, true}};
  for (const Calibration& c : cals) {
    SimulationOptions o;
    o.initial_soc = 0.35;
    o.segments = eec2.spans;
    auto r = testing::MakeSimulator(c).Run(eec2.cycle, o);
    if (!r.ok()) throw std::runtime_error(c.name + ": " + r.status().ToString());
    rows.push_back({c.name, r->summary, false});
  }
  return rows;
}

std::string Fmt(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

TEST(DpComparison, MatchesTheGoldenTable) {
  const ResolvedComposite eec2 = testing::SharedComposite("eec2");
  const auto vehicle = testing::DemoVehicle();
  const DpResult dp = SolveOrThrow(eec2.cycle, GoldenDp(eec2));
  const double dp_corrected = SocCorrectedFuelG(dp.run.summary, *vehicle);
  const std::vector<Row> rows = RunRows(eec2, dp);

  Json table = Json::object();
  std::ostringstream md;
  md << "| Calibration | Fuel (g) | Final SOC (%) | SOC-corrected fuel (g) | SOC-corrected mpgge | "
        "Gap to DP, SOC-corrected (%) | DP at the same end SOC (g) | Gap at the same end SOC (%) |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Row& row : rows) {
    const RunSummary& s = row.summary;
    const double corrected = SocCorrectedFuelG(s, *vehicle);
    // The DP at this run's end SOC (the charge-sustaining optimum serves for runs that end
    // between 35 % and where it ends: it is optimal for those constraints too).
    double same_end = dp.run.summary.fuel_g;
    if (!row.is_dp && !(s.final_soc >= 0.35 && s.final_soc <= dp.run.summary.final_soc)) {
      DpParams p = GoldenDp(eec2);
      p.final_soc_min = s.final_soc;
      same_end = SolveOrThrow(eec2.cycle, p).run.summary.fuel_g;
    }
    const Json values = {{"fuel_g", s.fuel_g},
                         {"final_soc_pct", s.final_soc * 100.0},
                         {"soc_corrected_fuel_g", corrected},
                         {"vehicle_fuel_economy_mpgge", s.vehicle_fuel_economy_mpgge},
                         {"gap_to_dp_pct", GapToOptimumPct(corrected, dp_corrected)},
                         {"dp_same_end_soc_fuel_g", same_end},
                         {"gap_same_end_soc_pct", GapToOptimumPct(s.fuel_g, same_end)}};
    table[row.label] = values;
    md << "| " << row.label << " | " << Fmt(s.fuel_g, 0) << " | " << Fmt(s.final_soc * 100.0, 2) << " | "
       << Fmt(corrected, 0) << " | " << Fmt(s.vehicle_fuel_economy_mpgge, 1) << " | "
       << Fmt(values["gap_to_dp_pct"].get<double>(), 1) << " | " << Fmt(same_end, 0) << " | "
       << Fmt(values["gap_same_end_soc_pct"].get<double>(), 1) << " |\n";
    // Whatever the numbers: nothing beats the optimum at its own end SOC, every run closes
    // its energy balance and follows the trace.
    EXPECT_LE(same_end, s.fuel_g + 1e-9) << row.label;
    EXPECT_LT(std::abs(s.energy_balance_error_pct), 0.5) << row.label;
    EXPECT_EQ(s.trace_miss_steps, 0) << row.label;
  }
  if (testing::Regenerating()) {
    std::ofstream(kGolden + "dp_comparison.json") << table.dump(1) << "\n";
    std::ofstream(kGolden + "dp_comparison.md") << md.str();
    GTEST_SKIP() << "golden table regenerated: " << kGolden << "dp_comparison.json";
  }
  std::ifstream in(kGolden + "dp_comparison.json");
  ASSERT_TRUE(in) << "missing dp_comparison.json (run once with HEVCAL_REGENERATE_GOLDEN=1)";
  const Json expected = Json::parse(in);
  ASSERT_EQ(expected.size(), table.size());
  for (const auto& [label, values] : expected.items()) {
    ASSERT_TRUE(table.contains(label)) << label;
    for (const auto& [metric, value] : values.items()) {
      const auto [abs_tol, rel_tol] = Tolerances().at(metric);
      const double want = value.get<double>();
      const double got = table[label][metric].get<double>();
      EXPECT_LE(std::abs(got - want), std::max(abs_tol, rel_tol * std::abs(want)))
          << label << " " << metric << ": got " << got << ", golden " << want;
    }
  }
}

}  // namespace
}  // namespace hevcal
