// The run-time shift logic (core/shift_schedule.h ShiftLogic): one gear per decision, at
// least min_time_in_gear_s between shifts in every mode, and forced (protection) shifts
// only when the engine would leave its speed range, one gear at a time.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "core/shift_schedule.h"

namespace hevcal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Four gears, one layer, lines flat in APP: upshifts at 5, 10, 15 m/s, downshifts 1 m/s
// below them.
ShiftLookup Lookup() {
  ShiftSchedule s;
  s.gears = 4;
  s.app = {0.0, 1.0};
  s.speed_mps = {0.0, 10.0, 20.0};
  s.soc = {0.35};
  s.gear_map.assign(1, std::vector<std::vector<int>>(2, std::vector<int>{1, 2, 4}));
  s.upshift_mps = {{{5, 5}, {10, 10}, {15, 15}}};
  s.downshift_mps = {{{4, 4}, {9, 9}, {14, 14}}};
  auto l = ShiftLookup::Create(s);
  EXPECT_TRUE(l.ok()) << l.status().ToString();
  return std::move(l).value();
}

// One step: speed v, pedal app, SOC soc, traction or not, dt; braking = decelerating
// without traction.
ShiftDecision Step(ShiftLogic& logic, double v, double app, double soc, bool traction, double dt,
                   const TorqueReach& reach = {}, bool braking = false) {
  ShiftInput in;
  in.v_mps = v;
  in.app = app;
  in.soc = soc;
  in.traction = traction;
  in.dt_s = dt;
  in.reach = reach;
  in.braking = braking;
  return logic.Update(in);
}

// Windows wide enough that protection never fires unless a test narrows them.
std::vector<GearSpeedWindow> Wide() { return {{0, 100}, {0, 100}, {0, 100}, {0, 100}}; }

TEST(ShiftLogic, OneGearPerDecisionAndTheMinimumTimeBetweenShifts) {
  const ShiftLookup lookup = Lookup();
  ShiftLogic logic(&lookup, ShiftLogicParams{2.0, 10.0, 0.0, false}, Wide(), 1);
  // At 20 m/s the schedule wants 4th: it gets there one gear per decision, 2 s apart.
  std::vector<int> gears;
  for (int t = 0; t < 7; ++t) gears.push_back(Step(logic, 20.0, 0.3, 0.35, true, 1.0).gear);
  EXPECT_EQ(gears, (std::vector<int>{2, 2, 3, 3, 4, 4, 4}));
  // Braking down to a stop: one gear per decision, 2 s apart, whatever the mode.
  gears.clear();
  for (int t = 0; t < 7; ++t) gears.push_back(Step(logic, 0.0, 0.0, 0.35, false, 1.0).gear);
  EXPECT_EQ(gears, (std::vector<int>{3, 3, 2, 2, 1, 1, 1}));
}

// first_gear_at_standstill: a step that does not move drops to 1st at once, whatever the
// clock; while the vehicle moves the rule does nothing (one gear per decision, the clock).
TEST(ShiftLogic, FirstGearAtStandstillDropsToFirstAtOnceOnlyWhenStanding) {
  const ShiftLookup lookup = Lookup();
  const ShiftLogicParams p{2.0, 10.0, 0.0, true};
  ShiftLogic logic(&lookup, p, Wide(), 1);
  for (int t = 0; t < 5; ++t) Step(logic, 20.0, 0.3, 0.35, true, 1.0);
  ASSERT_EQ(logic.gear(), 4);
  // Braking at 3 m/s, 1 s after the last shift: still moving, so the clock holds 4th,
  // then one gear.
  EXPECT_EQ(Step(logic, 3.0, 0.0, 0.35, false, 1.0, {}, true).gear, 4);
  EXPECT_EQ(Step(logic, 3.0, 0.0, 0.35, false, 1.0, {}, true).gear, 3);
  // Standing, 1 s after that shift: 1st at once, and the clock restarts.
  const ShiftDecision d = Step(logic, 0.0, 0.0, 0.35, false, 1.0);
  EXPECT_EQ(d.from, 3);
  EXPECT_EQ(d.gear, 1);
  EXPECT_FALSE(d.forced);
  EXPECT_DOUBLE_EQ(logic.time_in_gear_s(), 0.0);
  EXPECT_EQ(Step(logic, 0.0, 0.0, 0.35, false, 1.0).gear, 1);
  // Without the rule the same stop in 3rd walks down one gear per clock.
  ShiftLogic model(&lookup, ShiftLogicParams{2.0, 10.0, 0.0, false}, Wide(), 3);
  std::vector<int> gears;
  Step(model, 3.0, 0.0, 0.35, false, 1.0, {}, true);  // the clock starts full: 2nd
  for (int t = 0; t < 3; ++t) gears.push_back(Step(model, 0.0, 0.0, 0.35, false, 1.0).gear);
  EXPECT_EQ(gears, (std::vector<int>{2, 1, 1}));
}

