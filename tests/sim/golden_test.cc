// The paper's comparison on the demo vehicle (Table 1 and Tables C1/C2): the generated
// SOC-independent (2-D) and SOC-dependent (3-D) schedules and a conventional engine-speed
// baseline (core/baseline_schedule.h, standing in for the unpublished stock 8L45 schedule),
// on eec2 from 30, 35 and 40 % SOC with the default torque split, checked against the
// golden table tests/sim/golden/paper_comparison.json with the tolerances below.
//
// Regenerate only deliberately: HEVCAL_REGENERATE_GOLDEN=1 rewrites the JSON and the
// Markdown tables (tests/sim/golden/paper_comparison.md, pasted into README.md) and the
// test then passes trivially; review the diff before committing it.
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
#include "core/sweep.h"
#include "tests/sim/sim_fixture.h"

namespace hevcal {
namespace {

using Json = nlohmann::json;

const std::string kGoldenJson = std::string(HEVCAL_SOURCE_DIR) + "/tests/sim/golden/paper_comparison.json";
const std::string kGoldenMd = std::string(HEVCAL_SOURCE_DIR) + "/tests/sim/golden/paper_comparison.md";

// Metric → (absolute tolerance, relative tolerance); a value passes when within either.
const std::map<std::string, std::pair<double, double>>& Tolerances() {
  static const std::map<std::string, std::pair<double, double>> kTol = {
      {"initial_soc_pct", {1e-9, 0.0}},
      {"final_soc_pct", {0.1, 0.0}},
      {"fuel_g", {0.0, 0.01}},
      {"engine_fuel_economy_mpg", {0.0, 0.01}},
      {"engine_efficiency_pct", {0.3, 0.0}},
      {"motor_discharge_efficiency_pct", {0.5, 0.0}},
      {"motor_charge_efficiency_pct", {0.5, 0.0}},
      {"vehicle_fuel_economy_mpgge", {0.0, 0.01}},
      {"vehicle_efficiency_pct", {0.3, 0.0}},
      {"shifts_per_km", {0.0, 0.03}},
      {"engine_starts", {3.0, 0.0}},
      {"distance_km", {0.0, 0.001}},
      {"energy_balance_error_pct", {0.01, 0.0}},
  };
  return kTol;
}

// Rows of the README tables, in the paper's order.
const char* const kTableRows[] = {"initial_soc_pct",
                                  "final_soc_pct",
                                  "engine_fuel_economy_mpg",
                                  "engine_efficiency_pct",
                                  "motor_discharge_efficiency_pct",
                                  "motor_charge_efficiency_pct",
                                  "vehicle_fuel_economy_mpgge",
                                  "vehicle_efficiency_pct",
                                  "fuel_g",
                                  "shifts_per_km",
                                  "engine_starts"};

SweepTable RunComparison() {
  const auto vehicle = testing::DemoVehicle();
  SweepSpec spec;
  spec.calibrations.push_back(testing::GeneratedCalibration(false));
  spec.calibrations.push_back(testing::GeneratedCalibration(true));
  Calibration baseline;
  baseline.name = "baseline";
  auto schedule = BaselineSchedule(*vehicle, BaselineParams{});
  if (!schedule.ok()) throw std::runtime_error(schedule.status().ToString());
  baseline.schedule = std::move(schedule).value();
  spec.calibrations.push_back(baseline);
  const ResolvedComposite eec2 = testing::SharedComposite("eec2");
  spec.cycles.push_back({"eec2", eec2.cycle, eec2.spans, eec2.segment_names, eec2.weights});
  spec.initial_socs = {0.35, 0.30, 0.40};
  spec.reference_column = 0;  // 2-D from 35 %, the paper's reference column
  auto t = RunSweep(vehicle, spec);
  if (!t.ok()) throw std::runtime_error(t.status().ToString());
  return std::move(t).value();
}

const SweepRow& Row(const SweepTable& t, const std::string& name) {
  for (const SweepRow& r : t.rows) {
    if (r.name == name) return r;
  }
  throw std::runtime_error("no row " + name);
}

int Column(const SweepTable& t, const std::string& cal, double soc) {
  for (size_t i = 0; i < t.columns.size(); ++i) {
    if (t.columns[i].calibration == cal && std::abs(t.columns[i].initial_soc - soc) < 1e-9) return static_cast<int>(i);
  }
  throw std::runtime_error("no column " + cal);
}

std::string Fmt(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string Pct(double v) {
  if (!std::isfinite(v)) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.2f%%", v);
  return buf;
}

// A Markdown table of `cols` with % differences of each against the first.
std::string MarkdownTable(const SweepTable& t, const std::vector<std::pair<std::string, int>>& cols) {
  std::ostringstream os;
  os << "| Parameter | Unit |";
  for (const auto& c : cols) os << " " << c.first << " |";
  for (size_t i = 1; i < cols.size(); ++i) os << " " << cols[i].first << " vs " << cols[0].first << " |";
  os << "\n|---|---|";
  for (size_t i = 0; i < 2 * cols.size() - 1; ++i) os << "---:|";
  os << "\n";
  for (const char* name : kTableRows) {
    const SweepRow& r = Row(t, name);
    const int decimals = r.unit.empty() ? 0 : (r.name == "fuel_g" ? 0 : (r.name == "shifts_per_km" ? 2 : 1));
    os << "| " << r.label << " | " << r.unit << " |";
    for (const auto& c : cols) os << " " << Fmt(r.values[static_cast<size_t>(c.second)], decimals) << " |";
    const double ref = r.values[static_cast<size_t>(cols[0].second)];
    for (size_t i = 1; i < cols.size(); ++i) {
      const double v = r.values[static_cast<size_t>(cols[i].second)];
      os << " " << (ref != 0 ? Pct((v - ref) / std::abs(ref) * 100.0) : (v == 0 ? Pct(0) : Pct(NAN))) << " |";
    }
    os << "\n";
  }
  return os.str();
}

TEST(PaperComparison, MatchesTheGoldenTable) {
  const SweepTable t = RunComparison();
  Json golden = Json::object();
  for (const SweepColumn& c : t.columns) {
    Json col = Json::object();
    for (const SweepRow& r : t.rows) {
      if (Tolerances().count(r.name)) col[r.name] = r.values[&c - t.columns.data()];
    }
    golden[c.Label()] = col;
  }
  if (testing::Regenerating()) {
    std::ofstream(kGoldenJson) << golden.dump(1) << "\n";
    const int d2 = Column(t, "2d", 0.35), d3 = Column(t, "3d", 0.35), base = Column(t, "baseline", 0.35);
    const int d3_30 = Column(t, "3d", 0.30), d3_40 = Column(t, "3d", 0.40);
    std::ofstream md(kGoldenMd);
    md << "eec2 from 35 % SOC (the paper's Table 1, plus the baseline):\n\n"
       << MarkdownTable(t, {{"SOC independent (2-D)", d2}, {"SOC dependent (3-D)", d3}, {"Baseline", base}})
       << "\nSOC-dependent (3-D) schedule from 30, 35 and 40 % (Tables C1/C2):\n\n"
       << MarkdownTable(t, {{"35 % (at target)", d3}, {"30 % (5 % below)", d3_30}, {"40 % (5 % above)", d3_40}});
    GTEST_SKIP() << "golden table regenerated: " << kGoldenJson;
  }
  std::ifstream in(kGoldenJson);
  ASSERT_TRUE(in) << "missing " << kGoldenJson << " (run once with HEVCAL_REGENERATE_GOLDEN=1)";
  const Json expected = Json::parse(in);
  ASSERT_EQ(expected.size(), golden.size());
  for (const auto& [label, col] : expected.items()) {
    ASSERT_TRUE(golden.contains(label)) << label;
    for (const auto& [metric, value] : col.items()) {
      const auto [abs_tol, rel_tol] = Tolerances().at(metric);
      const double want = value.get<double>();
      const double got = golden[label][metric].get<double>();
      EXPECT_LE(std::abs(got - want), std::max(abs_tol, rel_tol * std::abs(want)))
          << label << " " << metric << ": got " << got << ", golden " << want;
    }
  }
}

// The paper's qualitative findings hold on the demo vehicle, whatever the golden numbers.
TEST(PaperComparison, ChargeSustainsAndTheSocDependentScheduleReactsToSoc) {
  const SweepTable t = RunComparison();
  const SweepRow& final_soc = Row(t, "final_soc_pct");
  for (size_t i = 0; i < t.columns.size(); ++i) {
    EXPECT_NEAR(final_soc.values[i], 35.0, 1.5) << t.columns[i].Label();
    EXPECT_LT(std::abs(Row(t, "energy_balance_error_pct").values[i]), 0.5);
  }
  // From below target the 3-D schedule holds lower gears (more shifts, as the paper's
  // Figure 12 describes: later upshifts, earlier downshifts).
  const SweepRow& shifts = Row(t, "shifts");
  EXPECT_NE(shifts.values[static_cast<size_t>(Column(t, "3d", 0.30))],
            shifts.values[static_cast<size_t>(Column(t, "2d", 0.30))]);
}

}  // namespace
}  // namespace hevcal
