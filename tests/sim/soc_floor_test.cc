// Driving at and below the SOC floor and at the ceiling on every shared vehicle (the demo
// Camaro of ../shared/data/json/vehicles and the product's synthetic demo vehicle) over
// every shared cycle, with the cost function and ECMS and with the 2-D and 3-D schedules;
// and the DP optimum from the floor (core/dp.h uses the same step).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/dp.h"
#include "core/schedule_generator.h"
#include "core/simulator.h"
#include "tests/sim/sim_fixture.h"
#include "tests/testing/synthetic_vehicles.h"

namespace hevcal {
namespace {

std::shared_ptr<const Vehicle> SharedVehicle(int index) {
  if (index == 0) return testing::DemoVehicle();
  static const auto kSynthetic = std::make_shared<const Vehicle>(testing::SyntheticDemo());
  return kSynthetic;
}

struct EdgeCase {
  int vehicle = 0;        // 0 demo Camaro, 1 synthetic demo
  bool layered = false;   // 3-D schedule
  bool ecms = false;
};

class SharedVehiclesAtTheSocEdges : public ::testing::TestWithParam<EdgeCase> {};

TEST_P(SharedVehiclesAtTheSocEdges, EveryCycleDrivesTheTraceFromTheFloorBelowItAndTheCeiling) {
  const EdgeCase& ec = GetParam();
  const auto vehicle = SharedVehicle(ec.vehicle);
  Calibration cal;
  cal.name = ec.layered ? "3d" : "2d";
  cal.schedule = std::move(GenerateSchedule(*vehicle, GenerationParams{}, ec.layered)).value();
  if (ec.ecms) cal.torque_split.strategy = EcmsParams{};
  auto sim = Simulator::Create(vehicle, cal);
  ASSERT_TRUE(sim.ok()) << sim.status().ToString();
  const double lo = vehicle->battery().soc_min();
  const double hi = vehicle->battery().soc_max();
  for (const char* name : {"udds", "hwfet", "us06", "sc03", "nycc"}) {
    const DriveCycle cycle = testing::SharedCycle(name);
    for (const double soc : {lo, lo - 0.005, hi}) {
      SimulationOptions o;
      o.initial_soc = soc;
      auto r = sim->Run(cycle, o);
      ASSERT_TRUE(r.ok()) << r.status().ToString();
      const RunSummary& s = r->summary;
      const std::string at = vehicle->spec().name + " " + cal.name + (ec.ecms ? " ECMS " : " ") + name + " from " +
                             std::to_string(soc * 100) + " %";
      EXPECT_TRUE(s.valid) << at << ": " << s.invalid_reason;
      EXPECT_EQ(s.limit_violation_steps, 0) << at;
      EXPECT_NEAR(s.distance_m, s.target_distance_m, 2e-3 * s.target_distance_m) << at;
      EXPECT_LT(std::abs(s.energy_balance_error_pct), 0.5) << at;
      if (soc <= lo) {
        EXPECT_GT(s.fuel_g, 0.0) << at;
        EXPECT_GT(s.final_soc, lo) << at << ": charges back above the floor";
      } else {
        EXPECT_LE(s.final_soc, hi + 1e-9) << at;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Shared, SharedVehiclesAtTheSocEdges,
                         ::testing::Values(EdgeCase{0, false, false}, EdgeCase{0, true, false}, EdgeCase{0, false, true},
                                           EdgeCase{1, false, false}, EdgeCase{1, true, false},
                                           EdgeCase{1, false, true}),
                         [](const ::testing::TestParamInfo<EdgeCase>& info) {
                           return std::string(info.param.vehicle == 0 ? "DemoCamaro" : "SyntheticDemo") +
                                  (info.param.layered ? "3d" : "2d") + (info.param.ecms ? "Ecms" : "CostFunction");
                         });

TEST(SocFloor, TheDpOptimumFromTheFloorFollowsTheTraceAndSustainsCharge) {
  for (int index : {0, 1}) {
    const auto vehicle = SharedVehicle(index);
    auto pt = Powertrain::Create(vehicle);
    ASSERT_TRUE(pt.ok());
    DpParams p;
    p.initial_soc = vehicle->battery().soc_min();
    p.soc_step = 0.002;
    p.motor_torque_levels = 21;
    auto r = SolveDp(*pt, testing::SharedCycle("udds"), p);
    ASSERT_TRUE(r.ok()) << vehicle->spec().name << ": " << r.status().ToString();
    const RunSummary& s = r->run.summary;
    EXPECT_TRUE(s.valid) << s.invalid_reason;
    EXPECT_EQ(s.trace_miss_steps, 0);
    EXPECT_GE(s.final_soc, p.initial_soc - 1e-9);
    EXPECT_LT(r->soc_lo, vehicle->battery().soc_min());  // the grid reaches below the floor
    EXPECT_GT(s.fuel_g, 0.0);
    EXPECT_LT(std::abs(s.energy_balance_error_pct), 0.5);
  }
}

}  // namespace
}  // namespace hevcal
