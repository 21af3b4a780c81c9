// The shift logic of MODEL.md §3 in whole runs on the demo vehicle (issue 12): one gear per
// decision and at least min_time_in_gear_s between shifts in every mode, braking and
// regeneration included, checked from the time series independently of the summary; and
// the tour's eec2 run (3-D schedule from 35 %) with no short stint and at most a tenth of
// the 168 reversals it made before the shift logic and the schedule shaping.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/simulator.h"
#include "tests/sim/sim_fixture.h"

namespace hevcal {
namespace {

struct FromTimeSeries {
  int shifts = 0;
  int jumps = 0;            // more than one gear in one step
  int short_gaps = 0;       // a shift less than min_time after the previous one
  int reversals_3s = 0;     // A→B→A within 3 s
};

FromTimeSeries Count(const std::vector<TimeSeriesRow>& ts, double min_time_s) {
  FromTimeSeries c;
  double last_t = -1e9;
  int last_from = 0, last_to = 0;
  for (size_t i = 1; i < ts.size(); ++i) {
    const int a = ts[i - 1].gear;
    const int b = ts[i].gear;
    if (a == b) continue;
    const double t = ts[i - 1].time_s;  // the shift happens at the step's start
    ++c.shifts;
    c.jumps += std::abs(b - a) > 1;
    c.short_gaps += t - last_t < min_time_s - 1e-9;
    c.reversals_3s += (b == last_from && a == last_to && t - last_t <= 3.0 + 1e-9);
    last_t = t;
    last_from = a;
    last_to = b;
  }
  return c;
}

TEST(Driveability, EveryCycleShiftsOneGearAtATimeAndNeverSoonerThanTheMinimumTime) {
  for (const bool layered : {false, true}) {
    for (const bool ecms : {false, true}) {
      Calibration cal = testing::GeneratedCalibration(layered);
      if (ecms) cal.torque_split.strategy = EcmsParams{};
      const Simulator sim = testing::MakeSimulator(cal);
      for (const char* name : {"udds", "hwfet", "us06", "sc03", "nycc"}) {
        for (const double soc : {0.30, 0.35, 0.40}) {
          SimulationOptions o;
          o.initial_soc = soc;
          o.record_timeseries = true;
          auto r = sim.Run(testing::SharedCycle(name), o);
          ASSERT_TRUE(r.ok());
          const FromTimeSeries c = Count(r->timeseries, cal.shift_logic.min_time_in_gear_s);
          const std::string at = cal.name + (ecms ? " ECMS " : " ") + name + " from " + std::to_string(soc);
          EXPECT_EQ(c.shifts, r->summary.shifts) << at;
          EXPECT_EQ(c.jumps, 0) << at;
          // Only a forced (protection) shift may come sooner, and the shaped schedules
          // leave none.
          EXPECT_EQ(r->summary.forced_shifts, 0) << at;
          EXPECT_EQ(c.short_gaps, 0) << at;
          if (r->summary.shifts >= 2) { EXPECT_GE(r->summary.shortest_time_in_gear_s, 2.0 - 1e-9) << at; }
          EXPECT_LE(r->summary.hunting_events, 5) << at;
        }
      }
    }
  }
}

TEST(Driveability, TheToursEec2RunHasNoShortStintAndATenthOfTheReversals) {
  const Simulator sim = testing::MakeSimulator(testing::GeneratedCalibration(true));
  const ResolvedComposite eec2 = testing::SharedComposite("eec2");
  SimulationOptions o;
  o.initial_soc = 0.35;
  o.segments = eec2.spans;
  o.record_timeseries = true;
  auto r = sim.Run(eec2.cycle, o);
  ASSERT_TRUE(r.ok());
  const FromTimeSeries c = Count(r->timeseries, 2.0);
  EXPECT_EQ(c.short_gaps, 0);
  EXPECT_EQ(c.jumps, 0);
  EXPECT_LE(c.reversals_3s, 16);  // 168 at main 4d20c27
  EXPECT_EQ(r->summary.hunting_events, c.reversals_3s);
  EXPECT_GE(r->summary.shortest_time_in_gear_s, 2.0);
  EXPECT_EQ(r->summary.forced_shifts, 0);
  EXPECT_LT(r->summary.shifts, 580);  // 580 before
  EXPECT_TRUE(r->summary.valid) << r->summary.invalid_reason;
  // The segments' own driveability metrics add up to no more than the run's.
  int segment_shifts = 0;
  for (const RunSummary& s : r->segment_summaries) segment_shifts += s.shifts;
  EXPECT_EQ(segment_shifts, r->summary.shifts);
}

}  // namespace
}  // namespace hevcal
