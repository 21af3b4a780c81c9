// Synthetic vehicles for property tests: the product's synthetic demo vehicle
// (core/synthetic_maps.h) with another gear count (ratios spaced geometrically from 4.6 in
// 1st to 0.64 in top, the 8L45's spread), another battery pack and SOC window, and another
// accessory load, so that a property is checked on more than the shared vehicles.
#ifndef HEVCAL_TESTS_TESTING_SYNTHETIC_VEHICLES_H_
#define HEVCAL_TESTS_TESTING_SYNTHETIC_VEHICLES_H_

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/synthetic_maps.h"
#include "core/vehicle.h"

namespace hevcal::testing {

struct SyntheticVariant {
  int gears = 8;
  int cells_parallel = 2;       // 1: a 19.6 Ah pack with twice the resistance
  double soc_min = 0.20;
  double soc_max = 0.80;
  double aux_power_w = 500.0;
  std::string Name() const {
    return std::to_string(gears) + "-speed, " + std::to_string(cells_parallel) + "p, SOC " +
           std::to_string(static_cast<int>(std::lround(soc_min * 100))) + ".." +
           std::to_string(static_cast<int>(std::lround(soc_max * 100))) + " %, aux " +
           std::to_string(static_cast<int>(aux_power_w)) + " W";
  }
};

inline std::vector<double> GeometricRatios(int gears, double first = 4.6, double top = 0.64) {
  std::vector<double> r;
  for (int k = 0; k < gears; ++k) r.push_back(first * std::pow(top / first, static_cast<double>(k) / (gears - 1)));
  return r;
}

inline VehicleSpec SyntheticVariantSpec(const SyntheticVariant& variant) {
  auto spec = SyntheticDemoVehicle();
  if (!spec.ok()) throw std::runtime_error(spec.status().ToString());
  VehicleSpec v = std::move(spec).value();
  v.name = "synthetic " + variant.Name();
  if (variant.gears != 8) {
    v.gear_ratios = GeometricRatios(variant.gears);
    v.gear_efficiency.assign(static_cast<size_t>(variant.gears), 0.97);
  }
  SyntheticBatteryParams b;
  b.cells_parallel = variant.cells_parallel;
  b.soc_min = variant.soc_min;
  b.soc_max = variant.soc_max;
  auto battery = SyntheticBattery(b);
  if (!battery.ok()) throw std::runtime_error(battery.status().ToString());
  v.battery = std::move(battery).value();
  v.aux_power_w = variant.aux_power_w;
  return v;
}

inline Vehicle SyntheticVariantVehicle(const SyntheticVariant& variant) {
  auto v = Vehicle::Create(SyntheticVariantSpec(variant));
  if (!v.ok()) throw std::runtime_error(v.status().ToString());
  return std::move(v).value();
}

// The variants the schedule property tests run on: 4 to 10 gears with other packs, SOC
// windows and accessory loads.
inline std::vector<SyntheticVariant> FourToTenGearVariants() {
  return {SyntheticVariant{4}, SyntheticVariant{5, 1, 0.30, 0.70}, SyntheticVariant{6},
          SyntheticVariant{7, 3, 0.10, 0.90, 900}, SyntheticVariant{8}, SyntheticVariant{9, 1},
          SyntheticVariant{10, 2, 0.25, 0.75, 300}};
}
// A test name for variant `index` ("Gears7_3").
inline std::string VariantTestName(const SyntheticVariant& variant, std::size_t index) {
  return "Gears" + std::to_string(variant.gears) + "_" + std::to_string(index);
}

// The product's synthetic demo vehicle itself.
inline Vehicle SyntheticDemo() {
  auto spec = SyntheticDemoVehicle();
  if (!spec.ok()) throw std::runtime_error(spec.status().ToString());
  auto v = Vehicle::Create(std::move(spec).value());
  if (!v.ok()) throw std::runtime_error(v.status().ToString());
  return std::move(v).value();
}

}  // namespace hevcal::testing

#endif  // HEVCAL_TESTS_TESTING_SYNTHETIC_VEHICLES_H_
