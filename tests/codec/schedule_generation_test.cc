// Properties of generated schedules on the demo Camaro (real ADVISOR maps, 8L45 ratios,
// ../shared/data/json/vehicles/p3-camaro-demo.json), read through the vehicle codec.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/schedule_generator.h"
#include "core/units.h"
#include "server/codec/model_json.h"
#include "tests/testing/shared_data.h"

namespace hevcal {
namespace {

class CamaroSchedule : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto v = codec::VehicleModelFromJson(
        codec::Json::parse(testing::ReadShared("data/json/vehicles/p3-camaro-demo.json")));
    ASSERT_TRUE(v.ok()) << v.status().ToString();
    vehicle_ = new Vehicle(std::move(v).value());
    auto flat = GenerateSchedule(*vehicle_, GenerationParams{});
    ASSERT_TRUE(flat.ok()) << flat.status().ToString();
    flat_ = new ShiftSchedule(std::move(flat).value());
    auto layered = GenerateSchedule(*vehicle_, GenerationParams{}, true);
    ASSERT_TRUE(layered.ok()) << layered.status().ToString();
    layered_ = new ShiftSchedule(std::move(layered).value());
  }
  static void TearDownTestSuite() {
    delete vehicle_;
    delete flat_;
    delete layered_;
  }

  static Vehicle* vehicle_;
  static ShiftSchedule* flat_;
  static ShiftSchedule* layered_;
};

Vehicle* CamaroSchedule::vehicle_ = nullptr;
ShiftSchedule* CamaroSchedule::flat_ = nullptr;
ShiftSchedule* CamaroSchedule::layered_ = nullptr;

TEST_F(CamaroSchedule, HasThePaperShapeAndValidates) {
  EXPECT_EQ(flat_->gears, 8);
  EXPECT_EQ(flat_->gear_map[0].size(), 51u);
  EXPECT_EQ(flat_->gear_map[0][0].size(), 43u);
  EXPECT_FALSE(flat_->soc_dependent);
  EXPECT_TRUE(ValidateShiftSchedule(*flat_).ok());
  EXPECT_TRUE(layered_->soc_dependent);
  EXPECT_EQ(layered_->soc.size(), 7u);
  EXPECT_TRUE(ValidateShiftSchedule(*layered_).ok());
}

TEST_F(CamaroSchedule, DownshiftIsBelowUpshiftInEveryRowOfEveryLayer) {
  for (const ShiftSchedule* s : {flat_, layered_}) {
    for (size_t l = 0; l < s->soc.size(); ++l) {
      for (size_t k = 0; k < 7; ++k) {
        for (size_t j = 0; j < s->app.size(); ++j) {
          const double up = s->upshift_mps[l][k][j];
          const double dn = s->downshift_mps[l][k][j];
          ASSERT_EQ(std::isnan(up), std::isnan(dn)) << l << " " << k << " " << j;
          if (!std::isnan(up)) { EXPECT_LT(dn, up) << "layer " << l << " pair " << k + 1 << " app " << j; }
        }
      }
    }
  }
}

TEST_F(CamaroSchedule, UpshiftLinesAreOrdered) {
  for (const ShiftSchedule* s : {flat_, layered_}) {
    for (size_t l = 0; l < s->soc.size(); ++l) {
      for (size_t k = 0; k + 1 < 7; ++k) {
        for (size_t j = 0; j < s->app.size(); ++j) {
          const double a = s->upshift_mps[l][k][j];
          const double b = s->upshift_mps[l][k + 1][j];
          if (std::isnan(a)) {
            EXPECT_TRUE(std::isnan(b)) << "pair " << k + 2 << " shifts where pair " << k + 1 << " never does";
          } else if (!std::isnan(b)) {
            EXPECT_LE(a, b) << "layer " << l << " pair " << k + 1 << " app " << j;
          }
        }
      }
    }
  }
}

