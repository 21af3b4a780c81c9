// The adaptive ECMS (core/adaptive_ecms.h) and its place in the torque split on the toy
// vehicle: the equivalence-factor law (PI, cubic term, clamps, anti-windup), the kinetic
// energy reference, the on/off rule with its thresholds and dwell times, and that with no
// adaptation it decides exactly as ECMS at the target.
#include "core/adaptive_ecms.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/torque_split.h"
#include "tests/testing/toy_vehicle.h"

namespace hevcal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Powertrain ToyPowertrain() {
  auto v = Vehicle::Create(testing::ToyVehicleSpec());
  return std::move(Powertrain::Create(std::move(v).value())).value();
}

TorqueSplit Split(const AdaptiveEcmsParams& a, double soc_target = 0.5,
                  double min_engine_state_s = TorqueSplitParams{}.min_engine_state_s) {
  TorqueSplitParams p;
  p.strategy = a;
  p.soc_target = soc_target;
  p.min_engine_state_s = min_engine_state_s;
  auto s = TorqueSplit::Create(ToyPowertrain(), p);
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  return std::move(s).value();
}

TEST(AdaptiveEcms, EquivalenceFactorIsPiPlusCubicAroundS0) {
  AdaptiveEcmsParams p;
  p.equivalence_factor = 3.0;
  p.kp_per_pct = 0.5;
  p.k3_per_pct3 = 0.01;
  p.ki_per_pct_s = 0.001;
  EquivalenceState st;
  st.soc_error_integral_pct_s = 200.0;
  // 2 % below the reference: 3 + 0.5·2 + 0.01·8 + 0.001·200.
  EXPECT_NEAR(EquivalenceFactor(p, st, 0.33, 0.35), 3.0 + 1.0 + 0.08 + 0.2, 1e-12);
  // Above it the factor falls: battery energy is cheap.
  EXPECT_NEAR(EquivalenceFactor(p, st, 0.37, 0.35), 3.0 - 1.0 - 0.08 + 0.2, 1e-12);
  // Clamped to [s_min, s_max].
  EXPECT_DOUBLE_EQ(EquivalenceFactor(p, st, 0.05, 0.35), p.s_max);
  EXPECT_DOUBLE_EQ(EquivalenceFactor(p, st, 0.95, 0.35), p.s_min);
}

TEST(AdaptiveEcms, IntegralWindsOnlyNearTheReferenceAndWhileTheClampAllows) {
  AdaptiveEcmsParams p;
  p.equivalence_factor = 3.0;
  p.kp_per_pct = 0.0;
  p.ki_per_pct_s = 0.01;
  p.s_max = 4.0;
  p.integral_band_pct = 10.0;
  EquivalenceState st;
  AdvanceEquivalence(p, 0.34, 0.35, 10.0, &st);  // 1 % below for 10 s
  EXPECT_NEAR(st.soc_error_integral_pct_s, 10.0, 1e-12);
  // Far below for long: the integral stops where K_i·E reaches s_max − s0 = 1.
  for (int i = 0; i < 1000; ++i) AdvanceEquivalence(p, 0.30, 0.35, 1.0, &st);
  EXPECT_NEAR(st.soc_error_integral_pct_s, 100.0, 1e-9);
  EXPECT_DOUBLE_EQ(EquivalenceFactor(p, st, 0.30, 0.35), 4.0);
  // Back above the reference it unwinds at once (no stored excess to burn first).
  AdvanceEquivalence(p, 0.36, 0.35, 1.0, &st);
  EXPECT_NEAR(st.soc_error_integral_pct_s, 99.0, 1e-9);
  // Outside the integral band nothing accumulates.
  p.integral_band_pct = 1.0;
  EquivalenceState band;
  AdvanceEquivalence(p, 0.33, 0.35, 10.0, &band);  // 2 % below
  EXPECT_EQ(band.soc_error_integral_pct_s, 0.0);
  AdvanceEquivalence(p, 0.345, 0.35, 10.0, &band);  // 0.5 % below
  EXPECT_NEAR(band.soc_error_integral_pct_s, 5.0, 1e-9);
  // Without K_i nothing accumulates.
  EquivalenceState none;
  p.ki_per_pct_s = 0.0;
  AdvanceEquivalence(p, 0.30, 0.35, 100.0, &none);
  EXPECT_EQ(none.soc_error_integral_pct_s, 0.0);
}

