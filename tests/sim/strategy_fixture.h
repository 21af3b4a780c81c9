// Shared set-up of the online-strategy tests (issue 13): the two vehicles (the demo
// vehicle from ../shared, the synthetic compact one of core/synthetic_maps.h), the six
// shared cycles, and the calibrations `hevcal calibrate` finds for each with its defaults,
// checked in under tests/sim/golden/ and searched anew only with
// HEVCAL_REGENERATE_GOLDEN=1.
#ifndef HEVCAL_TESTS_SIM_STRATEGY_FIXTURE_H_
#define HEVCAL_TESTS_SIM_STRATEGY_FIXTURE_H_

#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/synthetic_maps.h"
#include "server/codec/calibration_json.h"
#include "server/codec/schedule_json.h"
#include "server/optimize/calibrate_json.h"
#include "server/optimize/strategy_calibration.h"
#include "tests/sim/sim_fixture.h"

namespace hevcal::testing {

inline std::string GoldenPath(const std::string& name) {
  return std::string(HEVCAL_SOURCE_DIR) + "/tests/sim/golden/" + name;
}

struct StrategyVehicle {
  std::string key;  // "demo" | "compact": names the checked-in calibration
  std::shared_ptr<const Vehicle> vehicle;
};

inline std::shared_ptr<const Vehicle> CompactVehicle() {
  static const std::shared_ptr<const Vehicle> kVehicle = [] {
    auto spec = SyntheticCompactVehicle();
    if (!spec.ok()) throw std::runtime_error(spec.status().ToString());
    auto v = Vehicle::Create(std::move(spec).value());
    if (!v.ok()) throw std::runtime_error(v.status().ToString());
    return std::make_shared<const Vehicle>(std::move(v).value());
  }();
  return kVehicle;
}

inline std::vector<StrategyVehicle> StrategyVehicles() { return {{"demo", DemoVehicle()}, {"compact", CompactVehicle()}}; }

// A shared cycle by name (a built-in composite laid out), as the comparison takes it.
inline ReadyCycle SharedReadyCycle(const std::string& name) {
  if (BuiltInComposite(name)) return CompositeReadyCycle(name, SharedComposite(name));
  return PlainReadyCycle(SharedCycle(name));
}

// eec2, udds, hwfet, us06, sc03, nycc.
inline const std::vector<ReadyCycle>& SharedStrategyCycles() {
  static const std::vector<ReadyCycle> kCycles = [] {
    std::vector<ReadyCycle> c;
    for (const char* name : {"eec2", "udds", "hwfet", "us06", "sc03", "nycc"}) c.push_back(SharedReadyCycle(name));
    return c;
  }();
  return kCycles;
}

// The spec `hevcal calibrate --vehicle V --out CAL.json` runs.
inline optimize::CalibrateSpec DefaultCalibrateSpec(const std::shared_ptr<const Vehicle>& vehicle) {
  optimize::CalibrateSpec spec;
  spec.vehicle = vehicle;
  for (const char* name : {"udds", "hwfet", "us06", "eec2"}) spec.cycles.push_back(SharedReadyCycle(name));
  return spec;
}

// The checked-in calibration of `v` (searched and rewritten when regenerating, once per
// process).
inline Calibration CalibratedCalibration(const StrategyVehicle& v) {
  static std::mutex mu;
  static std::map<std::string, Calibration> cache;
  std::lock_guard<std::mutex> lock(mu);
  if (auto it = cache.find(v.key); it != cache.end()) return it->second;
  const std::string path = GoldenPath("calibrated_" + v.key + "_calibration.json");
  if (RegeneratingCalibrations()) {
    const optimize::CalibrateSpec spec = DefaultCalibrateSpec(v.vehicle);
    auto r = optimize::CalibrateStrategy(spec);
    if (!r.ok()) throw std::runtime_error(r.status().ToString());
    Calibration c = r->calibration;
    c.name = v.vehicle->spec().name + "-" + spec.strategy + "-calibrated";
    std::ofstream(path) << codec::CalibrationToJson(c, optimize::CalibratedSource(*r, spec, v.vehicle->spec().name),
                                                   codec::GenerationParamsToJson(r->generation))
                               .dump(1)
                        << "\n";
  }
  std::ifstream in(path);
  if (!in) throw std::runtime_error("missing " + path + " (run once with HEVCAL_REGENERATE_GOLDEN=1)");
  auto doc = codec::CalibrationDocumentFromJson(nlohmann::json::parse(in));
  if (!doc.ok()) throw std::runtime_error(path + ": " + doc.status().ToString());
  cache[v.key] = doc->calibration;
  return doc->calibration;
}

}  // namespace hevcal::testing

#endif  // HEVCAL_TESTS_SIM_STRATEGY_FIXTURE_H_
