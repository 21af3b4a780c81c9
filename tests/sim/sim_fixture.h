// Shared set-up of the simulation tests: the demo vehicle and the EPA cycles from the
// public data (../shared/data, never copied), generated 2-D and 3-D schedules, and
// calibrations with default torque-split parameters.
#ifndef HEVCAL_TESTS_SIM_SIM_FIXTURE_H_
#define HEVCAL_TESTS_SIM_SIM_FIXTURE_H_

#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "core/composite_cycle.h"
#include "core/drive_cycle.h"
#include "core/schedule_generator.h"
#include "core/simulator.h"
#include "core/vehicle.h"
#include "server/codec/model_json.h"
#include "tests/testing/shared_data.h"

namespace hevcal::testing {

// Whether the golden tests rewrite their tables: HEVCAL_REGENERATE_GOLDEN=1 re-runs the
// searches whose calibrations are checked in too; =tables rewrites the tables from the
// checked-in calibrations (when the yardstick changed, not the search).
inline bool Regenerating() {
  const char* regen = std::getenv("HEVCAL_REGENERATE_GOLDEN");
  return regen != nullptr && (std::string(regen) == "1" || std::string(regen) == "tables");
}
inline bool RegeneratingCalibrations() {
  const char* regen = std::getenv("HEVCAL_REGENERATE_GOLDEN");
  return regen != nullptr && std::string(regen) == "1";
}

inline std::shared_ptr<const Vehicle> DemoVehicle() {
  static const std::shared_ptr<const Vehicle> kVehicle = [] {
    auto v = codec::VehicleModelFromJson(
        nlohmann::json::parse(ReadShared("data/json/vehicles/p3-camaro-demo.json")));
    if (!v.ok()) throw std::runtime_error(v.status().ToString());
    return std::make_shared<const Vehicle>(std::move(v).value());
  }();
  return kVehicle;
}

inline DriveCycle SharedCycle(const std::string& name) {
  auto c = codec::CycleFromCsv(ReadShared("data/cycles/" + name + ".csv"), name);
  if (!c.ok()) throw std::runtime_error(c.status().ToString());
  return std::move(c).value();
}

inline Result<DriveCycle> LookupSharedCycle(const std::string& name) { return SharedCycle(name); }

inline ResolvedComposite SharedComposite(const std::string& name) {
  auto r = ResolveComposite(*BuiltInComposite(name), LookupSharedCycle);
  if (!r.ok()) throw std::runtime_error(r.status().ToString());
  return std::move(r).value();
}

inline Calibration GeneratedCalibration(bool soc_dependent) {
  auto s = GenerateSchedule(*DemoVehicle(), GenerationParams{}, soc_dependent);
  if (!s.ok()) throw std::runtime_error(s.status().ToString());
  Calibration c;
  c.name = soc_dependent ? "3d" : "2d";
  c.schedule = std::move(s).value();
  return c;
}

inline Simulator MakeSimulator(const Calibration& c) {
  auto s = Simulator::Create(DemoVehicle(), c);
  if (!s.ok()) throw std::runtime_error(s.status().ToString());
  return std::move(s).value();
}

}  // namespace hevcal::testing

#endif  // HEVCAL_TESTS_SIM_SIM_FIXTURE_H_
