// Hand edits of shift schedules (core/schedule_edit.h): each edit kind on generated
// schedules of synthetic vehicles with 4 to 10 gears (tests/testing/synthetic_vehicles.h),
// the gear map and lines kept consistent, and every shaping violation named at the edit's
// field with its line, pair and APP.
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/schedule_edit.h"
#include "core/schedule_generator.h"
#include "core/units.h"
#include "tests/testing/synthetic_vehicles.h"

namespace hevcal {
namespace {

using testing::SyntheticVariant;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// gear(APP_j, v_i) = 1 + #{k : UP_k(APP_j) ≤ v_i} on every cell.
::testing::AssertionResult MapFollowsLines(const ShiftSchedule& s) {
  for (size_t l = 0; l < s.soc.size(); ++l) {
    for (size_t j = 0; j < s.app.size(); ++j) {
      for (size_t i = 0; i < s.speed_mps.size(); ++i) {
        int g = 1;
        for (const auto& line : s.upshift_mps[l]) g += !std::isnan(line[j]) && line[j] <= s.speed_mps[i] ? 1 : 0;
        if (g != s.gear_map[l][j][i]) {
          return ::testing::AssertionFailure() << "layer " << l << " APP " << j << " speed " << i << ": map "
                                               << s.gear_map[l][j][i] << ", lines " << g;
        }
      }
    }
  }
  return ::testing::AssertionSuccess();
}

// The number of values that differ between two schedules (cells and line points).
int Differences(const ShiftSchedule& a, const ShiftSchedule& b) {
  int n = 0;
  for (size_t l = 0; l < a.soc.size(); ++l) {
    for (size_t j = 0; j < a.app.size(); ++j) {
      for (size_t i = 0; i < a.speed_mps.size(); ++i) n += a.gear_map[l][j][i] != b.gear_map[l][j][i];
      for (size_t k = 0; k < a.upshift_mps[l].size(); ++k) {
        for (const bool up : {true, false}) {
          const double x = (up ? a.upshift_mps : a.downshift_mps)[l][k][j];
          const double y = (up ? b.upshift_mps : b.downshift_mps)[l][k][j];
          n += !((std::isnan(x) && std::isnan(y)) || x == y);
        }
      }
    }
  }
  return n;
}

ScheduleEdit Point(size_t layer, int pair, size_t app, double speed_mps, bool upshift = true) {
  ScheduleEdit e;
  e.kind = ScheduleEdit::Kind::kShiftPoint;
  e.layer = layer;
  e.pair = pair;
  e.app = app;
  e.speed_mps = speed_mps;
  e.upshift = upshift;
  return e;
}

ScheduleEdit Cells(size_t layer, size_t app_first, size_t app_last, size_t speed_first, size_t speed_last, int gear) {
  ScheduleEdit e;
  e.kind = ScheduleEdit::Kind::kGearCells;
  e.layer = layer;
  e.app_first = app_first;
  e.app_last = app_last;
  e.speed_first = speed_first;
  e.speed_last = speed_last;
  e.gear = gear;
  return e;
}

// An APP index where pair k's upshift is finite and has room to move up by `room` without
// reaching the next pair's upshift or the APP point above; -1 when none.
int RoomyApp(const ShiftSchedule& s, size_t layer, size_t k, double room) {
  const auto& up = s.upshift_mps[layer];
  for (size_t j = 1; j + 1 < s.app.size(); ++j) {
    const double x = up[k][j];
    if (std::isnan(x)) continue;
    const double next_pair = k + 1 < up.size() ? up[k + 1][j] : INFINITY;
    const double next_app = up[k][j + 1];
    if ((std::isnan(next_pair) || next_pair > x + room) && (std::isnan(next_app) || next_app > x + room)) {
      return static_cast<int>(j);
    }
  }
  return -1;
}

class EditOnSyntheticVehicles : public ::testing::TestWithParam<SyntheticVariant> {};

TEST_P(EditOnSyntheticVehicles, EachEditKindChangesExactlyItsValuesAndKeepsMapAndLinesConsistent) {
  const Vehicle v = testing::SyntheticVariantVehicle(GetParam());
  const GenerationParams params;
  auto generated = GenerateSchedule(v, params, /*soc_dependent=*/true);
  ASSERT_TRUE(generated.ok()) << generated.status().ToString();
  const ShiftSchedule& base = *generated;
  ASSERT_TRUE(MapFollowsLines(base));
  const size_t layer = 2;

  // A downshift point lowered by 1 km/h where that keeps it above the APP point below, the
  // pair below and min_rpm in the higher gear: that one value, the map unchanged.
  const double d = units::KphToMps(1.0);
  size_t k = 0;
  int j = -1;
  for (size_t kk = 0; kk < base.downshift_mps[layer].size() && j < 0; ++kk) {
    const auto& dn = base.downshift_mps[layer];
    for (size_t jj = 1; jj < base.app.size() && j < 0; ++jj) {
      const double x = dn[kk][jj];
      if (std::isnan(x) || !(dn[kk][jj - 1] <= x - d)) continue;
      if (kk > 0 && !(dn[kk - 1][jj] <= x - d)) continue;
      if (v.EngineSpeed(x - d, static_cast<int>(kk) + 2) < v.engine().min_radps()) continue;
      k = kk;
      j = static_cast<int>(jj);
    }
  }
  ASSERT_GE(j, 0) << GetParam().Name();
  const double dn = base.downshift_mps[layer][k][static_cast<size_t>(j)];
  auto lowered = ApplyScheduleEdits(
      base, {Point(layer, static_cast<int>(k) + 1, static_cast<size_t>(j), dn - d, false)}, &v, params.shaping);
  ASSERT_TRUE(lowered.ok()) << GetParam().Name() << ": " << lowered.status().ToString();
  EXPECT_EQ(Differences(base, lowered->schedule), 1);
  EXPECT_EQ(lowered->applied[0].old_speed_mps, dn);
  EXPECT_EQ(lowered->applied[0].cells_changed, 0);

  // An upshift point of the top pair moved up one grid step: the point and the cells it
  // passes, one gear down each, the map still the lines'.
  const size_t top = static_cast<size_t>(v.gear_count() - 2);
  const double step = base.speed_mps[1] - base.speed_mps[0];
  const int jt = RoomyApp(base, layer, top, step);
  if (jt >= 0) {
    const double old_up = base.upshift_mps[layer][top][static_cast<size_t>(jt)];
    auto raised = ApplyScheduleEdits(base, {Point(layer, v.gear_count() - 1, static_cast<size_t>(jt), old_up + step)},
                                     &v, params.shaping);
    if (raised.ok()) {
      EXPECT_TRUE(MapFollowsLines(raised->schedule));
      EXPECT_EQ(Differences(base, raised->schedule), 1 + raised->applied[0].cells_changed);
      EXPECT_GE(raised->applied[0].cells_changed, 1);
    } else {
      // Raising the top upshift may take the lower gear past max_rpm: then that is the reason.
      EXPECT_EQ(raised.status().Pointer(), "/edits/0/speed_kph");
      EXPECT_NE(raised.status().Reason().find("rpm"), std::string::npos) << raised.status().ToString();
    }
  }

  // Cells: the lowest speed cell of 2nd gear in one row set to 1st gear moves the 1→2
  // crossing by one grid step; the upshift follows, the downshift keeps its distance.
  const auto& row = base.gear_map[layer][static_cast<size_t>(j)];
  size_t c = 0;
  while (c < row.size() && row[c] < 2) ++c;
  ASSERT_LT(c, row.size());
  auto cells = ApplyScheduleEdits(base, {Cells(layer, static_cast<size_t>(j), static_cast<size_t>(j), c, c, 1)}, &v,
                                  params.shaping);
  if (cells.ok()) {
    const ShiftSchedule& s = cells->schedule;
    EXPECT_TRUE(MapFollowsLines(s));
    EXPECT_EQ(s.gear_map[layer][static_cast<size_t>(j)][c], 1);
    EXPECT_EQ(cells->applied[0].old_gears, (std::vector<std::vector<int>>{{row[c]}}));
    EXPECT_EQ(cells->applied[0].cells_changed, 1);
    ASSERT_FALSE(cells->applied[0].lines.empty());
    EXPECT_EQ(s.upshift_mps[layer][0][static_cast<size_t>(j)], base.speed_mps[c + 1]);
    const double gap = base.upshift_mps[layer][0][static_cast<size_t>(j)] - base.downshift_mps[layer][0][static_cast<size_t>(j)];
    EXPECT_NEAR(s.upshift_mps[layer][0][static_cast<size_t>(j)] - s.downshift_mps[layer][0][static_cast<size_t>(j)], gap, 1e-12);
    EXPECT_EQ(Differences(base, s), 1 + static_cast<int>(cells->applied[0].lines.size()));
  } else {
    // A one-cell change may leave a neighbouring APP's point above it or an island: then
    // the failure is named at the edit's gear.
    for (const FieldIssue& issue : cells.status().issues()) EXPECT_EQ(issue.pointer, "/edits/0/gear");
  }
  // Other layers never move.
  if (lowered.ok()) {
    for (size_t l = 0; l < base.soc.size(); ++l) {
      if (l == layer) continue;
      EXPECT_EQ(lowered->schedule.gear_map[l], base.gear_map[l]);
    }
  }
}

TEST_P(EditOnSyntheticVehicles, AFallingUpshiftIsNamedWithItsPairAndApp) {
  const Vehicle v = testing::SyntheticVariantVehicle(GetParam());
  const GenerationParams params;
  auto base = GenerateSchedule(v, params);
  ASSERT_TRUE(base.ok());
  // The 2→3 upshift at the top APP pulled down to the 0 % point's speed minus 1 km/h: below
  // the APP point before it.
  const size_t last = base->app.size() - 1;
  const double low = base->upshift_mps[0][1][0] - units::KphToMps(1.0);
  auto r = ApplyScheduleEdits(*base, {Point(0, 2, last, low)}, &v, params.shaping);
  ASSERT_FALSE(r.ok());
  bool named = false;
  for (const FieldIssue& issue : r.status().issues()) {
    EXPECT_EQ(issue.pointer, "/edits/0/speed_kph");
    if (issue.reason.find("upshift 2→3 at 100 % APP would fall below the 98 % APP point") != std::string::npos) named = true;
  }
  EXPECT_TRUE(named) << GetParam().Name() << ": " << r.status().ToString();
}

INSTANTIATE_TEST_SUITE_P(
    Variants, EditOnSyntheticVehicles,
    ::testing::ValuesIn(testing::FourToTenGearVariants()),
    [](const ::testing::TestParamInfo<SyntheticVariant>& info) { return testing::VariantTestName(info.param, info.index); });

// A two-speed vehicle with a hand schedule: speeds 0..100 kph in 10 kph steps, APP 0, 50,
// 100 %, upshift 70/80/90, downshift 60/70/80 kph (the shaping test's).
class HandEditTest : public ::testing::Test {
 protected:
  void SetUp() override {
    VehicleSpec spec = testing::SyntheticVariantSpec(SyntheticVariant{2});
    spec.gear_ratios = {2.0, 1.2};
    vehicle_ = std::make_unique<Vehicle>(std::move(Vehicle::Create(spec)).value());
    s_.gears = 2;
    s_.app = {0.0, 0.5, 1.0};
    for (int i = 0; i <= 10; ++i) s_.speed_mps.push_back(units::KphToMps(10.0 * i));
    s_.soc = {0.35};
    s_.upshift_mps = {{{units::KphToMps(70), units::KphToMps(80), units::KphToMps(90)}}};
    s_.downshift_mps = {{{units::KphToMps(60), units::KphToMps(70), units::KphToMps(80)}}};
    s_.gear_map.assign(1, std::vector<std::vector<int>>(3, std::vector<int>(11, 1)));
    for (size_t j = 0; j < 3; ++j) {
      for (size_t i = 0; i < 11; ++i) s_.gear_map[0][j][i] = s_.speed_mps[i] >= s_.upshift_mps[0][0][j] - 1e-9 ? 2 : 1;
    }
    ASSERT_TRUE(CheckShapedSchedule(s_, *vehicle_, shaping_).ok()) << CheckShapedSchedule(s_, *vehicle_, shaping_).ToString();
  }
  std::unique_ptr<Vehicle> vehicle_;
  ShiftSchedule s_;
  ShapingParams shaping_;
};

TEST_F(HandEditTest, EveryFailingFieldIsNamedAtOnceAndNothingChanges) {
  // Edit 0: the 50 % upshift down to 66 kph: below the 0 % point (70) and below its own
  // downshift (70): a gap failure too.
  // Edit 1: the 100 % downshift to 78 kph, a value edit 2 then moves again (the value is
  // edit 2's, so edit 1 is not blamed).
  // Edit 2: the whole 100 % row to 2nd gear: 2nd below min_rpm at low speed, and the 1→2
  // line of the 100 % row at 0 kph falls below the 50 % point.
  const std::vector<ScheduleEdit> edits = {Point(0, 1, 1, units::KphToMps(66)),
                                           Point(0, 1, 2, units::KphToMps(78), false), Cells(0, 2, 2, 0, 10, 2)};
  auto r = ApplyScheduleEdits(s_, edits, vehicle_.get(), shaping_);
  ASSERT_FALSE(r.ok());
  std::vector<std::string> zero, two;
  for (const FieldIssue& issue : r.status().issues()) {
    EXPECT_NE(issue.pointer, "/edits/1/speed_kph") << issue.reason;
    if (issue.pointer == "/edits/0/speed_kph") zero.push_back(issue.reason);
    if (issue.pointer == "/edits/2/gear") two.push_back(issue.reason);
  }
  auto has = [](const std::vector<std::string>& reasons, const std::string& text) {
    for (const auto& r : reasons) {
      if (r.find(text) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(has(zero, "upshift 1→2 at 50 % APP would fall below the 0 % APP point (70 km/h): 66 km/h"))
      << r.status().ToString();
  EXPECT_TRUE(has(zero, "upshift 1→2 at 50 % APP (66 km/h) would be only -4 km/h above downshift 2→1 (70 km/h)"))
      << r.status().ToString();
  EXPECT_TRUE(has(two, "would turn the engine at")) << r.status().ToString();
  EXPECT_TRUE(has(two, "upshift 1→2 at 100 % APP would fall below the 50 % APP point (66 km/h): 0 km/h"))
      << r.status().ToString();
}

TEST_F(HandEditTest, NonDecreasingRowsOnlyAndFieldErrorsForBadEdits) {
  // 2nd gear at 100 kph of the 0 % row set to 1st: the row would fall from 2 to 1.
  auto falling = ApplyScheduleEdits(s_, {Cells(0, 0, 0, 10, 10, 1)}, vehicle_.get(), shaping_);
  ASSERT_FALSE(falling.ok());
  EXPECT_EQ(falling.status().Pointer(), "/edits/0/gear");
  EXPECT_NE(falling.status().Reason().find("row at 0 % APP would fall from gear 2 at 90 km/h to gear 1 at 100 km/h"),
            std::string::npos)
      << falling.status().ToString();

  ScheduleEdit bad = Point(3, 2, 7, -1);
  auto r = ApplyScheduleEdits(s_, {bad, Cells(0, 2, 1, 0, 20, 3)}, vehicle_.get(), shaping_);
  ASSERT_FALSE(r.ok());
  std::vector<std::string> pointers;
  for (const FieldIssue& issue : r.status().issues()) pointers.push_back(issue.pointer);
  EXPECT_EQ(pointers, (std::vector<std::string>{"/edits/0/soc_pct", "/edits/0/pair", "/edits/0/app_pct",
                                                "/edits/0/speed_kph", "/edits/1/app_pct", "/edits/1/speed_kph",
                                                "/edits/1/gear"}));
  EXPECT_EQ(ApplyScheduleEdits(s_, {}, vehicle_.get(), shaping_).status().Pointer(), "/edits");
}

TEST_F(HandEditTest, NeverFollowsTheDownshiftAndUnshapedValuesElsewhereDoNotRefuse) {
  // The 100 % upshift made never: the downshift follows, the row is all 1st gear.
  auto never = ApplyScheduleEdits(s_, {Point(0, 1, 2, kNaN)}, vehicle_.get(), shaping_);
  ASSERT_TRUE(never.ok()) << never.status().ToString();
  EXPECT_TRUE(std::isnan(never->schedule.downshift_mps[0][0][2]));
  EXPECT_EQ(never->schedule.gear_map[0][2], std::vector<int>(11, 1));
  EXPECT_EQ(never->applied[0].cells_changed, 2);
  ASSERT_EQ(never->applied[0].lines.size(), 1u);
  EXPECT_FALSE(never->applied[0].lines[0].upshift);
  EXPECT_TRUE(MapFollowsLines(never->schedule));
  // And back: the downshift comes back min_gap below it.
  auto back = ApplyScheduleEdits(never->schedule, {Point(0, 1, 2, units::KphToMps(95))}, vehicle_.get(), shaping_);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_NEAR(back->schedule.downshift_mps[0][0][2], units::KphToMps(90), 1e-12);
  EXPECT_EQ(back->schedule.gear_map[0][2][10], 2);

  // A schedule that already breaks a property at 0 % APP (gap 2 kph) still takes an edit
  // at 100 % that keeps its own values right.
  ShiftSchedule loose = s_;
  loose.downshift_mps[0][0][0] = units::KphToMps(68);
  auto elsewhere = ApplyScheduleEdits(loose, {Point(0, 1, 2, units::KphToMps(95))}, vehicle_.get(), shaping_);
  EXPECT_TRUE(elsewhere.ok()) << elsewhere.status().ToString();
  // Without a vehicle the engine speeds are not checked: 2nd gear from 0 kph is accepted
  // as far as they go (the row and lines stay consistent).
  auto low = ApplyScheduleEdits(s_, {Cells(0, 2, 2, 0, 10, 2)}, nullptr, shaping_);
  ASSERT_FALSE(low.ok());  // ... but 0 kph at 100 % falls below the 50 % point (80 kph)
  EXPECT_NE(low.status().Reason().find("would fall below the 50 % APP point (80 km/h): 0 km/h"), std::string::npos)
      << low.status().ToString();
}

TEST(FindShapingViolations, FindsEveryFailureWhereCheckShapedScheduleStopsAtTheFirst) {
  const Vehicle v = testing::SyntheticDemo();
  auto s = GenerateSchedule(v, GenerationParams{});
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(FindShapingViolations(*s, &v, ShapingParams{}).empty());
  ShiftSchedule broken = *s;
  broken.downshift_mps[0][2][10] = broken.upshift_mps[0][2][10];  // no gap
  broken.downshift_mps[0][3][20] = broken.upshift_mps[0][3][20];
  const auto found = FindShapingViolations(broken, &v, ShapingParams{});
  // Each raised downshift has no gap and stands above the next APP's downshift.
  std::vector<std::string> gaps, falls;
  for (const ShapingViolation& f : found) {
    if (f.kind == ShapingViolation::Kind::kGapTooSmall) gaps.push_back(f.pointer);
    if (f.kind == ShapingViolation::Kind::kFallsInApp) falls.push_back(f.pointer);
  }
  EXPECT_EQ(found.size(), 4u);
  EXPECT_EQ(gaps, (std::vector<std::string>{"/downshift_kph/0/2/10", "/downshift_kph/0/3/20"}));
  EXPECT_EQ(falls, (std::vector<std::string>{"/downshift_kph/0/2/11", "/downshift_kph/0/3/21"}));
  EXPECT_EQ(CheckShapedSchedule(broken, v, ShapingParams{}).Pointer(), found[0].pointer);
  EXPECT_EQ(CheckShapedSchedule(broken, v, ShapingParams{}).Reason(), found[0].message);
}

}  // namespace
}  // namespace hevcal
