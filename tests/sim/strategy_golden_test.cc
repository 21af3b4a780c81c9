// The online strategies against the optimum on every shared cycle (issue 13), for the demo
// vehicle and the synthetic compact one (core/synthetic_maps.h), through the comparison of
// core/comparison.h (the table of `hevcal compare`): per cycle from 35 % SOC the paper's
// controller (cost function on the Eq 12 SOC-dependent schedule), ECMS (s = 4.25, the default) and the
// adaptive ECMS with its defaults (both on the Eq 12 2-D schedule), and the calibration
// `hevcal calibrate` finds with its defaults (tuned on udds, hwfet, us06 and eec2 from 30,
// 35 and 40 %: sc03 and nycc are cycles it has not seen) — fuel, final SOC, the DP at the
// same end SOC, the gap, shifts per km, engine starts — checked against
// tests/sim/golden/strategy_comparison.json with the tolerances below; the Markdown
// tables (tests/sim/golden/strategy_comparison.md) are README.md's.
//
// The calibrations are checked in (tests/sim/golden/calibrated_*_calibration.json), so
// this test only simulates them. Regenerate deliberately: HEVCAL_REGENERATE_GOLDEN=1
// re-runs both calibrations, rewrites them, the JSON and the Markdown, and the test then
// passes trivially (=tables rewrites the JSON and the Markdown from the checked-in
// calibrations); review the diff before committing it.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/comparison.h"
#include "tests/sim/strategy_fixture.h"

