// Measured-run metrics on hand-computable traces (the toy vehicle of tests/testing).
#include "core/measured_run.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "core/units.h"
#include "tests/testing/toy_vehicle.h"

namespace hevcal {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::Not;

Powertrain Toy() {
  auto v = Vehicle::Create(testing::ToyVehicleSpec());
  EXPECT_TRUE(v.ok()) << v.status().ToString();
  auto p = Powertrain::Create(std::move(v).value());
  EXPECT_TRUE(p.ok());
  return std::move(p).value();
}

// 0 → 5 m/s over 5 s, then 5 s at 5 m/s: 37.5 m.
DriveCycle Ramp() {
  auto c = DriveCycle::Create("ramp", {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, {0, 1, 2, 3, 4, 5, 5, 5, 5, 5, 5});
  EXPECT_TRUE(c.ok());
  return std::move(c).value();
}

// f(t) every step_s for t = 0 .. span_s, stamped start_s + t on the logger's clock.
template <typename F>
MeasuredSeries Sampled(F f, double start_s, double step_s, double span_s) {
  MeasuredSeries s;
  const int n = static_cast<int>(span_s / step_s + 0.5);
  for (int i = 0; i <= n; ++i) {
    s.time_s.push_back(start_s + step_s * i);
    s.values.push_back(f(step_s * i));
  }
  return s;
}

// At 2 Hz over 10 s from the logger's t = 100 s.
MeasuredSeries Series(double (*f)(double)) { return Sampled(f, 100.0, 0.5, 10.0); }

void Set(MeasuredRun* r, Signal s, MeasuredSeries m) { r->series[static_cast<size_t>(s)] = std::move(m); }

MeasuredRun RampRun() {
  MeasuredRun r;
  Set(&r, Signal::kSpeed, Series([](double t) { return std::min(t, 5.0); }));
  Set(&r, Signal::kFuelRate, Series([](double) { return 1.0; }));
  Set(&r, Signal::kEngineSpeed, Series([](double) { return 200.0; }));
  Set(&r, Signal::kEngineTorque, Series([](double) { return 50.0; }));
  Set(&r, Signal::kBatteryCurrent, Series([](double) { return 40.0; }));
  Set(&r, Signal::kGear, Series([](double t) { return t < 5 ? 1.0 : 2.0; }));
  r.initial_soc = 0.5;
  r.bag_emissions_g = EmissionTotals{0.1, 1.0, 30.0};
  return r;
}

TEST(MeasuredRun, Table1MetricsOfAHandComputableRun) {
  const Powertrain pt = Toy();
  auto m = ComputeMeasuredMetrics(RampRun(), pt, Ramp(), {});
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  const RunSummary& s = m->summary;
  EXPECT_DOUBLE_EQ(m->time_offset_s, 100.0);
  EXPECT_DOUBLE_EQ(m->measured_duration_s, 10.0);
  EXPECT_NEAR(s.distance_m, 37.5, 1e-9);
  EXPECT_NEAR(s.target_distance_m, 37.5, 1e-9);
  EXPECT_NEAR(s.fuel_g, 10.0, 1e-12);  // 1 g/s over (0, 10]
  EXPECT_NEAR(s.fuel_l, 10.0 / 749.0, 1e-12);
  EXPECT_NEAR(s.engine_on_time_s, 10.0, 1e-12);
  EXPECT_NEAR(s.engine_on_distance_m, 37.5, 1e-9);
  const double gallons = 10.0 / 749.0 / units::kLitersPerUsGallon;
  EXPECT_NEAR(s.engine_fuel_economy_mpg, 37.5 / units::kMetersPerMile / gallons, 1e-9);
  EXPECT_NEAR(s.engine_efficiency, 50.0 * 200.0 * 10.0 / (10.0 * 42600.0), 1e-12);
  // Coulomb counting from 50 %: 40 A for 10 s out of 40 Ah.
  EXPECT_DOUBLE_EQ(s.initial_soc, 0.5);
  EXPECT_NEAR(s.final_soc, 0.5 - 400.0 / (40.0 * 3600.0), 1e-12);
  EXPECT_NEAR(m->soc_integrated_final, s.final_soc, 1e-15);
  EXPECT_FALSE(m->soc_logged);
  EXPECT_TRUE(std::isnan(m->soc_logged_minus_integrated));
  EXPECT_EQ(s.shifts, 1);
  EXPECT_EQ(s.engine_starts, 0);  // on from the first sample
  // Eq 13 with the toy battery (40 Ah, 350 V) and 0.0375 km.
  EXPECT_NEAR(s.ec_ess_wh_per_km, (400.0 / (40.0 * 3600.0)) * 40.0 * 350.0 / 0.0375, 1e-9);
  // Eq 18 on the engine-on distance; gasoline 0.866 carbon, 749 g/L.
  const double fcc = 0.866 * 749.0 * units::kLitersPerUsGallon;
  const double carbon = 0.817 * 0.1 + 0.429 * 1.0 + 0.273 * 30.0;
  EXPECT_NEAR(m->carbon_balance_fuel_economy_mpg, fcc / (carbon / (37.5 / units::kMetersPerMile)), 1e-9);
  EXPECT_EQ(m->emissions_source, "bags");
  EXPECT_NEAR(m->carbon_balance_difference_pct,
              (m->carbon_balance_fuel_economy_mpg - s.engine_fuel_economy_mpg) / m->carbon_balance_fuel_economy_mpg * 100,
              1e-9);
  // The driven trace is the target: no misses and J2951 at zero.
  EXPECT_EQ(s.trace_miss_steps, 0);
  EXPECT_NEAR(s.j2951_rmsse_mps, 0.0, 1e-12);
  EXPECT_NEAR(s.j2951_er_pct, 0.0, 1e-9);
  // No motor torque or speed: the motor rows are unmeasured, the rest is not.
  EXPECT_THAT(m->unmeasured, Contains("motor_discharge_efficiency_pct"));
  EXPECT_THAT(m->unmeasured, Contains("energy_balance_error_pct"));
  EXPECT_THAT(m->unmeasured, Not(Contains("fuel_g")));
  EXPECT_THAT(m->unmeasured, Not(Contains("final_soc_pct")));
  EXPECT_TRUE(std::isnan(s.motor_charge_efficiency));
  EXPECT_TRUE(std::isnan(s.energy_balance_error_pct));
  // The trace on the cycle's 11 points.
  ASSERT_EQ(m->trace.time_s.size(), 11u);
  EXPECT_EQ(m->trace.gear[4], 1);
  EXPECT_EQ(m->trace.gear[6], 2);
}

TEST(MeasuredRun, LoggedAndIntegratedSocAreBothReported) {
  MeasuredRun r = RampRun();
  r.initial_soc.reset();
  Set(&r, Signal::kSoc, Series([](double t) { return 0.6 - 40.0 * t / (40.0 * 3600.0) + 0.001 * (t >= 10); }));
  auto m = ComputeMeasuredMetrics(r, Toy(), Ramp(), {});
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_TRUE(m->soc_logged);
  EXPECT_DOUBLE_EQ(m->summary.initial_soc, 0.6);
  EXPECT_NEAR(m->summary.final_soc, 0.6 - 400.0 / 144000.0 + 0.001, 1e-12);
  EXPECT_NEAR(m->soc_integrated_final, 0.6 - 400.0 / 144000.0, 1e-12);
  EXPECT_NEAR(m->soc_logged_minus_integrated, 0.001, 1e-12);
}

TEST(MeasuredRun, TraceMissesAndSegments) {
  MeasuredRun r = RampRun();
  // 2 m/s short over the plateau: outside the ±2 mph band from t = 6.
  Set(&r, Signal::kSpeed, Series([](double t) { return t < 5 ? t : (t < 6 ? 5.0 - 2.0 * (t - 5) : 3.0); }));
  const std::vector<SegmentSpan> spans{{0, 5, 0}, {5, 10, 1}};
  auto m = ComputeMeasuredMetrics(r, Toy(), Ramp(), spans);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_GT(m->summary.trace_miss_steps, 0);
  EXPECT_NEAR(m->summary.max_speed_error_mps, 2.0, 1e-12);
  EXPECT_NEAR(m->summary.distance_short_m, 9.0, 1e-9);  // 37.5 m − (12.5 + 4 + 12) m
  EXPECT_LT(m->summary.j2951_dr_pct, -20.0);
  EXPECT_GT(m->summary.j2951_rmsse_mps, 1.0);
  ASSERT_EQ(m->segment_summaries.size(), 2u);
  EXPECT_NEAR(m->segment_summaries[0].fuel_g, 5.0, 1e-12);
  EXPECT_NEAR(m->segment_summaries[1].fuel_g, 5.0, 1e-12);
  EXPECT_EQ(m->segment_summaries[0].shifts + m->segment_summaries[1].shifts, 1);
}

TEST(MeasuredRun, ModalEmissionsWhenThereAreNoBags) {
  MeasuredRun r = RampRun();
  r.bag_emissions_g.reset();
  Set(&r, Signal::kHc, Series([](double) { return 0.01; }));
  Set(&r, Signal::kCo, Series([](double) { return 0.1; }));
  Set(&r, Signal::kCo2, Series([](double) { return 3.0; }));
  auto m = ComputeMeasuredMetrics(r, Toy(), Ramp(), {});
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->emissions_source, "modal");
  EXPECT_NEAR(m->emissions_g->co2_g, 30.0, 1e-12);
  EXPECT_NEAR(m->emissions_g->hc_g, 0.1, 1e-12);
}

TEST(MeasuredRun, ALogStartedBeforeTheTraceIsAligned) {
  // The logger ran from t = 100 s; the ramp starts at 106.3 s, the log ends at 125 s.
  MeasuredRun r;
  Set(&r, Signal::kSpeed, Sampled([](double t) { return std::clamp(t - 6.3, 0.0, 5.0); }, 100.0, 0.1, 25.0));
  Set(&r, Signal::kFuelRate, Sampled([](double) { return 1.0; }, 100.0, 0.1, 25.0));
  r.initial_soc = 0.5;
  auto m = ComputeMeasuredMetrics(r, Toy(), Ramp(), {});
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->time_offset_source, "aligned");
  EXPECT_NEAR(m->time_offset_s, 106.3, 1e-9);
  EXPECT_NEAR(m->summary.distance_m, 37.5, 1e-6);
  EXPECT_NEAR(m->summary.j2951_rmsse_mps, 0.0, 1e-6);
  // Given explicitly, the offset is used as it is.
  r.time_offset_s = 100.0;
  auto given = ComputeMeasuredMetrics(r, Toy(), Ramp(), {});
  ASSERT_TRUE(given.ok());
  EXPECT_EQ(given->time_offset_source, "given");
  EXPECT_GT(given->summary.j2951_rmsse_mps, 1.0);
}

