// Driving at and below the SOC floor and at the ceiling (core/powertrain_step.h,
// core/simulator.h) on synthetic vehicles with other gear counts, packs and SOC windows
// (tests/testing/synthetic_vehicles.h) over the built-in NEDC: every run drives the trace,
// stays inside the battery limits, balances its energy, and from the floor charges back;
// with the cost function and with ECMS.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/modal_cycles.h"
#include "core/schedule_generator.h"
#include "core/simulator.h"
#include "tests/testing/synthetic_vehicles.h"

namespace hevcal {
namespace {

using testing::SyntheticVariant;

struct FloorCase {
  SyntheticVariant vehicle;
  bool ecms = false;
};

class SocWindowEdges : public ::testing::TestWithParam<FloorCase> {};

TEST_P(SocWindowEdges, RunsFromTheFloorBelowItAndTheCeilingDriveTheTrace) {
  const FloorCase& fc = GetParam();
  const auto vehicle = std::make_shared<const Vehicle>(testing::SyntheticVariantVehicle(fc.vehicle));
  const double lo = vehicle->battery().soc_min();
  const double hi = vehicle->battery().soc_max();
  // A calibration made for this pack: its target in the middle of the window.
  const double target = 0.5 * (lo + hi);
  GenerationParams gp;
  gp.soc_target = target;
  Calibration cal;
  cal.name = "2d";
  auto schedule = GenerateSchedule(*vehicle, gp);
  ASSERT_TRUE(schedule.ok()) << schedule.status().ToString();
  cal.schedule = std::move(schedule).value();
  cal.torque_split.soc_target = target;
  if (fc.ecms) cal.torque_split.strategy = EcmsParams{3.75, target - 0.05, target + 0.05, 3};
  auto sim = Simulator::Create(vehicle, cal);
  ASSERT_TRUE(sim.ok()) << sim.status().ToString();
  const DriveCycle nedc = NedcCycle();
  for (const double soc : {lo, lo - 0.005, lo - 0.05, hi}) {
    SimulationOptions o;
    o.initial_soc = soc;
    auto r = sim->Run(nedc, o);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    const RunSummary& s = r->summary;
    const std::string at = fc.vehicle.Name() + (fc.ecms ? " ECMS" : " cost function") + " from " +
                           std::to_string(soc * 100) + " %";
    EXPECT_TRUE(s.valid) << at << ": " << s.invalid_reason;
    EXPECT_EQ(s.limit_violation_steps, 0) << at;
    EXPECT_LT(s.longest_trace_excursion_s, 1.0) << at;
    EXPECT_NEAR(s.distance_m, s.target_distance_m, 1e-3 * s.target_distance_m) << at;
    EXPECT_LT(std::abs(s.energy_balance_error_pct), 0.5) << at;
    if (soc <= lo) {
      EXPECT_GT(s.fuel_g, 0.0) << at;
      EXPECT_GT(s.final_soc, soc) << at << ": the strategy charges back from the floor";
    } else {
      EXPECT_LE(s.final_soc, hi + 1e-9) << at;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Variants, SocWindowEdges,
    ::testing::Values(FloorCase{SyntheticVariant{8}}, FloorCase{SyntheticVariant{8}, true},
                      FloorCase{SyntheticVariant{4, 1, 0.30, 0.70}}, FloorCase{SyntheticVariant{6, 3, 0.10, 0.90, 900}, true},
                      FloorCase{SyntheticVariant{10, 1, 0.25, 0.75, 300}}, FloorCase{SyntheticVariant{5, 2, 0.40, 0.60}, true}),
    [](const ::testing::TestParamInfo<FloorCase>& info) {
      return "Gears" + std::to_string(info.param.vehicle.gears) + (info.param.ecms ? "Ecms" : "CostFunction") + "_" +
             std::to_string(info.index);
    });

TEST(SocFloor, ARunMayStartBelowTheFloorButNotAboveTheCeiling) {
  const auto vehicle = std::make_shared<const Vehicle>(testing::SyntheticDemo());
  Calibration cal;
  cal.schedule = std::move(GenerateSchedule(*vehicle, GenerationParams{})).value();
  auto sim = Simulator::Create(vehicle, cal);
  ASSERT_TRUE(sim.ok());
  SimulationOptions o;
  o.initial_soc = 0.801;
  const Status s = sim->Run(Ece15Cycle(), o).status();
  EXPECT_EQ(s.Pointer(), "/initial_soc_pct");
  EXPECT_NE(s.message().find("soc_max 80 %"), std::string::npos) << s.ToString();
  o.initial_soc = -0.01;
  EXPECT_EQ(sim->Run(Ece15Cycle(), o).status().Pointer(), "/initial_soc_pct");
  o.initial_soc = 0.0;
  EXPECT_TRUE(sim->Run(Ece15Cycle(), o).ok());
}

}  // namespace
}  // namespace hevcal