TEST(ShiftLogic, ReportsEachDecision) {
  const ShiftLookup lookup = Lookup();
  ShiftLogic logic(&lookup, ShiftLogicParams{2.0, 10.0, 0.0, false}, Wide(), 2);
  ShiftDecision d = Step(logic, 3.0, 0.3, 0.35, true, 1.0);
  EXPECT_EQ(d.from, 2);
  EXPECT_EQ(d.gear, 1);
  EXPECT_EQ(d.shifts(), 1);
  EXPECT_FALSE(d.forced);
  d = Step(logic, 6.0, 0.3, 0.35, true, 1.0);  // wants 2nd again, 1 s later: held
  EXPECT_EQ(d.gear, 1);
  EXPECT_EQ(d.shifts(), 0);
  EXPECT_DOUBLE_EQ(logic.time_in_gear_s(), 1.0);
}

// Hold (the adaptive ECMS's shift gate) undoes the step's shift and lets the clock run on,
// so that the schedule asks again at the next step.
TEST(ShiftLogic, HoldKeepsTheGearAndRunsTheClockOn) {
  const ShiftLookup lookup = Lookup();
  ShiftLogic logic(&lookup, ShiftLogicParams{2.0, 10.0, 0.0, false}, Wide(), 1);
  ShiftDecision d = Step(logic, 20.0, 0.3, 0.35, true, 1.0);
  ASSERT_EQ(d.gear, 2);
  logic.Hold();
  EXPECT_EQ(logic.gear(), 1);
  EXPECT_TRUE(std::isinf(logic.time_in_gear_s()));  // the clock as it was: never shifted
  d = Step(logic, 20.0, 0.3, 0.35, true, 1.0);      // asked again at once
  EXPECT_EQ(d.from, 1);
  EXPECT_EQ(d.gear, 2);
  Step(logic, 20.0, 0.3, 0.35, true, 1.0);
  Step(logic, 20.0, 0.3, 0.35, true, 1.0);          // 2 s in 2nd: 3rd
  ASSERT_EQ(logic.gear(), 3);
  logic.Hold();
  EXPECT_EQ(logic.gear(), 2);
  EXPECT_DOUBLE_EQ(logic.time_in_gear_s(), 2.0);
  logic.Hold();                                     // twice is once
  EXPECT_EQ(logic.gear(), 2);
  EXPECT_DOUBLE_EQ(logic.time_in_gear_s(), 2.0);
}

TEST(ShiftLogic, ForcesOneGearOnOverSpeedInAnyModeAndOnUnderSpeedOnlyInTraction) {
  const ShiftLookup lookup = Lookup();
  // 1st ends at 8 m/s, 2nd runs 3..16, 3rd 6..24, 4th 9..32.
  const std::vector<GearSpeedWindow> w = {{0, 8}, {3, 16}, {6, 24}, {9, 32}};
  ShiftLogic logic(&lookup, ShiftLogicParams{2.0, 10.0, 0.0, false}, w, 1);
  ShiftDecision d = Step(logic, 4.0, 0.3, 0.35, true, 1.0);  // schedule: below 5, stays in 1st
  EXPECT_EQ(d.gear, 1);
  // Coasting at 9 m/s in 1st: over-speed, forced up one gear though 2nd was not due by time.
  d = Step(logic, 9.0, 0.0, 0.35, false, 0.5);
  EXPECT_EQ(d.gear, 2);
  EXPECT_TRUE(d.forced);
  // The clock restarted: the schedule's 2→3 (at 10 m/s) waits 2 s...
  d = Step(logic, 11.0, 0.0, 0.35, true, 1.0);
  EXPECT_EQ(d.gear, 2);
  d = Step(logic, 11.0, 0.0, 0.35, true, 1.0);
  EXPECT_EQ(d.gear, 3);
  EXPECT_FALSE(d.forced);
  // Braking to 2 m/s in 3rd (under 6 m/s): nothing forced outside traction...
  d = Step(logic, 2.0, 0.0, 0.35, false, 0.5);
  EXPECT_EQ(d.gear, 3);
  EXPECT_FALSE(d.forced);
  // ... but in traction the engine could not run coupled: one gear down per decision.
  d = Step(logic, 2.0, 0.5, 0.35, true, 0.5);
  EXPECT_EQ(d.gear, 2);
  EXPECT_TRUE(d.forced);
  d = Step(logic, 2.0, 0.5, 0.35, true, 0.5);
  EXPECT_EQ(d.gear, 1);
  EXPECT_TRUE(d.forced);
}