TEST(AdaptiveEcms, ReferenceMakesRoomForTheKineticEnergy) {
  AdaptiveEcmsParams p;
  p.kinetic_energy_share = 0.5;
  // ½·2000 kg·(27.78 m/s)² = 771.6 kJ; half of it into a 40 Ah · 350 V pack: 1.53 % SOC.
  const double v = 100.0 / 3.6;
  const double expected = 0.5 * 0.5 * 2000.0 * v * v / (40.0 * 3600.0 * 350.0);
  EXPECT_NEAR(SocReference(p, 0.35, v, 2000.0, 40.0 * 3600.0, 350.0), 0.35 - expected, 1e-12);
  EXPECT_DOUBLE_EQ(SocReference(p, 0.35, 0.0, 2000.0, 40.0 * 3600.0, 350.0), 0.35);
}

TEST(AdaptiveEcms, EngineStateChangesOnlyWhenItSavesMoreThanTheThreshold) {
  AdaptiveEcmsParams p;
  p.start_threshold_gps = 0.1;
  p.stop_threshold_gps = 0.05;
  // Off: starts only when on is cheaper by more than 0.1 g/s.
  EXPECT_FALSE(ChooseEngineOn(p, false, 1.95, 2.0));
  EXPECT_TRUE(ChooseEngineOn(p, false, 1.85, 2.0));
  // On: stops only when off is cheaper by more than 0.05 g/s.
  EXPECT_TRUE(ChooseEngineOn(p, true, 2.0, 1.97));
  EXPECT_FALSE(ChooseEngineOn(p, true, 2.0, 1.9));
  // The only feasible state wins whatever the thresholds.
  EXPECT_TRUE(ChooseEngineOn(p, false, 5.0, kInf));
  EXPECT_FALSE(ChooseEngineOn(p, true, kInf, 5.0));
}

// The flat-bottomed feedback: K_o acts only on the error beyond ±b, with its sign.
TEST(AdaptiveEcms, TheOutsideGainActsOnlyBeyondTheBand) {
  AdaptiveEcmsParams p{.equivalence_factor = 3.0, .kp_per_pct = 1.0, .kp_outside_band_per_pct = 2.0,
                       .feedback_band_pct = 0.5, .k3_per_pct3 = 0.0, .ki_per_pct_s = 0.0};
  const EquivalenceState st;
  // 0.3 % below the reference, inside the band: K_p alone.
  EXPECT_NEAR(EquivalenceFactor(p, st, 0.347, 0.35), 3.0 + 0.3, 1e-9);
  // 2 % below: K_p on all of it, K_o on the 1.5 % beyond the band.
  EXPECT_NEAR(EquivalenceFactor(p, st, 0.33, 0.35), 3.0 + 2.0 + 2.0 * 1.5, 1e-9);
  // 1 % above: falling by K_p on 1 % and K_o on 0.5 %.
  EXPECT_NEAR(EquivalenceFactor(p, st, 0.36, 0.35), 3.0 - 1.0 - 2.0 * 0.5, 1e-9);
  // No band: K_o adds to K_p everywhere.
  p.feedback_band_pct = 0.0;
  EXPECT_NEAR(EquivalenceFactor(p, st, 0.349, 0.35), 3.0 + 3.0 * 0.1, 1e-9);
  p = {};
  p.kp_outside_band_per_pct = -1.0;
  EXPECT_EQ(ValidateAdaptiveEcmsParams(p).Pointer(), "/adaptive_ecms/kp_outside_band_per_pct");
  p = {};
  p.feedback_band_pct = -0.1;
  EXPECT_EQ(ValidateAdaptiveEcmsParams(p).Pointer(), "/adaptive_ecms/feedback_band_pct");
}

TEST(AdaptiveEcms, RejectsBadParametersWithTheirJsonNames) {
  AdaptiveEcmsParams p;
  p.s_min = 5.0;
  p.s_max = 4.0;
  EXPECT_EQ(ValidateAdaptiveEcmsParams(p).Pointer(), "/adaptive_ecms/s_max");
  p = {};
  p.equivalence_factor = 20.0;
  EXPECT_EQ(ValidateAdaptiveEcmsParams(p).Pointer(), "/adaptive_ecms/equivalence_factor");
  p = {};
  p.kinetic_energy_share = 1.5;
  EXPECT_EQ(ValidateAdaptiveEcmsParams(p).Pointer(), "/adaptive_ecms/kinetic_energy_share");
  p = {};
  p.shift_gate_margin_gps = -0.01;
  EXPECT_EQ(ValidateAdaptiveEcmsParams(p).Pointer(), "/adaptive_ecms/shift_gate_margin_gps");
  p.shift_gate_margin_gps = 0.0;
  EXPECT_TRUE(ValidateAdaptiveEcmsParams(p).ok());
  p = {};
  p.min_engine_on_s = -1.0;
  EXPECT_EQ(ValidateAdaptiveEcmsParams(p).Pointer(), "/adaptive_ecms/min_engine_on_s");
  TorqueSplitParams ts;
  ts.strategy = p;
  EXPECT_FALSE(TorqueSplit::Create(ToyPowertrain(), ts).ok());
}

