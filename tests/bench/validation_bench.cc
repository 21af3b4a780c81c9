// The release-gate checklist (core/validation.h) on the demo Camaro, one core. Target
// (issue 12): the six-run default checklist (eec2 from 30, 35 and 40 %, udds, hwfet, us06)
// ≤ 100 ms without the DP gap. BM_DefaultChecklistWithTimeSeries is the same with every
// run's time series kept, as the validate job (server/jobs/validate_job.cc) runs it to
// store the runs. BM_Eec2Run is the single eec2 run of the same calibration, measured in
// the same process, for the ratio (the checklist is about 3.5 eec2 runs of work).
#include <memory>
#include <stdexcept>
#include <string>

#include <benchmark/benchmark.h>

#include "core/composite_cycle.h"
#include "core/schedule_generator.h"
#include "core/simulator.h"
#include "core/validation.h"
#include "server/codec/model_json.h"
#include "tests/testing/shared_data.h"

namespace hevcal {
namespace {

const Powertrain& Camaro() {
  static const Powertrain* pt = [] {
    auto v = codec::VehicleModelFromJson(
        codec::Json::parse(testing::ReadShared("data/json/vehicles/p3-camaro-demo.json")));
    if (!v.ok()) throw std::runtime_error(v.status().ToString());
    auto p = Powertrain::Create(std::move(v).value());
    if (!p.ok()) throw std::runtime_error(p.status().ToString());
    return new Powertrain(std::move(p).value());
  }();
  return *pt;
}

Result<DriveCycle> Stored(const std::string& name) {
  return codec::CycleFromCsv(testing::ReadShared("data/cycles/" + name + ".csv"), name);
}

// Cycles read once, so that the benchmark measures the runs, not the CSV parser.
Result<DriveCycle> Cached(const std::string& name) {
  static const DriveCycle udds = std::move(Stored("udds")).value();
  static const DriveCycle hwfet = std::move(Stored("hwfet")).value();
  static const DriveCycle us06 = std::move(Stored("us06")).value();
  if (name == "udds") return udds;
  if (name == "hwfet") return hwfet;
  if (name == "us06") return us06;
  return Status::NotFound(name);
}

const Calibration& Calibration3d() {
  static const Calibration* c = [] {
    auto s = GenerateSchedule(Camaro().vehicle(), GenerationParams{}, true);
    if (!s.ok()) throw std::runtime_error(s.status().ToString());
    auto* cal = new Calibration;
    cal->name = "3d";
    cal->schedule = std::move(s).value();
    return cal;
  }();
  return *c;
}

void BM_DefaultChecklist(benchmark::State& state) {
  const ValidationParams params;
  for (auto _ : state) {
    auto r = RunValidation(Camaro(), Calibration3d(), params, Cached);
    if (!r.ok()) {
      state.SkipWithError(r.status().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(r->passed);
  }
  state.counters["runs"] = static_cast<double>(params.checklist.size());
}

void BM_DefaultChecklistWithTimeSeries(benchmark::State& state) {
  ValidationParams params;
  params.record_timeseries = true;
  for (auto _ : state) {
    auto r = RunValidation(Camaro(), Calibration3d(), params, Cached);
    if (!r.ok()) {
      state.SkipWithError(r.status().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(r->cases.back().run.timeseries.size());
  }
  state.counters["runs"] = static_cast<double>(params.checklist.size());
}

void BM_Eec2Run(benchmark::State& state) {
  auto eec2 = ResolveComposite(*BuiltInComposite("eec2"), Cached);
  auto sim = Simulator::Create(Camaro(), Calibration3d());
  if (!eec2.ok() || !sim.ok()) {
    state.SkipWithError("set-up failed");
    return;
  }
  SimulationOptions o;
  o.segments = eec2->spans;
  for (auto _ : state) {
    auto r = sim->Run(eec2->cycle, o);
    benchmark::DoNotOptimize(r->summary.fuel_g);
  }
}

BENCHMARK(BM_DefaultChecklist)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DefaultChecklistWithTimeSeries)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Eec2Run)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hevcal

BENCHMARK_MAIN();
