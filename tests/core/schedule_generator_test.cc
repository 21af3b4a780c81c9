#include "core/schedule_generator.h"

#include <atomic>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/units.h"
#include "core/vehicle.h"
#include "tests/testing/toy_vehicle.h"

namespace hevcal {
namespace {

using units::KphToMps;
using units::MpsToKph;

// The two-gear toy of tests/testing/toy_vehicle.h: gears {4, 2}, FD 4, r 0.3 m, motor
// ratio 2, ideal driveline. Engine speed ω_e = v/0.3·4·G = 53.33·v (1st), 26.67·v (2nd);
// engine 1000..6000 rpm (104.72..628.32 rad/s):
//   1st reaches 6000 rpm at v = 628.32·0.3/16 = 11.781 m/s = 42.41 kph;
//   2nd reaches 1000 rpm at v = 104.72·0.3/8 = 3.927 m/s = 14.14 kph and 6000 rpm at 84.82 kph.
// WOT 150 N·m → at the wheels 150·4·4 = 2400 N·m (1st), 150·2·4 = 1200 N·m (2nd); motor
// 200 N·m·2·4 = 1600 N·m. T_W,max = 4000 N·m while 1st is speed-valid, else 2800 N·m.
// Willans engine: fuel·LHV = 2000 + 20ω + 2.5·T·ω W, so PL = 2000 + 20ω + 1.5·T·ω and
// PL_E,Max = 2000 + (20 + 1.5·150)·628.32 = 155 938 W (at 6000 rpm, WOT).
Vehicle Toy() {
  auto v = Vehicle::Create(testing::ToyVehicleSpec());
  EXPECT_TRUE(v.ok()) << v.status().ToString();
  return std::move(v).value();
}

GenerationParams ToyGrid() {
  GenerationParams p;
  p.app = {0.0, 0.5, 0.75, 1.0};
  p.speed_mps.clear();
  for (double kph : {0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 90.0}) p.speed_mps.push_back(KphToMps(kph));
  return p;
}

TEST(ScheduleGenerator, TwoGearToyMatchesTheHandComputedMap) {
  const Vehicle toy = Toy();
  auto s = GenerateSchedule(toy, ToyGrid());
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  // Speeds 0, 10, 20, 30, 40, 50, 90 kph.
  // 0 and 10 kph: 2nd turns the engine at 0 and 74 rad/s < 104.72 → only 1st (launch).
  // APP 0: T_D = 0, T_E = 0 in both gears: η = 0 and PL = 2000 + 20ω, so the gear with the
  //   lower engine speed wins: 2nd from 20 kph on.
  // APP 0.5, 20 kph (5.556 m/s; ω1 = 296.3, ω2 = 148.1 rad/s): T_D = 2000 N·m; 2nd is
  //   torque-valid (1200 + 1600 = 2800 ≥ 2000).
  //   1st: T_E = 2000/16 = 125 N·m, P = 37 037 W, fuel·LHV = 2000 + 5926 + 92 593 = 100 519 W,
  //        η = 0.3685, PL = 63 481 W, F = 0.5·0.3685 + 0.5·(1 − 63 481/155 938) = 0.4807.
  //   2nd: T_E = 2000/8 = 250 → WOT 150 N·m, P = 22 222 W, fuel·LHV = 60 519 W, η = 0.3672,
  //        PL = 38 296 W, F = 0.1836 + 0.5·(1 − 0.2456) = 0.5608 → 2nd.
  //   40 kph (ω1 = 592.6, ω2 = 296.3): 1st F = 0.1861 + 0.5·(1 − 124 963/155 938) = 0.2854,
  //   2nd (WOT) F = 0.1867 + 0.5·(1 − 74 593/155 938) = 0.4475 → 2nd.
  // APP 0.75 and 1 below 42.41 kph: T_D = 3000 / 4000 N·m > 2800 → 2nd not torque-valid → 1st.
  // 50 kph: 1st over-speeds; T_W,max = 2800, 2nd valid at every APP.
  // 90 kph: both over 6000 rpm → no speed-valid gear → the top gear, 2nd.
  const std::vector<std::vector<int>> expected = {
      {1, 1, 2, 2, 2, 2, 2},
      {1, 1, 2, 2, 2, 2, 2},
      {1, 1, 1, 1, 1, 2, 2},
      {1, 1, 1, 1, 1, 2, 2},
  };
  ASSERT_EQ(s->gear_map.size(), 1u);
  EXPECT_EQ(s->gear_map[0], expected);
  // Upshift: APP 0 and 0.5 at the 20 kph grid point; APP 0.75 and 1 at 50 kph, lowered to
  // 42.41 kph where 1st reaches 6000 rpm. Downshift 5 kph below (above 14.14 kph, where 2nd
  // reaches 1000 rpm, so it stays).
  const double v_max_1 = units::RpmToRadps(6000) * 0.3 / 16;
  ASSERT_EQ(s->upshift_mps[0].size(), 1u);
  EXPECT_DOUBLE_EQ(s->upshift_mps[0][0][0], KphToMps(20));
  EXPECT_DOUBLE_EQ(s->upshift_mps[0][0][1], KphToMps(20));
  EXPECT_DOUBLE_EQ(s->upshift_mps[0][0][2], v_max_1);
  EXPECT_DOUBLE_EQ(s->upshift_mps[0][0][3], v_max_1);
  EXPECT_NEAR(MpsToKph(s->downshift_mps[0][0][0]), 15.0, 1e-9);
  EXPECT_NEAR(MpsToKph(s->downshift_mps[0][0][3]), MpsToKph(v_max_1) - 5.0, 1e-9);
  EXPECT_TRUE(ValidateShiftSchedule(*s).ok());
}

TEST(ScheduleGenerator, ChargingLayerOfTheToyDownshiftsWhereTheChargeTorqueDoesNotFit) {
  const Vehicle toy = Toy();
  GenerationParams p = ToyGrid();
  p.soc_layers = {0.30, 0.35};
  auto s = GenerateSchedule(toy, p, /*soc_dependent=*/true);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  // SOC 30 %: d = −5 %, I_min = 45·tanh(−2) = −43.38 A, P_el = −43.38·350 = −15 183 W.
  // The motor generates at η 0.9: T_m = −15 183/(0.9·ω_m), ω_m = 26.67·v.
  // APP 0.5, 20 kph: ω_m = 148.1, T_m = −113.9 N·m, at the wheels −911 N·m; V_T for 2nd:
  //   1200 + 1600 = 2800 < 2000 + 911 → not valid → 1st.
  // 30 kph: ω_m = 222.2, T_m = −75.9 N·m (−607 at the wheels): 2800 ≥ 2607 → both valid;
  //   both engines end at WOT (T_E = 2607/16 = 163 → 150, 2607/8 → 150):
  //   1st P = 66 667 W, PL = 110 889 W, F = 0.5·0.3755 + 0.5·(1 − 0.7111) = 0.3322;
  //   2nd P = 33 333 W, PL = 56 444 W, F = 0.1856 + 0.5·(1 − 0.3620) = 0.5047 → 2nd.
  const std::vector<int> expected_half = {1, 1, 1, 2, 2, 2, 2};
  EXPECT_EQ(s->gear_map[0][1], expected_half);
  EXPECT_DOUBLE_EQ(s->upshift_mps[0][0][1], KphToMps(30));
  // The target layer is the 2-D schedule.
  auto flat = GenerateSchedule(toy, p);
  ASSERT_TRUE(flat.ok());
  EXPECT_EQ(s->gear_map[1], flat->gear_map[0]);
}

TEST(ScheduleGenerator, ExactTiesGoToTheHigherGear) {
  // A flat fuel map: at APP 0 both gears read the same fuel (η = 0, the same PL), an
  // exact tie, which goes to 2nd wherever 2nd is speed-valid.
  VehicleSpec spec = testing::ToyVehicleSpec();
  for (auto& row : spec.engine.fuel_gps) row.assign(row.size(), 10.0);
  auto v = Vehicle::Create(spec);
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  GenerationParams p = ToyGrid();
  p.app = {0.0};
  auto s = GenerateSchedule(*v, p);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->gear_map[0][0], (std::vector<int>{1, 1, 2, 2, 2, 2, 2}));
}

TEST(ScheduleGenerator, SixGearVehicleWorksLikeEight) {
  for (const std::vector<double>& gears :
       {std::vector<double>{4.0, 2.8, 2.0, 1.5, 1.1, 0.85},
        std::vector<double>{4.6, 3.0, 2.1, 1.7, 1.3, 1.0, 0.85, 0.66}}) {
    auto v = Vehicle::Create(testing::ToyVehicleSpec(gears));
    ASSERT_TRUE(v.ok());
    auto s = GenerateSchedule(*v, GenerationParams{}, true);
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    const int k = static_cast<int>(gears.size());
    EXPECT_EQ(s->gears, k);
    EXPECT_TRUE(ValidateShiftSchedule(*s).ok());
    for (const auto& layer : s->upshift_mps) ASSERT_EQ(layer.size(), static_cast<size_t>(k - 1));
    // The top gear is reached at light load, and every gear is used somewhere.
    std::vector<bool> used(static_cast<size_t>(k), false);
    for (const auto& row : s->gear_map[0]) {
      for (int g : row) used[static_cast<size_t>(g - 1)] = true;
    }
    for (int g = 0; g < k; ++g) EXPECT_TRUE(used[static_cast<size_t>(g)]) << "gear " << g + 1 << " of " << k;
    EXPECT_FALSE(std::isnan(s->upshift_mps[0][static_cast<size_t>(k - 2)][0]));
  }
}

TEST(ScheduleGenerator, ReportsProgressAndStopsWhenCancelled) {
  const Vehicle toy = Toy();
  std::vector<double> seen;
  GenerationControl control;
  control.progress = [&](double f) { seen.push_back(f); };
  auto s = GenerateSchedule(toy, GenerationParams{}, true, control);
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(seen.size(), 51u * 7u);
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_GT(seen[i], seen[i - 1]);
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);

