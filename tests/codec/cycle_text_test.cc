// Drive-cycle import through the tolerant reader: the shapes accepted, the ones refused
// (with the line named), and the shared cycles' canonical JSON unchanged.
#include "server/codec/cycle_text.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/units.h"
#include "server/codec/model_json.h"
#include "server/util/sha256.h"
#include "tests/testing/shared_data.h"

namespace hevcal::codec {
namespace {

using ::testing::HasSubstr;

DriveCycle Ok(Result<DriveCycle> r) {
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return r.ok() ? std::move(r).value() : DriveCycle();
}

// The canonical JSON of the shared cycles as stored (CanonicalBytes = compact dump). The
// SHA-256s are those main's CycleFromCsv stored (checked against a main build's
// `hevcal import`); their values also equal an independent parse (Python float() of the
// CSV cells, "%.12g" rounding of speed_mps).
TEST(CycleImport, SharedCyclesKeepTheirCanonicalJsonAndSha256) {
  const std::pair<const char*, const char*> kCycles[] = {
      {"udds", "7fa7f9024c604b1ce1e1210804a6d12bd1914ba86a572051a0bbe7f15ff12aae"},
      {"hwfet", "c0207e0d446c4ffcb5925e8f1e1db1aaeb8af6b560aceb4135630a2936398cb4"},
      {"us06", "4eb6d37f51d32595fa347f7b40057021c059733fd518549c3706c4632688b1cc"},
      {"sc03", "d83b69215f0efac92196276288da299586128d48d4536b2aa82de08449eabe6f"},
      {"nycc", "956174a47a12dff424608f3d12db4abd3b0510c2b433595c5e786418da5832fd"},
  };
  for (const auto& [name, sha] : kCycles) {
    const DriveCycle c = Ok(CycleFromText(testing::ReadShared(std::string("data/cycles/") + name + ".csv"), name));
    EXPECT_TRUE(c.grade().empty());
    EXPECT_EQ(util::Sha256Hex(CycleToJson(c).dump()), sha) << name;
  }
}

TEST(CycleImport, FastSimColumnNamesWithGrade) {
  const DriveCycle c = Ok(CycleFromCsv("cycSecs,cycMps,cycGrade,cycRoadType\n0,0,0,0\n1,1.5,0.02,0\n2,3,-0.01,0\n", "fs"));
  EXPECT_EQ(c.speed_mps(), (std::vector<double>{0, 1.5, 3}));
  EXPECT_EQ(c.grade(), (std::vector<double>{0, 0.02, -0.01}));
  const Json j = CycleToJson(c);
  EXPECT_EQ(j["grade_pct"], Json::parse("[0, 2, -1]"));
  const DriveCycle back = Ok(CycleFromJson(j, "x"));
  EXPECT_EQ(back.grade(), c.grade());
  const DriveCycle fs3 = Ok(CycleFromCsv("time_s,speed_mps,grade_pct\n0,0,0\n1,2,5\n", "fs3"));
  EXPECT_DOUBLE_EQ(fs3.grade()[1], 0.05);
  EXPECT_THAT(CycleFromCsv("cycSecs,cycMps,cycGrade\n0,0,0\n1,1,7\n", "x").status().message(),
              HasSubstr("/grade_pct/1: must be a finite grade within ±60 %"));
}

TEST(CycleImport, UnitsInTheHeaderOrAUnitsRow) {
  const DriveCycle a = Ok(CycleFromCsv("Time [s],Speed [km/h]\n0,0\n1,36\n", "a"));
  EXPECT_NEAR(a.speed_mps()[1], 10.0, 1e-12);
  const DriveCycle b = Ok(CycleFromCsv("time,speed\ns,mph\n0,0\n1,10\n", "b"));
  EXPECT_NEAR(b.speed_mps()[1], 4.4704, 1e-12);
  const DriveCycle ms = Ok(CycleFromCsv("time (ms),vehicle speed (m/s)\n0,0\n500,2\n", "ms"));
  EXPECT_EQ(ms.time_s()[1], 0.5);
}

TEST(CycleImport, SemicolonsWithDecimalCommasAndBom) {
  const DriveCycle c = Ok(CycleFromText("\xef\xbb\xbfZeit [s];Geschwindigkeit [km/h]\n0;0\n0,5;1,8\n1;3,6\n", "de"));
  EXPECT_EQ(c.time_s(), (std::vector<double>{0, 0.5, 1}));
  EXPECT_NEAR(c.speed_mps()[2], 1.0, 1e-12);
}

TEST(CycleImport, TabSeparatedPublishedTableWithPhaseAndAcceleration) {
  const std::string wltc =
      "WLTC class 3b (excerpt)\n"
      "Time [s]\tPhase\tSpeed [km/h]\tAcceleration [m/s²]\n"
      "0\tLow\t0.0\t0.00\n"
      "1\tLow\t0.0\t0.00\n"
      "2\tLow\t3.1\t0.86\n"
      "3\tMedium\t5.7\t0.72\n";
  const DriveCycle c = Ok(CycleFromText(wltc, "wltc"));
  EXPECT_EQ(c.size(), 4);
  EXPECT_NEAR(c.speed_mps()[3], 5.7 / 3.6, 1e-12);
}

TEST(CycleImport, SpeedOnlyTraceWithAGivenStep) {
  const DriveCycle c = Ok(CycleFromCsv("# step_s: 0.5\nspeed [km/h]\n0\n18\n36\n", "s"));
  EXPECT_EQ(c.time_s(), (std::vector<double>{0, 0.5, 1.0}));
  CycleTextOptions o;
  o.step_s = 2;
  const DriveCycle d = Ok(CycleFromCsv("speed_mps\n0\n1\n", "d", o));
  EXPECT_EQ(d.time_s(), (std::vector<double>{0, 2}));
  EXPECT_EQ(CycleFromCsv("speed_mps\n0\n1\n", "x").status().message(),
            "line 1: no time column (time_s, time [s], cycSecs, ...); a speed-only trace needs its step: add a line "
            "'# step_s: 1' or give step_s");
}

TEST(CycleImport, RefusedShapesNameTheLine) {
  EXPECT_EQ(CycleFromCsv("time,speed\n0,0\n1,1\n", "x").status().message(),
            "line 1, speed: no speed unit (write speed [km/h], speed_kph, speed_mps or a units row)");
  EXPECT_EQ(CycleFromCsv("time [s],speed [rpm]\n0,0\n", "x").status().message(),
            "line 1, speed [rpm] (unit 'rpm'): no speed unit (write speed [km/h], speed_kph, speed_mps or a units row)");
  EXPECT_EQ(CycleFromCsv("time [h],speed_kph\n0,0\n1,\n", "x").status().message(), "line 3, speed_kph: missing value");
  EXPECT_EQ(CycleFromCsv("time [parsec],speed_kph\n0,0\n1,1\n", "x").status().message(),
            "line 1, time [parsec]: time unit 'parsec' (use s, ms, min or h)");
  EXPECT_EQ(CycleFromCsv("Cycle title\ntime_s;speed_kph\n0;0\n1;abc\n", "x").status().message(),
            "line 4, speed_kph: not a number ('abc')");
  EXPECT_EQ(CycleFromCsv("a,b\n0,0\n", "x").status().message(), "line 1: header has no time_s column");
}

}  // namespace
}  // namespace hevcal::codec
