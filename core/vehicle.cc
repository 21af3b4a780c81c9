#include "core/vehicle.h"

#include <algorithm>
#include <cmath>

#include "core/limits.h"
#include "core/units.h"

namespace hevcal {

Result<Vehicle> Vehicle::Create(VehicleSpec spec) {
  HEVCAL_RETURN_IF_ERROR(CheckPositive("/mass_kg", spec.mass_kg));
  if (spec.rotating_mass_kg) {
    HEVCAL_RETURN_IF_ERROR(CheckScalar("/rotating_mass_kg", *spec.rotating_mass_kg, 0, spec.mass_kg));
  }
  const bool coefficients = spec.f0_n || spec.f1_n_per_mps || spec.f2_n_per_mps2;
  if (coefficients) {
    if (!spec.f0_n) return Status::FieldError("/f0_n", "missing (f0_n, f1_n_per_mps and f2_n_per_mps2 go together)");
    if (!spec.f1_n_per_mps) return Status::FieldError("/f1_n_per_mps", "missing (f0_n, f1_n_per_mps and f2_n_per_mps2 go together)");
    if (!spec.f2_n_per_mps2) return Status::FieldError("/f2_n_per_mps2", "missing (f0_n, f1_n_per_mps and f2_n_per_mps2 go together)");
    HEVCAL_RETURN_IF_ERROR(CheckScalar("/f0_n", *spec.f0_n, 0, 1e5));
    HEVCAL_RETURN_IF_ERROR(CheckScalar("/f1_n_per_mps", *spec.f1_n_per_mps, -1e3, 1e4));
    HEVCAL_RETURN_IF_ERROR(CheckScalar("/f2_n_per_mps2", *spec.f2_n_per_mps2, 0, 1e3));
  } else {
    if (!spec.cd) return Status::FieldError("/cd", "missing (give cd, frontal_area_m2 and crr, or f0_n, f1_n_per_mps and f2_n_per_mps2)");
    if (!spec.frontal_area_m2) return Status::FieldError("/frontal_area_m2", "missing (cd, frontal_area_m2 and crr go together)");
    if (!spec.crr) return Status::FieldError("/crr", "missing (cd, frontal_area_m2 and crr go together)");
    HEVCAL_RETURN_IF_ERROR(CheckScalar("/cd", *spec.cd, 0, 5, false, true));
    HEVCAL_RETURN_IF_ERROR(CheckScalar("/frontal_area_m2", *spec.frontal_area_m2, 0, 50, false, true));
    HEVCAL_RETURN_IF_ERROR(CheckScalar("/crr", *spec.crr, 0, 1));
    HEVCAL_RETURN_IF_ERROR(CheckPositive("/air_density", spec.air_density_kg_per_m3));
  }
  HEVCAL_RETURN_IF_ERROR(CheckPositive("/wheel_radius_m", spec.wheel_radius_m));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/aux_power_w", spec.aux_power_w, 0, 1e6));
  if (spec.gear_ratios.empty()) return Status::FieldError("/gear_ratios", "needs at least one gear");
  HEVCAL_RETURN_IF_ERROR(CheckLimit("/gear_ratios", &Limits::gears, static_cast<double>(spec.gear_ratios.size())));
  HEVCAL_RETURN_IF_ERROR(CheckRange("/gear_ratios", spec.gear_ratios, 0, 1e3, false, true));
  for (size_t k = 1; k < spec.gear_ratios.size(); ++k) {
    if (!(spec.gear_ratios[k] < spec.gear_ratios[k - 1])) {
      return Status::FieldError("/gear_ratios/" + std::to_string(k),
                                "must be lower than the gear before it (1st gear first)");
    }
  }
  if (!spec.gear_efficiency.empty()) {
    if (spec.gear_efficiency.size() != spec.gear_ratios.size()) {
      return Status::FieldError("/gear_efficiency", "has " + std::to_string(spec.gear_efficiency.size()) +
                                                        " values, gear_ratios has " +
                                                        std::to_string(spec.gear_ratios.size()));
    }
    HEVCAL_RETURN_IF_ERROR(CheckRange("/gear_efficiency", spec.gear_efficiency, 0, 1, false, true));
  }
  HEVCAL_RETURN_IF_ERROR(CheckPositive("/final_drive", spec.final_drive));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/final_drive_efficiency", spec.final_drive_efficiency, 0, 1, false, true));
  HEVCAL_RETURN_IF_ERROR(CheckPositive("/motor_ratio", spec.motor_ratio));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/motor_ratio_efficiency", spec.motor_ratio_efficiency, 0, 1, false, true));

  Vehicle v;
  {
    auto engine = EngineModel::Create(spec.engine);
    if (!engine.ok()) return engine.status().Prefixed("/engine");
    v.engine_ = std::move(engine).value();
  }
  {
    auto motor = MotorModel::Create(spec.motor);
    if (!motor.ok()) return motor.status().Prefixed("/motor");
    v.motor_ = std::move(motor).value();
  }
  {
    auto battery = BatteryModel::Create(spec.battery);
    if (!battery.ok()) return battery.status().Prefixed("/battery");
    v.battery_ = std::move(battery).value();
  }
  v.gear_eff_ = spec.gear_efficiency.empty() ? std::vector<double>(spec.gear_ratios.size(), 1.0)
                                             : spec.gear_efficiency;
  v.rotating_mass_kg_ = spec.rotating_mass_kg.value_or(0.03 * spec.mass_kg);
  v.spec_ = std::move(spec);
  return v;
}

double Vehicle::RoadLoadForce(double v) const {
  if (!(v > 0)) return 0.0;
  if (spec_.f0_n) return *spec_.f0_n + *spec_.f1_n_per_mps * v + *spec_.f2_n_per_mps2 * v * v;
  return 0.5 * spec_.air_density_kg_per_m3 * *spec_.cd * *spec_.frontal_area_m2 * v * v +
         spec_.mass_kg * units::kGravityMps2 * *spec_.crr;
}

bool Vehicle::EngineSpeedValid(double v, int k) const {
  const double w = EngineSpeed(v, k);
  if (w > engine_.max_radps()) return false;
  return k == 1 || w >= engine_.min_radps();
}

double Vehicle::EngineEvalSpeed(double v, int k) const {
  const double w = EngineSpeed(v, k);
  return (k == 1 && w < engine_.min_radps()) ? engine_.min_radps() : w;
}

double Vehicle::EngineWotAtWheel(double v, int k) const {
  if (!EngineSpeedValid(v, k)) return 0.0;
  return OutputToWheel(EngineToOutput(engine_.MaxTorque(EngineEvalSpeed(v, k)), k));
}

double Vehicle::MaxWheelTorque(double v) const {
  double best = 0.0;
  for (int k = 1; k <= gear_count(); ++k) best = std::max(best, EngineWotAtWheel(v, k));
  return best + MotorMaxAtWheel(v);
}

double Vehicle::AppForTorque(double t_wheel, double v) const {
  if (!(t_wheel > 0)) return 0.0;
  const double t_max = MaxWheelTorque(v);
  if (!(t_max > 0)) return 1.0;
  return std::clamp(t_wheel / t_max, 0.0, 1.0);
}

}  // namespace hevcal
