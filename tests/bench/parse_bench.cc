// What one upload costs a handler thread (issue 16: "big uploads parsed without holding a
// handler thread for seconds"): the strict JSON parse of the largest body the server takes
// (16 MiB), and parse + validation + canonical form of the largest map and cycle the limits
// (core/limits.h) allow, against the demo engine map and the udds cycle as baselines.
// Read the figures as ratios to the baseline of the same run. Run:
//   build/tests/bench/hevcal_parse_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <string>

#include <benchmark/benchmark.h>

#include "core/limits.h"
#include "server/service/catalog.h"
#include "server/codec/json_parse.h"
#include "server/codec/model_json.h"
#include "tests/testing/shared_data.h"

namespace hevcal {
namespace {

using Json = nlohmann::json;

// A 16 MiB JSON document of number arrays (like a big map), the largest body accepted.
const std::string& BodyAtTheLimit() {
  static const std::string text = [] {
    std::string out = "{\"rows\":[";
    const std::size_t target = 16u << 20;
    for (int row = 0; out.size() < target - 4096; ++row) {
      if (row > 0) out += ',';
      out += '[';
      for (int i = 0; i < 100; ++i) {
        if (i > 0) out += ',';
        out += std::to_string(1000.0 + row * 0.123 + i * 1.7).substr(0, 9);
      }
      out += ']';
    }
    out += "]}";
    return out;
  }();
  return text;
}

// The largest engine map the limits allow: axis_points speeds × (table_cells / axis_points)
// torques.
const std::string& LargestEngineMap() {
  static const std::string text = [] {
    Json engine = Json::parse(testing::ReadShared("data/json/maps/engine-saturn-1p9l.json"));
    const Limits limits;
    const int n_speed = static_cast<int>(limits.axis_points);
    const int n_torque = static_cast<int>(limits.table_cells / limits.axis_points);
    Json speeds = Json::array();
    Json torques = Json::array();
    Json grid = Json::array();
    Json wot = Json::array();
    for (int i = 0; i < n_speed; ++i) speeds.push_back(1000.0 + 5.0 * i);
    for (int j = 0; j < n_torque; ++j) torques.push_back(0.5 * j);
    for (int i = 0; i < n_speed; ++i) {
      Json row = Json::array();
      for (int j = 0; j < n_torque; ++j) row.push_back(0.1 + 0.001 * i + 0.002 * j);
      grid.push_back(std::move(row));
      wot.push_back(100.0);
    }
    engine["speed_rpm"] = speeds;
    engine["torque_nm"] = torques;
    engine["fuel_gps"] = grid;
    engine["max_torque_nm"] = wot;
    engine["min_rpm"] = 1000;
    engine["idle_rpm"] = 1000;
    engine["max_rpm"] = 1000.0 + 5.0 * (n_speed - 1);
    return engine.dump();
  }();
  return text;
}

// The longest cycle the limits allow, as CSV (10 Hz, within cycle_duration_s).
const std::string& LongestCycleCsv() {
  static const std::string text = [] {
    std::string out = "time_s,speed_mps\n";
    const Limits limits;
    for (std::int64_t i = 0; i < limits.cycle_points; ++i) {
      out += std::to_string(i * 0.1) + "," + std::to_string(10.0 + (i % 100) * 0.05) + "\n";
    }
    return out;
  }();
  return text;
}

void CanonicalMapOrDie(benchmark::State& state, const std::string& text) {
  for (auto _ : state) {
    auto parsed = codec::ParseJson(text);
    if (!parsed.ok()) state.SkipWithError(parsed.status().ToString().c_str());
    auto canonical = service::CanonicalMap("engine", "", *parsed);
    if (!canonical.ok()) {
      state.SkipWithError(canonical.status().ToString().c_str());
      break;
    }
    benchmark::DoNotOptimize(service::CanonicalBytes(*canonical));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

void CanonicalCycleOrDie(benchmark::State& state, const std::string& text) {
  for (auto _ : state) {
    auto cycle = codec::CycleFromText(text, "c");
    if (!cycle.ok()) {
      state.SkipWithError(cycle.status().ToString().c_str());
      break;
    }
    benchmark::DoNotOptimize(service::CanonicalBytes(codec::CycleToJson(*cycle)));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

void BM_ParseJson_BodyAtTheLimit16MiB(benchmark::State& state) {
  const std::string& text = BodyAtTheLimit();
  for (auto _ : state) benchmark::DoNotOptimize(codec::ParseJson(text));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_ParseJson_BodyAtTheLimit16MiB)->Unit(benchmark::kMillisecond);

void BM_CanonicalMap_DemoEngine(benchmark::State& state) {
  CanonicalMapOrDie(state, testing::ReadShared("data/json/maps/engine-saturn-1p9l.json"));
}
BENCHMARK(BM_CanonicalMap_DemoEngine)->Unit(benchmark::kMillisecond);

void BM_CanonicalMap_LargestEngine(benchmark::State& state) { CanonicalMapOrDie(state, LargestEngineMap()); }
BENCHMARK(BM_CanonicalMap_LargestEngine)->Unit(benchmark::kMillisecond);

void BM_CanonicalCycle_Udds(benchmark::State& state) {
  CanonicalCycleOrDie(state, testing::ReadShared("data/cycles/udds.csv"));
}
BENCHMARK(BM_CanonicalCycle_Udds)->Unit(benchmark::kMillisecond);

void BM_CanonicalCycle_LongestCsv(benchmark::State& state) { CanonicalCycleOrDie(state, LongestCycleCsv()); }
BENCHMARK(BM_CanonicalCycle_LongestCsv)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hevcal

BENCHMARK_MAIN();
