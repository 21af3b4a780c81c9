// The validation params and report JSON (server/codec/validation_json.h).
#include "server/codec/validation_json.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace hevcal::codec {
namespace {

TEST(ValidationJson, ParamsDefaultRoundTripAndNameBadFields) {
  auto d = ValidationParamsFromJson(Json::object());
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  ASSERT_EQ(d->checklist.size(), 6u);
  EXPECT_EQ(d->checklist[0].cycle, "eec2");
  EXPECT_DOUBLE_EQ(*d->checklist[0].initial_soc, 0.30);
  EXPECT_FALSE(d->checklist[3].initial_soc.has_value());
  EXPECT_DOUBLE_EQ(d->charge_sustaining_fraction, 0.01);
  const Json j = ValidationParamsToJson(*d);
  EXPECT_EQ(j["checklist"][3], (Json{{"cycle", "udds"}}));
  EXPECT_EQ(j["charge_sustaining_pct"], 1);
  EXPECT_EQ(j["trace_tolerance"]["speed_tolerance_mph"], 2);
  auto back = ValidationParamsFromJson(Json::parse(j.dump()));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(ValidationParamsToJson(*back), j);

  auto p = ValidationParamsFromJson(Json::parse(
      R"({"checklist":[{"cycle":"nedc","initial_soc_pct":40}],"charge_sustaining_pct":2,"gap_to_dp":true,
          "trace_tolerance":{"speed_tolerance_mph":4,"max_excursion_s":3}})"));
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  ASSERT_EQ(p->checklist.size(), 1u);
  EXPECT_DOUBLE_EQ(*p->checklist[0].initial_soc, 0.40);
  EXPECT_DOUBLE_EQ(p->charge_sustaining_fraction, 0.02);
  EXPECT_TRUE(p->compute_dp_gap);
  EXPECT_DOUBLE_EQ(p->metrics.trace_tolerance.speed_tolerance_mps, 4 * 0.44704);
  EXPECT_DOUBLE_EQ(p->metrics.trace_tolerance.max_excursion_s, 3.0);

  EXPECT_EQ(ValidationParamsFromJson(Json::parse(R"({"checklist":[{"cycle":"udds","soc":3}]})")).status().message(),
            "/checklist/0/soc: unknown field");
  EXPECT_EQ(ValidationParamsFromJson(Json::parse(R"({"checklist":[{"initial_soc_pct":3}]})")).status().message(),
            "/checklist/0/cycle: missing");
  EXPECT_EQ(ValidationParamsFromJson(Json::parse(R"({"checklist":[]})")).status().Pointer(), "/checklist");
  EXPECT_EQ(ValidationParamsFromJson(Json::parse(R"({"checklist":[{"cycle":"udds","initial_soc_pct":130}]})"))
                .status()
                .Pointer(),
            "/checklist/0/initial_soc_pct");
  EXPECT_EQ(ValidationParamsFromJson(Json::parse(R"({"trace_tolerance":{"max_excursion_s":0}})")).status().Pointer(),
            "/trace_tolerance/max_excursion_s");
  EXPECT_EQ(ValidationParamsFromJson(Json::parse(R"({"max_hunting_per_100km":-1})")).status().Pointer(),
            "/max_hunting_per_100km");
}

TEST(ValidationJson, ReportCarriesEveryCheckAndTheRunSummary) {
  ValidationReport r;
  r.passed = false;
  r.failures = {"udds from 35 %: charge_sustaining: too much"};
  ValidationCaseResult c;
  c.cycle = "udds";
  c.initial_soc = 0.35;
  c.passed = false;
  c.summary.fuel_g = 800;
  c.checks.push_back({"charge_sustaining", true, false, 4.1, 1.0, "% of fuel energy", "too much"});
  c.checks.push_back({"gap_to_dp", false, true, std::numeric_limits<double>::quiet_NaN(), 0.0, "%", "no optimum"});
  c.gap_to_dp_pct = 20.5;
  r.cases.push_back(c);
  const Json j = ValidationReportToJson(r);
  EXPECT_FALSE(j["passed"].get<bool>());
  EXPECT_EQ(j["failures"].size(), 1u);
  const Json& e = j["cases"][0];
  EXPECT_EQ(e["cycle"], "udds");
  EXPECT_EQ(e["initial_soc_pct"], 35);
  EXPECT_EQ(e["checks"][0], (Json{{"name", "charge_sustaining"}, {"gated", true}, {"passed", false}, {"measured", 4.1},
                                  {"threshold", 1}, {"unit", "% of fuel energy"}, {"detail", "too much"}}));
  EXPECT_TRUE(e["checks"][1]["measured"].is_null());
  EXPECT_EQ(e["summary"]["fuel_g"], 800);
  EXPECT_EQ(e["gap_to_dp_pct"], 20.5);
  EXPECT_FALSE(e.contains("dp_fuel_g"));
}

}  // namespace
}  // namespace hevcal::codec