TEST(ShiftLogic, KicksDownWhenTheGearCannotDeliverAndLetsTheMotorDriveAnUnderSpeedGear) {
  const ShiftLookup lookup = Lookup();
  const std::vector<GearSpeedWindow> w = {{0, 8}, {3, 16}, {6, 24}, {9, 32}};
  ShiftLogic logic(&lookup, ShiftLogicParams{2.0, 10.0, 0.0, false}, w, 3);
  // 3rd at 12 m/s can give 300 N·m, the step needs 400, 2nd gives 500: kickdown.
  TorqueReach reach{true, 400.0, 500.0, 300.0, 200.0};
  ShiftDecision d = Step(logic, 12.0, 0.3, 0.35, true, 1.0, reach);
  EXPECT_EQ(d.gear, 2);
  EXPECT_FALSE(d.forced);
  // The schedule wants 3rd again (12 > 10) but 3rd could not deliver: held in 2nd.
  reach = {true, 400.0, 600.0, 500.0, 300.0};
  EXPECT_EQ(Step(logic, 12.0, 0.3, 0.35, true, 5.0, reach).gear, 2);
  // With less demand it goes up.
  reach = {true, 250.0, 600.0, 500.0, 300.0};
  EXPECT_EQ(Step(logic, 12.0, 0.3, 0.35, true, 1.0, reach).gear, 3);
  // The upshift torque reserve: 3rd gives 10 % more than the demand, the default asks 20 %.
  ShiftLogic reserve(&lookup, ShiftLogicParams{}, w, 2);
  reach = {true, 300.0, 600.0, 500.0, 330.0};
  EXPECT_EQ(Step(reserve, 12.0, 0.3, 0.35, true, 1.0, reach).gear, 2);
  reach.higher_nm = 361.0;
  EXPECT_EQ(Step(reserve, 12.0, 0.3, 0.35, true, 1.0, reach).gear, 3);
  // No kickdown when the lower gear gives no more.
  ShiftLogic flat(&lookup, ShiftLogicParams{2.0, 10.0, 0.0, false}, w, 3);
  reach = {true, 400.0, 300.0, 300.0, 200.0};
  EXPECT_EQ(Step(flat, 12.0, 0.3, 0.35, true, 1.0, reach).gear, 3);
  // 3rd at 4 m/s is below its window; in traction the motor alone gives the 100 N·m the
  // step needs (reach.current_nm): nothing is forced, the schedule steps down in time.
  ShiftLogic ev(&lookup, ShiftLogicParams{2.0, 10.0, 0.0, false}, w, 3);
  reach = {true, 100.0, 150.0, 120.0, 0.0};
  d = Step(ev, 5.0, 0.3, 0.35, true, 0.5, reach);
  EXPECT_EQ(d.gear, 2);  // the schedule's 3→2 (below 9 m/s)
  EXPECT_FALSE(d.forced);
  d = Step(ev, 2.5, 0.3, 0.35, true, 1.0, reach);  // 2nd under-speed too, the clock at 1 s
  EXPECT_EQ(d.gear, 2);
  EXPECT_FALSE(d.forced);
  reach.demand_nm = 200.0;  // more than the motor gives: forced down
  d = Step(ev, 2.5, 0.3, 0.35, true, 0.5, reach);
  EXPECT_EQ(d.gear, 1);
  EXPECT_TRUE(d.forced);
}