TEST(MeasuredRun, RefusesRunsThatDoNotCoverTheCycle) {
  MeasuredRun r = RampRun();
  auto no_speed = r;
  no_speed.series[static_cast<size_t>(Signal::kSpeed)].reset();
  EXPECT_EQ(ComputeMeasuredMetrics(no_speed, Toy(), Ramp(), {}).status().message(),
            "/channels/speed: is required (the driven speed)");
  auto late = r;
  late.time_offset_s = 107.0;  // the log holds only 3 s of the cycle
  EXPECT_THAT(ComputeMeasuredMetrics(late, Toy(), Ramp(), {}).status().message(),
              HasSubstr("/channels/speed: covers 3 s of the cycle's 10 s"));
  auto short_fuel = r;
  MeasuredSeries f = Series([](double) { return 1.0; });
  f.time_s.resize(10);
  f.values.resize(10);
  Set(&short_fuel, Signal::kFuelRate, f);
  EXPECT_EQ(ComputeMeasuredMetrics(short_fuel, Toy(), Ramp(), {}).status().message(),
            "/channels/fuel_rate: covers t = 100–104.5 s, the run needs 100–110 s");
  auto backwards = r;
  MeasuredSeries g = Series([](double) { return 1.0; });
  g.time_s[3] = g.time_s[2];
  Set(&backwards, Signal::kGear, g);
  EXPECT_EQ(ComputeMeasuredMetrics(backwards, Toy(), Ramp(), {}).status().message(),
            "/channels/gear: time does not increase at sample 3 (t = 101 s)");
}

