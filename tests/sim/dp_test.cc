// The DP optimum (core/dp.h) and the DP-derived schedule (core/dp_schedule.h) on the demo
// vehicle and the shared cycles.
//
// Resolution: these tests run the DP on eec (one pass, 1 870 s) with 0.2 % SOC steps over
// ±6 % (61 points) and the full 41 motor torques — a tenth of the benchmark's grid, so
// the suite stays fast; the full-resolution figures are in the golden comparison
// (tests/sim/dp_golden_test.cc, 0.1 % steps) and the benchmark (tests/bench/dp_bench.cc).
#include <cmath>

#include <gtest/gtest.h>

#include "core/baseline_schedule.h"
#include "core/comparison.h"
#include "core/dp.h"
#include "core/dp_schedule.h"
#include "tests/sim/sim_fixture.h"
#include "tests/sim/strategy_fixture.h"

namespace hevcal {
namespace {

DpParams ReducedParams(double initial_soc = 0.35) {
  DpParams p;
  p.initial_soc = initial_soc;
  p.soc_step = 0.002;
  p.soc_window = 0.06;
  return p;
}

Calibration Baseline() {
  Calibration c;
  c.name = "baseline";
  auto s = BaselineSchedule(*testing::DemoVehicle(), BaselineParams{});
  if (!s.ok()) throw std::runtime_error(s.status().ToString());
  c.schedule = std::move(s).value();
  return c;
}

const Powertrain& DemoPowertrain() {
  static const Powertrain* pt = new Powertrain(Powertrain::Create(testing::DemoVehicle()).value());
  return *pt;
}

// A DP solution that ends at or above final_soc: the charge-sustaining one when it does
// (it then ends with at least as much energy as the run it is compared with), else the DP
// held to SOC_N ≥ final_soc.
DpResult OptimumEndingAtOrAbove(const DpResult& charge_sustaining, const DriveCycle& cycle, double final_soc) {
  if (charge_sustaining.run.summary.final_soc >= final_soc) return charge_sustaining;
  DpParams p = ReducedParams();
  p.final_soc_min = final_soc;
  auto r = SolveDp(DemoPowertrain(), cycle, p);
  if (!r.ok()) throw std::runtime_error(r.status().ToString());
  return std::move(r).value();
}

TEST(DpOnDemo, OptimumFollowsTheTraceClosesTheEnergyBalanceAndSustainsCharge) {
  const ResolvedComposite eec = testing::SharedComposite("eec");
  DpParams p = ReducedParams();
  p.segments = eec.spans;
  const auto r = SolveDp(DemoPowertrain(), eec.cycle, p);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const RunSummary& s = r->run.summary;
  EXPECT_GE(s.final_soc, 0.35 - 1e-12);
  EXPECT_LT(std::abs(s.energy_balance_error_pct), 0.5);
  EXPECT_EQ(s.trace_miss_steps, 0);
  EXPECT_NEAR(s.distance_m, eec.cycle.distance_m(), 1e-6 * eec.cycle.distance_m());
  EXPECT_EQ(r->forward_fallback_steps, 0);
  EXPECT_EQ(r->soc_points, 61);
  EXPECT_EQ(r->run.timeseries.size(), static_cast<size_t>(eec.cycle.size()));
  ASSERT_EQ(r->run.segment_summaries.size(), 4u);
  double segment_fuel = 0;
  for (const RunSummary& seg : r->run.segment_summaries) segment_fuel += seg.fuel_g;
  EXPECT_NEAR(segment_fuel, s.fuel_g, 1e-6 * s.fuel_g);
  // The objective is the fuel plus the penalties actually paid, and the grid's estimate of
  // it is close (the value function is linear in SOC between 0.2 % steps).
  EXPECT_NEAR(r->objective_g, s.fuel_g + 0.05 * s.shifts + 0.2 * s.engine_starts, 1e-6);
  EXPECT_NEAR(r->value_estimate_g, r->objective_g, 0.02 * r->objective_g);
  // Every moving step votes, with the gear it used, and every gear it used was speed-valid.
  for (const GearVote& v : r->votes) {
    EXPECT_TRUE(testing::DemoVehicle()->EngineSpeedValid(v.speed_mps, v.gear)) << v.speed_mps << " " << v.gear;
  }
}

// The claim, honestly compared: each rule-based calibration is run, and the DP is
// held to that run's end SOC (SOC_N ≥ the rule-based final SOC), so neither side profits
// from energy left in (or taken from) the battery; then the DP's fuel is no more.
TEST(DpOnDemo, OptimumUsesNoMoreFuelThanAnyRuleBasedCalibrationAtItsEndSoc) {
  const ResolvedComposite eec = testing::SharedComposite("eec");
  const auto dp = SolveDp(DemoPowertrain(), eec.cycle, ReducedParams());
  ASSERT_TRUE(dp.ok()) << dp.status().ToString();
  for (const Calibration& c : {testing::GeneratedCalibration(false), testing::GeneratedCalibration(true), Baseline()}) {
    SimulationOptions o;
    o.initial_soc = 0.35;
    auto run = testing::MakeSimulator(c).Run(eec.cycle, o);
    ASSERT_TRUE(run.ok()) << run.status().ToString();
    const double final_soc = run->summary.final_soc;
    const DpResult best = OptimumEndingAtOrAbove(*dp, eec.cycle, final_soc);
    EXPECT_GE(best.run.summary.final_soc, final_soc - 1e-12) << c.name;
    EXPECT_LE(best.run.summary.fuel_g, run->summary.fuel_g) << c.name;
    // And the margin is real: the rule-based controller keeps the engine on.
    EXPECT_GT(GapToOptimumPct(run->summary.fuel_g, best.run.summary.fuel_g), 5.0) << c.name;
  }
}

TEST(DpOnDemo, ThreadsGiveTheSameOptimum) {
  const DriveCycle udds = testing::SharedCycle("udds");
  DpParams p = ReducedParams();
  p.threads = 1;
  const auto one = SolveDp(DemoPowertrain(), udds, p);
  p.threads = 2;
  const auto two = SolveDp(DemoPowertrain(), udds, p);
  ASSERT_TRUE(one.ok() && two.ok());
  EXPECT_EQ(one->run.summary.fuel_g, two->run.summary.fuel_g);
  EXPECT_EQ(one->value_estimate_g, two->value_estimate_g);
}

// The driveability line at the optimum: held to engine-on events of at least 5 s (the
// metrics' short event), the DP on UDDS has none under 5 s where the free one has many,
// its objective (same grid, fewer choices) is no lower, and it still follows the trace and
// sustains charge. Its threads, too, give the same optimum.
TEST(DpOnDemo, AFiveSecondMinimumEngineOnTimeLeavesNoShortEventAtALowPrice) {
  const DriveCycle udds = testing::SharedCycle("udds");
  DpParams p = ReducedParams();
  const auto free = SolveDp(DemoPowertrain(), udds, p);
  ASSERT_TRUE(free.ok()) << free.status().ToString();
  EXPECT_GT(free->run.summary.short_engine_on_events, 5);
  p.min_engine_on_s = 5.0;
  p.threads = 1;
  const auto held = SolveDp(DemoPowertrain(), udds, p);
  ASSERT_TRUE(held.ok()) << held.status().ToString();
  const RunSummary& s = held->run.summary;
  EXPECT_EQ(s.short_engine_on_events, 0);
  EXPECT_EQ(s.trace_miss_steps, 0);
  EXPECT_GE(s.final_soc, 0.35 - 1e-12);
  EXPECT_EQ(held->forward_fallback_steps, 0);
  EXPECT_GE(held->value_estimate_g, free->value_estimate_g - 1e-9);
  EXPECT_NEAR(held->objective_g, s.fuel_g + 0.05 * s.shifts + 0.2 * s.engine_starts, 1e-6);
  EXPECT_LT(GapToOptimumPct(s.fuel_g, free->run.summary.fuel_g), 5.0);
  p.threads = 2;
  const auto two = SolveDp(DemoPowertrain(), udds, p);
  ASSERT_TRUE(two.ok());
  EXPECT_EQ(two->run.summary.fuel_g, s.fuel_g);
  EXPECT_EQ(two->value_estimate_g, held->value_estimate_g);
}

// The comparison's DP window (the SOC swing plus a margin) must not bound the optimum. The
// compact vehicle's small pack swings further on eec2 than the 4-% margin allows: held to
// it the DP keeps away from the window's top and burns more; SolveDpAtEndSoc sees the
// trajectory near an edge that is not the battery's and solves again in the battery's
// window, which gives the optimum of the battery's window itself.
TEST(DpOnCompact, TheComparisonsWindowWidensWhereItWouldBoundTheOptimum) {
  const Powertrain pt = Powertrain::Create(testing::CompactVehicle()).value();
  const ReadyCycle eec2 = testing::SharedReadyCycle("eec2");
  DpParams p;
  p.soc_step = 0.002;
  p.initial_soc = 0.35;
  p.final_soc_min = 0.35;
  p.segments = eec2.segments;
  p.soc_window = 0.04;
  const auto narrow = SolveDp(pt, eec2.cycle, p);
  ASSERT_TRUE(narrow.ok()) << narrow.status().ToString();
  EXPECT_TRUE(TouchesNarrowedWindow(*narrow, pt.vehicle().battery(), p.soc_step));
  p.soc_window = 0.0;
  const auto battery = SolveDp(pt, eec2.cycle, p);
  ASSERT_TRUE(battery.ok()) << battery.status().ToString();
  EXPECT_FALSE(TouchesNarrowedWindow(*battery, pt.vehicle().battery(), p.soc_step));
  EXPECT_LT(battery->run.summary.fuel_g, narrow->run.summary.fuel_g - 0.5);
  const auto compared = SolveDpAtEndSoc(pt, eec2, p, 0.35, 0.35, 0.35, 0.04);
  ASSERT_TRUE(compared.ok()) << compared.status().ToString();
  EXPECT_EQ(compared->run.summary.fuel_g, battery->run.summary.fuel_g);
  // The demo's larger pack stays well inside the same window: no second solve.
  const auto demo = SolveDp(DemoPowertrain(), testing::SharedReadyCycle("udds").cycle, ReducedParams());
  ASSERT_TRUE(demo.ok());
  EXPECT_FALSE(TouchesNarrowedWindow(*demo, testing::DemoVehicle()->battery(), 0.002));
}

TEST(DpOnDemo, DerivedScheduleKeepsTheEngineWithinLimitsAndRunsWithTheOnlineSplit) {
  const ResolvedComposite eec = testing::SharedComposite("eec");
  const auto dp = SolveDp(DemoPowertrain(), eec.cycle, ReducedParams());
  ASSERT_TRUE(dp.ok()) << dp.status().ToString();
  const Vehicle& veh = *testing::DemoVehicle();
  for (bool layered : {false, true}) {
    DpScheduleParams sp;
    if (layered) sp.soc_layers = GenerationParams{}.soc_layers;
    const auto s = DpDerivedSchedule(veh, dp->votes, sp);
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    EXPECT_EQ(s->soc_dependent, layered);
    // MODEL.md §3's required properties of shift lines.
    for (size_t l = 0; l < s->soc.size(); ++l) {
      for (size_t a = 0; a < s->app.size(); ++a) {
        const std::vector<int>& row = s->gear_map[l][a];
        for (size_t i = 0; i < row.size(); ++i) {
          if (i > 0) {
            EXPECT_GE(row[i], row[i - 1]);
          }
          EXPECT_TRUE(veh.EngineSpeedValid(s->speed_mps[i], row[i])) << l << " " << a << " " << i;
        }
        double previous_up = 0;
        for (int k = 0; k + 1 < s->gears; ++k) {
          const double up = s->upshift_mps[l][static_cast<size_t>(k)][a];
          const double dn = s->downshift_mps[l][static_cast<size_t>(k)][a];
          if (std::isnan(up)) continue;
          EXPECT_LT(dn, up);
          EXPECT_GE(up, previous_up);
          previous_up = up;
          EXPECT_LE(veh.EngineSpeed(up, k + 1), veh.engine().max_radps() * (1 + 1e-9));
        }
      }
    }
    Calibration c;
    c.name = layered ? "dp-3d" : "dp-2d";
    c.schedule = *s;
    SimulationOptions o;
    o.initial_soc = 0.35;
    auto run = testing::MakeSimulator(c).Run(eec.cycle, o);
    ASSERT_TRUE(run.ok()) << run.status().ToString();
    EXPECT_EQ(run->summary.trace_miss_steps, 0);
    EXPECT_LT(std::abs(run->summary.energy_balance_error_pct), 0.5);
    const DpResult best = OptimumEndingAtOrAbove(*dp, eec.cycle, run->summary.final_soc);
    EXPECT_LE(best.run.summary.fuel_g, run->summary.fuel_g);
  }
}

// The lower feasibility boundary of a step can lie where the controls that end exactly at
// the next step's boundary may not run (below the SOC floor nothing may discharge), while
// the same controls are allowed from a higher SOC: the boundary is then that SOC, not
// "never". The compact synthetic vehicle on eec, from 35 %, with the whole battery window
// (the grid reaches below the floor) met that case at US06's first hill: before the
// boundary search tried higher starts, every end SOC from 34.5 % up was "infeasible" there.
TEST(DpOnCompact, BoundaryBelowTheFloorStaysFeasibleFromAbove) {
  const Powertrain pt = Powertrain::Create(testing::CompactVehicle()).value();
  const ReadyCycle eec = testing::SharedReadyCycle("eec");
  for (double end : {0.345, 0.35, 0.355}) {
    DpParams p;
    p.initial_soc = 0.35;
    p.soc_step = 0.002;
    p.soc_window = 0.0;  // the battery's whole window
    p.motor_torque_levels = 21;
    p.final_soc_min = end;
    p.segments = eec.segments;
    auto r = SolveDp(pt, eec.cycle, p);
    ASSERT_TRUE(r.ok()) << "end SOC >= " << end * 100 << " %: " << r.status().ToString();
    EXPECT_GE(r->run.summary.final_soc, end - 1e-4);
    EXPECT_EQ(r->run.summary.trace_miss_steps, 0);
  }
}

// The gap decomposition's DP (core/dp.h, fixed gears) on the case that needed the release
// of unreachable fixed gears: the compact vehicle's calibration on us06 holds gear 4 at
// 80 km/h with the motor exactly at the battery's discharge limit, a torque off the DP's
// grid; with that gear and the next step's fixed, no trajectory existed. Released, the DP
// held to the run's other engine-on gears lies between the free optimum and the run.
TEST(DpOnCompact, HeldToACalibrationsGearsItLiesBetweenTheOptimumAndTheRun) {
  const testing::StrategyVehicle compact{"compact", testing::CompactVehicle()};
  const Powertrain pt = Powertrain::Create(compact.vehicle).value();
  const ReadyCycle us06 = testing::SharedReadyCycle("us06");
  auto sim = Simulator::Create(compact.vehicle, testing::CalibratedCalibration(compact));
  ASSERT_TRUE(sim.ok()) << sim.status().ToString();
  SimulationOptions so;
  so.initial_soc = 0.35;
  so.record_timeseries = true;
  auto run = sim->Run(us06.cycle, so);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  DpParams p = ReducedParams();
  p.final_soc_min = run->summary.final_soc;
  auto free = SolveDp(pt, us06.cycle, p);
  ASSERT_TRUE(free.ok()) << free.status().ToString();
  p.fixed_gears = EngineOnGears(*run);
  auto held = SolveDp(pt, us06.cycle, p);
  ASSERT_TRUE(held.ok()) << held.status().ToString();
  EXPECT_GE(held->fixed_gears_ignored, 1);
  EXPECT_GT(held->fixed_gear_steps, 250);
  EXPECT_GE(held->run.summary.fuel_g, free->run.summary.fuel_g * (1 - 1e-9));
  EXPECT_LE(held->run.summary.fuel_g, run->summary.fuel_g);
  // On every step it held, the DP used the run's gear.
  size_t k = 0;
  int same = 0;
  for (size_t i = 1; i < held->run.timeseries.size() && k < p.fixed_gears.size(); ++i) {
    if (std::abs(held->run.timeseries[i].time_s - p.fixed_gears[k].t_end_s) > 1e-6) continue;
    same += held->run.timeseries[i].gear == p.fixed_gears[k].gear ? 1 : 0;
    ++k;
  }
  EXPECT_GE(same, held->fixed_gear_steps);
  EXPECT_LT(same, static_cast<int>(p.fixed_gears.size()));  // the released step used another gear
}

}  // namespace
}  // namespace hevcal
