// Run metrics by hand (Eq 13–18), the energy-balance residual, SAE J2951 ratings, the
// weighted composite result and the stable metric names.
#include "core/metrics.h"

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/units.h"
#include "tests/testing/toy_vehicle.h"

namespace hevcal {
namespace {

Vehicle Toy() { return std::move(Vehicle::Create(testing::ToyVehicleSpec())).value(); }

TEST(Metrics, Table1RowsByHand) {
  // Toy: battery 40 Ah / 350 V nominal; gasoline 42 600 J/g, 749 g/L.
  RunTotals t;
  t.initial_soc = 0.35;
  t.soc_change = 0.01;
  t.distance_m = 10000;
  t.engine_on_distance_m = 8000;
  t.fuel_g = 500;
  t.fuel_energy_j = 500 * 42600.0;
  t.engine_work_j = 0.3 * t.fuel_energy_j;
  t.motoring_mechanical_j = 90;
  t.motoring_electrical_j = 100;
  t.generating_mechanical_j = 100;
  t.generating_electrical_j = 80;
  t.positive_wheel_work_j = 5e6;
  t.shifts = 25;
  const RunSummary s = Summarize(t, Toy());
  EXPECT_DOUBLE_EQ(s.final_soc, 0.36);
  const double ec_ess = (0.35 - 0.36) * 40 * 350 / 10.0;  // Wh/km, Eq 13
  const double ec_fuel = 500 * 42600.0 / 3600.0 / 10.0;  // Eq 14
  EXPECT_NEAR(s.ec_ess_wh_per_km, ec_ess, 1e-9);
  EXPECT_NEAR(s.ec_fuel_wh_per_km, ec_fuel, 1e-9);
  EXPECT_NEAR(s.ec_fuel_corrected_wh_per_km, ec_fuel + 0.25 * ec_ess, 1e-9);  // Eq 15
  EXPECT_NEAR(s.vehicle_fuel_economy_mpgge, 33705.0 / (ec_fuel + 1.25 * ec_ess) / 1.609344, 1e-9);  // Eq 16
  const double gallons = 500 / 749.0 / 3.785411784;
  EXPECT_NEAR(s.engine_fuel_economy_mpg, 8000 / 1609.344 / gallons, 1e-9);  // Eq 17
  EXPECT_NEAR(s.engine_efficiency, 0.3, 1e-12);
  EXPECT_NEAR(s.motor_discharge_efficiency, 0.9, 1e-12);
  EXPECT_NEAR(s.motor_charge_efficiency, 0.8, 1e-12);
  EXPECT_NEAR(s.vehicle_efficiency, 5e6 / (t.fuel_energy_j + (0.35 - 0.36) * 40 * 350 * 3600), 1e-12);
  EXPECT_NEAR(s.shifts_per_km, 2.5, 1e-12);
}

TEST(Metrics, EnergyBalanceResidualIsRelativeToTheSources) {
  RunTotals t;
  t.fuel_energy_j = 1000;
  t.battery_chemical_out_j = 200;
  t.battery_chemical_in_j = 100;
  t.engine_loss_j = 700;
  t.road_load_work_j = 250;
  t.kinetic_energy_change_j = 0;
  t.battery_loss_j = 10;
  EXPECT_NEAR(EnergyBalanceErrorPct(t), (1100.0 - 960.0) / 1200.0 * 100.0, 1e-12);
  t.road_load_work_j = 390;
  EXPECT_NEAR(EnergyBalanceErrorPct(t), 0.0, 1e-12);
}

// The paper's Table 3 (VIL, E85): carbon-balance fuel economy of the SOC-independent and
// SOC-dependent runs from Table B1's emissions over the engine-on distance. With E85 at
// 0.57 carbon mass fraction and 781 g/L the result is within 2.5 % of the paper's (the
// paper's fuel carbon content is not printed).
TEST(Metrics, CarbonBalanceFuelEconomyReproducesThePapersTable3) {
  const double fcc = FuelCarbonGramsPerGallon(FuelProperties{});
  EXPECT_NEAR(fcc, 0.57 * 781 * 3.785411784, 1e-9);
  const double indep = CarbonBalanceFuelEconomyMpg(2.6, 18.1, 8978.2, 21.3 * 1.609344, fcc);
  const double dep = CarbonBalanceFuelEconomyMpg(2.8, 19.2, 7736.2, 21.9 * 1.609344, fcc);
  EXPECT_NEAR(indep, 14.8, 0.025 * 14.8);
  EXPECT_NEAR(dep, 17.7, 0.025 * 17.7);
  // By hand: FCC / ((0.817·HC + 0.429·CO + 0.273·CO2) / miles).
  EXPECT_NEAR(CarbonBalanceFuelEconomyMpg(1, 2, 3, 1.609344, 100), 100 / (0.817 + 0.858 + 0.819), 1e-12);
  EXPECT_EQ(CarbonBalanceFuelEconomyMpg(0, 0, 0, 10, 100), 0.0);
}

TEST(J2951, IdenticalTracesRateZeroAndAShortfallIsSeen) {
  std::vector<double> t, v, slow;
  for (int i = 0; i <= 200; ++i) {
    t.push_back(i);
    const double s = i < 100 ? 0.2 * i : std::max(0.0, 20.0 - 0.4 * (i - 100));
    v.push_back(s);
    slow.push_back(0.9 * s);
  }
  const J2951RoadLoad rl = J2951RoadLoadFor(Toy());
  EXPECT_DOUBLE_EQ(rl.a_n, 100);
  EXPECT_DOUBLE_EQ(rl.c_n_per_mps2, 0.4);
  EXPECT_DOUBLE_EQ(rl.equivalent_mass_kg, 1.015 * 1500);
  const DriveQuality same = ComputeJ2951(t, v, v, rl);
  EXPECT_EQ(same.er_pct, 0.0);
  EXPECT_EQ(same.dr_pct, 0.0);
  EXPECT_EQ(same.eer_pct, 0.0);
  EXPECT_EQ(same.ascr_pct, 0.0);
  EXPECT_EQ(same.iwr_pct, 0.0);
  EXPECT_EQ(same.rmsse_mps, 0.0);
  const DriveQuality q = ComputeJ2951(t, v, slow, rl);
  EXPECT_NEAR(q.dr_pct, -10.0, 0.1);
  EXPECT_NEAR(q.ascr_pct, -10.0, 0.3);  // the 0.03 m/s floor shifts it slightly
  EXPECT_LT(q.iwr_pct, -15.0);  // inertial work ∝ a·v: about 0.81
  EXPECT_LT(q.er_pct, q.dr_pct);
  EXPECT_NEAR(q.eer_pct, (1 - (1 + q.dr_pct / 100) / (1 + q.er_pct / 100)) * 100, 1e-9);
  EXPECT_GT(q.rmsse_mps, 0.5);
}

TEST(Metrics, WeightedCompositeUsesConsumptionsNotFuelEconomies) {
  RunSummary a, b;
  a.ec_fuel_wh_per_km = 400;
  a.ec_ess_wh_per_km = 10;
  a.ec_fuel_corrected_wh_per_km = 402.5;
  a.engine_fuel_economy_mpg = 20;
  a.fuel_g = 100;
  a.distance_m = 2000;
  b.ec_fuel_wh_per_km = 800;
  b.ec_ess_wh_per_km = -10;
  b.ec_fuel_corrected_wh_per_km = 797.5;
  b.engine_fuel_economy_mpg = 40;
  b.fuel_g = 300;
  b.distance_m = 3000;
  const std::vector<RunSummary> segs = {a, b};
  const std::vector<double> w = {0.25, 0.75};
  const WeightedSummary ws = CombineWeighted(segs, w);
  EXPECT_NEAR(ws.ec_fuel_wh_per_km, 0.25 * 400 + 0.75 * 800, 1e-9);
  EXPECT_NEAR(ws.ec_ess_wh_per_km, 0.25 * 10 - 0.75 * 10, 1e-9);
  EXPECT_NEAR(ws.vehicle_fuel_economy_mpgge, 33705.0 / (0.25 * 412.5 + 0.75 * 787.5) / 1.609344, 1e-9);
  EXPECT_NEAR(ws.engine_fuel_economy_mpg, 1 / (0.25 / 20 + 0.75 / 40), 1e-9);
  EXPECT_NEAR(ws.fuel_g_per_km, 0.25 * 50 + 0.75 * 100, 1e-9);
}

TEST(Metrics, FieldNamesAreUniqueAndCarryTheContractNames) {
  std::set<std::string> names;
  for (const MetricField& f : MetricFields()) EXPECT_TRUE(names.insert(std::string(f.name)).second) << f.name;
  for (const char* n : {"initial_soc_pct", "final_soc_pct", "fuel_g", "distance_km", "engine_fuel_economy_mpg",
                        "engine_efficiency_pct", "motor_discharge_efficiency_pct", "motor_charge_efficiency_pct",
                        "vehicle_fuel_economy_mpgge", "vehicle_efficiency_pct", "energy_balance_error_pct"}) {
    EXPECT_TRUE(names.count(n)) << n;
  }
  RunSummary s;
  s.final_soc = 0.365;
  EXPECT_DOUBLE_EQ(FindMetricField("final_soc_pct")->value(s), 36.5);
  EXPECT_EQ(FindMetricField("nope"), nullptr);
}

// Adds one-second steps of 10 m/s to `t` from `gears` and `engine` (one entry per step),
// starting at time t0; returns the end time.
double AddSteps(RunTotals* t, double t0, const std::vector<int>& gears, const std::vector<bool>& engine,
                int gear_before = 1, bool engine_before = false) {
  StepDemand d;
  d.dt_s = 1.0;
  d.v_start_mps = d.v_end_mps = d.v_mps = 10.0;
  d.moving = true;
  for (size_t i = 0; i < gears.size(); ++i) {
    StepOutcome o;
    o.mech.engine_on = engine[i];
    StepEvents e;
    e.time_s = t0 + static_cast<double>(i);
    e.gear_from = i == 0 ? gear_before : gears[i - 1];
    e.gear = gears[i];
    e.forced_shift = i == 3;
    const bool was_on = i == 0 ? engine_before : static_cast<bool>(engine[i - 1]);
    e.engine_started = engine[i] && !was_on;
    t->Add(d, o, 1000.0, 10.0, 10.0, e);
  }
  return t0 + static_cast<double>(gears.size());
}

TEST(Metrics, DriveabilityFromShiftAndEngineEvents) {
  RunTotals t;
  // Shifts at 1 (1→2), 3 (2→3), 4 (3→2: reverses 2→3 after 1 s), 9 (2→3), 13 (3→2, after 4 s).
  const std::vector<int> gears = {1, 2, 2, 3, 2, 2, 2, 2, 2, 3, 3, 3, 3, 2, 2, 2};
  // Engine on 2..4 (3 s, short), 6..13 (8 s), 15.. (still on at the end: not counted).
  const std::vector<bool> engine = {false, false, true, true, true, false, true, true,
                                    true,  true,  true, true, true, true,  false, true};
  AddSteps(&t, 0.0, gears, engine);
  const RunSummary s = Summarize(t, Toy());
  EXPECT_EQ(s.shifts, 5);
  EXPECT_EQ(s.forced_shifts, 1);  // the step at index 3
  EXPECT_EQ(s.hunting_events, 1);
  // Times between shifts: 2, 1, 5, 4 → shortest 1, median 3.
  EXPECT_DOUBLE_EQ(s.shortest_time_in_gear_s, 1.0);
  EXPECT_DOUBLE_EQ(s.median_time_in_gear_s, 3.0);
  EXPECT_EQ(s.engine_starts, 3);
  EXPECT_NEAR(s.engine_starts_per_km, 3 / 0.16, 1e-9);
  EXPECT_EQ(s.short_engine_on_events, 1);
  EXPECT_NEAR(s.hunting_per_100km, 100.0 / 0.16, 1e-9);

  // The same reversal 4 s apart is not hunting; 3 s apart is (the window is inclusive).
  MetricsParams p;
  p.hunting_window_s = 0.5;
  EXPECT_EQ(Summarize(t, Toy(), p).hunting_events, 0);
  p.hunting_window_s = 4.0;
  EXPECT_EQ(Summarize(t, Toy(), p).hunting_events, 2);
  p.short_engine_on_s = 10.0;
  EXPECT_EQ(Summarize(t, Toy(), p).short_engine_on_events, 2);
}

TEST(Metrics, TimeInGearNeedsTwoShiftsAndAGapInTimeEndsEveryInterval) {
  RunTotals none;
  AddSteps(&none, 0.0, {1, 1, 2, 2}, {false, false, false, false});
  const RunSummary one = Summarize(none, Toy());
  EXPECT_EQ(one.shifts, 1);
  EXPECT_TRUE(std::isnan(one.shortest_time_in_gear_s));
  EXPECT_TRUE(std::isnan(one.median_time_in_gear_s));
  // A segment made of two pieces: 0..4 and 100..104. The reversal across the gap and the
  // engine-on period across it are not events of the segment.
  RunTotals seg;
  AddSteps(&seg, 0.0, {1, 1, 2, 2}, {false, true, true, true});
  AddSteps(&seg, 100.0, {1, 1, 1, 1}, {true, false, false, false}, 2, true);
  const RunSummary s = Summarize(seg, Toy());
  EXPECT_EQ(s.shifts, 2);
  EXPECT_EQ(s.hunting_events, 0);
  EXPECT_TRUE(std::isnan(s.shortest_time_in_gear_s));
  EXPECT_EQ(s.short_engine_on_events, 0);
}

TEST(TraceTolerance, ExcursionsAreTimedByLinearCrossingsOfTheBand) {
  // A 20 m/s cruise, driven 1 m/s slow from 10 to 12 s and 3 m/s slow from 20 to 23 s.
  std::vector<double> t, target, driven;
  for (int i = 0; i <= 40; ++i) {
    t.push_back(i);
    target.push_back(20.0);
    driven.push_back(i >= 10 && i <= 12 ? 19.0 : (i >= 20 && i <= 23 ? 17.0 : 20.0));
  }
  const TraceToleranceParams p;  // 2 mph = 0.894 m/s
  const std::vector<TraceExcursion> x = TraceExcursions(t, target, driven, p);
  ASSERT_EQ(x.size(), 2u);
  // 1 m/s slow exceeds the band by 0.106 m/s; it crosses back in within the neighbouring
  // seconds at 0.106/1.0 of the way: from 9.894 to 12.106 s.
  EXPECT_NEAR(x[0].start_s, 9.0 + (1.0 - 0.10592 / 1.0) , 1e-3);
  EXPECT_NEAR(x[0].duration_s(), 2.0 + 2 * 0.10592, 1e-3);
  EXPECT_NEAR(x[0].max_error_mps, 1.0 - 0.89408, 1e-12);
  EXPECT_NEAR(x[1].max_error_mps, 3.0 - 0.89408, 1e-12);
  RunTotals totals;
  totals.AddTraceExcursions(x, 0.0, 40.0, p);
  EXPECT_EQ(totals.long_trace_excursions, 2);
  EXPECT_NEAR(totals.first_long_excursion_s, x[0].start_s, 1e-12);
  const RunSummary s = Summarize(totals, Toy());
  EXPECT_FALSE(s.valid);
  EXPECT_NE(s.invalid_reason.find("2 excursions of 2 s or longer"), std::string::npos) << s.invalid_reason;
  // Clipped to a window that holds only the first excursion's start.
  RunTotals part;
  part.AddTraceExcursions(x, 0.0, 11.0, p);
  EXPECT_EQ(part.long_trace_excursions, 0);
  EXPECT_TRUE(Summarize(part, Toy()).valid);
}

TEST(TraceTolerance, TheBandSpansTheTraceWithinOneSecondAndBothSides) {
  // A step in the trace from 10 to 20 m/s at 5 s: driving it a second late stays inside
  // (the lower limit at 5 s is the lowest trace point within ±1 s); two seconds late not.
  std::vector<double> t, target, late1, late2, fast;
  for (int i = 0; i <= 10; ++i) {
    t.push_back(i);
    target.push_back(i < 5 ? 10.0 : 20.0);
    late1.push_back(i < 6 ? 10.0 : 20.0);
    late2.push_back(i < 7 ? 10.0 : 20.0);
    fast.push_back(i == 2 ? 11.5 : target.back());
  }
  const TraceToleranceParams p;
  EXPECT_TRUE(TraceExcursions(t, target, late1, p).empty());
  const auto x = TraceExcursions(t, target, late2, p);
  ASSERT_EQ(x.size(), 1u);
  EXPECT_GT(x[0].start_s, 5.0);
  EXPECT_LT(x[0].end_s, 7.0);
  ASSERT_EQ(TraceExcursions(t, target, fast, p).size(), 1u);  // 1.5 m/s above a flat trace
  // A step outside a battery limit makes a run invalid as well.
  RunTotals limits;
  limits.limit_violation_steps = 3;
  const RunSummary s = Summarize(limits, Toy());
  EXPECT_FALSE(s.valid);
  EXPECT_EQ(s.invalid_reason, "3 steps ran outside a battery limit");
}

}  // namespace
}  // namespace hevcal