// With no adaptation, no thresholds and the same dwell, the adaptive ECMS at the target is
// ECMS with p(SOC) = 1: the same candidate every time.
TEST(AdaptiveEcms, WithoutAdaptationDecidesAsEcmsAtTheTarget) {
  AdaptiveEcmsParams a;
  a.equivalence_factor = 2.5;
  a.kp_per_pct = 0.0;
  a.ki_per_pct_s = 0.0;
  a.start_threshold_gps = 0.0;
  a.stop_threshold_gps = 0.0;
  a.min_engine_on_s = 0.0;
  a.kinetic_energy_share = 0.0;
  const TorqueSplit adaptive = Split(a);
  TorqueSplitParams ep;
  ep.strategy = EcmsParams{2.5, 0.3, 0.7, 3};
  ep.soc_target = 0.5;
  const TorqueSplit ecms = std::move(TorqueSplit::Create(ToyPowertrain(), ep)).value();
  const Powertrain& pt = adaptive.powertrain();
  const BatteryPoint b = pt.Battery(0.5, 1.0);
  int compared = 0;
  for (double v0 : {3.0, 8.0, 15.0, 25.0}) {
    for (double dv : {-1.5, 0.0, 0.5, 1.5, 3.0}) {
      const StepDemand d = pt.Demand(v0, v0 + dv, 1.0);
      const GearPoint g = pt.AtGear(d, 2);
      const SplitDecision x = adaptive.Decide(d, g, b, ControllerState{});
      const SplitDecision y = ecms.Decide(d, g, b, ControllerState{});
      ASSERT_EQ(x.found, y.found);
      if (!x.found) continue;
      EXPECT_EQ(x.mech.engine_on, y.mech.engine_on) << v0 << " " << dv;
      EXPECT_DOUBLE_EQ(x.mech.motor_torque_nm, y.mech.motor_torque_nm) << v0 << " " << dv;
      EXPECT_NEAR(x.cost, y.cost, 1e-12);
      ++compared;
    }
  }
  EXPECT_GT(compared, 15);
}

TEST(AdaptiveEcms, BelowTheReferenceTheEngineChargesMore) {
  AdaptiveEcmsParams a;
  a.kinetic_energy_share = 0.0;
  const TorqueSplit split = Split(a);
  const Powertrain& pt = split.powertrain();
  const StepDemand d = pt.Demand(10.0, 10.5, 1.0);
  const GearPoint g = pt.AtGear(d, 2);
  ControllerState on;
  on.engine_on = true;
  const SplitDecision low = split.Decide(d, g, pt.Battery(0.45, 1.0), on);
  const SplitDecision high = split.Decide(d, g, pt.Battery(0.55, 1.0), on);
  ASSERT_TRUE(low.found && high.found);
  EXPECT_TRUE(low.mech.engine_on);
  EXPECT_LT(low.mech.battery_power_w, 0.0);  // charging
  EXPECT_LT(low.mech.battery_power_w, high.mech.battery_power_w);
  EXPECT_GT(split.EquivalenceFactorAt(d, on, 0.45), split.EquivalenceFactorAt(d, on, 0.55));
}

// The shift gate holds a shift when the decision in the new gear, priced at s0 (not at
// s(t)), is not cheaper by the margin; never without a margin or for another strategy.
TEST(AdaptiveEcms, TheShiftGateHoldsAShiftThatBuysLessThanTheMarginAtS0) {
  AdaptiveEcmsParams a;
  a.kp_per_pct = 3.0;  // s(t) far from s0 below the target
  a.kinetic_energy_share = 0.0;
  const TorqueSplit ungated = Split(a);
  a.shift_gate_margin_gps = 0.02;
  const TorqueSplit gated = Split(a);
  const Powertrain& pt = gated.powertrain();
  const double lhv = pt.vehicle().engine().lhv_j_per_g();
  int held = 0;
  int taken = 0;
  for (double soc : {0.45, 0.5, 0.55}) {
    const BatteryPoint b = pt.Battery(soc, 1.0);
    for (double v0 : {6.0, 10.0, 16.0}) {
      for (double dv : {0.2, 0.8, 1.6}) {
        const StepDemand d = pt.Demand(v0, v0 + dv, 1.0);
        for (int from = 1; from <= 3; ++from) {
          const int to = from + 1;
          const GearPoint gf = pt.AtGear(d, from);
          const GearPoint gt = pt.AtGear(d, to);
          ControllerState on;
          on.engine_on = true;
          auto price = [&](const GearPoint& g) {
            const SplitDecision x = gated.Decide(d, g, b, on);
            if (!x.found) return kInf;
            const double i = Powertrain::CurrentForPower(b, x.mech.battery_power_w);
            return x.mech.fuel_gps + a.equivalence_factor / lhv * b.ocv_v * i;
          };
          const double keep = price(gf);
          const bool expected = std::isfinite(keep) && keep <= price(gt) + 0.02;
          SplitDecision kept;
          EXPECT_EQ(gated.HoldsShift(d, gf, gt, b, on, &kept), expected) << soc << " " << v0 << " " << dv << " " << from;
          // The decision handed back is Decide's in the gear the step runs in.
          const SplitDecision direct = gated.Decide(d, expected ? gf : gt, b, on);
          EXPECT_EQ(kept.found, direct.found);
          EXPECT_EQ(kept.mech.motor_torque_nm, direct.mech.motor_torque_nm);
          EXPECT_EQ(kept.mech.engine_on, direct.mech.engine_on);
          EXPECT_FALSE(ungated.HoldsShift(d, gf, gt, b, on));
          (expected ? held : taken)++;
        }
      }
    }
  }
  EXPECT_GT(held, 0);
  EXPECT_GT(taken, 0);
  TorqueSplitParams ep;
  ep.strategy = EcmsParams{};
  const TorqueSplit ecms = std::move(TorqueSplit::Create(ToyPowertrain(), ep)).value();
  const StepDemand d = pt.Demand(10.0, 10.5, 1.0);
  EXPECT_FALSE(ecms.HoldsShift(d, pt.AtGear(d, 2), pt.AtGear(d, 3), pt.Battery(0.5, 1.0), ControllerState{}));
}