// Every gear the schedule can be in keeps the engine within [min_rpm, max_rpm], except
// 1st below min_rpm (launch): the gear-map cells, and both gears of every hysteresis band
// (gear k from its downshift-in speed up to its upshift, at the band's ends).
TEST_F(CamaroSchedule, ScheduledGearsKeepTheEngineWithinItsSpeedRange) {
  const double lo = vehicle_->engine().min_radps() * (1 - 1e-12);
  const double hi = vehicle_->engine().max_radps() * (1 + 1e-12);
  for (const ShiftSchedule* s : {flat_, layered_}) {
    for (size_t l = 0; l < s->soc.size(); ++l) {
      for (size_t j = 0; j < s->app.size(); ++j) {
        for (size_t i = 0; i < s->speed_mps.size(); ++i) {
          const int g = s->gear_map[l][j][i];
          const double w = vehicle_->EngineSpeed(s->speed_mps[i], g);
          EXPECT_LE(w, hi) << l << " " << j << " " << i;
          if (g > 1) { EXPECT_GE(w, lo) << l << " " << j << " " << i; }
        }
        for (int k = 1; k < 8; ++k) {
          const double up = s->upshift_mps[l][static_cast<size_t>(k - 1)][j];
          const double dn = s->downshift_mps[l][static_cast<size_t>(k - 1)][j];
          if (std::isnan(up)) continue;
          EXPECT_LE(vehicle_->EngineSpeed(up, k), hi) << "gear " << k << " at its upshift";
          EXPECT_LE(vehicle_->EngineSpeed(dn, k), hi) << "gear " << k << " after the downshift";
          EXPECT_GE(vehicle_->EngineSpeed(dn, k + 1), lo) << "gear " << k + 1 << " at its downshift";
          EXPECT_GE(vehicle_->EngineSpeed(up, k + 1), lo) << "gear " << k + 1 << " after the upshift";
        }
      }
    }
  }
}

TEST_F(CamaroSchedule, ZeroPedalUpshiftsEarlierThanFullPedal) {
  const size_t full = flat_->app.size() - 1;
  for (size_t k = 0; k < 7; ++k) {
    const double at_zero = flat_->upshift_mps[0][k][0];
    const double at_full = flat_->upshift_mps[0][k][full];
    ASSERT_FALSE(std::isnan(at_zero)) << "pair " << k + 1 << " never upshifts at APP 0";
    // Null at 100 % = never: later than any speed.
    if (!std::isnan(at_full)) { EXPECT_LT(at_zero, at_full) << "pair " << k + 1; }
  }
}

TEST_F(CamaroSchedule, TargetLayerEqualsTheTwoDimensionalScheduleBitForBit) {
  size_t target = layered_->soc.size();
  for (size_t l = 0; l < layered_->soc.size(); ++l) {
    if (layered_->soc[l] == GenerationParams{}.soc_target) target = l;
  }
  ASSERT_EQ(target, 3u);
  EXPECT_EQ(layered_->gear_map[target], flat_->gear_map[0]);
  for (size_t k = 0; k < 7; ++k) {
    for (size_t j = 0; j < flat_->app.size(); ++j) {
      const double a = layered_->upshift_mps[target][k][j];
      const double b = flat_->upshift_mps[0][k][j];
      EXPECT_TRUE((std::isnan(a) && std::isnan(b)) || a == b);
      const double c = layered_->downshift_mps[target][k][j];
      const double d = flat_->downshift_mps[0][k][j];
      EXPECT_TRUE((std::isnan(c) && std::isnan(d)) || c == d);
    }
  }
}

TEST_F(CamaroSchedule, LayersBelowTargetMoveMoreCellsToALowerGearThanToAHigherOne) {
  for (size_t l = 0; l < 3; ++l) {
    int lower = 0;
    int higher = 0;
    for (size_t j = 0; j < layered_->app.size(); ++j) {
      for (size_t i = 0; i < layered_->speed_mps.size(); ++i) {
        const int g = layered_->gear_map[l][j][i];
        const int target = flat_->gear_map[0][j][i];
        lower += g < target;
        higher += g > target;
      }
    }
    EXPECT_GT(lower, higher) << "SOC layer " << layered_->soc[l];
    EXPECT_GT(lower, 100) << "SOC layer " << layered_->soc[l];
  }
}

