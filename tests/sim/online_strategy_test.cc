// The online strategies on the shared cycles (issue 13): causality (a run on a cycle cut
// at t is the run on the whole cycle up to t) and charge sustaining of the calibrated
// adaptive ECMS from 30, 35 and 40 % on the shared cycles, for the demo vehicle and the
// synthetic compact one.
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/comparison.h"
#include "core/schedule_generator.h"
#include "tests/sim/strategy_fixture.h"

namespace hevcal {
namespace {

SimulationResult RunOrThrow(const std::shared_ptr<const Vehicle>& vehicle, const Calibration& c,
                            const DriveCycle& cycle, double soc) {
  auto sim = Simulator::Create(vehicle, c);
  if (!sim.ok()) throw std::runtime_error(sim.status().ToString());
  SimulationOptions o;
  o.initial_soc = soc;
  o.record_timeseries = true;
  auto r = sim->Run(cycle, o);
  if (!r.ok()) throw std::runtime_error(r.status().ToString());
  return std::move(r).value();
}

// A calibration with the adaptive ECMS's shift gate (core/adaptive_ecms.h) at 0.03 g/s
// and a 2-s shift clock.
Calibration Gated(Calibration c) {
  std::get<AdaptiveEcmsParams>(c.torque_split.strategy).shift_gate_margin_gps = 0.03;
  c.shift_logic.min_time_in_gear_s = 2.0;
  return c;
}

// The decision at t uses nothing after t: the trajectory of a cycle cut at t is the whole
// run's, bit for bit, up to t (with the shift gate too).
TEST(OnlineStrategy, IsCausal) {
  for (const testing::StrategyVehicle& v : testing::StrategyVehicles()) {
    Calibration defaults;
    defaults.schedule = GenerateSchedule(*v.vehicle, GenerationParams{}, false).value();
    defaults.torque_split.strategy = AdaptiveEcmsParams{};
    for (const Calibration& c : {defaults, testing::CalibratedCalibration(v), Gated(testing::CalibratedCalibration(v))}) {
      for (const char* name : {"udds", "us06"}) {
        const DriveCycle full = testing::SharedCycle(name);
        const SimulationResult whole = RunOrThrow(v.vehicle, c, full, 0.33);
        for (double t : {137.0, 402.0, 599.0}) {
          const DriveCycle cut = full.Slice(0, t, std::string(name) + "-cut").value();
          const SimulationResult part = RunOrThrow(v.vehicle, c, cut, 0.33);
          ASSERT_EQ(part.timeseries.size(), static_cast<size_t>(cut.size()));
          ASSERT_LE(part.timeseries.size(), whole.timeseries.size());
          for (size_t i = 0; i < part.timeseries.size(); ++i) {
            const TimeSeriesRow& a = part.timeseries[i];
            const TimeSeriesRow& b = whole.timeseries[i];
            ASSERT_EQ(a.time_s, b.time_s);
            ASSERT_EQ(a.gear, b.gear) << v.key << " " << name << " t=" << a.time_s;
            ASSERT_EQ(a.engine_on, b.engine_on) << v.key << " " << name << " t=" << a.time_s;
            ASSERT_EQ(a.engine_torque_nm, b.engine_torque_nm) << v.key << " " << name << " t=" << a.time_s;
            ASSERT_EQ(a.motor_torque_nm, b.motor_torque_nm) << v.key << " " << name << " t=" << a.time_s;
            ASSERT_EQ(a.soc, b.soc) << v.key << " " << name << " t=" << a.time_s;
          }
        }
      }
    }
  }
}

// Charge sustaining (core/comparison.h), issue 13's goal: the final SOC within ±0.5 % of
// 35 %, or of the reachable end nearest to it, from 30, 35 and 40 % on every shared cycle,
// the four the calibration was tuned on (udds, hwfet, us06, eec2) and the two it has not
// seen (sc03, nycc); the trace driven at least as well as the paper's controller drives it;
// and driveability no worse than the paper's schedule: over the tuning runs no more shifts
// per km than the paper's controller on its Eq 12 3-D schedule (what calibrate holds it
// to), no hunting where the paper has none, and every engine-on event at least 5 s (the
// adaptive ECMS's min_engine_on_s).
TEST(OnlineStrategy, CalibratedAdaptiveEcmsSustainsChargeOnEverySharedCycle) {
  for (const testing::StrategyVehicle& v : testing::StrategyVehicles()) {
    Calibration paper;
    paper.schedule = GenerateSchedule(*v.vehicle, GenerationParams{}, true).value();
    ComparisonSpec spec;
    spec.entries.push_back({"calibrated", "own", testing::CalibratedCalibration(v)});
    spec.entries.push_back({"paper", "eq12-3d", paper});
    spec.cycles = testing::SharedStrategyCycles();
    spec.initial_socs = {0.30, 0.35, 0.40};
    auto t = RunComparison(v.vehicle, spec);
    ASSERT_TRUE(t.ok()) << t.status().ToString();
    ASSERT_EQ(t->rows.size(), 36u);
    std::set<std::string> tuned;
    for (const ReadyCycle& c : testing::DefaultCalibrateSpec(v.vehicle).cycles) tuned.insert(c.name);
    // Both entries drive the same runs, so shifts per km compare as shift counts.
    int shifts = 0;
    int paper_shifts = 0;
    for (size_t k = 0; k < 18; ++k) {
      const ComparisonRow& r = t->rows[k];
      const ComparisonRow& p = t->rows[18 + k];
      ASSERT_EQ(r.cycle, p.cycle);
      EXPECT_TRUE(r.charge_sustaining)
          << v.key << " " << r.cycle << " from " << r.initial_soc * 100 << " %: ends at " << r.summary.final_soc * 100
          << " %, target " << r.cs_target_soc * 100 << " % (reachable " << r.reachable_soc_lo * 100 << ".."
          << r.reachable_soc_hi * 100 << " %)";
      EXPECT_LE(r.summary.trace_miss_time_s, p.summary.trace_miss_time_s + 1e-9) << v.key << " " << r.cycle;
      EXPECT_LE(r.summary.hunting_events, p.summary.hunting_events) << v.key << " " << r.cycle;
      EXPECT_EQ(r.summary.short_engine_on_events, 0) << v.key << " " << r.cycle;
      if (tuned.count(r.cycle) != 0) {
        shifts += r.summary.shifts;
        paper_shifts += p.summary.shifts;
      }
    }
    EXPECT_LE(shifts, paper_shifts) << v.key << ": shifts over the tuning runs";
  }
}

// The same spec writes the same calibration whatever the thread count: how many candidate
// schedules continue to the second round is the spec's, not the machine's (it was the
// thread count, so that a 1-core and a 4-core machine calibrated otherwise than a 2-core
// one). Three candidates, so that a second round exists.
// The shift gate on the demo's calibration with a 2-s clock, from 35 %: it holds the
// schedule's shifts that buy no fuel at s0, so the car shifts far less on eec2 and hwfet
// (584 → 292 shifts on eec2, 72 → 34 on hwfet), drives the trace as well and burns at most
// 2 % more (SOC-corrected fuel energy, Eq 15: +0.3 % on eec2, +1.2 % on hwfet); a margin no shift can beat holds every schedule
// shift in traction, leaving fewer still.
TEST(OnlineStrategy, TheShiftGateHoldsShiftsThatBuyNoFuel) {
  const testing::StrategyVehicle demo = testing::StrategyVehicles().front();
  Calibration clock = testing::CalibratedCalibration(demo);
  clock.shift_logic.min_time_in_gear_s = 2.0;
  const Calibration gated = Gated(testing::CalibratedCalibration(demo));
  Calibration closed = gated;
  std::get<AdaptiveEcmsParams>(closed.torque_split.strategy).shift_gate_margin_gps = 100.0;
  for (const char* name : {"eec2", "hwfet"}) {
    const DriveCycle cycle = testing::SharedReadyCycle(name).cycle;
    const RunSummary free = RunOrThrow(demo.vehicle, clock, cycle, 0.35).summary;
    const RunSummary held = RunOrThrow(demo.vehicle, gated, cycle, 0.35).summary;
    const RunSummary shut = RunOrThrow(demo.vehicle, closed, cycle, 0.35).summary;
    EXPECT_LT(held.shifts, 0.6 * free.shifts) << name;
    EXPECT_LT(shut.shifts, held.shifts) << name;
    EXPECT_LE(held.trace_miss_time_s, free.trace_miss_time_s) << name;
    EXPECT_LT(held.ec_fuel_corrected_wh_per_km, 1.02 * free.ec_fuel_corrected_wh_per_km) << name;
    std::printf("%s: shifts %d / %d / %d, corrected fuel %.1f / %.1f Wh/km\n", name, free.shifts, held.shifts,
                shut.shifts, free.ec_fuel_corrected_wh_per_km, held.ec_fuel_corrected_wh_per_km);
  }
}

TEST(StrategyCalibration, TheThreadCountChangesTheTimeNotTheCalibration) {
  optimize::CalibrateSpec spec = testing::DefaultCalibrateSpec(testing::CompactVehicle());
  spec.cycles = {testing::SharedReadyCycle("nycc"), testing::SharedReadyCycle("sc03")};
  spec.initial_socs = {0.35};
  spec.max_evaluations = 60;
  ASSERT_GT(spec.schedules.size(), static_cast<size_t>(spec.continued_searches));
  std::vector<optimize::CalibrateResult> results;
  for (int threads : {1, 3}) {
    spec.threads = threads;
    auto r = optimize::CalibrateStrategy(spec);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    results.push_back(std::move(r).value());
  }
  const optimize::CalibrateResult& a = results[0];
  const optimize::CalibrateResult& b = results[1];
  EXPECT_EQ(a.schedule, b.schedule);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.values, b.values);
  ASSERT_EQ(a.report.rows.size(), b.report.rows.size());
  for (size_t i = 0; i < a.report.rows.size(); ++i) {
    EXPECT_EQ(a.report.rows[i].summary.fuel_g, b.report.rows[i].summary.fuel_g) << a.report.rows[i].cycle;
  }
}

// Restarts: the search from seeds seed, seed+1, ..., the best kept by step 6's order. Two
// restarts write what the better of the two single searches writes, and the seed changes
// a single search (other samples, another path).
TEST(StrategyCalibration, RestartsKeepTheBestOfTheSeedsSearches) {
  optimize::CalibrateSpec spec = testing::DefaultCalibrateSpec(testing::CompactVehicle());
  spec.cycles = {testing::SharedReadyCycle("nycc"), testing::SharedReadyCycle("sc03")};
  spec.initial_socs = {0.35};
  spec.max_evaluations = 60;
  spec.threads = 2;
  spec.restarts = 1;
  std::vector<optimize::CalibrateResult> single;
  for (int seed : {0, 1}) {
    spec.seed = seed;
    auto r = optimize::CalibrateStrategy(spec);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    ASSERT_EQ(r->restarts.size(), 1u);
    EXPECT_EQ(r->seed, seed);
    single.push_back(std::move(r).value());
  }
  EXPECT_NE(single[0].values, single[1].values);
  spec.seed = 0;
  spec.restarts = 2;
  auto both = optimize::CalibrateStrategy(spec);
  ASSERT_TRUE(both.ok()) << both.status().ToString();
  ASSERT_EQ(both->restarts.size(), 2u);
  auto better = [](const optimize::CalibrateResult& a, const optimize::CalibrateResult& b) {  // step 6
    if (a.level != b.level) return a.level < b.level;
    if (a.level == 3 && a.constraint != b.constraint) return a.constraint < b.constraint;
    return a.objective < b.objective;
  };
  const bool second = better(single[1], single[0]);
  const optimize::CalibrateResult& best = single[second ? 1 : 0];
  EXPECT_EQ(both->seed, second ? 1 : 0);
  EXPECT_EQ(both->values, best.values);
  EXPECT_EQ(both->objective, best.objective);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(both->restarts[static_cast<size_t>(k)].objective, single[static_cast<size_t>(k)].objective);
  }
  // The shared s0 scan counts once.
  EXPECT_LT(both->evaluations, single[0].evaluations + single[1].evaluations);
}

