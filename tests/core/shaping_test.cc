// Driveability shaping of generated schedules (core/schedule_generator.h): the properties
// on synthetic vehicles with 4 to 10 gears and other batteries (tests/testing/
// synthetic_vehicles.h), the raw Eq 12 schedule kept beside the shaped one, the target
// layer of the 3-D schedule equal to the 2-D schedule, and CheckShapedSchedule naming what
// fails.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/schedule_generator.h"
#include "core/shift_schedule.h"
#include "core/units.h"
#include "tests/testing/synthetic_vehicles.h"

namespace hevcal {
namespace {

using testing::SyntheticVariant;

class ShapingOnSyntheticVehicles : public ::testing::TestWithParam<SyntheticVariant> {};

TEST_P(ShapingOnSyntheticVehicles, GeneratedSchedulesHaveEveryShapingProperty) {
  const Vehicle v = testing::SyntheticVariantVehicle(GetParam());
  const GenerationParams params;
  for (const bool layered : {false, true}) {
    auto s = GenerateSchedule(v, params, layered);
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    EXPECT_TRUE(ValidateShiftSchedule(*s).ok());
    const Status shaped = CheckShapedSchedule(*s, v, params.shaping);
    EXPECT_TRUE(shaped.ok()) << GetParam().Name() << (layered ? " 3-D: " : " 2-D: ") << shaped.ToString();
    ASSERT_TRUE(s->raw.has_value());
    // Every gear is scheduled somewhere (shaping removes islands, not gears).
    for (size_t l = 0; l < s->soc.size(); ++l) {
      for (int k = 1; k < v.gear_count(); ++k) {
        EXPECT_FALSE(std::isnan(s->upshift_mps[l][static_cast<size_t>(k - 1)][0]))
            << GetParam().Name() << " layer " << l << ": pair " << k << " never upshifts at APP 0";
      }
    }
  }
}

TEST_P(ShapingOnSyntheticVehicles, TargetLayerEqualsTheTwoDimensionalScheduleBitForBit) {
  const Vehicle v = testing::SyntheticVariantVehicle(GetParam());
  auto flat = GenerateSchedule(v, GenerationParams{});
  auto layered = GenerateSchedule(v, GenerationParams{}, true);
  ASSERT_TRUE(flat.ok() && layered.ok());
  const size_t target = 3;  // 30, 32, 34, 35, ...
  ASSERT_EQ(layered->soc[target], GenerationParams{}.soc_target);
  EXPECT_EQ(layered->gear_map[target], flat->gear_map[0]);
  EXPECT_EQ(layered->raw->gear_map[target], flat->raw->gear_map[0]);
  auto same = [](const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
    for (size_t k = 0; k < a.size(); ++k) {
      for (size_t j = 0; j < a[k].size(); ++j) {
        if (!((std::isnan(a[k][j]) && std::isnan(b[k][j])) || a[k][j] == b[k][j])) return false;
      }
    }
    return a.size() == b.size();
  };
  EXPECT_TRUE(same(layered->upshift_mps[target], flat->upshift_mps[0]));
  EXPECT_TRUE(same(layered->downshift_mps[target], flat->downshift_mps[0]));
}

INSTANTIATE_TEST_SUITE_P(
    Variants, ShapingOnSyntheticVehicles,
    ::testing::ValuesIn(testing::FourToTenGearVariants()),
    [](const ::testing::TestParamInfo<SyntheticVariant>& info) { return testing::VariantTestName(info.param, info.index); });

TEST(Shaping, DisabledGivesTheUnshapedScheduleAndKeepsItAsRaw) {
  const Vehicle v = testing::SyntheticDemo();
  GenerationParams off;
  off.shaping.enabled = false;
  auto unshaped = GenerateSchedule(v, off);
  auto shaped = GenerateSchedule(v, GenerationParams{});
  ASSERT_TRUE(unshaped.ok() && shaped.ok());
  // The raw lines of a shaped schedule are the lines the unshaped generation produces.
  EXPECT_EQ(shaped->raw->gear_map, unshaped->raw->gear_map);
  for (size_t k = 0; k < unshaped->upshift_mps[0].size(); ++k) {
    for (size_t j = 0; j < unshaped->app.size(); ++j) {
      const double a = shaped->raw->upshift_mps[0][k][j];
      const double b = unshaped->upshift_mps[0][k][j];
      EXPECT_TRUE((std::isnan(a) && std::isnan(b)) || a == b) << k << " " << j;
    }
  }
  // The raw gear map is the Eq 12 search itself.
  auto search = SearchGearMap(v, off, off.soc_target);
  ASSERT_TRUE(search.ok());
  EXPECT_EQ(unshaped->raw->gear_map[0], *search);
}

// A two-gear schedule on one layer, speeds 0..100 kph in 10 kph steps, APP 0, 50, 100 %.
ShiftSchedule HandSchedule(std::vector<double> up_kph, std::vector<double> dn_kph) {
  ShiftSchedule s;
  s.gears = 2;
  s.app = {0.0, 0.5, 1.0};
  for (int i = 0; i <= 10; ++i) s.speed_mps.push_back(units::KphToMps(10.0 * i));
  s.soc = {0.35};
  s.upshift_mps.assign(1, std::vector<std::vector<double>>(1));
  s.downshift_mps = s.upshift_mps;
  for (double x : up_kph) s.upshift_mps[0][0].push_back(units::KphToMps(x));
  for (double x : dn_kph) s.downshift_mps[0][0].push_back(units::KphToMps(x));
  s.gear_map.assign(1, std::vector<std::vector<int>>(3, std::vector<int>(11, 1)));
  for (size_t j = 0; j < 3; ++j) {
    for (size_t i = 0; i < 11; ++i) s.gear_map[0][j][i] = s.speed_mps[i] >= s.upshift_mps[0][0][j] ? 2 : 1;
  }
  return s;
}

TEST(CheckShapedSchedule, NamesTheFallingLineTheTooSmallGapAndTheIsland) {
  // A 2-speed synthetic vehicle, ratios 2.0 and 1.2: 1st reaches max_rpm at about 162 kph,
  // 2nd min_rpm at about 39 kph.
  VehicleSpec spec = testing::SyntheticVariantSpec(SyntheticVariant{2});
  spec.gear_ratios = {2.0, 1.2};
  const Vehicle v = std::move(Vehicle::Create(spec)).value();
  ASSERT_LT(units::MpsToKph(v.SpeedAtEngineSpeed(v.engine().min_radps(), 2)), 50.0);
  ASSERT_GT(units::MpsToKph(v.SpeedAtEngineSpeed(v.engine().max_radps(), 1)), 100.0);
  ShapingParams p;
  ShiftSchedule ok = HandSchedule({70, 80, 90}, {60, 70, 80});
  EXPECT_TRUE(CheckShapedSchedule(ok, v, p).ok()) << CheckShapedSchedule(ok, v, p).ToString();
  EXPECT_EQ(CheckShapedSchedule(ok, testing::SyntheticDemo(), p).Pointer(), "/gears");  // 8 gears, not 2

  const ShiftSchedule falling = HandSchedule({80, 70, 90}, {70, 60, 80});
  const Status f = CheckShapedSchedule(falling, v, p);
  EXPECT_EQ(f.Pointer(), "/upshift_kph/0/0/1") << f.ToString();
  EXPECT_NE(f.message().find("upshift 1→2 falls from 80 km/h at 0 % APP to 70 km/h at 50 %"), std::string::npos)
      << f.ToString();
  ShapingParams lenient = p;
  lenient.monotone_in_app = false;
  EXPECT_TRUE(CheckShapedSchedule(falling, v, lenient).ok());

  const ShiftSchedule narrow = HandSchedule({70, 80, 90}, {60, 77, 80});
  const Status g = CheckShapedSchedule(narrow, v, p);
  EXPECT_EQ(g.Pointer(), "/downshift_kph/0/0/1") << g.ToString();
  EXPECT_NE(g.message().find("only 3 km/h below"), std::string::npos) << g.ToString();

  ShiftSchedule island = ok;
  island.gear_map[0][1][5] = 2;  // 2nd at 50 kph, 50 % APP: one cell inside 1st
  const Status i = CheckShapedSchedule(island, v, p);
  EXPECT_EQ(i.Pointer(), "/gear_map/0/1/5") << i.ToString();
  EXPECT_NE(i.message().find("island"), std::string::npos) << i.ToString();
  island.gear_map[0][1][5] = 1;
  island.gear_map[0][1][10] = 1;  // 1st at 100 kph inside 2nd: the grid's edge does not shelter it
  EXPECT_EQ(CheckShapedSchedule(island, v, p).Pointer(), "/gear_map/0/1/10");
  ShapingParams keep = p;
  keep.max_island_cells = 0;
  EXPECT_TRUE(CheckShapedSchedule(island, v, keep).ok());
  // Below min_rpm: 2nd at 20 kph.
  ShiftSchedule lugging = ok;
  lugging.gear_map[0][1][2] = 2;
  EXPECT_NE(CheckShapedSchedule(lugging, v, keep).message().find("outside its speed range"), std::string::npos);
}

TEST(Shaping, RejectsBadShapingParamsWithTheirField) {
  const Vehicle v = testing::SyntheticDemo();
  GenerationParams p;
  p.shaping.min_gap_mps = -1;
  EXPECT_EQ(GenerateSchedule(v, p).status().Pointer(), "/shaping/min_gap_kph");
  p = GenerationParams{};
  p.shaping.max_island_cells = -1;
  EXPECT_EQ(GenerateSchedule(v, p).status().Pointer(), "/shaping/max_island_cells");
}

TEST(Shaping, AWiderGapMovesTheDownshiftsNotTheProperties) {
  const Vehicle v = testing::SyntheticDemo();
  GenerationParams wide;
  wide.shaping.min_gap_mps = units::KphToMps(12.0);
  auto s = GenerateSchedule(v, wide, true);
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(CheckShapedSchedule(*s, v, wide.shaping).ok()) << CheckShapedSchedule(*s, v, wide.shaping).ToString();
  // The default's 5 kph schedule does not meet a 12 kph gap.
  auto d = GenerateSchedule(v, GenerationParams{}, true);
  EXPECT_FALSE(CheckShapedSchedule(*d, v, wide.shaping).ok());
}

}  // namespace
}  // namespace hevcal