  std::atomic<bool> cancel{false};
  control.cancel = &cancel;
  control.progress = [&](double f) {
    if (f > 0.5) cancel.store(true);
  };
  auto stopped = GenerateSchedule(toy, GenerationParams{}, true, control);
  EXPECT_EQ(stopped.status().code(), StatusCode::kCancelled);
}

TEST(ScheduleGenerator, RejectsBadParamsWithFieldNames) {
  const Vehicle toy = Toy();
  GenerationParams p;
  p.app = {0.0, 0.5, 0.4};
  EXPECT_EQ(GenerateSchedule(toy, p).status().message(), "/app_pct: breakpoints must strictly increase at index 2");
  p = GenerationParams{};
  p.app.push_back(1.2);
  EXPECT_EQ(GenerateSchedule(toy, p).status().Pointer(), "/app_pct/51");
  p = GenerationParams{};
  p.soc_sigma = 0;
  EXPECT_EQ(GenerateSchedule(toy, p).status().Pointer(), "/soc_sigma_pct");
  p = GenerationParams{};
  p.hysteresis_mps = std::nan("");
  EXPECT_EQ(GenerateSchedule(toy, p).status().Pointer(), "/hysteresis_kph");
}

TEST(ScheduleGenerator, DefaultGridsArePaperSized) {
  const GenerationParams p;
  ASSERT_EQ(p.app.size(), 51u);
  ASSERT_EQ(p.speed_mps.size(), 43u);
  EXPECT_DOUBLE_EQ(p.app[3], 0.06);
  EXPECT_DOUBLE_EQ(MpsToKph(p.speed_mps.back()), 131.25);
  EXPECT_EQ(p.soc_layers.size(), 7u);
}