// Another SOC target moves the Eq 12 3-D schedule's layers with it (they stayed at 30–40 %
// for a 50 % target, so the SOC-dependent candidate and the paper's reference schedule
// were generated for SOCs that battery never ran at).
TEST(StrategyCalibration, TheSocDependentScheduleIsGeneratedAroundTheTarget) {
  optimize::CalibrateSpec spec = testing::DefaultCalibrateSpec(testing::CompactVehicle());
  spec.cycles = {testing::SharedReadyCycle("nycc")};
  spec.initial_socs = {0.50};
  spec.soc_target = 0.50;
  spec.schedules = {"eq12-3d"};
  spec.max_evaluations = 12;
  spec.samples_per_candidate = 2;
  auto r = optimize::CalibrateStrategy(spec);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->generation.soc_layers, SocLayersAround(0.50));
  EXPECT_EQ(r->calibration.schedule.soc, SocLayersAround(0.50));
  EXPECT_EQ(r->calibration.torque_split.soc_target, 0.50);
}

// A calibration that meets the search's constraints: feasible, every report run charge
// sustaining (and, with trace_too, without trace miss), and no more shifts per km over the
// runs than the paper's controller.
void ExpectChargeAndShiftsHeld(const optimize::CalibrateResult& r, bool trace_too) {
  EXPECT_TRUE(r.feasible);
  double shifts = 0.0;
  double km = 0.0;
  for (const ComparisonRow& row : r.report.rows) {
    EXPECT_TRUE(row.charge_sustaining) << row.cycle << " from " << row.initial_soc * 100 << " %";
    if (trace_too) {
      EXPECT_EQ(row.summary.trace_miss_time_s, 0.0) << row.cycle << " from " << row.initial_soc * 100 << " %";
    }
    shifts += row.summary.shifts;
    km += row.summary.distance_m / 1000.0;
  }
  EXPECT_LE(shifts / km, r.reference_shifts_per_km);
}