TEST(ShiftLogic, NeverSchedulesAGearItsWindowWouldForceOutAgain) {
  const ShiftLookup lookup = Lookup();
  // 2nd starts at 7 m/s: the schedule's 1→2 at 5 m/s must wait until 7.
  const std::vector<GearSpeedWindow> w = {{0, 100}, {7, 100}, {0, 100}, {0, 100}};
  ShiftLogic logic(&lookup, ShiftLogicParams{2.0, 10.0, 0.0, false}, w, 1);
  EXPECT_EQ(Step(logic, 6.0, 0.3, 0.35, true, 1.0).gear, 1);
  EXPECT_EQ(Step(logic, 7.0, 0.3, 0.35, true, 1.0).gear, 2);
  // 1st ends at 3 m/s in this one: the 2→1 downshift (below 4) waits until 3.
  const std::vector<GearSpeedWindow> w2 = {{0, 3}, {0, 100}, {0, 100}, {0, 100}};
  ShiftLogic down(&lookup, ShiftLogicParams{2.0, 10.0, 0.0, false}, w2, 2);
  EXPECT_EQ(Step(down, 3.5, 0.3, 0.35, false, 1.0).gear, 2);
  EXPECT_EQ(Step(down, 3.0, 0.3, 0.35, false, 1.0).gear, 1);
}

TEST(ShiftLogic, NoUpshiftWhileBrakingButDownshiftsGoOn) {
  const ShiftLookup lookup = Lookup();
  ShiftLogic logic(&lookup, ShiftLogicParams{}, Wide(), 2);
  // Braking at 12 m/s in 2nd: the lines say 3rd (above 10), but not while braking.
  EXPECT_EQ(Step(logic, 12.0, 0.0, 0.35, false, 1.0, {}, true).gear, 2);
  EXPECT_EQ(Step(logic, 12.0, 0.0, 0.35, false, 1.0, {}, false).gear, 3);  // coasting steady
  ShiftLogic down(&lookup, ShiftLogicParams{}, Wide(), 3);
  EXPECT_EQ(Step(down, 8.0, 0.0, 0.35, false, 1.0, {}, true).gear, 2);  // below 9: down, braking or not
}

TEST(ShiftLogic, ValidatesItsParams) {
  EXPECT_TRUE(ValidateShiftLogicParams(ShiftLogicParams{}).ok());
  ShiftLogicParams p;
  p.min_time_in_gear_s = -1;
  EXPECT_EQ(ValidateShiftLogicParams(p).Pointer(), "/min_time_in_gear_s");
  p = ShiftLogicParams{};
  p.kickdown_horizon_s = std::nan("");
  EXPECT_EQ(ValidateShiftLogicParams(p).Pointer(), "/kickdown_horizon_s");
  p = ShiftLogicParams{};
  p.upshift_torque_reserve = -0.1;
  EXPECT_EQ(ValidateShiftLogicParams(p).Pointer(), "/upshift_torque_reserve");
}

TEST(ShiftLogic, NeverLinesHoldTheGearBelowAndLeaveTheGearAbove) {
  ShiftSchedule s;
  s.gears = 2;
  s.app = {0.0, 1.0};
  s.speed_mps = {0.0, 10.0};
  s.soc = {0.35};
  s.gear_map.assign(1, std::vector<std::vector<int>>(2, std::vector<int>{1, 1}));
  s.upshift_mps = {{{kNaN, kNaN}}};
  s.downshift_mps = {{{kNaN, kNaN}}};
  auto lookup = ShiftLookup::Create(s);
  ASSERT_TRUE(lookup.ok());
  ShiftLogic logic(&*lookup, ShiftLogicParams{2.0, 10.0, 0.0, false}, {{0, 100}, {0, 100}}, 2);
  EXPECT_EQ(Step(logic, 50.0, 0.3, 0.35, true, 1.0).gear, 1);
  EXPECT_EQ(Step(logic, 50.0, 0.3, 0.35, true, 5.0).gear, 1);
}

}  // namespace
}  // namespace hevcal
