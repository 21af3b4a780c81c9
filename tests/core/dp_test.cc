// Dynamic-programming optimum (core/dp.h) and the DP-derived schedule (core/dp_schedule.h)
// on hand-checkable problems built from the toy vehicle.
#include "core/dp.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "core/dp_schedule.h"
#include "core/powertrain_step.h"
#include "core/units.h"
#include "tests/testing/toy_vehicle.h"

namespace hevcal {
namespace {

// The hand-solvable problem: the toy vehicle made lossless where losses would blur the
// arithmetic (motor efficiency 1, battery resistance 1e-12 Ω, no aux), with a constant
// road load f0 = 400/3 N and no inertia term (constant speed), driving 10 m/s for 3 s.
//   wheel speed 10/0.3 = 33.333 rad/s, output shaft ×FD 4 = 133.333 rad/s,
//   motor ×k_m 2 = 266.667 rad/s; engine ×G: gear 1 (4) 533.333 rad/s, gear 2 (2) 266.667.
//   wheel torque F·r = 133.333·0.3 = 40 N·m, output torque 40/4 = 10 N·m, road power
//   F·v = 1333.33 W.
// Engine (Willans): fuel·LHV = 2000 + 20·ω + 2.5·T·ω W, LHV 42 600 J/g, so at a fixed speed
// every joule of engine work costs 2.5 J of fuel, and every second on costs 2000 + 20·ω W
// on top: gear 2 7333.3 W, gear 1 12 666.7 W.
// Controls: engine off → the motor gives T_out/k_m = 5 N·m, P = 5·266.667 = 1333.33 W,
// SOC falls by u = 1333.33 W / (350 V · 3600 · 40 Ah) per step. Engine on with the motor
// on the 41-point grid (−200..200 step 10): T_E = (10 − 2·T_m)/G ≥ 0 needs T_m ≤ 5, so
// T_m = −10·j (j = 0..14), charging 2j·u. Every SOC change is a multiple of u, so with
// soc_step = u the grid is exact.
// Charge sustaining over 3 steps: 0 engine steps leave −3u (infeasible). With one engine
// step at j = 1 and two EV steps, SOC ends at +2u − 2u = 0 and the engine does all the road
// work, 3 · 1333.33 = 4000 J: in gear 2 the fuel is (7333.33 + 2.5·4000)/42 600 =
// 17 333.33/42 600 = 0.406886 g; in gear 1 (12 666.67 + 10 000)/42 600 = 0.532081 g. Every
// further engine second adds at least 7333.33/42 600 = 0.172 g, which no saving offsets
// (engine work is 2.5 J/J in every option). So:
// - default penalties (shift 0.05 g, start 0.2 g): shift to gear 2 (0.05 < 0.532 − 0.407),
//   one start: fuel 0.406886 g, objective 0.656886 g, SOC_N = SOC_0;
// - a 10 g shift penalty: stay in gear 1: fuel 0.532081 g, objective 0.732081 g.
constexpr double kSpeedMps = 10.0;
constexpr double kRoadPowerW = 400.0 / 3.0 * kSpeedMps;
constexpr double kLhv = 42600.0;

VehicleSpec HandVehicleSpec() {
  VehicleSpec v = testing::ToyVehicleSpec();
  v.f0_n = 400.0 / 3.0;
  v.f2_n_per_mps2 = 0.0;
  v.motor.efficiency.assign(3, std::vector<double>(3, 1.0));
  v.battery.r_discharge_ohm = {1e-12, 1e-12};
  v.battery.r_charge_ohm = {1e-12, 1e-12};
  return v;
}

std::shared_ptr<const Vehicle> HandVehicle(const VehicleSpec& v = HandVehicleSpec()) {
  auto veh = Vehicle::Create(v);
  EXPECT_TRUE(veh.ok()) << veh.status().ToString();
  return std::make_shared<const Vehicle>(std::move(veh).value());
}

DriveCycle Constant(double v, int seconds) {
  std::vector<double> t;
  std::vector<double> s;
  for (int i = 0; i <= seconds; ++i) {
    t.push_back(i);
    s.push_back(v);
  }
  return DriveCycle::Create("constant", t, s).value();
}

DpParams HandParams() {
  DpParams p;
  p.initial_soc = 0.5;
  p.soc_step = kRoadPowerW / (350.0 * 3600.0 * 40.0);  // u
  p.soc_window = 10 * p.soc_step;
  p.threads = 1;
  return p;
}

TEST(Dp, ThreeStepHandProblemReturnsTheHandOptimum) {
  const Powertrain pt = Powertrain::Create(HandVehicle()).value();
  const auto r = SolveDp(pt, Constant(kSpeedMps, 3), HandParams());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const double engine_radps = kSpeedMps / 0.3 * 4 * 2;  // gear 2
  const double fuel = (2000.0 + 20.0 * engine_radps + 2.5 * 3 * kRoadPowerW) / kLhv;
  EXPECT_NEAR(fuel, 17333.333333 / 42600.0, 1e-9);
  EXPECT_NEAR(r->run.summary.fuel_g, fuel, 1e-9);
  EXPECT_NEAR(r->objective_g, fuel + 0.2 + 0.05, 1e-9);
  EXPECT_NEAR(r->value_estimate_g, r->objective_g, 1e-5);  // float value function
  EXPECT_EQ(r->run.totals.engine_starts, 1);
  EXPECT_EQ(r->run.totals.shifts, 1);
  EXPECT_NEAR(r->run.summary.final_soc, 0.5, 1e-12);
  EXPECT_EQ(r->run.timeseries.size(), 4u);
  EXPECT_EQ(r->votes.size(), 3u);
  int engine_steps = 0;
  for (size_t i = 1; i < r->run.timeseries.size(); ++i) {
    const TimeSeriesRow& row = r->run.timeseries[i];
    if (!row.engine_on) continue;
    ++engine_steps;
    EXPECT_EQ(row.gear, 2);
    EXPECT_NEAR(row.motor_torque_nm, -10.0, 1e-9);
    EXPECT_NEAR(row.engine_torque_nm, 15.0, 1e-9);  // (10 − 2·(−10)) / 2
  }
  EXPECT_EQ(engine_steps, 1);
}

TEST(Dp, ShiftPenaltyKeepsTheHandProblemInFirstGear) {
  const Powertrain pt = Powertrain::Create(HandVehicle()).value();
  DpParams p = HandParams();
  p.shift_penalty_g = 10.0;
  const auto r = SolveDp(pt, Constant(kSpeedMps, 3), p);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  // (2000 + 20·533.333 + 2.5·4000) / 42 600
  EXPECT_NEAR(r->run.summary.fuel_g, 22666.666667 / 42600.0, 1e-9);
  EXPECT_NEAR(r->objective_g, 22666.666667 / 42600.0 + 0.2, 1e-9);
  EXPECT_EQ(r->run.totals.shifts, 0);
  for (const TimeSeriesRow& row : r->run.timeseries) EXPECT_EQ(row.gear, 1);
}

// The hand problem with SOC_N ≥ SOC_0 + 2u, on the hand vehicle or a variant of it.
Result<DpResult> SolveForTwoUnitsOfCharge(const VehicleSpec& v) {
  const Powertrain pt = Powertrain::Create(HandVehicle(v)).value();
  DpParams p = HandParams();
  p.final_soc_min = p.initial_soc + 2 * p.soc_step;
  return SolveDp(pt, Constant(kSpeedMps, 3), p);
}

TEST(Dp, TerminalConstraintAboveTheStartBuysCharge) {
  // SOC_N ≥ SOC_0 + 2u: the engine step charges with j = 2 (4u, T_m = −20 N·m) instead of
  // j = 1, i.e. 2 · 1333.33 J more engine work than the road needs:
  // (7333.33 + 2.5 · (4000 + 2666.67)) / 42 600 = 24 000 / 42 600 g.
  const auto r = SolveForTwoUnitsOfCharge(HandVehicleSpec());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_NEAR(r->run.summary.fuel_g, 24000.0 / 42600.0, 1e-9);
  EXPECT_NEAR(r->run.summary.final_soc, 0.5 + 2 * HandParams().soc_step, 1e-12);
}

TEST(Dp, AWindowEdgeIsOnlyABoundaryThroughAControlFeasibleThere) {
  // The same problem with the charge current limited to 20 A: the engine step may charge
  // with j ≤ 2 (2j·u per step at 3.81 A per u: 15.2 A), no more. Backwards from SOC_N ≥
  // SOC_0 + 2u, the most-charging candidate of the grid (j = 14, 107 A) would reach below
  // the window's edge SOC_0 − 10u in one step; taken as the edge's boundary, the edge has
  // no feasible value behind it, and every earlier step was declared infeasible (found on
  // a vehicle with a heavier body: eec2 from 55 % "no control sequence", although the
  // whole-window DP never left 48–61 %). The answer is the unlimited one: j = 2 is used.
  VehicleSpec v = HandVehicleSpec();
  v.battery.max_charge_a = 20.0;
  const auto r = SolveForTwoUnitsOfCharge(v);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_NEAR(r->run.summary.fuel_g, 24000.0 / 42600.0, 1e-9);
  EXPECT_NEAR(r->run.summary.final_soc, 0.5 + 2 * HandParams().soc_step, 1e-12);
  ASSERT_EQ(r->run.timeseries.size(), 4u);
  for (const TimeSeriesRow& row : r->run.timeseries) EXPECT_GE(row.battery_current_a, -20.0 - 1e-9);
}

TEST(Dp, ThreadCountDoesNotChangeTheResult) {
  const Powertrain pt = Powertrain::Create(HandVehicle()).value();
  std::vector<double> t;
  std::vector<double> v;
  for (int i = 0; i <= 40; ++i) {
    t.push_back(i);
    v.push_back(i <= 20 ? 0.6 * i : 0.6 * (40 - i));
  }
  const DriveCycle cycle = DriveCycle::Create("ramp", t, v).value();
  DpParams p;
  p.initial_soc = 0.5;
  p.soc_step = 0.0005;
  p.soc_window = 0.05;
  p.threads = 1;
  const auto one = SolveDp(pt, cycle, p);
  p.threads = 3;
  const auto three = SolveDp(pt, cycle, p);
  ASSERT_TRUE(one.ok()) << one.status().ToString();
  ASSERT_TRUE(three.ok()) << three.status().ToString();
  EXPECT_EQ(three->threads, 3);
  EXPECT_EQ(one->run.summary.fuel_g, three->run.summary.fuel_g);
  EXPECT_EQ(one->run.summary.final_soc, three->run.summary.final_soc);
  EXPECT_EQ(one->evaluations, three->evaluations);
  EXPECT_GE(one->run.summary.final_soc, 0.5 - 1e-12);
  EXPECT_LT(std::abs(one->run.summary.energy_balance_error_pct), 0.5);
}

TEST(Dp, BoundaryLineKeepsACoarseGridFeasibleAndTight) {
  // 500 W of accessories drain the battery at standstill (only T_m = 0 there), 1.4 mA·h a
  // step, far less than the 1 % grid step. Infinite-cost interpolation would put the
  // feasible boundary a whole grid step higher at each of those 30 steps and find nothing;
  // the boundary line keeps it exact, so the DP ends exactly at the constraint: the
  // driving part recharges what standing used, no more.
  VehicleSpec spec = testing::ToyVehicleSpec();
  spec.aux_power_w = 500.0;
  const Powertrain pt = Powertrain::Create(Vehicle::Create(spec).value()).value();
  std::vector<double> t;
  std::vector<double> v;
  for (int i = 0; i <= 70; ++i) {
    t.push_back(i);
    v.push_back(std::clamp(0.5 * (i - 30), 0.0, 10.0));  // 30 s standing, then 0.5 m/s² to 10 m/s
  }
  DpParams p;
  p.initial_soc = 0.5;
  p.soc_step = 0.01;
  p.soc_window = 0.05;
  const auto r = SolveDp(pt, DriveCycle::Create("stand-then-drive", t, v).value(), p);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_GE(r->run.summary.final_soc, 0.5 - 1e-12);
  EXPECT_LT(r->run.summary.final_soc, 0.5 + 1e-4);
  EXPECT_EQ(r->forward_fallback_steps, 0);
  EXPECT_EQ(r->soc_points, 11);
}

TEST(Dp, ReportsAStepTheVehicleCannotFollow) {
  const Powertrain pt = Powertrain::Create(HandVehicle()).value();
  // 0 → 30 m/s in one second: far beyond 150 N·m of engine and 200 N·m of motor.
  const DriveCycle cycle = DriveCycle::Create("launch", {0, 1, 2}, {0, 1, 30}).value();
  DpParams p;
  p.initial_soc = 0.5;
  const auto r = SolveDp(pt, cycle, p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(r.status().message().find("step 2 (t=2"), std::string::npos) << r.status().message();
}

TEST(Dp, ReportsAnUnreachableTerminalConstraint) {
  const Powertrain pt = Powertrain::Create(HandVehicle()).value();
  DpParams p = HandParams();
  p.soc_window = 3 * p.soc_step;                       // the grid ends at SOC_0 + 3u ...
  p.final_soc_min = p.initial_soc + 9.5 * p.soc_step;  // ... below the terminal constraint
  const auto r = SolveDp(pt, Constant(kSpeedMps, 3), p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(r.status().message().find("no control sequence"), std::string::npos) << r.status().message();
}

TEST(Dp, RejectsBadParamsWithTheirField) {
  const Powertrain pt = Powertrain::Create(HandVehicle()).value();
  DpParams p = HandParams();
  p.soc_step = 0;
  EXPECT_NE(SolveDp(pt, Constant(kSpeedMps, 3), p).status().message().find("/soc_step_pct"), std::string::npos);
  p = HandParams();
  p.motor_torque_levels = 1;
  EXPECT_NE(SolveDp(pt, Constant(kSpeedMps, 3), p).status().message().find("/motor_torque_levels"), std::string::npos);
  p = HandParams();
  p.initial_soc = 0.9;
  EXPECT_NE(SolveDp(pt, Constant(kSpeedMps, 3), p).status().message().find("/initial_soc_pct"), std::string::npos);
  p = HandParams();
  p.initial_gear = 3;
  EXPECT_NE(SolveDp(pt, Constant(kSpeedMps, 3), p).status().message().find("/initial_gear"), std::string::npos);
}

TEST(Dp, FixedGearsHoldTheTrajectoryToThemAndLeaveTheRestFree) {
  const Powertrain pt = Powertrain::Create(HandVehicle()).value();
  // Gear 1 on every step: the optimum of gear 1 alone (the 10 g shift penalty's answer).
  DpParams p = HandParams();
  p.fixed_gears = {{1.0, 1}, {2.0, 1}, {3.0, 1}};
  auto r = SolveDp(pt, Constant(kSpeedMps, 3), p);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_NEAR(r->run.summary.fuel_g, 22666.666667 / 42600.0, 1e-9);
  EXPECT_EQ(r->run.totals.shifts, 0);
  EXPECT_EQ(r->fixed_gear_steps, 3);
  EXPECT_EQ(r->fixed_gears_ignored, 0);
  // Gear 1 on the middle step only: the engine step moves to a free one in gear 2 and the
  // fixed step drives electrically in gear 1 (the gear is fixed, the engine state is not).
  p.fixed_gears = {{2.0, 1}};
  r = SolveDp(pt, Constant(kSpeedMps, 3), p);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_NEAR(r->run.summary.fuel_g, 17333.333333 / 42600.0, 1e-9);
  EXPECT_EQ(r->run.timeseries[2].gear, 1);
  EXPECT_FALSE(r->run.timeseries[2].engine_on);
  // The free optimum's own engine-on gears give it back; a time that names no step is
  // counted, not applied.
  const auto free = SolveDp(pt, Constant(kSpeedMps, 3), HandParams());
  ASSERT_TRUE(free.ok());
  p.fixed_gears = EngineOnGears(free->run);
  ASSERT_EQ(p.fixed_gears.size(), 1u);
  EXPECT_EQ(p.fixed_gears[0].gear, 2);
  p.fixed_gears.push_back({7.5, 1});
  r = SolveDp(pt, Constant(kSpeedMps, 3), p);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_NEAR(r->run.summary.fuel_g, free->run.summary.fuel_g, 1e-12);
  EXPECT_EQ(r->fixed_gear_steps, 1);
  EXPECT_EQ(r->fixed_gears_ignored, 1);
}

TEST(Dp, FixedGearsThatCannotHoldAreReleasedUntilTheRestCan) {
  // Three gears, four steps; every gear usable except: step 1 offers gear 1 only, and
  // step 3 does not offer gear 2.
  auto usable = [](size_t t, int h) {
    if (h < 1 || h > 3) return false;
    if (t == 1) return h == 1;
    if (t == 3) return h != 2;
    return true;
  };
  // Step 3's own gear is unusable; step 2 (gear 3) cannot be reached from step 1, which
  // offers gear 1 only; step 0 (gear 1) can.
  EXPECT_EQ(ReleaseUnreachableFixedGears({1, 0, 3, 2}, usable), (std::vector<int>{1, 0, 0, 0}));
  // A release frees a step for its neighbour: step 2 (gear 3) goes; step 3 (gear 3) then
  // stays, next to a free step 2 that offers gear 3.
  EXPECT_EQ(ReleaseUnreachableFixedGears({0, 0, 3, 3}, usable), (std::vector<int>{0, 0, 0, 3}));
  // Fixed neighbours one gear apart all hold; of two that are two apart, the earlier goes.
  EXPECT_EQ(ReleaseUnreachableFixedGears({2, 1, 2, 3}, usable), (std::vector<int>{2, 1, 2, 3}));
  EXPECT_EQ(ReleaseUnreachableFixedGears({3, 1, 0, 0}, usable), (std::vector<int>{0, 1, 0, 0}));
}

TEST(Dp, RejectsFixedGearsOutOfRangeOrOutOfOrder) {
  const Powertrain pt = Powertrain::Create(HandVehicle()).value();
  DpParams p = HandParams();
  p.fixed_gears = {{1.0, 3}};
  EXPECT_EQ(SolveDp(pt, Constant(kSpeedMps, 3), p).status().message(), "/fixed_gears/0/gear: must be from 1 to 2");
  p.fixed_gears = {{2.0, 1}, {1.0, 1}};
  EXPECT_NE(SolveDp(pt, Constant(kSpeedMps, 3), p).status().message().find("/fixed_gears/1/t_end_s"),
            std::string::npos);
}

// The hand problem started at the battery's floor (soc_min = SOC_0 = 0.5): the motor may
// not discharge there, so the engine must run on step 1. Free, it runs that one step,
// charging 2u for the two EV steps (0.406886 g, an engine-on event of 1 s). Held to
// events of at least 2 s, it must run steps 1 and 2: the cheapest such plan charges 2u
// on one of them (the grid's next charge level above the u the EV step needs), ends at
// SOC_0 + u and burns 2 · 7333.33 J of running plus 2.5 · (4000 + 1333.33) J of work =
// 28 000 J = 0.657277 g. The event of the free DP would count as short; this one not.
TEST(Dp, AMinimumEngineOnTimeHoldsEveryEventThatLong) {
  VehicleSpec v = HandVehicleSpec();
  v.battery.soc_min = 0.5;
  const Powertrain pt = Powertrain::Create(HandVehicle(v)).value();
  DpParams p = HandParams();
  p.metrics.short_engine_on_s = 2.0;  // what the metrics count as short
  const auto free = SolveDp(pt, Constant(kSpeedMps, 3), p);
  ASSERT_TRUE(free.ok()) << free.status().ToString();
  EXPECT_NEAR(free->run.summary.fuel_g, 17333.333333 / kLhv, 1e-9);
  EXPECT_EQ(free->run.summary.short_engine_on_events, 1);
  p.min_engine_on_s = 2.0;
  const auto held = SolveDp(pt, Constant(kSpeedMps, 3), p);
  ASSERT_TRUE(held.ok()) << held.status().ToString();
  EXPECT_NEAR(held->run.summary.fuel_g, 28000.0 / kLhv, 1e-9);
  EXPECT_NEAR(held->objective_g, 28000.0 / kLhv + 0.2 + 0.05, 1e-9);
  EXPECT_NEAR(held->run.summary.final_soc, 0.5 + p.soc_step, 1e-12);
  EXPECT_EQ(held->run.summary.short_engine_on_events, 0);
  EXPECT_EQ(held->run.totals.engine_starts, 1);
  const std::vector<TimeSeriesRow>& ts = held->run.timeseries;
  ASSERT_EQ(ts.size(), 4u);
  EXPECT_TRUE(ts[1].engine_on);
  EXPECT_TRUE(ts[2].engine_on);
  EXPECT_FALSE(ts[3].engine_on);
  // The size estimate bounds what the run takes with its extra engine states.
  EXPECT_GE(EstimateDp(pt.vehicle(), Constant(kSpeedMps, 3), p).memory_bytes, static_cast<double>(held->memory_bytes));
  EXPECT_GT(held->memory_bytes, free->memory_bytes);
}

// Time, not steps: with half-second sub-steps the 2-s event spans four of them. Each then
// charges j·u (the grid is u/2), so one of the four at j = 1 repays the EV second exactly:
// 2 · 7333.33 J of running plus 2.5 · 4000 J = 24 666.67 J, ending at SOC_0.
TEST(Dp, TheMinimumEngineOnTimeCountsSecondsOverSubSteps) {
  VehicleSpec v = HandVehicleSpec();
  v.battery.soc_min = 0.5;
  const Powertrain pt = Powertrain::Create(HandVehicle(v)).value();
  DpParams p = HandParams();
  p.soc_step /= 2;
  p.max_step_s = 0.5;
  p.min_engine_on_s = 2.0;
  p.metrics.short_engine_on_s = 2.0;
  const auto r = SolveDp(pt, Constant(kSpeedMps, 3), p);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->steps, 6);
  EXPECT_NEAR(r->run.summary.fuel_g, 24666.666667 / kLhv, 1e-9);
  EXPECT_NEAR(r->run.summary.final_soc, 0.5, 1e-12);
  EXPECT_EQ(r->run.summary.short_engine_on_events, 0);
  EXPECT_NEAR(r->run.summary.engine_on_time_s, 2.0, 1e-9);
}

// An event still running when the cycle ends is not short (the metrics' rule), so the
// constraint leaves a last-second start alone: with the floor below SOC_0 the free and the
// held DP both find the 0.406886-g plan, whatever its event's position.
TEST(Dp, AnEventRunningAtTheEndIsNotHeldToTheMinimum) {
  const Powertrain pt = Powertrain::Create(HandVehicle()).value();
  DpParams p = HandParams();
  p.min_engine_on_s = 3.0;
  p.metrics.short_engine_on_s = 3.0;
  const auto r = SolveDp(pt, Constant(kSpeedMps, 3), p);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_NEAR(r->run.summary.fuel_g, 17333.333333 / kLhv, 1e-9);
  EXPECT_EQ(r->run.summary.short_engine_on_events, 0);
  EXPECT_TRUE(r->run.timeseries.back().engine_on);
  p.min_engine_on_s = -1;
  EXPECT_EQ(SolveDp(pt, Constant(kSpeedMps, 3), p).status().message().rfind("/min_engine_on_s: ", 0), 0u);
  p.min_engine_on_s = 61;
  EXPECT_EQ(SolveDp(pt, Constant(kSpeedMps, 3), p).status().message().rfind("/min_engine_on_s: ", 0), 0u);
}

TEST(Dp, AGapDecomposesIntoTheScheduleAndTheTorqueSplit) {
  // Run 110 g, the DP with its gears 104 g, the free DP 100 g: 10 % = 4 % + 6 %.
  const GapDecomposition g = DecomposeGap(110.0, 104.0, 100.0);
  EXPECT_NEAR(g.gap_pct, 10.0, 1e-12);
  EXPECT_NEAR(g.schedule_share_pct, 4.0, 1e-12);
  EXPECT_NEAR(g.torque_split_share_pct, 6.0, 1e-12);
  EXPECT_EQ(DecomposeGap(1.0, 1.0, 0.0).gap_pct, 0.0);
}

TEST(Dp, StopsWhenCancelledAndReportsProgress) {
  const Powertrain pt = Powertrain::Create(HandVehicle()).value();
  DpParams p = HandParams();
  std::vector<double> seen;
  p.progress = [&](double f) { seen.push_back(f); };
  ASSERT_TRUE(SolveDp(pt, Constant(kSpeedMps, 100), p).ok());
  ASSERT_FALSE(seen.empty());
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]);
  std::atomic<bool> cancel{true};
  p.cancel = &cancel;
  EXPECT_EQ(SolveDp(pt, Constant(kSpeedMps, 100), p).status().code(), StatusCode::kCancelled);
}

// DP-derived schedule: votes on a toy grid with two gears.
TEST(DpSchedule, MajorityOfVotesDecidesTheCellAndRowsBecomeMonotone) {
  // Toy gears 4 and 2: gear 2 is speed-valid from 3.93 m/s (1000 rpm), gear 1 up to
  // 11.78 m/s (6000 rpm).
  const auto veh = HandVehicle();
  DpScheduleParams p;
  p.app = {0.0, 0.5, 1.0};
  p.speed_mps = {0.0, 5.0, 10.0, 15.0, 20.0};
  p.neighbour_weight = 0.0;
  std::vector<GearVote> votes;
  // APP 0.5: at 5 m/s 2 s of gear 1 beat 1 s of gear 2; at 10 m/s 3 s of gear 2 beat 1 s
  // of gear 1; 15 m/s gear 2; 20 m/s unvoted (filled from 15 m/s).
  votes.push_back({0.5, 5.0, 0.35, 2, true, 1.0});
  votes.push_back({0.5, 5.0, 0.35, 1, true, 2.0});
  votes.push_back({0.5, 10.0, 0.35, 2, true, 3.0});
  votes.push_back({0.5, 10.0, 0.35, 1, true, 1.0});
  votes.push_back({0.5, 15.0, 0.35, 2, true, 1.0});
  // APP 1.0: majorities 2, 1, 2 at 5, 10, 15 m/s are not monotone; the monotone row with
  // the most votes is 1, 1, 1, 2, 2 (score 3 + 1 = 4, against 1 + 1 = 2 for 1, 2, 2, 2, 2).
  votes.push_back({1.0, 5.0, 0.35, 2, true, 1.0});
  votes.push_back({1.0, 10.0, 0.35, 1, true, 3.0});
  votes.push_back({1.0, 15.0, 0.35, 2, true, 1.0});
  const auto s = DpDerivedSchedule(*veh, votes, p);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_EQ(s->gear_map.size(), 1u);
  EXPECT_FALSE(s->soc_dependent);
  EXPECT_EQ(s->gear_map[0][1], (std::vector<int>{1, 1, 2, 2, 2}));
  EXPECT_EQ(s->gear_map[0][2], (std::vector<int>{1, 1, 1, 2, 2}));
  // APP 0 has no votes and copies the nearest voted row (APP 0.5).
  EXPECT_EQ(s->gear_map[0][0], s->gear_map[0][1]);
  // The 1→2 upshift sits at the first speed in gear 2, the downshift 5 kph below.
  EXPECT_NEAR(s->upshift_mps[0][0][1], 10.0, 1e-12);
  EXPECT_NEAR(s->downshift_mps[0][0][1], 10.0 - 5.0 / 3.6, 1e-12);
  // APP 1.0: 15 m/s is beyond gear 1's 11.78 m/s, so the upshift comes at 11.78 m/s.
  EXPECT_NEAR(s->upshift_mps[0][0][2], units::RpmToRadps(6000) / (4.0 * 4.0 / 0.3), 1e-9);
}

TEST(DpSchedule, EngineOffVotesWeighLessAndSocLayersFallBackToTheTwoDMap) {
  const auto veh = HandVehicle();
  DpScheduleParams p;
  p.app = {0.0, 1.0};
  p.speed_mps = {0.0, 10.0, 20.0};
  p.neighbour_weight = 0.0;
  p.ev_vote_weight = 0.1;
  p.soc_layers = {0.3, 0.4};
  std::vector<GearVote> votes;
  // At 10 m/s: engine-off votes for gear 1 (5 s · 0.1 = 0.5) lose against 1 s of gear 2 on.
  votes.push_back({0.0, 10.0, 0.31, 1, false, 5.0});
  votes.push_back({0.0, 10.0, 0.31, 2, true, 1.0});
  // Layer 40 %: a vote for gear 1 at 20 m/s, where gear 1 would turn 4·4·20/0.3 = 1067 rad/s
  // (> 6000 rpm): not speed-valid, so gear 2 stays.
  votes.push_back({0.0, 20.0, 0.39, 1, true, 1.0});
  const auto s = DpDerivedSchedule(*veh, votes, p);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_EQ(s->gear_map.size(), 2u);
  EXPECT_TRUE(s->soc_dependent);
  EXPECT_EQ(s->gear_map[0][0], (std::vector<int>{1, 2, 2}));
  EXPECT_EQ(s->gear_map[1][0], (std::vector<int>{1, 2, 2}));
}

TEST(DpSchedule, UnvotedCellsTakeAGivenFillMap) {
  const auto veh = HandVehicle();
  DpScheduleParams p;
  p.app = {0.0, 1.0};
  p.speed_mps = {0.0, 5.0, 10.0, 15.0};
  p.neighbour_weight = 0.0;
  p.fill_map = {{1, 1, 1, 2}, {1, 2, 2, 2}};
  // One vote: APP 0 at 5 m/s for gear 2. Without fill_map the row would become 1, 2, 2, 2
  // (nearest fill); with it the unvoted 10 m/s cell takes fill_map's gear 1, and the
  // monotone row that keeps the vote and the fill is 1, 2, 2, 2 only if it must: the vote
  // (score 1) outweighs the fill bonus, so 5 m/s stays in gear 2 and 10 m/s follows.
  std::vector<GearVote> votes = {{0.0, 5.0, 0.35, 2, true, 1.0}};
  const auto s = DpDerivedSchedule(*veh, votes, p);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->gear_map[0][0], (std::vector<int>{1, 2, 2, 2}));
  // The APP 1.0 row has no vote at all: it is fill_map's row.
  EXPECT_EQ(s->gear_map[0][1], (std::vector<int>{1, 2, 2, 2}));
  p.fill_map = {{1, 1, 1, 2}, {1, 1, 1, 2}};
  votes.clear();
  votes.push_back({1.0, 15.0, 0.35, 2, true, 1.0});
  const auto t = DpDerivedSchedule(*veh, votes, p);
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_EQ(t->gear_map[0][0], (std::vector<int>{1, 1, 1, 2}));
  p.fill_map = {{1, 1}};
  EXPECT_NE(DpDerivedSchedule(*veh, votes, p).status().message().find("/fill_map"), std::string::npos);
}

TEST(DpSchedule, NeedsAMovingStep) {
  const auto veh = HandVehicle();
  EXPECT_EQ(DpDerivedSchedule(*veh, {}, DpScheduleParams{}).status().code(), StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace hevcal