// A vehicle whose only charge-sustaining candidate is the DP-derived schedule, which shifts
// more than the paper's: the demo with an 8 A·h pack run at 60 % in a 45–75 % window. The
// search must bring the shifts down to the paper's: with 1 % more shifts priced like 0.1 %
// of gap it kept 6.6 % more ("constraints not met"); at 1 % of gap it meets them (the demo
// and compact calibrations are the same at either price).
TEST(StrategyCalibration, ASmallPackAtAnotherTargetKeepsThePapersShifts) {
  nlohmann::json j = nlohmann::json::parse(testing::ReadShared("data/json/vehicles/p3-camaro-demo.json"));
  nlohmann::json& battery = j["battery"];
  battery["capacity_ah"] = 8;
  battery["max_charge_a"] = 150;
  battery["max_discharge_a"] = 200;
  battery["soc_min_pct"] = 45;
  battery["soc_max_pct"] = 75;
  auto vehicle = codec::VehicleModelFromJson(j);
  ASSERT_TRUE(vehicle.ok()) << vehicle.status().ToString();
  optimize::CalibrateSpec spec = testing::DefaultCalibrateSpec(std::make_shared<const Vehicle>(*std::move(vehicle)));
  spec.soc_target = 0.60;
  spec.initial_socs = {0.55, 0.60, 0.65};
  auto r = optimize::CalibrateStrategy(spec);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectChargeAndShiftsHeld(*r, /*trace_too=*/false);
}

