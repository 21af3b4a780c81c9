// Drive-cycle simulation on the demo Camaro, single thread, and the parallel sweep.
// Targets (issue 4): eec2 (3 740 s at 1 Hz, 41 torque candidates per step, summary only)
// ≤ 5 ms; the same run recording the full time series is reported for the ratio; a
// 1 000-run sweep on all cores ≤ 5 s.
#include <memory>
#include <stdexcept>

#include <benchmark/benchmark.h>

#include "core/composite_cycle.h"
#include "core/schedule_generator.h"
#include "core/simulator.h"
#include "core/sweep.h"
#include "server/codec/model_json.h"
#include "tests/testing/shared_data.h"

namespace hevcal {
namespace {

std::shared_ptr<const Vehicle> Camaro() {
  static const std::shared_ptr<const Vehicle> vehicle = [] {
    auto v = codec::VehicleModelFromJson(
        codec::Json::parse(testing::ReadShared("data/json/vehicles/p3-camaro-demo.json")));
    if (!v.ok()) throw std::runtime_error(v.status().ToString());
    return std::make_shared<const Vehicle>(std::move(v).value());
  }();
  return vehicle;
}

const ResolvedComposite& Eec2() {
  static const ResolvedComposite* c = [] {
    auto r = ResolveComposite(*BuiltInComposite("eec2"), [](const std::string& name) {
      return codec::CycleFromCsv(testing::ReadShared("data/cycles/" + name + ".csv"), name);
    });
    if (!r.ok()) throw std::runtime_error(r.status().ToString());
    return new ResolvedComposite(std::move(r).value());
  }();
  return *c;
}

Calibration Generated(bool soc_dependent) {
  auto s = GenerateSchedule(*Camaro(), GenerationParams{}, soc_dependent);
  if (!s.ok()) throw std::runtime_error(s.status().ToString());
  Calibration c;
  c.name = soc_dependent ? "3d" : "2d";
  c.schedule = std::move(s).value();
  return c;
}

void RunEec2(benchmark::State& state, bool soc_dependent, bool timeseries) {
  auto sim = Simulator::Create(Camaro(), Generated(soc_dependent));
  if (!sim.ok()) {
    state.SkipWithError(sim.status().ToString().c_str());
    return;
  }
  SimulationOptions o;
  o.initial_soc = 0.35;
  o.record_timeseries = timeseries;
  o.segments = Eec2().spans;
  for (auto _ : state) {
    auto r = sim->Run(Eec2().cycle, o);
    if (!r.ok()) {
      state.SkipWithError(r.status().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(r->summary.fuel_g);
  }
  state.counters["steps"] = static_cast<double>(Eec2().cycle.size() - 1);
  state.counters["ns_per_step"] = benchmark::Counter(static_cast<double>(Eec2().cycle.size() - 1),
                                                     benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}

void BM_Eec2Summary2D(benchmark::State& state) { RunEec2(state, false, false); }
void BM_Eec2Summary3D(benchmark::State& state) { RunEec2(state, true, false); }
void BM_Eec2TimeSeries3D(benchmark::State& state) { RunEec2(state, true, true); }

// 1 000 runs: 2 calibrations × 500 initial SOCs (30..40 %) on eec2, on every core.
void BM_Sweep1000Eec2(benchmark::State& state) {
  SweepSpec spec;
  spec.calibrations = {Generated(false), Generated(true)};
  for (int i = 0; i < 500; ++i) spec.initial_socs.push_back(0.30 + 0.10 * i / 499.0);
  ReadyCycle cycle;
  cycle.name = "eec2";
  cycle.cycle = Eec2().cycle;
  cycle.segments = Eec2().spans;
  spec.cycles = {cycle};
  for (auto _ : state) {
    auto t = RunSweep(Camaro(), spec);
    if (!t.ok()) {
      state.SkipWithError(t.status().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(t->columns.data());
  }
  state.counters["runs"] = 1000;
}

BENCHMARK(BM_Eec2Summary2D)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Eec2Summary3D)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Eec2TimeSeries3D)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep1000Eec2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace hevcal

BENCHMARK_MAIN();
