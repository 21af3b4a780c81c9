// P3 parallel hybrid vehicle: road load, transmission, final drive, the motor on the
// transmission output shaft, and its three component models (MODEL.md §1–2).
//
// Kinematics: ω_w = v / r_w, ω_e = ω_w·FD·G_k, ω_m = ω_w·FD·k_m.
//
// Torque balance. hevcal balances torque at the transmission output shaft, where the P3
// motor sits, and applies each efficiency in the direction power flows through it:
//   engine → output   T_E·G_k·η_k                (the engine never absorbs power here)
//   motor → output    T_m·k_m·η_km  when motoring, T_m·k_m/η_km when generating
//   output → wheels   T_out·FD·η_FD when T_out ≥ 0, T_out·FD/η_FD when T_out < 0
// For every case with net traction (T_out ≥ 0) this is exactly MODEL.md §1's referral of
// each torque to the wheels (including charging while driving: T_m·k_m·FD·η_FD/η_km), so
// the schedule search is unchanged. It differs only in regenerative braking, where
// MODEL.md's product would multiply by η_FD for power that flows *from* the wheels and so
// create energy; here that power is divided by η_FD, and energy balances.
//
// Launch: in gear 1 below the engine's min speed the launch device slips; the engine turns
// at min_rpm (EngineEvalSpeed) and its torque passes through; the slip power is a loss.
//
// Immutable after Create(); safe to share across threads.
#ifndef HEVCAL_CORE_VEHICLE_H_
#define HEVCAL_CORE_VEHICLE_H_

#include <optional>
#include <string>
#include <vector>

#include "core/battery.h"
#include "core/engine.h"
#include "core/motor.h"
#include "core/status.h"

namespace hevcal {

struct VehicleSpec {
  std::string name;
  std::string description;
  double mass_kg = 0.0;                          // test mass
  std::optional<double> rotating_mass_kg;        // default 3 % of mass_kg
  // Road load: dynamometer coefficients (all three; they replace cd/A/crr when given) ...
  std::optional<double> f0_n;
  std::optional<double> f1_n_per_mps;
  std::optional<double> f2_n_per_mps2;
  // ... or aerodynamic drag and rolling resistance.
  std::optional<double> cd;
  std::optional<double> frontal_area_m2;
  std::optional<double> crr;
  double air_density_kg_per_m3 = 1.2;            // JSON air_density
  double wheel_radius_m = 0.0;
  double aux_power_w = 0.0;                      // electrical accessories, from the battery
  std::vector<double> gear_ratios;               // K gears, 1st first
  std::vector<double> gear_efficiency;           // K; empty = all 1
  double final_drive = 0.0;
  double final_drive_efficiency = 1.0;
  double motor_ratio = 1.0;                      // k_m, motor speed / output shaft speed
  double motor_ratio_efficiency = 1.0;           // η_km
  EngineSpec engine;
  MotorSpec motor;
  BatterySpec battery;
};

class Vehicle {
 public:
  static Result<Vehicle> Create(VehicleSpec spec);
  Vehicle() = default;

  const EngineModel& engine() const { return engine_; }
  const MotorModel& motor() const { return motor_; }
  const BatteryModel& battery() const { return battery_; }
  const VehicleSpec& spec() const { return spec_; }  // maps inside are as given to Create

  int gear_count() const { return static_cast<int>(spec_.gear_ratios.size()); }
  double gear_ratio(int k) const { return spec_.gear_ratios[static_cast<size_t>(k - 1)]; }  // k = 1..K
  double gear_efficiency(int k) const { return gear_eff_[static_cast<size_t>(k - 1)]; }
  double final_drive() const { return spec_.final_drive; }
  double final_drive_efficiency() const { return spec_.final_drive_efficiency; }
  double motor_ratio() const { return spec_.motor_ratio; }
  double motor_ratio_efficiency() const { return spec_.motor_ratio_efficiency; }
  double wheel_radius_m() const { return spec_.wheel_radius_m; }
  double mass_kg() const { return spec_.mass_kg; }
  double rotating_mass_kg() const { return rotating_mass_kg_; }
  double effective_mass_kg() const { return spec_.mass_kg + rotating_mass_kg_; }
  double aux_power_w() const { return spec_.aux_power_w; }

