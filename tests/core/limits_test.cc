// The limits table (core/limits.h) and where core enforces it; threads that the OS refuses
// (core/parallel.h); the DP's bounds on its params, grid, memory and work (core/dp.h).
#include "core/limits.h"

#include <algorithm>
#include <atomic>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "core/dp.h"
#include "core/drive_cycle.h"
#include "core/parallel.h"
#include "core/powertrain_step.h"
#include "core/schedule_generator.h"
#include "core/table.h"
#include "tests/testing/toy_vehicle.h"

namespace hevcal {
namespace {

std::shared_ptr<const Vehicle> Toy() {
  auto vehicle = Vehicle::Create(testing::ToyVehicleSpec());
  EXPECT_TRUE(vehicle.ok()) << vehicle.status().ToString();
  return std::make_shared<const Vehicle>(std::move(vehicle).value());
}

DriveCycle Trace(int seconds) {
  std::vector<double> t;
  std::vector<double> v;
  for (int i = 0; i <= seconds; ++i) {
    t.push_back(i);
    v.push_back(std::min({1.0 * i, 1.0 * (seconds - i), 8.0}));  // 1 m/s² ramps to 8 m/s
  }
  return DriveCycle::Create("trace", t, v).value();
}

TEST(Limits, TheReadmeTableIsTheDefinition) {
  std::ifstream in(std::string(HEVCAL_SOURCE_DIR) + "/README.md");
  std::stringstream readme;
  readme << in.rdbuf();
  EXPECT_NE(readme.str().find(LimitsMarkdownTable()), std::string::npos)
      << "README.md's limits table differs from core/limits.h; it should read:\n"
      << LimitsMarkdownTable();
}

TEST(Limits, EveryLimitIsNamedOnceAndPositive) {
  std::set<std::string_view> names;
  const Limits defaults;
  for (const LimitInfo& info : LimitTable()) {
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    EXPECT_EQ(defaults.*(info.field), info.default_value) << info.name;
    EXPECT_GT(info.default_value, 0) << info.name;
    EXPECT_FALSE(info.unit.empty()) << info.name;
    EXPECT_EQ(FindLimit(info.name), &info);
  }
  EXPECT_TRUE(ValidateLimits(defaults).ok());
  Limits zero;
  zero.cycle_points = 0;
  EXPECT_EQ(ValidateLimits(zero).Pointer(), "/limits/cycle_points");
}

TEST(Limits, SizesOverALimitAreRefusedNamingIt) {
  // time_s: [0, 1e300] once simulated to a final SOC of -1.3e285.
  const auto forever = DriveCycle::Create("x", {0, 1e300}, {0, 0});
  ASSERT_FALSE(forever.ok());
  EXPECT_EQ(forever.status().code(), StatusCode::kResourceExhausted);
  EXPECT_EQ(forever.status().Pointer(), "/time_s");
  EXPECT_NE(forever.status().message().find("over the limit cycle_duration_s = 86400"), std::string::npos)
      << forever.status().message();

  Limits limits;
  limits.cycle_points = 10;
  limits.axis_points = 5;
  limits.table_cells = 12;
  limits.gears = 3;
  ScopedLimits scoped(limits);
  const auto long_cycle = DriveCycle::Create("x", std::vector<double>(11, 0.0), std::vector<double>(11, 0.0));
  EXPECT_EQ(long_cycle.status().code(), StatusCode::kResourceExhausted);
  EXPECT_EQ(long_cycle.status().message(), "/time_s: 11 points is over the limit cycle_points = 10");
  EXPECT_EQ(Axis::Create("/speed_rpm", {1, 2, 3, 4, 5, 6}).status().message(),
            "/speed_rpm: 6 points is over the limit axis_points = 5");
  EXPECT_TRUE(Axis::Create("/speed_rpm", {1, 2, 3, 4, 5}).ok());
  const Axis x = Axis::Create("/x", {1, 2, 3, 4}).value();
  const Axis y = Axis::Create("/y", {1, 2, 3, 4}).value();
  const auto table = Table2D::Create("/fuel_gps", x, y, std::vector<std::vector<double>>(4, std::vector<double>(4, 1)));
  EXPECT_EQ(table.status().message(), "/fuel_gps: 16 cells is over the limit table_cells = 12");
  VehicleSpec many_gears = testing::ToyVehicleSpec({5, 4, 3, 2});
  EXPECT_EQ(Vehicle::Create(many_gears).status().Pointer(), "/gear_ratios");
}

TEST(Limits, GenerationParamsAreBoundedBeforeAnyWork) {
  GenerationParams params;
  params.speed_mps = UniformGrid(0.0, 55.0, 55.0 / 200000.0);  // the 200 000-point request
  const Status axis = ValidateGenerationParams(params);
  EXPECT_EQ(axis.code(), StatusCode::kResourceExhausted);
  EXPECT_EQ(axis.Pointer(), "/speed_kph");
  EXPECT_NE(axis.message().find("axis_points"), std::string::npos);

  params = GenerationParams{};
  params.soc_layers.clear();
  for (int i = 0; i < 102; ++i) params.soc_layers.push_back(0.2 + 0.005 * i);  // the 100 000-layer request, smaller
  const Status layers = ValidateGenerationParams(params);
  EXPECT_EQ(layers.Pointer(), "/soc_pct");
  EXPECT_NE(layers.message().find("soc_layers = 101"), std::string::npos) << layers.message();

  params = GenerationParams{};
  params.app = UniformGrid(0.0, 1.0, 0.002);        // 501 points
  params.speed_mps = UniformGrid(0.0, 35.0, 0.05);  // 701 points: 351 201 cells a layer
  EXPECT_TRUE(CheckGenerationSize(params, /*soc_dependent=*/false).ok());
  const Status cells = CheckGenerationSize(params, /*soc_dependent=*/true);  // × 7 layers
  EXPECT_EQ(cells.Pointer(), "/soc_pct");
  EXPECT_NE(cells.message().find("2458407 cells is over the limit schedule_cells = 1000000"), std::string::npos)
      << cells.message();
  EXPECT_EQ(GenerateSchedule(*Toy(), params, true).status().code(), StatusCode::kResourceExhausted);
}

TEST(RunOnThreads, ARefusedThreadShrinksTheTeamInsteadOfEndingTheProcess) {
  SetThreadCreationCapForTesting(2);  // the OS grants two threads, then refuses
  std::atomic<int> ran{0};
  std::atomic<int> mask{0};
  int team_at_ready = 0;
  const int team = RunOnThreads(
      8, [&](int workers) { team_at_ready = workers; },
      [&](int worker) {
        ++ran;
        mask |= 1 << worker;
      });
  SetThreadCreationCapForTesting(0);
  EXPECT_EQ(team, 3);
  EXPECT_EQ(team_at_ready, 3);
  EXPECT_EQ(ran.load(), 3);
  EXPECT_EQ(mask.load(), 0b111);
  EXPECT_EQ(RunOnThreads(0, {}, [](int) {}), 1);
}

TEST(DpLimits, ParamsAreBounded) {
  const auto vehicle = Toy();
  DpParams p;
  p.initial_soc = 0.5;
  p.threads = 100000;  // the request that ended the server
  Status s = ValidateDpParams(p, *vehicle);
  EXPECT_EQ(s.Pointer(), "/threads");
  EXPECT_NE(s.message().find("job_threads"), std::string::npos) << s.message();
  p.threads = 0;
  p.soc_step = 1e-11;  // 1e-9 % (it once became an int of 1.5e10)
  EXPECT_EQ(ValidateDpParams(p, *vehicle).Pointer(), "/soc_step_pct");
  p.soc_step = 0.000001;  // allowed step, but the whole window: far too many grid points
  p.soc_window = 1.0;
  const Status grid = CheckDpSize(*vehicle, Trace(10), p);
  EXPECT_EQ(grid.code(), StatusCode::kResourceExhausted);
  EXPECT_EQ(grid.Pointer(), "/soc_step_pct");
  EXPECT_NE(grid.message().find("dp_soc_points"), std::string::npos) << grid.message();
}

TEST(DpLimits, MemoryAndWorkAreEstimatedBeforeAllocating) {
  const auto vehicle = Toy();
  DpParams p;
  p.initial_soc = 0.5;
  const DriveCycle cycle = Trace(100);
  const DpEstimate e = EstimateDp(*vehicle, cycle, p);
  EXPECT_EQ(e.steps, 100);
  EXPECT_GT(e.soc_points, 100);
  auto pt = Powertrain::Create(vehicle);
  ASSERT_TRUE(pt.ok());
  auto solved = SolveDp(*pt, cycle, p);
  ASSERT_TRUE(solved.ok()) << solved.status().ToString();
  // Upper bounds of what the run really used.
  EXPECT_EQ(solved->soc_points, static_cast<int>(e.soc_points));
  EXPECT_LE(static_cast<double>(solved->memory_bytes), e.memory_bytes);
  EXPECT_LE(static_cast<double>(solved->evaluations), e.evaluations);

  Limits limits;
  limits.dp_memory_mib = 1;
  {
    ScopedLimits scoped(limits);
    const Status memory = CheckDpSize(*vehicle, Trace(2000), p);
    EXPECT_EQ(memory.code(), StatusCode::kResourceExhausted);
    EXPECT_NE(memory.message().find("dp_memory_mib = 1"), std::string::npos) << memory.message();
    EXPECT_EQ(SolveDp(*pt, Trace(2000), p).status().code(), StatusCode::kResourceExhausted);
  }
  limits = Limits{};
  limits.dp_evaluations_millions = 1;
  {
    ScopedLimits scoped(limits);
    const Status work = CheckDpSize(*vehicle, Trace(2000), p);
    EXPECT_NE(work.message().find("dp_evaluations_millions = 1"), std::string::npos) << work.message();
  }
  // A long interval is sub-stepped: its steps count, so a sparse trace cannot hide them.
  const DriveCycle sparse = DriveCycle::Create("sparse", {0, 80000}, {0, 0}).value();
  EXPECT_EQ(EstimateDp(*vehicle, sparse, p).steps, 80000);
}

TEST(DpLimits, RunsOnTheThreadsItGets) {
  const auto vehicle = Toy();
  auto pt = Powertrain::Create(vehicle);
  ASSERT_TRUE(pt.ok());
  DpParams p;
  p.initial_soc = 0.5;
  p.threads = 8;
  const auto reference = SolveDp(*pt, Trace(60), p);
  ASSERT_TRUE(reference.ok()) << reference.status().ToString();
  SetThreadCreationCapForTesting(1);
  const auto fewer = SolveDp(*pt, Trace(60), p);
  SetThreadCreationCapForTesting(0);
  ASSERT_TRUE(fewer.ok()) << fewer.status().ToString();
  EXPECT_EQ(fewer->threads, 2);
  EXPECT_EQ(fewer->run.summary.fuel_g, reference->run.summary.fuel_g);
  EXPECT_EQ(fewer->objective_g, reference->objective_g);
}

}  // namespace
}  // namespace hevcal
