// The shared powertrain step on the hand-checkable toy vehicle (tests/testing/toy_vehicle.h):
// 1500 kg, f0 100 N, f2 0.4 N/(m/s)², r 0.3 m, FD 4, gears {4, 2}, motor ratio 2, ideal
// driveline, motor η 0.9 (±200 N·m), battery 350 V / 0.1 Ω, aux 0 unless set.
#include "core/powertrain_step.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/units.h"
#include "tests/testing/toy_vehicle.h"

namespace hevcal {
namespace {

Powertrain Toy(VehicleSpec spec = testing::ToyVehicleSpec()) {
  auto v = Vehicle::Create(std::move(spec));
  EXPECT_TRUE(v.ok()) << v.status().ToString();
  auto p = Powertrain::Create(std::move(v).value());
  EXPECT_TRUE(p.ok());
  return std::move(p).value();
}

// Sum of every sink of a step must equal its sources (MODEL.md §5).
double Imbalance(const StepOutcome& o) {
  const double sources = o.fuel_power_w + o.battery_chemical_w;
  const double sinks = o.engine_loss_w + o.launch_slip_loss_w + o.gearbox_loss_w + o.motor_loss_w +
                       o.motor_ratio_loss_w + o.final_drive_loss_w + o.battery_loss_w + o.aux_w + o.friction_brake_w +
                       o.wheel_power_w;
  return sources - sinks;
}

TEST(PowertrainStep, DemandFollowsTheTraceByHand) {
  const Powertrain pt = Toy();
  const StepDemand d = pt.Demand(10.0, 12.0, 1.0);
  EXPECT_DOUBLE_EQ(d.v_mps, 11.0);
  EXPECT_DOUBLE_EQ(d.accel_mps2, 2.0);
  EXPECT_NEAR(d.road_load_force_n, 100 + 0.4 * 121, 1e-9);
  EXPECT_NEAR(d.tractive_force_n, 148.4 + 3000, 1e-9);
  EXPECT_NEAR(d.wheel_torque_nm, 3148.4 * 0.3, 1e-9);
  EXPECT_NEAR(d.output_torque_nm, 3148.4 * 0.3 / 4, 1e-9);
  EXPECT_NEAR(d.motor_speed_radps, 11.0 / 0.3 * 4 * 2, 1e-9);
  EXPECT_DOUBLE_EQ(d.motor_max_torque_nm, 200.0);
  EXPECT_DOUBLE_EQ(d.motor_min_torque_nm, -200.0);
  EXPECT_TRUE(d.traction);
}

TEST(PowertrainStep, EngineTorqueComesFromTheBalanceAtTheOutputShaft) {
  const Powertrain pt = Toy();
  const StepDemand d = pt.Demand(10.0, 12.0, 1.0);
  const GearPoint g = pt.AtGear(d, 2);
  const BatteryPoint b = pt.Battery(0.5, 1.0);
  const StepOutcome o = pt.Evaluate(d, g, b, 50.0, true);
  ASSERT_TRUE(o.feasible()) << o.violations;
  const double t_out = 3148.4 * 0.3 / 4;
  const double we = 11.0 / 0.3 * 4 * 2;
  EXPECT_NEAR(o.mech.engine_torque_nm, (t_out - 50.0 * 2) / 2, 1e-9);
  EXPECT_NEAR(o.mech.engine_speed_radps, we, 1e-9);
  EXPECT_NEAR(o.mech.fuel_gps, testing::ToyFuelGps(we, o.mech.engine_torque_nm), 1e-12);
  const double wm = we;  // same ratio product: 4 × 2
  EXPECT_NEAR(o.mech.motor_electrical_w, 50.0 * wm / 0.9, 1e-9);
  const double p = o.mech.battery_power_w;
  const double i = (350 - std::sqrt(350 * 350 - 4 * 0.1 * p)) / 0.2;
  EXPECT_NEAR(o.battery_current_a, i, 1e-9);
  EXPECT_NEAR(o.battery_voltage_v, 350 - 0.1 * i, 1e-9);
  EXPECT_NEAR(o.soc_end, 0.5 - i / (40 * 3600), 1e-15);
  EXPECT_NEAR(o.wheel_torque_nm, d.wheel_torque_nm, 1e-9);
  EXPECT_NEAR(Imbalance(o), 0.0, 1e-6);
}

TEST(PowertrainStep, LaunchSlipRunsTheEngineAtMinSpeedInFirstGear) {
  const Powertrain pt = Toy();
  const StepDemand d = pt.Demand(0.0, 1.0, 1.0);
  const GearPoint g = pt.AtGear(d, 1);
  const double kinematic = 0.5 / 0.3 * 4 * 4;
  EXPECT_NEAR(g.engine_kinematic_speed_radps, kinematic, 1e-9);
  EXPECT_DOUBLE_EQ(g.engine_speed_radps, units::RpmToRadps(1000));
  EXPECT_TRUE(g.engine_speed_valid);
  const StepOutcome o = pt.Evaluate(d, g, pt.Battery(0.5, 1.0), 0.0, true);
  ASSERT_TRUE(o.feasible());
  EXPECT_NEAR(o.launch_slip_loss_w, o.mech.engine_torque_nm * (units::RpmToRadps(1000) - kinematic), 1e-9);
  EXPECT_GT(o.launch_slip_loss_w, 0.0);
  EXPECT_NEAR(Imbalance(o), 0.0, 1e-6);
  // Gear 2 at this speed under-speeds the engine.
  EXPECT_FALSE(pt.AtGear(d, 2).engine_speed_valid);
  EXPECT_TRUE(pt.Evaluate(d, pt.AtGear(d, 2), pt.Battery(0.5, 1.0), 0.0, true).violations & kViolationEngineSpeed);
}

TEST(PowertrainStep, BrakingRegeneratesWithinTheMotorLimitAndFrictionTakesTheRest) {
  const Powertrain pt = Toy();
  const BatteryPoint b = pt.Battery(0.5, 1.0);
  const StepDemand gentle = pt.Demand(10.0, 8.0, 1.0);
  ASSERT_FALSE(gentle.traction);
  const double tm = pt.RegenTorque(gentle, b);
  EXPECT_NEAR(tm, gentle.output_torque_nm / 2, 1e-9);  // the whole demand
  const StepOutcome og = pt.Complete(gentle, pt.AtGear(gentle, 2), b, pt.EngineOff(gentle, b));
  ASSERT_TRUE(og.feasible());
  EXPECT_NEAR(og.friction_brake_w, 0.0, 1e-9);
  EXPECT_LT(og.battery_current_a, 0.0);
  EXPECT_NEAR(Imbalance(og), 0.0, 1e-6);

  const StepDemand hard = pt.Demand(10.0, 4.0, 1.0);
  EXPECT_DOUBLE_EQ(pt.RegenTorque(hard, b), -200.0);
  const StepOutcome oh = pt.Complete(hard, pt.AtGear(hard, 2), b, pt.EngineOff(hard, b));
  ASSERT_TRUE(oh.feasible());
  const double friction_torque = hard.wheel_torque_nm - (-200.0 * 2 * 4);
  EXPECT_NEAR(oh.friction_brake_w, -friction_torque * hard.wheel_speed_radps, 1e-6);
  EXPECT_NEAR(oh.wheel_torque_nm, hard.wheel_torque_nm, 1e-9);
  EXPECT_NEAR(Imbalance(oh), 0.0, 1e-6);
  // Motoring while braking is rejected.
  EXPECT_TRUE(pt.Mechanical(hard, pt.AtGear(hard, 2), 10.0, false).violations & kViolationDemand);
}

TEST(PowertrainStep, RegenStopsAtTheBatteryChargeLimit) {
  VehicleSpec spec = testing::ToyVehicleSpec();
  spec.battery.max_charge_a = 20;
  const Powertrain pt = Toy(spec);
  const BatteryPoint b = pt.Battery(0.5, 1.0);
  const StepDemand d = pt.Demand(10.0, 4.0, 1.0);
  const StepOutcome o = pt.Complete(d, pt.AtGear(d, 2), b, pt.EngineOff(d, b));
  EXPECT_TRUE(o.feasible()) << o.violations;
  EXPECT_NEAR(o.battery_current_a, -20.0, 1e-6);
  EXPECT_GT(o.friction_brake_w, 0.0);
}

TEST(PowertrainStep, StandstillAllowsNoMotorTorqueAndIdlesADecoupledEngine) {
  VehicleSpec spec = testing::ToyVehicleSpec();
  spec.aux_power_w = 700;
  const Powertrain pt = Toy(spec);
  const StepDemand d = pt.Demand(0.0, 0.0, 1.0);
  EXPECT_FALSE(d.moving);
  const GearPoint g = pt.AtGear(d, 1);
  EXPECT_DOUBLE_EQ(g.engine_speed_radps, units::RpmToRadps(800));
  const BatteryPoint b = pt.Battery(0.5, 1.0);
  const StepOutcome idle = pt.Evaluate(d, g, b, 0.0, true);
  ASSERT_TRUE(idle.feasible());
  // The toy map starts at 1000 rpm: idle at 800 rpm reads its clamped lowest row.
  EXPECT_NEAR(idle.mech.fuel_gps, testing::ToyFuelGps(units::RpmToRadps(1000), 0), 1e-12);
  EXPECT_NEAR(idle.engine_loss_w, idle.fuel_power_w, 1e-9);
  EXPECT_NEAR(idle.mech.battery_power_w, 700.0, 1e-9);
  EXPECT_NEAR(Imbalance(idle), 0.0, 1e-6);
  EXPECT_TRUE(pt.Evaluate(d, g, b, 20.0, true).violations & kViolationMotorTorque);
  EXPECT_EQ(pt.Evaluate(d, g, b, 0.0, false).mech.fuel_gps, 0.0);
}

TEST(PowertrainStep, FlagsEngineTorqueOutsideZeroToWot) {
  const Powertrain pt = Toy();
  const StepDemand d = pt.Demand(10.0, 14.0, 1.0);  // T_out ≈ 463 N·m
  const GearPoint g = pt.AtGear(d, 2);
  const BatteryPoint b = pt.Battery(0.5, 1.0);
  EXPECT_TRUE(pt.Mechanical(d, g, -100.0, true).violations & kViolationEngineTorque);  // T_E > 150
  EXPECT_TRUE(pt.Mechanical(d, g, 200.0, true).feasible() == (d.output_torque_nm - 400 >= 0));
  const StepDemand light = pt.Demand(10.0, 10.0, 1.0);
  EXPECT_TRUE(pt.Mechanical(light, pt.AtGear(light, 2), 150.0, true).violations & kViolationEngineTorque);  // T_E < 0
  // Engine off: the motor must meet the demand exactly.
  EXPECT_TRUE(pt.Mechanical(light, g, 1.0, false).violations & kViolationDemand);
  EXPECT_TRUE(pt.EngineOff(light, b).feasible());
}

TEST(PowertrainStep, BatteryWindowCombinesCurrentLimitsAndTheSocWindow) {
  const Powertrain pt = Toy();
  const BatteryPoint mid = pt.Battery(0.5, 1.0);
  EXPECT_DOUBLE_EQ(mid.max_current_a, 300.0);
  EXPECT_DOUBLE_EQ(mid.min_current_a, -200.0);
  EXPECT_NEAR(mid.max_power_w, (350 - 300 * 0.1) * 300, 1e-9);
  EXPECT_NEAR(mid.min_power_w, (350 + 200 * 0.1) * -200, 1e-9);
  // 10 A·s of room above soc_min: at most 10 A over one second.
  const BatteryPoint low = pt.Battery(0.2 + 10.0 / (40 * 3600), 1.0);
  EXPECT_NEAR(low.max_current_a, 10.0, 1e-6);
  const StepDemand d = pt.Demand(10.0, 12.0, 1.0);
  const StepOutcome o = pt.Evaluate(d, pt.AtGear(d, 2), low, 100.0, true);
  EXPECT_FALSE(Powertrain::BatteryPowerFeasible(low, o.mech.battery_power_w));
  EXPECT_TRUE(o.violations & kViolationSoc);
}

// The floor forbids the motor to discharge, never the accessories, engine-only driving,
// charging or regeneration; at soc_max charging beyond the accessories stops.
TEST(PowertrainStep, SocFloorForbidsMotorDischargeButNeverTheAccessoriesOrCharging) {
  VehicleSpec spec = testing::ToyVehicleSpec();
  spec.aux_power_w = 700;
  const Powertrain pt = Toy(spec);
  const double aux_a = 2.0 * 700 / (350 + std::sqrt(350.0 * 350 - 4 * 0.1 * 700));
  const StepDemand stand = pt.Demand(0.0, 0.0, 1.0);
  const StepDemand cruise = pt.Demand(10.0, 10.0, 1.0);
  const StepDemand brake = pt.Demand(10.0, 8.0, 1.0);
  for (const double soc : {0.2, 0.2 - 1e-5, 0.15}) {
    const BatteryPoint b = pt.Battery(soc, 1.0);
    EXPECT_NEAR(b.accessory_current_a, aux_a, 1e-12);
    EXPECT_NEAR(b.max_current_a, aux_a, 1e-12) << soc;
    // Standing with the accessories on: feasible, and the SOC dips below the floor.
    const StepOutcome idle = pt.Evaluate(stand, pt.AtGear(stand, 1), b, 0.0, false);
    EXPECT_TRUE(idle.feasible()) << soc << " " << idle.violations;
    EXPECT_LT(idle.soc_end, soc);
    // Engine-only driving and charging while driving: feasible.
    const GearPoint g = pt.AtGear(cruise, 2);
    EXPECT_TRUE(pt.Evaluate(cruise, g, b, 0.0, true).feasible()) << soc;
    const StepOutcome charge = pt.Evaluate(cruise, g, b, -50.0, true);
    EXPECT_TRUE(charge.feasible()) << soc;
    EXPECT_GT(charge.soc_end, soc);
    EXPECT_TRUE(Powertrain::BatteryPowerFeasible(b, charge.mech.battery_power_w));
    // Regeneration: feasible.
    EXPECT_TRUE(pt.Complete(brake, pt.AtGear(brake, 2), b, pt.EngineOff(brake, b)).feasible()) << soc;
    // Motor discharge: not.
    const StepOutcome assist = pt.Evaluate(cruise, g, b, 2.0, true);  // T_E 3.25 N·m, 1.3 kW
    EXPECT_TRUE(assist.violations & kViolationSoc) << soc;
    EXPECT_FALSE(Powertrain::BatteryPowerFeasible(b, assist.mech.battery_power_w));
    EXPECT_FALSE(pt.EngineOff(cruise, b).feasible() && Powertrain::BatteryPowerFeasible(b, pt.EngineOff(cruise, b).battery_power_w));
  }
  // Just above the floor the motor may discharge down to it.
  const BatteryPoint above = pt.Battery(0.2 + 50.0 / (40 * 3600), 1.0);
  EXPECT_NEAR(above.max_current_a, 50.0, 1e-6);
  // At soc_max: no charging beyond what the accessories draw; the motor may generate that.
  const BatteryPoint full = pt.Battery(0.8, 1.0);
  EXPECT_DOUBLE_EQ(full.min_current_a, 0.0);
  const GearPoint g = pt.AtGear(cruise, 2);
  const double p_aux_only = pt.Mechanical(cruise, g, 0.0, true).battery_power_w;
  EXPECT_NEAR(p_aux_only, 700.0, 1e-9);
  EXPECT_TRUE(pt.Evaluate(cruise, g, full, -1.0, true).feasible());
  EXPECT_TRUE(pt.Evaluate(cruise, g, full, -50.0, true).violations & kViolationSoc);
  const double regen = pt.RegenTorque(brake, full);
  EXPECT_LT(regen, 0.0);
  EXPECT_NEAR(pt.Mechanical(brake, pt.AtGear(brake, 2), regen, false).battery_power_w, 0.0, 1e-3);
}

TEST(PowertrainStep, BelowMinRpmOutsideTractionAnUpperGearIdlesTheEngineDecoupled) {
  const Powertrain pt = Toy();
  // 2nd reaches 1000 rpm at 3.927 m/s: braking from 3 to 2 m/s in 2nd.
  const StepDemand brake = pt.Demand(3.0, 2.0, 1.0);
  const GearPoint g = pt.AtGear(brake, 2);
  EXPECT_TRUE(g.engine_speed_valid);
  EXPECT_DOUBLE_EQ(g.engine_speed_radps, units::RpmToRadps(800));
  const StepOutcome o = pt.Evaluate(brake, g, pt.Battery(0.5, 1.0), 0.0, true);
  EXPECT_TRUE(o.feasible());
  EXPECT_NEAR(o.mech.fuel_gps, testing::ToyFuelGps(units::RpmToRadps(1000), 0), 1e-12);  // clamped lowest row
  EXPECT_NEAR(Imbalance(o), 0.0, 1e-6);
  // In traction the same gear cannot run the engine.
  const StepDemand pull = pt.Demand(2.0, 3.0, 1.0);
  EXPECT_FALSE(pt.AtGear(pull, 2).engine_speed_valid);
}

TEST(PowertrainStep, MaxOutputIsWotPlusTheBatteryLimitedMotor) {
  const Powertrain pt = Toy();
  const StepDemand d = pt.Demand(10.0, 20.0, 1.0);
  const GearPoint g = pt.AtGear(d, 2);
  const Powertrain::MaxDelivery m = pt.MaxOutput(d, g, pt.Battery(0.5, 1.0));
  EXPECT_TRUE(m.engine_on);
  EXPECT_DOUBLE_EQ(m.motor_torque_nm, 200.0);
  EXPECT_NEAR(m.output_torque_nm, 150 * 2 + 200 * 2, 1e-9);
  EXPECT_EQ(ClassifyMode(d, pt.Mechanical(d, g, 200.0, true)), StepMode::kAssist);
}

}  // namespace
}  // namespace hevcal