  // Road-load force without inertia (N) at speed v (m/s): F0 + F1·v + F2·v², or
  // ½·ρ·Cd·A·v² + m·g·Crr; 0 at standstill.
  double RoadLoadForce(double v) const;
  // Tractive force the trace needs: road load + (m + m_rot)·a.
  double TractiveForce(double v, double a) const { return RoadLoadForce(v) + effective_mass_kg() * a; }

  double WheelSpeed(double v) const { return v / spec_.wheel_radius_m; }
  double OutputShaftSpeed(double v) const { return WheelSpeed(v) * spec_.final_drive; }
  double EngineSpeed(double v, int k) const { return OutputShaftSpeed(v) * gear_ratio(k); }
  double MotorSpeed(double v) const { return OutputShaftSpeed(v) * spec_.motor_ratio; }
  // V_S of MODEL.md §3: min ≤ ω_e ≤ max; gear 1 is valid at any speed with ω_e ≤ max.
  bool EngineSpeedValid(double v, int k) const;
  // The speed the engine turns at in gear k: min_rpm in gear 1 below it (launch slip).
  double EngineEvalSpeed(double v, int k) const;
  // The vehicle speed (m/s) at which gear k turns the engine at engine_radps.
  double SpeedAtEngineSpeed(double engine_radps, int k) const {
    return engine_radps * spec_.wheel_radius_m / (spec_.final_drive * gear_ratio(k));
  }

  // Torque referral (see the header comment).
  double EngineToOutput(double te, int k) const { return te * gear_ratio(k) * gear_efficiency(k); }
  double OutputToEngine(double t_out, int k) const { return t_out / (gear_ratio(k) * gear_efficiency(k)); }
  double MotorToOutput(double tm) const {
    return tm >= 0 ? tm * spec_.motor_ratio * spec_.motor_ratio_efficiency
                   : tm * spec_.motor_ratio / spec_.motor_ratio_efficiency;
  }
  double OutputToMotor(double t_out) const {
    return t_out >= 0 ? t_out / (spec_.motor_ratio * spec_.motor_ratio_efficiency)
                      : t_out * spec_.motor_ratio_efficiency / spec_.motor_ratio;
  }
  double OutputToWheel(double t_out) const {
    return t_out >= 0 ? t_out * spec_.final_drive * spec_.final_drive_efficiency
                      : t_out * spec_.final_drive / spec_.final_drive_efficiency;
  }
  double WheelToOutput(double t_w) const {
    return t_w >= 0 ? t_w / (spec_.final_drive * spec_.final_drive_efficiency)
                    : t_w * spec_.final_drive_efficiency / spec_.final_drive;
  }

  // Pedal map pieces (MODEL.md §2), wheel torques in N·m at speed v:
  // the engine's WOT torque at the wheels in gear k (0 when k is not speed-valid) ...
  double EngineWotAtWheel(double v, int k) const;
  // ... the motor's maximum torque at the wheels ...
  double MotorMaxAtWheel(double v) const { return OutputToWheel(MotorToOutput(motor_.MaxTorque(MotorSpeed(v)))); }
  // ... and T_W,max(v) = max_k EngineWotAtWheel(v, k) + MotorMaxAtWheel(v).
  double MaxWheelTorque(double v) const;
  // Driver demand T_D = APP·T_W,max(v), APP ∈ [0, 1].
  double DemandTorque(double app, double v) const { return app * MaxWheelTorque(v); }
  // Inverse pedal map: APP = clamp(T_req / T_W,max(v), 0, 1).
  double AppForTorque(double t_wheel, double v) const;

 private:
  VehicleSpec spec_;
  EngineModel engine_;
  MotorModel motor_;
  BatteryModel battery_;
  std::vector<double> gear_eff_;
  double rotating_mass_kg_ = 0.0;
};

}  // namespace hevcal

#endif  // HEVCAL_CORE_VEHICLE_H_
