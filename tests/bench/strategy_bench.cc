// The online strategies on the demo Camaro (issue 13). Targets: `hevcal calibrate` over
// 4 cycles × 3 initial SOCs (udds, hwfet, us06, eec2 from 30, 35, 40 %; the command's
// defaults) ≤ 30 s on 2 cores; one adaptive-ECMS eec2 run no slower than 2× the paper's
// cost-function run. Both eec2 runs use the Eq 12 2-D schedule, one thread, summary only;
// BM_Eec2AdaptiveOverCost times them back to back in every iteration and reports the
// ratio (the machine is shared and noisy: a ratio from one loop is what holds).
#include <chrono>
#include <memory>
#include <stdexcept>

#include <benchmark/benchmark.h>

#include "server/optimize/strategy_calibration.h"
#include "tests/sim/strategy_fixture.h"

namespace hevcal {
namespace {

Simulator Make(const StrategyParams& strategy) {
  Calibration c = testing::GeneratedCalibration(false);
  c.torque_split.strategy = strategy;
  return testing::MakeSimulator(c);
}

double RunOnce(const Simulator& sim, const ReadyCycle& eec2) {
  SimulationOptions o;
  o.initial_soc = 0.35;
  o.segments = eec2.segments;
  auto r = sim.Run(eec2.cycle, o);
  if (!r.ok()) throw std::runtime_error(r.status().ToString());
  return r->summary.fuel_g;
}

void RunEec2(benchmark::State& state, const StrategyParams& strategy) {
  const Simulator sim = Make(strategy);
  const ReadyCycle eec2 = testing::SharedReadyCycle("eec2");
  for (auto _ : state) benchmark::DoNotOptimize(RunOnce(sim, eec2));
}

void BM_Eec2CostFunction(benchmark::State& state) { RunEec2(state, CostFunctionParams{}); }
void BM_Eec2AdaptiveEcms(benchmark::State& state) { RunEec2(state, AdaptiveEcmsParams{}); }

void BM_Eec2AdaptiveOverCost(benchmark::State& state) {
  const Simulator cost = Make(CostFunctionParams{});
  const Simulator adaptive = Make(AdaptiveEcmsParams{});
  const ReadyCycle eec2 = testing::SharedReadyCycle("eec2");
  double cost_s = 0.0;
  double adaptive_s = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(RunOnce(cost, eec2));
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(RunOnce(adaptive, eec2));
    const auto t2 = std::chrono::steady_clock::now();
    cost_s += std::chrono::duration<double>(t1 - t0).count();
    adaptive_s += std::chrono::duration<double>(t2 - t1).count();
  }
  state.counters["cost_ms"] = cost_s / static_cast<double>(state.iterations()) * 1e3;
  state.counters["adaptive_ms"] = adaptive_s / static_cast<double>(state.iterations()) * 1e3;
  state.counters["ratio"] = cost_s > 0 ? adaptive_s / cost_s : 0.0;
}

void BM_Calibrate4Cycles3Socs(benchmark::State& state) {
  optimize::CalibrateSpec spec;
  spec.vehicle = testing::DemoVehicle();
  for (const char* name : {"udds", "hwfet", "us06", "eec2"}) spec.cycles.push_back(testing::SharedReadyCycle(name));
  spec.threads = static_cast<int>(state.range(0));
  int evaluations = 0;
  int dp_solves = 0;
  for (auto _ : state) {
    auto r = optimize::CalibrateStrategy(spec);
    if (!r.ok()) {
      state.SkipWithError(r.status().ToString().c_str());
      return;
    }
    evaluations = r->evaluations;
    dp_solves = r->dp_solves;
    benchmark::DoNotOptimize(r->objective);
  }
  state.counters["evaluations"] = evaluations;
  state.counters["dp_solves"] = dp_solves;
}

BENCHMARK(BM_Eec2CostFunction)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Eec2AdaptiveEcms)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Eec2AdaptiveOverCost)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Calibrate4Cycles3Socs)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace hevcal

BENCHMARK_MAIN();