TEST(AdaptiveEcms, EngineRunsAtLeastMinOnTimeAfterAStart) {
  AdaptiveEcmsParams a;
  a.min_engine_on_s = 5.0;
  a.equivalence_factor = 0.0;  // battery free: off is always cheaper while the motor can drive
  a.kp_per_pct = 0.0;
  a.ki_per_pct_s = 0.0;
  const TorqueSplit split = Split(a, 0.5, 2.0);
  const Powertrain& pt = split.powertrain();
  const StepDemand d = pt.Demand(10.0, 10.5, 1.0);
  const GearPoint g = pt.AtGear(d, 2);
  const BatteryPoint b = pt.Battery(0.5, 1.0);
  ControllerState st;
  st.engine_on = true;
  st.engine_state_time_s = 4.0;  // past min_engine_state_s, not past min_engine_on_s
  EXPECT_TRUE(split.Decide(d, g, b, st).mech.engine_on);
  st.engine_state_time_s = 5.0;
  EXPECT_FALSE(split.Decide(d, g, b, st).mech.engine_on);
  // Commit advances the integral with the step's start SOC and its reference.
  AdaptiveEcmsParams ai = a;
  ai.ki_per_pct_s = 0.001;
  ai.kinetic_energy_share = 0.0;
  ai.integral_band_pct = 5.0;
  const TorqueSplit integrating = Split(ai);
  StepOutcome o;
  o.soc_start = 0.48;
  ControllerState s2;
  integrating.Commit(d, o, &s2);
  EXPECT_NEAR(s2.equivalence.soc_error_integral_pct_s, 2.0, 1e-9);  // 2 % · 1 s
}

TEST(AdaptiveEcms, EngineStaysOffForMinOffTimeAfterAStopAndNotForTheSplitsDwell) {
  AdaptiveEcmsParams a;
  a.equivalence_factor = 10.0;  // battery dear: on (charging) is cheaper than motor-only
  a.kp_per_pct = 0.0;
  a.ki_per_pct_s = 0.0;
  a.min_engine_off_s = 2.0;
  const TorqueSplit split = Split(a, 0.5, 5.0);  // min_engine_state_s: not the off-dwell any more
  const Powertrain& pt = split.powertrain();
  const StepDemand d = pt.Demand(10.0, 10.5, 1.0);
  const GearPoint g = pt.AtGear(d, 2);
  const BatteryPoint b = pt.Battery(0.5, 1.0);
  ControllerState st;
  st.engine_on = false;
  EXPECT_TRUE(split.Decide(d, g, b, st).mech.engine_on);  // no dwell: it starts
  st.engine_state_time_s = 1.5;
  EXPECT_FALSE(split.Decide(d, g, b, st).mech.engine_on);
  st.engine_state_time_s = 2.0;  // past min_engine_off_s, not past min_engine_state_s
  EXPECT_TRUE(split.Decide(d, g, b, st).mech.engine_on);
  AdaptiveEcmsParams bad = a;
  bad.min_engine_off_s = -1.0;
  EXPECT_EQ(ValidateAdaptiveEcmsParams(bad).Pointer(), "/adaptive_ecms/min_engine_off_s");
}

}  // namespace
}  // namespace hevcal