// A vehicle with another gear count: the demo with a 10-speed box (ratios 4.70 … 0.64). The
// search's best point on the DP-derived schedule has a 4.5-s clock (5 s at 1-s steps) and
// shifts 2 % more per km than the paper's controller ("constraints not met"); the clock is
// flat between whole seconds, so the search cannot see that 6 s meets the shifts. At 6 s the
// vehicle stops in 3rd or 4th and falls behind the next hard launch (4 s of trace miss per
// eec2 run), unless the gear drops to 1st at standstill. Step 7 of the search tries both and
// must find the calibration that holds charge, trace and shifts.
TEST(StrategyCalibration, ATenSpeedVariantKeepsThePapersShiftsAndTheTrace) {
  nlohmann::json j = nlohmann::json::parse(testing::ReadShared("data/json/vehicles/p3-camaro-demo.json"));
  j["gear_ratios"] = {4.70, 2.99, 2.15, 1.77, 1.52, 1.28, 1.00, 0.85, 0.69, 0.64};
  j["gear_efficiency"] = {0.96, 0.965, 0.97, 0.97, 0.975, 0.975, 0.98, 0.975, 0.97, 0.97};
  auto vehicle = codec::VehicleModelFromJson(j);
  ASSERT_TRUE(vehicle.ok()) << vehicle.status().ToString();
  auto r = optimize::CalibrateStrategy(
      testing::DefaultCalibrateSpec(std::make_shared<const Vehicle>(*std::move(vehicle))));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectChargeAndShiftsHeld(*r, /*trace_too=*/true);
}

// `hevcal calibrate`'s defaults on the demo vehicle find a calibration that meets the
// search's constraints (charge sustaining on every tuning run, the trace, no more shifts per
// km than the paper's): the search itself, not only the checked-in result of an earlier
// one. Without the sampled points (samples_per_candidate = 0) the same search ends outside
// them on this vehicle; before the level for "charge and trace held" it ended with 2 of 12
// runs outside the band.
TEST(StrategyCalibration, TheDefaultSearchHoldsChargeTraceAndShiftsOnTheDemoVehicle) {
  const optimize::CalibrateSpec spec = testing::DefaultCalibrateSpec(testing::DemoVehicle());
  auto r = optimize::CalibrateStrategy(spec);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->feasible);
  EXPECT_LE(r->evaluations, spec.restarts * spec.max_evaluations);
  ASSERT_EQ(r->restarts.size(), static_cast<size_t>(spec.restarts));
  // Step 7's polish: on the demo the searches end at a feedback band of 0.33 %, short of a
  // point their own objective ranks better (4.48 against 4.57 at the band's bound).
  EXPECT_LT(r->objective, r->search_objective - 0.05);
  EXPECT_LE(r->level, r->search_level);
  ASSERT_EQ(r->report.rows.size(), 12u);
  for (const ComparisonRow& row : r->report.rows) {
    EXPECT_TRUE(row.charge_sustaining) << row.cycle << " from " << row.initial_soc * 100 << " %: ends at "
                                       << row.summary.final_soc * 100 << " %";
  }
}

}  // namespace
}  // namespace hevcal