// Eq 18 by hand from the paper's Table B1 (total emissions, engine-on distance) for E85 as
// CONTRACT.md defines it (carbon mass fraction 0.57, 781 g/L):
//   FCC = 0.57 · 781 g/L · 3.785411784 L/gal = 1685.15 g/gal
//   SOC independent: C = 0.817·2.6 + 0.429·18.1 + 0.273·8978.2 = 2460.94 g over 21.3 mi
//                    → FE = 1685.15 / (2460.94 / 21.3) = 14.585 mpg (the paper: 14.8)
//   SOC dependent:   C = 0.817·2.8 + 0.429·19.2 + 0.273·7736.2 = 2122.51 g over 21.9 mi
//                    → FE = 17.387 mpg (the paper: 17.7)
// The paper's FCC is not given; its values are about 1.5 % higher (FCC ≈ 1710 g/gal). Its
// stock-transmission row (8.0 engine-on miles) matches no distance of Table B1 (13.4 mpg
// needs ≈ 18 mi), so it is left out. Table 3's "percent difference" is (Eq 18 − Eq 17) /
// Eq 18: (14.8 − 18.0) / 14.8 = −21.6 %, (17.7 − 18.5) / 17.7 = −4.5 %.
TEST(MeasuredRun, CarbonBalanceFromThePapersTable3) {
  const FuelProperties e85{"E85", 28260.0, 781.0, 0.57};
  EXPECT_NEAR(FuelCarbonGramsPerGallon(e85), 1685.152, 1e-3);
  const double km = units::kMetersPerMile / 1000.0;
  EXPECT_NEAR(CarbonBalanceFuelEconomyMpg(2.6, 18.1, 8978.2, 21.3 * km, FuelCarbonGramsPerGallon(e85)), 14.5854, 1e-4);
  EXPECT_NEAR(CarbonBalanceFuelEconomyMpg(2.8, 19.2, 7736.2, 21.9 * km, FuelCarbonGramsPerGallon(e85)), 17.3874, 1e-4);

  // The same through a measured run: 21.3 mi at constant speed with the engine on, fuel
  // flow for 18.0 mpg (Eq 17, the paper's SOC-independent VIL figure), Table B1's bags.
  VehicleSpec spec = testing::ToyVehicleSpec();
  spec.engine.fuel = e85;
  auto vehicle = Vehicle::Create(spec);
  ASSERT_TRUE(vehicle.ok());
  auto pt = Powertrain::Create(std::move(vehicle).value());
  ASSERT_TRUE(pt.ok());
  const double duration = 1000.0;
  const double v = 21.3 * units::kMetersPerMile / duration;
  auto cycle = DriveCycle::Create("flat", {0, duration}, {v, v});
  ASSERT_TRUE(cycle.ok());
  const double fuel_gps = 21.3 / 18.0 * units::kLitersPerUsGallon * 781.0 / duration;
  MeasuredRun r;
  auto constant = [](double x) { return Sampled([x](double) { return x; }, 0.0, 1.0, 1000.0); };
  Set(&r, Signal::kSpeed, constant(v));
  Set(&r, Signal::kFuelRate, constant(fuel_gps));
  Set(&r, Signal::kEngineSpeed, constant(250.0));
  r.initial_soc = 0.5;
  r.bag_emissions_g = EmissionTotals{2.6, 18.1, 8978.2};
  auto m = ComputeMeasuredMetrics(r, *pt, *cycle, {});
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_NEAR(m->summary.engine_fuel_economy_mpg, 18.0, 1e-9);
  EXPECT_NEAR(m->carbon_balance_fuel_economy_mpg, 14.5854, 1e-4);
  EXPECT_NEAR(m->carbon_balance_difference_pct, (14.5854 - 18.0) / 14.5854 * 100.0, 1e-3);
  // The paper's own pairs reproduce its Table 3 column with this definition.
  for (const auto& [cb, inst, pct] : {std::tuple{14.8, 18.0, -21.6}, std::tuple{17.7, 18.5, -4.5},
                                      std::tuple{13.4, 14.6, -9.0}}) {
    EXPECT_NEAR((cb - inst) / cb * 100.0, pct, 0.05);
  }
}

}  // namespace
}  // namespace hevcal
