// Measured-run ingestion (issue 14). Target: a one-hour, 10 Hz MDF4 file with 20 channels
// decoded and turned into the measured metrics in ≤ 1 s. The file is the eec2 simulation
// of the demo Camaro (3 740 s) resampled to 10 Hz: the 11 signals hevcal maps, 9 more
// channels a test cell logs besides (temperatures, pressures), all FLOAT64, with a time
// master; once uncompressed (one DT) and once as INCA-style DZ blocks (transposition +
// deflate). BM_SimulateEec2 is the baseline the ratio is taken against (a plain simulate
// of the same cycle, summary only); BM_Mdf4IngestWithComparison adds the comparison
// simulation (with its time series) and the comparison itself.
#include <cmath>
#include <memory>
#include <stdexcept>

#include <benchmark/benchmark.h>

#include "core/composite_cycle.h"
#include "core/simulator.h"
#include "core/units.h"
#include "server/mdf4/mdf4_writer.h"
#include "server/testcell/testrun.h"
#include "tests/sim/sim_fixture.h"

namespace hevcal {
namespace {

std::shared_ptr<const Vehicle> Camaro() { return testing::DemoVehicle(); }

const ResolvedComposite& Eec2() {
  static const ResolvedComposite* c = new ResolvedComposite(testing::SharedComposite("eec2"));
  return *c;
}

const Calibration& TwoD() {
  static const Calibration* c = new Calibration(testing::GeneratedCalibration(false));
  return *c;
}

// The eec2 run at 10 Hz as 20 channels.
const std::string& Mdf4File(bool compress) {
  static const std::string* files[2] = {nullptr, nullptr};
  if (files[compress] != nullptr) return *files[compress];
  auto sim = Simulator::Create(Camaro(), TwoD());
  if (!sim.ok()) throw std::runtime_error(sim.status().ToString());
  SimulationOptions o;
  o.initial_soc = 0.35;
  o.record_timeseries = true;
  auto r = sim->Run(Eec2().cycle, o);
  if (!r.ok()) throw std::runtime_error(r.status().ToString());
  const auto& rows = r->timeseries;
  std::vector<double> t;
  std::vector<mdf4::WriteChannel> ch(20);
  const char* names[20] = {"VehSpd", "APP", "Gear", "EngSpd", "EngTrq", "FuelRate", "MotSpd", "MotTrq", "HvCur", "HvVolt",
                           "HvSoc", "TCool", "TOil", "TIntake", "PBaro", "PBoost", "TAmb", "Lambda", "TCat", "TBatt"};
  const char* units[20] = {"km/h", "%", "", "rpm", "Nm", "g/s", "rpm", "Nm", "A", "V",
                           "%", "degC", "degC", "degC", "kPa", "kPa", "degC", "-", "degC", "degC"};
  for (int c = 0; c < 20; ++c) ch[static_cast<size_t>(c)] = {names[c], units[c], "", {}};
  for (size_t i = 0; i + 1 < rows.size(); ++i) {
    for (int k = 0; k < 10; ++k) {
      const double f = k / 10.0;
      const TimeSeriesRow& a = rows[i];
      const TimeSeriesRow& b = rows[i + 1];
      const TimeSeriesRow& s = k == 0 ? a : b;
      t.push_back(a.time_s + f);
      const double v[20] = {3.6 * (a.speed_mps + f * (b.speed_mps - a.speed_mps)),
                            100 * s.app,
                            static_cast<double>(s.gear),
                            units::RadpsToRpm(s.engine_speed_radps),
                            s.engine_torque_nm,
                            s.fuel_gps,
                            units::RadpsToRpm(s.motor_speed_radps),
                            s.motor_torque_nm,
                            s.battery_current_a,
                            s.battery_voltage_v,
                            100 * (a.soc + f * (b.soc - a.soc)),
                            90 + std::sin(0.001 * static_cast<double>(t.size())),
                            95.0,
                            30.0,
                            100.0,
                            120.0,
                            22.0,
                            1.0,
                            500.0,
                            30.0};
      for (int c = 0; c < 20; ++c) ch[static_cast<size_t>(c)].values.push_back(v[c]);
    }
  }
  mdf4::WriteOptions wo;
  wo.compress = compress;
  auto bytes = mdf4::WriteMdf4(t, ch, wo);
  if (!bytes.ok()) throw std::runtime_error(bytes.status().ToString());
  files[compress] = new std::string(std::move(bytes).value());
  return *files[compress];
}

testcell::TestRunInputs Inputs(bool with_simulation) {
  testcell::TestRunInputs in;
  in.vehicle = Camaro();
  if (with_simulation) in.calibration = TwoD();
  in.cycle = {"eec2", Eec2().cycle, Eec2().spans, Eec2().segment_names, Eec2().weights};
  auto meta = testcell::TestRunMetaFromJson(codec::Json::parse(R"({"channels":{
      "speed":"VehSpd","app":"APP","gear":"Gear","engine_speed":"EngSpd","engine_torque":"EngTrq",
      "fuel_rate":"FuelRate","motor_speed":"MotSpd","motor_torque":"MotTrq","battery_current":"HvCur",
      "battery_voltage":"HvVolt","soc":"HvSoc"}})"));
  if (!meta.ok()) throw std::runtime_error(meta.status().ToString());
  in.meta = std::move(meta).value();
  return in;
}

void Ingest(benchmark::State& state, bool compress, bool with_simulation) {
  const std::string& file = Mdf4File(compress);
  const testcell::TestRunInputs in = Inputs(with_simulation);
  for (auto _ : state) {
    auto r = testcell::EvaluateTestRun(file, in);
    if (!r.ok()) {
      state.SkipWithError(r.status().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(r->measured.summary.fuel_g);
  }
  state.counters["file_MB"] = static_cast<double>(file.size()) / 1e6;
  state.counters["samples"] = 37400;
}

void BM_Mdf4IngestMetrics(benchmark::State& state) { Ingest(state, false, false); }
void BM_Mdf4IngestMetricsDz(benchmark::State& state) { Ingest(state, true, false); }
void BM_Mdf4IngestWithComparison(benchmark::State& state) { Ingest(state, true, true); }

void BM_SimulateEec2(benchmark::State& state) {
  auto sim = Simulator::Create(Camaro(), TwoD());
  if (!sim.ok()) {
    state.SkipWithError(sim.status().ToString().c_str());
    return;
  }
  SimulationOptions o;
  o.initial_soc = 0.35;
  o.segments = Eec2().spans;
  for (auto _ : state) {
    auto r = sim->Run(Eec2().cycle, o);
    if (!r.ok()) {
      state.SkipWithError(r.status().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(r->summary.fuel_g);
  }
}

BENCHMARK(BM_SimulateEec2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Mdf4IngestMetrics)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Mdf4IngestMetricsDz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Mdf4IngestWithComparison)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hevcal

BENCHMARK_MAIN();
