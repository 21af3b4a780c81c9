// The online torque split on the toy vehicle: the offline loss tables, the sign of the
// charge-sustaining term (MODEL.md §4: it must sustain charge), the engine dwell, the
// candidate set, and ECMS's penalty direction.
#include "core/torque_split.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "tests/testing/toy_vehicle.h"

namespace hevcal {
namespace {

Powertrain ToyPowertrain() {
  auto v = Vehicle::Create(testing::ToyVehicleSpec());
  return std::move(Powertrain::Create(std::move(v).value())).value();
}

TorqueSplit Split(TorqueSplitParams p = {}) {
  auto s = TorqueSplit::Create(ToyPowertrain(), p);
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  return std::move(s).value();
}

// Only the CS term counts.
TorqueSplitParams CsOnly() {
  TorqueSplitParams p;
  CostFunctionParams cf;
  cf.w1_ev_loss = 0;
  cf.w2_ic_loss = 0;
  cf.w4_transient = 0;
  cf.w3_charge_sustaining = 1;
  p.strategy = cf;
  p.soc_target = 0.5;
  return p;
}

TEST(LossTables, AreNormalizedWithTheBestEnginePointAtZero) {
  const Powertrain pt = ToyPowertrain();
  auto t = LossTables::Create(pt.vehicle());
  ASSERT_TRUE(t.ok());
  const EngineModel& e = pt.vehicle().engine();
  EXPECT_NEAR(t->pl_ic().Eval(e.best_efficiency_speed_radps(), e.best_efficiency_torque_nm()), 0.0, 1e-12);
  EXPECT_NEAR(t->pl_ic_engine_off(), e.best_efficiency_power_loss_w() / t->pl_ic_max_w(), 1e-12);
  double ic_max = 0, ev_max = 0;
  for (int i = 0; i < t->pl_ic().x().size(); ++i) {
    for (int j = 0; j < t->pl_ic().y().size(); ++j) ic_max = std::max(ic_max, t->pl_ic().At(i, j));
  }
  for (int i = 0; i < t->pl_ev().x().size(); ++i) {
    for (int j = 0; j < t->pl_ev().y().size(); ++j) ev_max = std::max(ev_max, t->pl_ev().At(i, j));
  }
  EXPECT_DOUBLE_EQ(ic_max, 1.0);
  EXPECT_DOUBLE_EQ(ev_max, 1.0);
  // Eq 4 by hand at 5000 rpm, +300 N·m (η 0.9, OCV 350 V, R 0.1 Ω).
  const double w = 5000 * M_PI / 30, p = 300 * w / 0.9;
  const double i = 2 * p / (350 + std::sqrt(350 * 350 - 4 * 0.1 * p));
  const double loss = std::abs(i * (350 - 0.1 * i) - 300 * w) + i * i * 0.1;
  EXPECT_NEAR(t->pl_ev().Eval(w, 300) * t->pl_ev_max_w(), loss, 1e-6);
}

// The paper prints ((SOC − SOC_target)·K_norm)^K_exp; hevcal uses (SOC_target − SOC) so that
// charging is cheap below the target and discharging cheap above it.
TEST(TorqueSplit, ChargeSustainingTermMakesChargingCheapBelowTargetAndDischargingAbove) {
  const TorqueSplit split = Split(CsOnly());
  const Powertrain& pt = split.powertrain();
  const StepDemand d = pt.Demand(10.0, 11.0, 1.0);
  const GearPoint g = pt.AtGear(d, 2);
  const ControllerState state;
  const MechanicalPoint charge = pt.Mechanical(d, g, -50.0, true);
  const MechanicalPoint discharge = pt.Mechanical(d, g, 50.0, true);
  ASSERT_TRUE(charge.feasible() && discharge.feasible());
  const BatteryPoint below = pt.Battery(0.45, 1.0);
  const BatteryPoint above = pt.Battery(0.55, 1.0);
  const BatteryPoint at = pt.Battery(0.5, 1.0);
  EXPECT_LT(split.Cost(d, g, below, state, charge), split.Cost(d, g, below, state, discharge));
  EXPECT_GT(split.Cost(d, g, above, state, charge), split.Cost(d, g, above, state, discharge));
  EXPECT_DOUBLE_EQ(split.Cost(d, g, at, state, charge), split.Cost(d, g, at, state, discharge));
  // Eq 8 by hand: ((0.5 − 0.45)·20)^3 · (−50/200).
  EXPECT_NEAR(split.Cost(d, g, below, state, charge), std::pow(0.05 * 20, 3) * (-50.0 / 200.0), 1e-12);
  // And the decision follows: the most negative feasible candidate below, the most
  // positive above.
  const SplitDecision low = split.Decide(d, g, below, state);
  const SplitDecision high = split.Decide(d, g, above, state);
  ASSERT_TRUE(low.found && high.found);
  EXPECT_LT(low.mech.motor_torque_nm, -50.0);  // as far as the engine's WOT allows
  EXPECT_LT(low.mech.battery_power_w, 0.0);
  EXPECT_GT(high.mech.motor_torque_nm, 50.0);
  EXPECT_GT(high.mech.battery_power_w, 0.0);
}

TEST(TorqueSplit, RejectsAnEvenExponentAndOtherBadParameters) {
  TorqueSplitParams p;
  std::get<CostFunctionParams>(p.strategy).cs_k_exp = 2;
  EXPECT_EQ(ValidateTorqueSplitParams(p).Pointer(), "/cost_function/cs_k_exp");
  p = {};
  p.motor_torque_candidates = 1;
  EXPECT_EQ(ValidateTorqueSplitParams(p).Pointer(), "/motor_torque_candidates");
  p = {};
  p.motor_torque_refinements = -1;
  EXPECT_EQ(ValidateTorqueSplitParams(p).Pointer(), "/motor_torque_refinements");
  p.motor_torque_refinements = 21;
  EXPECT_EQ(ValidateTorqueSplitParams(p).Pointer(), "/motor_torque_refinements");
  p = {};
  p.strategy = EcmsParams{3.0, 0.4, 0.3, 3};
  EXPECT_EQ(ValidateTorqueSplitParams(p).Pointer(), "/ecms/soc_max_pct");
  EXPECT_FALSE(TorqueSplit::Create(ToyPowertrain(), p).ok());
}

TEST(TorqueSplit, EngineKeepsItsStateForTheDwellUnlessItMustStart) {
  TorqueSplitParams p;
  std::get<CostFunctionParams>(p.strategy).engine_off_cost = -100;  // off is far cheaper
  const TorqueSplit split = Split(p);
  const Powertrain& pt = split.powertrain();
  const StepDemand d = pt.Demand(10.0, 10.5, 1.0);
  const GearPoint g = pt.AtGear(d, 2);
  const BatteryPoint b = pt.Battery(0.5, 1.0);
  ControllerState state;
  state.engine_on = true;
  state.engine_state_time_s = 1.0;
  EXPECT_TRUE(split.Decide(d, g, b, state).mech.engine_on);
  state.engine_state_time_s = 3.0;
  EXPECT_FALSE(split.Decide(d, g, b, state).mech.engine_on);
  // Off and locked, but the motor alone cannot deliver: the engine starts anyway.
  const StepDemand hard = pt.Demand(10.0, 14.0, 1.0);
  ControllerState off;
  off.engine_on = false;
  off.engine_state_time_s = 1.0;
  const SplitDecision dec = split.Decide(hard, pt.AtGear(hard, 2), b, off);
  ASSERT_TRUE(dec.found);
  EXPECT_TRUE(dec.mech.engine_on);
  // Commit restarts the clock on a change and remembers the engine torque.
  StepOutcome outcome;
  outcome.mech = dec.mech;
  split.Commit(hard, outcome, &off);
  EXPECT_TRUE(off.engine_on);
  EXPECT_DOUBLE_EQ(off.engine_state_time_s, 1.0);
  EXPECT_DOUBLE_EQ(off.previous_engine_torque_nm, dec.mech.engine_torque_nm);
}

// motor_torque_refinements: k halvings around the grid's best engine-on candidate find the
// cheapest motor torque of a grid 2^k times finer (to within that grid's cost), never a
// dearer one than the coarse grid's; k = 0 is the evenly spaced set alone.
TEST(TorqueSplit, RefinementsPlaceTheEngineOnPointWithinTheCoarseGridsCell) {
  for (const StrategyParams& strategy : {StrategyParams{EcmsParams{}}, StrategyParams{CostFunctionParams{}}}) {
    TorqueSplitParams p;
    p.strategy = strategy;
    p.motor_torque_candidates = 11;
    const TorqueSplit coarse = Split(p);
    p.motor_torque_refinements = 6;
    const TorqueSplit refined = Split(p);
    const Powertrain& pt = coarse.powertrain();
    ControllerState on;  // just started, so held on by the dwell: only engine-on candidates
    on.engine_on = true;
    on.engine_state_time_s = 1.0;
    int better = 0;
    for (const double v1 : {10.5, 11.0, 12.0}) {
      for (const double soc : {0.45, 0.5, 0.55}) {
        const StepDemand d = pt.Demand(10.0, v1, 1.0);
        const GearPoint g = pt.AtGear(d, 2);
        const BatteryPoint b = pt.Battery(soc, 1.0);
        const SplitDecision c = coarse.Decide(d, g, b, on);
        const SplitDecision r = refined.Decide(d, g, b, on);
        ASSERT_TRUE(c.found && r.found);
        ASSERT_TRUE(r.mech.engine_on);
        EXPECT_LE(r.cost, c.cost);
        // The same cost on a grid 2^6 times finer than the coarse one, by brute force.
        const int fine_n = (11 - 1) * 64 + 1;
        double fine_best = std::numeric_limits<double>::infinity();
        for (int i = 0; i < fine_n; ++i) {
          const MechanicalPoint m = pt.Mechanical(d, g, Powertrain::CandidateTorque(d, i, fine_n), true);
          if (!m.feasible() || !Powertrain::BatteryPowerFeasible(b, m.battery_power_w)) continue;
          fine_best = std::min(fine_best, refined.Cost(d, g, b, on, m));
        }
        const MechanicalPoint zero = pt.Mechanical(d, g, 0.0, true);
        if (zero.feasible()) fine_best = std::min(fine_best, refined.Cost(d, g, b, on, zero));
        EXPECT_NEAR(r.cost, fine_best, 1e-3 * std::max(1.0, std::abs(fine_best)))
            << StrategyName(strategy) << " v1 " << v1 << " soc " << soc;
        if (r.cost < c.cost - 1e-9) ++better;
      }
    }
    EXPECT_GT(better, 0) << StrategyName(strategy) << ": the refinement never found a cheaper point";
  }
}

TEST(TorqueSplit, BrakingRegeneratesWhateverTheStrategy) {
  for (const StrategyParams& s : {StrategyParams{CostFunctionParams{}}, StrategyParams{EcmsParams{}}}) {
    TorqueSplitParams p;
    p.strategy = s;
    const TorqueSplit split = Split(p);
    const Powertrain& pt = split.powertrain();
    const StepDemand d = pt.Demand(10.0, 8.0, 1.0);
    const BatteryPoint b = pt.Battery(0.5, 1.0);
    const SplitDecision dec = split.Decide(d, pt.AtGear(d, 2), b, ControllerState{});
    ASSERT_TRUE(dec.found);
    EXPECT_NEAR(dec.mech.motor_torque_nm, pt.RegenTorque(d, b), 1e-12);
  }
}

TEST(TorqueSplit, EcmsPenaltyMakesBatteryEnergyDearBelowTarget) {
  TorqueSplitParams p;
  p.strategy = EcmsParams{};
  std::get<EcmsParams>(p.strategy).equivalence_factor = 3.75;
  p.soc_target = 0.5;
  std::get<EcmsParams>(p.strategy).soc_min = 0.45;
  std::get<EcmsParams>(p.strategy).soc_max = 0.55;
  const TorqueSplit split = Split(p);
  const Powertrain& pt = split.powertrain();
  const StepDemand d = pt.Demand(10.0, 11.0, 1.0);
  const GearPoint g = pt.AtGear(d, 2);
  const MechanicalPoint discharge = pt.Mechanical(d, g, 50.0, true);
  const MechanicalPoint none = pt.Mechanical(d, g, 0.0, true);
  auto premium = [&](double soc) {
    const BatteryPoint b = pt.Battery(soc, 1.0);
    return split.Cost(d, g, b, {}, discharge) - split.Cost(d, g, b, {}, none);
  };
  EXPECT_GT(premium(0.46), premium(0.50));
  EXPECT_LT(premium(0.54), premium(0.50));
  // Eq 1–2 by hand at the target (p = 1): Δ = Δfuel + s/LHV·OCV·ΔI.
  const BatteryPoint b = pt.Battery(0.5, 1.0);
  const double di = Powertrain::CurrentForPower(b, discharge.battery_power_w) - Powertrain::CurrentForPower(b, none.battery_power_w);
  EXPECT_NEAR(premium(0.50), discharge.fuel_gps - none.fuel_gps + 3.75 / 42600.0 * 350.0 * di, 1e-12);
}

}  // namespace
}  // namespace hevcal
