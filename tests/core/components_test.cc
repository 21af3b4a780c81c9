#include <cmath>

#include <gtest/gtest.h>

#include "core/battery.h"
#include "core/engine.h"
#include "core/motor.h"
#include "core/synthetic_maps.h"
#include "core/units.h"
#include "core/vehicle.h"
#include "tests/testing/toy_vehicle.h"

namespace hevcal {
namespace {

using testing::ToyBatterySpec;
using testing::ToyEngineSpec;
using testing::ToyMotorSpec;
using testing::ToyVehicleSpec;

TEST(EngineModel, FuelEfficiencyAndLossFollowTheMap) {
  auto e = EngineModel::Create(ToyEngineSpec());
  ASSERT_TRUE(e.ok()) << e.status().ToString();
  const double w = units::RpmToRadps(2500);
  const double fuel = testing::ToyFuelGps(w, 75);
  EXPECT_NEAR(e->FuelRate(w, 75), fuel, 1e-12);
  EXPECT_NEAR(e->Efficiency(w, 75), 75 * w / (fuel * 42600), 1e-12);
  EXPECT_NEAR(e->PowerLoss(w, 75), fuel * 42600 - 75 * w, 1e-9);
  EXPECT_EQ(e->Efficiency(w, 0), 0.0);
  EXPECT_DOUBLE_EQ(e->MaxTorque(w), 150);
}

TEST(EngineModel, PowerLossMaxAndBestPointAreOverPointsInsideWot) {
  auto e = EngineModel::Create(ToyEngineSpec());
  ASSERT_TRUE(e.ok());
  // Loss = 2000 + 20ω + 1.5·T·ω and η = Tω / (2000 + 20ω + 2.5Tω) both grow with ω and T,
  // so inside WOT (T ≤ 150; the 200 N·m column is never visited) both peak at
  // (6000 rpm, 150 N·m).
  const double w = units::RpmToRadps(6000);
  EXPECT_NEAR(e->max_power_loss_w(), 2000 + 20 * w + 1.5 * 150 * w, 1e-6);
  EXPECT_DOUBLE_EQ(e->best_efficiency_torque_nm(), 150.0);
  EXPECT_DOUBLE_EQ(e->best_efficiency_speed_radps(), w);
  EXPECT_NEAR(e->best_efficiency_power_loss_w(), 2000 + 20 * w + 1.5 * 150 * w, 1e-6);
  EXPECT_NEAR(e->best_efficiency(), e->Efficiency(e->best_efficiency_speed_radps(), e->best_efficiency_torque_nm()),
              1e-12);
}

TEST(EngineModel, AcceptsAnEfficiencyMapInsteadOfFuel) {
  EngineSpec s = ToyEngineSpec();
  s.efficiency.assign(s.fuel_gps.size(), std::vector<double>(s.torque_nm.size(), 0.3));
  s.fuel_gps.clear();
  auto e = EngineModel::Create(s);
  ASSERT_TRUE(e.ok()) << e.status().ToString();
  const double w = units::RpmToRadps(3000);
  EXPECT_NEAR(e->FuelRate(w, 100), 100 * w / (0.3 * 42600), 1e-9);
}

TEST(EngineModel, RejectsBadInputWithFieldNames) {
  EngineSpec s = ToyEngineSpec();
  s.fuel_gps[3][2] = std::nan("");
  EXPECT_EQ(EngineModel::Create(s).status().message(), "/fuel_gps/3/2: not finite");
  s = ToyEngineSpec();
  s.speed_radps[4] = s.speed_radps[3];
  EXPECT_EQ(EngineModel::Create(s).status().message(), "/speed_rpm: breakpoints must strictly increase at index 4");
  s = ToyEngineSpec();
  s.max_radps = s.min_radps;
  EXPECT_EQ(EngineModel::Create(s).status().message(), "/max_rpm: must be > min_rpm");
  s = ToyEngineSpec();
  s.max_torque_nm.pop_back();
  EXPECT_EQ(EngineModel::Create(s).status().message(), "/max_torque_nm: has 5 values, /speed_rpm has 6 breakpoints");
}

TEST(MotorModel, ElectricalPowerDividesWhenMotoringAndMultipliesWhenGenerating) {
  auto m = MotorModel::Create(ToyMotorSpec());
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  const double w = 300;
  EXPECT_NEAR(m->ElectricalPower(w, 100), 100 * w / 0.9, 1e-9);
  EXPECT_NEAR(m->ElectricalPower(w, -100), -100 * w * 0.9, 1e-9);
  EXPECT_NEAR(m->TorqueForElectricalPower(w, -27000), -27000 / (w * 0.9), 1e-6);
  EXPECT_DOUBLE_EQ(m->TorqueForElectricalPower(w, 1e9), 200);  // clamped to the limit
  EXPECT_DOUBLE_EQ(m->TorqueForElectricalPower(0, 1000), 0);
  EXPECT_DOUBLE_EQ(m->MaxTorque(m->max_radps() + 1), 0);
}

// TorqueForElectricalPower steers its bisection by an estimate of the root and evaluates
// only near it; the result must be the plain bisection's bit for bit (the simulator's
// kickdown reach and every golden table depend on it), on a real-shaped map.
TEST(MotorModel, TorqueForElectricalPowerIsThePlainBisectionBitForBit) {
  auto spec = SyntheticMotor(SyntheticMotorParams{});
  ASSERT_TRUE(spec.ok()) << spec.status().ToString();
  auto m = MotorModel::Create(*spec);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  auto plain = [&](double w, double p_w) {
    double lo = m->MinTorque(w);
    double hi = m->MaxTorque(w);
    if (p_w <= m->ElectricalPower(w, lo)) return lo;
    if (p_w >= m->ElectricalPower(w, hi)) return hi;
    for (int i = 0; i < 60 && hi - lo > 1e-9; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (m->ElectricalPower(w, mid) < p_w) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return 0.5 * (lo + hi);
  };
  int inside = 0;
  for (double w = 10; w < m->max_radps(); w += 37.3) {
    const double p_min = m->ElectricalPower(w, m->MinTorque(w));
    const double p_max = m->ElectricalPower(w, m->MaxTorque(w));
    for (int k = -2; k <= 42; ++k) {
      const double p_w = p_min + (p_max - p_min) * k / 40.0 + 0.37 * k;
      const double t = m->TorqueForElectricalPower(w, p_w);
      ASSERT_EQ(t, plain(w, p_w)) << "w " << w << " p " << p_w;
      if (t > m->MinTorque(w) && t < m->MaxTorque(w)) ++inside;
    }
  }
  EXPECT_GT(inside, 500);
}

TEST(MotorModel, RejectsEfficiencyOutsideZeroOne) {
  MotorSpec s = ToyMotorSpec();
  s.efficiency[1][2] = 1.05;
  EXPECT_EQ(MotorModel::Create(s).status().message(), "/efficiency/1/2: 1.05 is outside (0, 1]");
}

TEST(BatteryModel, CurrentSolvesTheEquivalentCircuit) {
  auto b = BatteryModel::Create(ToyBatterySpec());
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  // P = V·I = (OCV − I·R)·I  →  for P = 35 kW, I = (350 − sqrt(350² − 4·0.1·35000)) / 0.2.
  const double i = (350 - std::sqrt(350.0 * 350 - 4 * 0.1 * 35000)) / 0.2;
  ASSERT_TRUE(b->CurrentForPower(35000, 0.5).has_value());
  EXPECT_NEAR(*b->CurrentForPower(35000, 0.5), i, 1e-9);
  EXPECT_NEAR(b->TerminalVoltage(0.5, i) * i, 35000, 1e-6);
  EXPECT_LT(*b->CurrentForPower(-20000, 0.5), 0);
  // Beyond OCV²/(4R) = 306 kW the power is not available.
  EXPECT_FALSE(b->CurrentForPower(400000, 0.5).has_value());
  // 40 A for 36 s from a 40 Ah pack is 1 % SOC.
  EXPECT_NEAR(b->SocAfter(0.5, 40, 36), 0.49, 1e-12);
}

TEST(BatteryModel, RejectsAnInvertedSocWindow) {
  BatterySpec s = ToyBatterySpec();
  s.soc_min = 0.9;
  EXPECT_EQ(BatteryModel::Create(s).status().message(), "/soc_max_pct: must be > soc_min_pct");
}

TEST(BatteryModel, CheckInWindowAcceptsTheEdgesAndNamesTheWindow) {
  BatterySpec s = ToyBatterySpec();
  s.soc_min = 0.2;
  s.soc_max = 0.8;
  auto b = BatteryModel::Create(s);
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_TRUE(b->CheckInWindow(0.2, "/x").ok());
  EXPECT_TRUE(b->CheckInWindow(0.8, "/x").ok());
  const Status low = b->CheckInWindow(0.05, "/initial_soc_pct");
  EXPECT_EQ(low.Pointer(), "/initial_soc_pct");
  EXPECT_EQ(low.message(), "/initial_soc_pct: must lie within the battery's window 20..80 %");
  EXPECT_FALSE(b->CheckInWindow(0.8000001, "/x").ok());
}

TEST(FormatNumber, SixSignificantDigitsWithoutTrailingZeros) {
  EXPECT_EQ(FormatNumber(20.0), "20");
  EXPECT_EQ(FormatNumber(0.35 * 100), "35");  // 35.00000000000001
  EXPECT_EQ(FormatNumber(35.17), "35.17");
  EXPECT_EQ(FormatNumber(-3.125), "-3.125");
  EXPECT_EQ(FormatNumber(1234567.0), "1.23457e+06");
  EXPECT_EQ(FormatNumber(1e-7), "1e-07");
}

TEST(Vehicle, KinematicsAndRoadLoad) {
  auto v = Vehicle::Create(ToyVehicleSpec());
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  EXPECT_DOUBLE_EQ(v->WheelSpeed(15), 50);
  EXPECT_DOUBLE_EQ(v->EngineSpeed(15, 1), 50 * 4 * 4);
  EXPECT_DOUBLE_EQ(v->MotorSpeed(15), 50 * 4 * 2);
  EXPECT_DOUBLE_EQ(v->RoadLoadForce(10), 100 + 0.4 * 100);
  EXPECT_DOUBLE_EQ(v->RoadLoadForce(0), 0);
  EXPECT_DOUBLE_EQ(v->TractiveForce(10, 1), 140 + 1500);
}

TEST(Vehicle, DefaultsRotatingMassToThreePercent) {
  VehicleSpec s = ToyVehicleSpec();
  s.rotating_mass_kg.reset();
  auto v = Vehicle::Create(s);
  ASSERT_TRUE(v.ok());
  EXPECT_DOUBLE_EQ(v->rotating_mass_kg(), 45);
}

TEST(Vehicle, TorqueReferralAppliesEfficiencyInTheDirectionOfPowerFlow) {
  VehicleSpec s = ToyVehicleSpec();
  s.gear_efficiency = {0.9, 0.95};
  s.final_drive_efficiency = 0.8;
  s.motor_ratio_efficiency = 0.5;
  auto v = Vehicle::Create(s);
  ASSERT_TRUE(v.ok());
  EXPECT_DOUBLE_EQ(v->EngineToOutput(100, 1), 100 * 4 * 0.9);
  EXPECT_DOUBLE_EQ(v->MotorToOutput(100), 100 * 2 * 0.5);
  EXPECT_DOUBLE_EQ(v->MotorToOutput(-100), -100 * 2 / 0.5);
  EXPECT_DOUBLE_EQ(v->OutputToWheel(100), 100 * 4 * 0.8);
  EXPECT_DOUBLE_EQ(v->OutputToWheel(-100), -100 * 4 / 0.8);
  for (double t : {-300.0, -1.0, 0.0, 2.0, 400.0}) {
    EXPECT_NEAR(v->WheelToOutput(v->OutputToWheel(t)), t, 1e-12);
    EXPECT_NEAR(v->OutputToMotor(v->MotorToOutput(t)), t, 1e-12);
    EXPECT_NEAR(v->OutputToEngine(v->EngineToOutput(t, 2), 2), t, 1e-12);
  }
  // Charging while driving (net traction) is MODEL.md §1's T_m·k_m·FD·η_FD/η_km.
  const double out = v->EngineToOutput(100, 1) + v->MotorToOutput(-50);
  ASSERT_GT(out, 0);
  EXPECT_NEAR(v->OutputToWheel(out), v->OutputToWheel(v->EngineToOutput(100, 1)) + (-50 * 2 * 4 * 0.8 / 0.5), 1e-9);
}

TEST(Vehicle, SpeedValidityAndLaunch) {
  auto v = Vehicle::Create(ToyVehicleSpec());
  ASSERT_TRUE(v.ok());
  // Gear 2 (ratio 2, FD 4, r 0.3): 1000 rpm at v = 104.72·0.3/8 = 3.93 m/s.
  const double v_min2 = units::RpmToRadps(1000) * 0.3 / 8;
  EXPECT_FALSE(v->EngineSpeedValid(v_min2 * 0.99, 2));
  EXPECT_TRUE(v->EngineSpeedValid(v_min2 * 1.01, 2));
  EXPECT_TRUE(v->EngineSpeedValid(0, 1));  // launch
  EXPECT_DOUBLE_EQ(v->EngineEvalSpeed(0, 1), units::RpmToRadps(1000));
  const double v_max1 = units::RpmToRadps(6000) * 0.3 / 16;
  EXPECT_FALSE(v->EngineSpeedValid(v_max1 * 1.01, 1));
}

TEST(Vehicle, PedalMapIsBestGearWotPlusMotorMax) {
  auto v = Vehicle::Create(ToyVehicleSpec());
  ASSERT_TRUE(v.ok());
  // At 5 m/s: gear 1 engine 1061 rpm (valid), WOT 150·4·4 = 2400 N·m at the wheels;
  // motor 200·2·4 = 1600 N·m.
  EXPECT_DOUBLE_EQ(v->MaxWheelTorque(5), 2400 + 1600);
  EXPECT_DOUBLE_EQ(v->DemandTorque(0.5, 5), 2000);
  EXPECT_DOUBLE_EQ(v->AppForTorque(2000, 5), 0.5);
  EXPECT_DOUBLE_EQ(v->AppForTorque(-10, 5), 0.0);
  EXPECT_DOUBLE_EQ(v->AppForTorque(1e6, 5), 1.0);
}

TEST(Vehicle, RejectsBadParametersWithFieldNames) {
  VehicleSpec s = ToyVehicleSpec();
  s.mass_kg = -1;
  EXPECT_EQ(Vehicle::Create(s).status().message(), "/mass_kg: must be > 0");
  s = ToyVehicleSpec({4.0, 0.0});
  EXPECT_EQ(Vehicle::Create(s).status().message(), "/gear_ratios/1: 0 is outside (0, 1000]");
  s = ToyVehicleSpec();
  s.engine.fuel_gps[1][1] = -1;
  EXPECT_EQ(Vehicle::Create(s).status().message(), "/engine/fuel_gps/1/1: -1 is outside [0, 1000000000]");
  s = ToyVehicleSpec();
  s.f2_n_per_mps2.reset();
  EXPECT_EQ(Vehicle::Create(s).status().Pointer(), "/f2_n_per_mps2");
}

}  // namespace
}  // namespace hevcal
