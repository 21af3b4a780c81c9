// The release-gate evidence of core/validation.h on the demo vehicle: the default
// checklist, each check's measured value and threshold, failures that name the case and
// the check, the optional gap to the DP optimum, and bad parameters.
#include "core/validation.h"

#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "tests/sim/sim_fixture.h"

namespace hevcal {
namespace {

// Stored cycles from the shared data, plus "sprint" (0 to 200 km/h in 10 s), which no
// powertrain follows.
Result<DriveCycle> Lookup(const std::string& name) {
  if (name == "sprint") {
    return DriveCycle::Create("sprint", {0, 10, 20, 30}, {0, 200 / 3.6, 200 / 3.6, 0});
  }
  if (name == "nosuch") return Status::NotFound("nosuch: no such cycle");
  return testing::SharedCycle(name);
}

Powertrain Demo() { return std::move(Powertrain::Create(testing::DemoVehicle())).value(); }

TEST(Validation, DefaultChecklistRunsSixCasesWithFourGatedChecksEach) {
  const Calibration cal = testing::GeneratedCalibration(true);
  auto r = RunValidation(Demo(), cal, ValidationParams{}, Lookup);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->cases.size(), 6u);
  const std::vector<std::pair<std::string, double>> expected = {{"eec2", 0.30}, {"eec2", 0.35}, {"eec2", 0.40},
                                                                {"udds", 0.35}, {"hwfet", 0.35}, {"us06", 0.35}};
  bool all = true;
  for (size_t i = 0; i < r->cases.size(); ++i) {
    const ValidationCaseResult& c = r->cases[i];
    EXPECT_EQ(c.cycle, expected[i].first);
    EXPECT_DOUBLE_EQ(c.initial_soc, expected[i].second);
    ASSERT_EQ(c.checks.size(), 4u);
    std::set<std::string> names;
    bool passed = true;
    for (const ValidationCheck& k : c.checks) {
      names.insert(k.name);
      EXPECT_TRUE(k.gated);
      EXPECT_FALSE(k.detail.empty());
      passed = passed && k.passed;
    }
    EXPECT_EQ(names, (std::set<std::string>{"charge_sustaining", "trace", "hunting", "energy_balance"}));
    EXPECT_EQ(c.passed, passed);
    all = all && passed;
    // The measured values are the run's.
    EXPECT_DOUBLE_EQ(c.checks[2].measured, c.summary.hunting_per_100km);
    EXPECT_DOUBLE_EQ(c.checks[3].measured, std::abs(c.summary.energy_balance_error_pct));
    EXPECT_TRUE(c.checks[1].passed) << c.checks[1].detail;  // the demo follows every trace
    EXPECT_TRUE(c.checks[3].passed);
    EXPECT_DOUBLE_EQ(c.checks[0].threshold, 1.0);
    const double nec_wh = (c.summary.final_soc - 0.35) * 39.2 * 340;
    EXPECT_NEAR(c.checks[0].measured, std::abs(nec_wh) * 3600 / c.summary.fuel_energy_j * 100, 1e-9);
  }
  EXPECT_EQ(r->passed, all);
  EXPECT_EQ(r->failures.empty(), all);
}

TEST(Validation, FailuresNameTheCaseTheCheckAndTheNumbers) {
  const Calibration cal = testing::GeneratedCalibration(false);
  ValidationParams p;
  p.checklist = {{"udds", 0.35}, {"sprint", std::nullopt}};
  p.charge_sustaining_fraction = 1e-9;
  auto r = RunValidation(Demo(), cal, p, Lookup);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_FALSE(r->passed);
  ASSERT_EQ(r->cases.size(), 2u);
  EXPECT_FALSE(r->cases[0].checks[0].passed);
  EXPECT_TRUE(r->cases[0].checks[1].passed);
  EXPECT_FALSE(r->cases[1].checks[1].passed);
  ASSERT_GE(r->failures.size(), 3u);
  EXPECT_EQ(r->failures[0].rfind("udds from 35 %: charge_sustaining: final SOC", 0), 0u) << r->failures[0];
  bool trace = false;
  for (const std::string& f : r->failures) trace = trace || f.rfind("sprint from 35 %: trace: the driven speed", 0) == 0;
  EXPECT_TRUE(trace);
}

TEST(Validation, TheGapToTheDpOptimumIsReportedNotGated) {
  const Calibration cal = testing::GeneratedCalibration(false);
  ValidationParams p;
  p.checklist = {{"udds", 0.35}};
  p.compute_dp_gap = true;
  p.dp.soc_step = 0.002;
  p.dp.motor_torque_levels = 21;
  auto r = RunValidation(Demo(), cal, p, Lookup);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->cases[0].checks.size(), 5u);
  const ValidationCheck& gap = r->cases[0].checks[4];
  EXPECT_EQ(gap.name, "gap_to_dp");
  EXPECT_FALSE(gap.gated);
  ASSERT_TRUE(r->cases[0].gap_to_dp_pct.has_value());
  EXPECT_GT(*r->cases[0].gap_to_dp_pct, 0.0);
  EXPECT_DOUBLE_EQ(gap.measured, *r->cases[0].gap_to_dp_pct);
  EXPECT_LT(*r->cases[0].dp_fuel_g, r->cases[0].summary.fuel_g);
}

TEST(Validation, BadParamsAndUnknownCyclesNameTheirField) {
  const Calibration cal = testing::GeneratedCalibration(false);
  ValidationParams p;
  p.checklist.clear();
  EXPECT_EQ(RunValidation(Demo(), cal, p, Lookup).status().Pointer(), "/checklist");
  p.checklist = {{"udds", 1.5}};
  EXPECT_EQ(RunValidation(Demo(), cal, p, Lookup).status().Pointer(), "/checklist/0/initial_soc_pct");
  p.checklist = {{"udds", 0.35}, {"nosuch", 0.35}};
  const Status s = RunValidation(Demo(), cal, p, Lookup).status();
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_NE(s.message().find("nosuch"), std::string::npos) << s.ToString();
  p = ValidationParams{};
  p.max_hunting_per_100km = -1;
  EXPECT_EQ(RunValidation(Demo(), cal, p, Lookup).status().Pointer(), "/max_hunting_per_100km");
}

}  // namespace
}  // namespace hevcal