TEST(ScheduleGenerator, TheDefaultSocLayersFollowTheTarget) {
  EXPECT_EQ(SocLayersAround(0.35), GenerationParams{}.soc_layers);  // exactly the literals
  const std::vector<double> at55 = SocLayersAround(0.55);
  ASSERT_EQ(at55.size(), 7u);
  EXPECT_DOUBLE_EQ(at55.front(), 0.50);
  EXPECT_DOUBLE_EQ(at55[3], 0.55);
  EXPECT_DOUBLE_EQ(at55.back(), 0.60);
  GenerationParams p;
  MoveSocTarget(&p, 0.55);
  EXPECT_EQ(p.soc_target, 0.55);
  EXPECT_EQ(p.soc_layers, at55);
  MoveSocTarget(&p, 0.50);  // from the defaults around 55 % to those around 50 %
  EXPECT_EQ(p.soc_layers, SocLayersAround(0.50));
  p.soc_layers = {0.45, 0.55};
  MoveSocTarget(&p, 0.35);  // chosen layers stay
  EXPECT_EQ(p.soc_layers, (std::vector<double>{0.45, 0.55}));
  EXPECT_EQ(p.soc_target, 0.35);
}

TEST(LinesFromGearRow, MakesRowsMonotoneAndKeepsBothGearsInsideEngineLimits) {
  const Vehicle toy = Toy();
  std::vector<double> speeds;
  for (double kph : {0.0, 10.0, 20.0, 30.0, 40.0}) speeds.push_back(KphToMps(kph));
  // A row that drops back to 1st at 40 kph: the suffix minimum keeps 1st from 20 kph up.
  RowShiftLines lines = LinesFromGearRow(toy, speeds, {1, 1, 2, 2, 1}, KphToMps(5));
  EXPECT_EQ(lines.gears, (std::vector<int>{1, 1, 1, 1, 1}));
  EXPECT_TRUE(std::isnan(lines.up_mps[0]));
  EXPECT_TRUE(std::isnan(lines.dn_mps[0]));
  // Upshift at 20 kph with a 10 kph hysteresis: 10 kph would put 2nd at 741 rpm, so the
  // downshift is raised to 14.14 kph, where 2nd reaches 1000 rpm.
  lines = LinesFromGearRow(toy, speeds, {1, 1, 2, 2, 2}, KphToMps(10));
  EXPECT_DOUBLE_EQ(lines.up_mps[0], KphToMps(20));
  EXPECT_NEAR(lines.dn_mps[0], units::RpmToRadps(1000) * 0.3 / 8, 1e-12);
}

}  // namespace
}  // namespace hevcal
