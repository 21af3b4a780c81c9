#include "core/driveability.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hevcal {
namespace {

TEST(Driveability, CountsHuntingStintsAndShortEngineOnEvents) {
  // 1 Hz samples. Gears: 1 until t=2, 2 from the step starting at 2 (sample 3), back to 1 at
  // 4 (A→B→A within 2 s: hunting), 2 at 9, 3 at 15 (an 0 = no gear sample between).
  const std::vector<double> t{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19};
  const std::vector<int> gear{1, 1, 1, 2, 2, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 0, 3, 3, 3, 3};
  // Engine: on 3..5 (2 s, short), on 10..19 (still running at the end).
  const std::vector<uint8_t> on{0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1};
  const DriveabilityMetrics m = ComputeDriveability(t, gear, on, 2000.0);
  EXPECT_EQ(m.shift_events, 4);   // 1→2 @2, 2→1 @4, 1→2 @9, 2→3 @15
  EXPECT_EQ(m.shifts, 4);
  EXPECT_EQ(m.hunting_events, 1);
  EXPECT_DOUBLE_EQ(m.min_time_in_gear_s, 2.0);     // stints 2, 5, 6
  EXPECT_DOUBLE_EQ(m.median_time_in_gear_s, 5.0);
  EXPECT_EQ(m.engine_starts, 2);
  EXPECT_DOUBLE_EQ(m.engine_starts_per_km, 1.0);
  EXPECT_EQ(m.short_engine_on_events, 1);
}

TEST(Driveability, TwoGearJumpCountsTwoShiftsAndOneEvent) {
  const DriveabilityMetrics m =
      ComputeDriveability(std::vector<double>{0, 1, 2}, std::vector<int>{5, 3, 3}, std::vector<uint8_t>{1, 1, 1}, 0);
  EXPECT_EQ(m.shifts, 2);
  EXPECT_EQ(m.shift_events, 1);
  EXPECT_TRUE(std::isnan(m.min_time_in_gear_s));  // fewer than two shifts
  EXPECT_EQ(m.engine_starts, 0);                  // on from the start
  EXPECT_EQ(m.engine_starts_per_km, 0.0);
}

TEST(Driveability, ReversalOutsideTheWindowIsNoHunting) {
  DriveabilityParams p;
  p.hunting_window_s = 3.0;
  const DriveabilityMetrics m = ComputeDriveability(std::vector<double>{0, 1, 2, 3, 4, 5, 6},
                                                    std::vector<int>{2, 3, 3, 3, 3, 2, 2},
                                                    std::vector<uint8_t>(7, 1), 1000, p);
  EXPECT_EQ(m.hunting_events, 0);  // 2→3 at 0, 3→2 at 4
  EXPECT_DOUBLE_EQ(m.min_time_in_gear_s, 4.0);
}

}  // namespace
}  // namespace hevcal