// Without shaping the stored map is Eq 12 with its rows made monotone (MODEL.md §3).
TEST_F(CamaroSchedule, MonotoneRowsKeepRawRowsThatAreAlreadyMonotone) {
  GenerationParams unshaped_params;
  unshaped_params.shaping.enabled = false;
  auto unshaped = GenerateSchedule(*vehicle_, unshaped_params);
  ASSERT_TRUE(unshaped.ok());
  auto raw = SearchGearMap(*vehicle_, GenerationParams{}, GenerationParams{}.soc_target);
  ASSERT_TRUE(raw.ok());
  EXPECT_EQ(flat_->raw->gear_map[0], *raw);
  int changed = 0;
  for (size_t j = 0; j < flat_->app.size(); ++j) {
    const std::vector<int>& r = (*raw)[j];
    const std::vector<int>& m = unshaped->gear_map[0][j];
    EXPECT_TRUE(std::is_sorted(m.begin(), m.end())) << "row " << j;
    if (std::is_sorted(r.begin(), r.end())) { EXPECT_EQ(r, m) << "row " << j; }
    for (size_t i = 0; i < r.size(); ++i) changed += r[i] != m[i];
  }
  // The raw map is nearly monotone; smoothing touches a few percent of the cells.
  EXPECT_LT(changed, 51 * 43 / 20);
}

TEST_F(CamaroSchedule, FineGridAgreesWithTheDefaultGridAtSharedPoints) {
  GenerationParams fine;
  fine.app = UniformGrid(0.0, 1.0, 0.01);
  fine.shaping.enabled = false;
  GenerationParams coarse;
  coarse.shaping.enabled = false;
  auto s = GenerateSchedule(*vehicle_, fine);
  auto c = GenerateSchedule(*vehicle_, coarse);
  ASSERT_TRUE(s.ok() && c.ok());
  // The APP axis only adds rows; every other row is the default grid's row (same speeds).
  int differ = 0;
  for (size_t j = 0; j < c->app.size(); ++j) {
    differ += s->gear_map[0][2 * j] != c->gear_map[0][j];
  }
  EXPECT_LE(differ, 2);
  // Shaped, the finer grid's lines still lie near the default's (isotonic fits of nearly
  // the same points).
  fine.shaping.enabled = true;
  auto shaped = GenerateSchedule(*vehicle_, fine);
  ASSERT_TRUE(shaped.ok());
  EXPECT_TRUE(CheckShapedSchedule(*shaped, *vehicle_, fine.shaping).ok());
  int far = 0;
  for (size_t k = 0; k < 7; ++k) {
    for (size_t j = 0; j < flat_->app.size(); ++j) {
      const double a = shaped->upshift_mps[0][k][2 * j];
      const double b = flat_->upshift_mps[0][k][j];
      if (std::isnan(a) != std::isnan(b) || (!std::isnan(a) && std::abs(a - b) > units::KphToMps(6.25))) ++far;
    }
  }
  EXPECT_LE(far, 7 * 51 / 10);
}

// Issue 12's finding: on the demo Camaro's 3-D schedule (35 % layer) the 1→2 upshift fell
// from 25 kph at 30 % APP to 15.6 at 50–80 %, and 7→8 from 94 kph at 10 % to 72 at
// 20–50 %. Shaped, every line rises with the pedal, on every layer, and every property of
// the shaping holds (islands, gaps, order, engine speed range).
TEST_F(CamaroSchedule, ShapedLinesRiseWithThePedalAndKeepEveryShapingProperty) {
  for (const ShiftSchedule* s : {flat_, layered_}) {
    const Status shaped = CheckShapedSchedule(*s, *vehicle_, GenerationParams{}.shaping);
    EXPECT_TRUE(shaped.ok()) << shaped.ToString();
    ASSERT_TRUE(s->raw.has_value());
  }
  // The raw lines show the problem the shaping removed.
  const auto& raw_12 = layered_->raw->upshift_mps[3][0];
  EXPECT_GT(raw_12[15], raw_12[25] + units::KphToMps(5));  // 30 % APP above 50 %
  const auto& shaped_12 = layered_->upshift_mps[3][0];
  for (size_t j = 1; j < shaped_12.size(); ++j) {
    if (!std::isnan(shaped_12[j])) { EXPECT_GE(shaped_12[j], shaped_12[j - 1]) << j; }
  }
  GenerationParams off;
  off.shaping.enabled = false;
  auto unshaped = GenerateSchedule(*vehicle_, off, true);
  ASSERT_TRUE(unshaped.ok());
  EXPECT_FALSE(CheckShapedSchedule(*unshaped, *vehicle_, GenerationParams{}.shaping).ok());
}

}  // namespace
}  // namespace hevcal