namespace hevcal {
namespace {

using Json = nlohmann::json;

// Column → (absolute tolerance, relative tolerance); a value passes within either.
const std::map<std::string, std::pair<double, double>>& Tolerances() {
  static const std::map<std::string, std::pair<double, double>> kTol = {
      {"fuel_g", {0.5, 0.005}},
      {"final_soc_pct", {0.05, 0.0}},
      {"dp_same_end_soc_fuel_g", {0.5, 0.005}},
      {"gap_same_end_soc_pct", {0.5, 0.0}},
      {"shifts_per_km", {0.0, 0.03}},
      {"engine_starts", {3.0, 0.05}},
      {"trace_miss_time_s", {2.0, 0.0}},
  };
  return kTol;
}

Json Num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::string Fmt(double v, int decimals) {
  if (!std::isfinite(v)) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// The entries of the table for one vehicle.
std::vector<ComparisonEntry> Entries(const testing::StrategyVehicle& v) {
  std::vector<ComparisonEntry> e;
  auto eq12 = [&](bool soc_dependent) {
    auto s = GenerateSchedule(*v.vehicle, GenerationParams{}, soc_dependent);
    if (!s.ok()) throw std::runtime_error(s.status().ToString());
    return std::move(s).value();
  };
  Calibration paper;
  paper.name = "paper";
  paper.schedule = eq12(true);
  e.push_back({"Paper's cost function (Eq 12 3-D)", "eq12-3d", paper});
  Calibration ecms = paper;
  ecms.schedule = eq12(false);
  ecms.torque_split.strategy = EcmsParams{};
  e.push_back({"ECMS, s = 4.25 (Eq 12 2-D)", "eq12-2d", ecms});
  Calibration aecms = ecms;
  aecms.torque_split.strategy = AdaptiveEcmsParams{};
  e.push_back({"Adaptive ECMS, defaults (Eq 12 2-D)", "eq12-2d", aecms});
  e.push_back({"Calibrated adaptive ECMS", "calibrated", testing::CalibratedCalibration(v)});
  return e;
}

ComparisonTable Compare(const testing::StrategyVehicle& v, const std::vector<ComparisonEntry>& entries,
                        const std::vector<double>& socs) {
  ComparisonSpec spec;
  spec.entries = entries;
  spec.cycles = testing::SharedStrategyCycles();
  spec.initial_socs = socs;
  auto t = RunComparison(v.vehicle, spec);
  if (!t.ok()) throw std::runtime_error(t.status().ToString());
  return std::move(t).value();
}

TEST(StrategyComparison, MatchesTheGoldenTables) {
  Json table = Json::object();
  std::ostringstream md;
  for (const testing::StrategyVehicle& v : testing::StrategyVehicles()) {
    const ComparisonTable t = Compare(v, Entries(v), {0.35});
    md << "**" << v.vehicle->spec().name << "**, from 35 % SOC:\n\n"
       << "| Cycle | Strategy | Fuel (g) | Final SOC (%) | DP at the same end SOC (g) | Gap (%) | Shifts per km "
          "| Engine starts | Trace misses (s) |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const ComparisonRow& r : t.rows) {
      // Whatever the numbers: nothing beats the optimum at its own end SOC and every run
      // closes its energy balance (trace misses are a column: the compact vehicle's power
      // is short of US06's hardest accelerations by a few seconds).
      EXPECT_LE(r.dp_fuel_g, r.summary.fuel_g + 1e-6) << r.strategy << " " << r.cycle;
      EXPECT_LT(std::abs(r.summary.energy_balance_error_pct), 0.5) << r.strategy << " " << r.cycle;
      const std::string key = v.vehicle->spec().name + " / " + r.cycle + " / " + r.strategy;
      table[key] = {{"fuel_g", r.summary.fuel_g},
                    {"final_soc_pct", r.summary.final_soc * 100.0},
                    {"dp_same_end_soc_fuel_g", Num(r.dp_fuel_g)},
                    {"gap_same_end_soc_pct", Num(r.gap_pct)},
                    {"shifts_per_km", r.summary.shifts_per_km},
                    {"engine_starts", r.summary.engine_starts},
                    {"trace_miss_time_s", r.summary.trace_miss_time_s}};
    }
    // Rows grouped by cycle in the Markdown.
    for (const ReadyCycle& c : testing::SharedStrategyCycles()) {
      for (const ComparisonRow& r : t.rows) {
        if (r.cycle != c.name) continue;
        md << "| " << r.cycle << " | " << r.strategy << " | " << Fmt(r.summary.fuel_g, 0) << " | "
           << Fmt(r.summary.final_soc * 100.0, 2) << " | " << Fmt(r.dp_fuel_g, 0) << " | " << Fmt(r.gap_pct, 1)
           << " | " << Fmt(r.summary.shifts_per_km, 2) << " | " << r.summary.engine_starts << " | "
           << Fmt(r.summary.trace_miss_time_s, 0) << " |\n";
      }
    }
    md << "\n";
  }
  if (testing::Regenerating()) {
    std::ofstream(testing::GoldenPath("strategy_comparison.json")) << table.dump(1) << "\n";
    std::ofstream(testing::GoldenPath("strategy_comparison.md")) << md.str();
    GTEST_SKIP() << "golden table regenerated: " << testing::GoldenPath("strategy_comparison.json");
  }
  std::ifstream in(testing::GoldenPath("strategy_comparison.json"));
  ASSERT_TRUE(in) << "missing strategy_comparison.json (run once with HEVCAL_REGENERATE_GOLDEN=1)";
  const Json expected = Json::parse(in);
  ASSERT_EQ(expected.size(), table.size());
  for (const auto& [label, values] : expected.items()) {
    ASSERT_TRUE(table.contains(label)) << label;
    for (const auto& [metric, value] : values.items()) {
      const auto [abs_tol, rel_tol] = Tolerances().at(metric);
      if (value.is_null()) {
        EXPECT_TRUE(table[label][metric].is_null()) << label << " " << metric;
        continue;
      }
      const double want = value.get<double>();
      const double got = table[label][metric].get<double>();
      EXPECT_LE(std::abs(got - want), std::max(abs_tol, rel_tol * std::abs(want)))
          << label << " " << metric << ": got " << got << ", golden " << want;
    }
  }
}

}  // namespace
}  // namespace hevcal
