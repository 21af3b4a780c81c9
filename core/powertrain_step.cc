#include "core/powertrain_step.h"

#include <algorithm>
#include <cmath>

namespace hevcal {

std::string_view StepModeName(StepMode mode) {
  switch (mode) {
    case StepMode::kStop: return "stop";
    case StepMode::kEv: return "ev";
    case StepMode::kEngine: return "engine";
    case StepMode::kAssist: return "assist";
    case StepMode::kCharge: return "charge";
    case StepMode::kRegen: return "regen";
    case StepMode::kBrake: return "brake";
  }
  return "stop";
}

StepMode ClassifyMode(const StepDemand& d, const MechanicalPoint& m) {
  constexpr double kSmallNm = 1e-3;
  if (!d.moving) return StepMode::kStop;
  if (!d.traction) return m.motor_torque_nm < -kSmallNm ? StepMode::kRegen : StepMode::kBrake;
  if (!m.engine_on) return StepMode::kEv;
  if (m.motor_torque_nm > kSmallNm) return StepMode::kAssist;
  if (m.motor_torque_nm < -kSmallNm) return StepMode::kCharge;
  return StepMode::kEngine;
}

Result<Powertrain> Powertrain::Create(Vehicle vehicle) {
  return Create(std::make_shared<const Vehicle>(std::move(vehicle)));
}

Result<Powertrain> Powertrain::Create(std::shared_ptr<const Vehicle> vehicle) {
  if (!vehicle) return Status::InvalidArgument("powertrain needs a vehicle");
  Powertrain p;
  p.vehicle_ = std::move(vehicle);
  const Vehicle& v = *p.vehicle_;
  p.inv_wheel_radius_ = 1.0 / v.wheel_radius_m();
  p.final_drive_ = v.final_drive();
  p.fd_eff_ = v.final_drive_efficiency();
  p.motor_ratio_ = v.motor_ratio();
  p.km_eff_ = v.motor_ratio_efficiency();
  p.effective_mass_kg_ = v.effective_mass_kg();
  p.aux_w_ = v.aux_power_w();
  p.lhv_j_per_g_ = v.engine().lhv_j_per_g();
  p.capacity_as_ = v.battery().capacity_as();
  return p;
}

StepDemand Powertrain::Demand(double v_start_mps, double v_end_mps, double dt_s) const {
  const Vehicle& veh = *vehicle_;
  StepDemand d;
  d.dt_s = dt_s;
  d.v_start_mps = v_start_mps;
  d.v_end_mps = v_end_mps;
  d.v_mps = 0.5 * (v_start_mps + v_end_mps);
  d.accel_mps2 = (v_end_mps - v_start_mps) / dt_s;
  d.moving = d.v_mps > 0.0;
  d.road_load_force_n = veh.RoadLoadForce(d.v_mps);
  d.tractive_force_n = d.road_load_force_n + effective_mass_kg_ * d.accel_mps2;
  d.wheel_speed_radps = d.v_mps * inv_wheel_radius_;
  d.wheel_torque_nm = d.tractive_force_n * veh.wheel_radius_m();
  d.output_torque_nm = veh.WheelToOutput(d.wheel_torque_nm);
  d.output_speed_radps = d.wheel_speed_radps * final_drive_;
  d.motor_speed_radps = d.output_speed_radps * motor_ratio_;
  if (d.moving) {
    d.motor_min_torque_nm = veh.motor().MinTorque(d.motor_speed_radps);
    d.motor_max_torque_nm = veh.motor().MaxTorque(d.motor_speed_radps);
  }
  d.motor_speed_cell = veh.motor().efficiency_table().x().Locate(d.motor_speed_radps);
  d.traction = d.moving && d.output_torque_nm > 0.0;
  return d;
}

GearPoint Powertrain::AtGear(const StepDemand& d, int gear) const {
  const Vehicle& veh = *vehicle_;
  const EngineModel& e = veh.engine();
  GearPoint g;
  g.gear = gear;
  g.engine_to_output = veh.gear_ratio(gear) * veh.gear_efficiency(gear);
  if (d.moving) {
    g.engine_kinematic_speed_radps = d.output_speed_radps * veh.gear_ratio(gear);
    g.engine_speed_valid = veh.EngineSpeedValid(d.v_mps, gear);
    g.engine_speed_radps = veh.EngineEvalSpeed(d.v_mps, gear);
    if (!g.engine_speed_valid && !d.traction && g.engine_kinematic_speed_radps < e.min_radps()) {
      // Coasting or braking below min_rpm above gear 1: the launch device opens and the
      // engine idles decoupled, as at standstill.
      g.engine_speed_valid = true;
      g.engine_speed_radps = e.idle_radps();
    }
  } else {
    g.engine_speed_valid = true;  // decoupled, idling
    g.engine_speed_radps = e.idle_radps();
  }
  g.engine_speed_cell = e.speed_axis().Locate(g.engine_speed_radps);
  g.engine_max_torque_nm = e.MaxTorque(g.engine_speed_cell);
  return g;
}

BatteryPoint Powertrain::Battery(double soc, double dt_s) const {
  const BatteryModel& bat = vehicle_->battery();
  BatteryPoint b;
  b.soc = soc;
  b.ocv_v = bat.Ocv(soc);
  b.r_discharge_ohm = bat.RDischarge(soc);
  b.r_charge_ohm = bat.RCharge(soc);
  const double soc_room_down_a = std::max(0.0, soc - bat.soc_min()) * capacity_as_ / dt_s;
  const double soc_room_up_a = std::max(0.0, bat.soc_max() - soc) * capacity_as_ / dt_s;
  // The floor limits the motor, not the accessories (see the header comment).
  b.accessory_current_a = CurrentForPower(b, aux_w_);
  b.max_current_a = std::min({bat.max_discharge_a(), b.ocv_v / (2.0 * b.r_discharge_ohm),
                              std::max(soc_room_down_a, b.accessory_current_a)});
  b.min_current_a = -std::min(bat.max_charge_a(), soc_room_up_a);
  auto power = [&](double i) { return (b.ocv_v - i * (i > 0 ? b.r_discharge_ohm : b.r_charge_ohm)) * i; };
  b.max_power_w = power(b.max_current_a);
  b.min_power_w = power(b.min_current_a);
  return b;
}

double Powertrain::MotorElectricalPower(const StepDemand& d, double motor_torque_nm) const {
  const Table2D& eff = vehicle_->motor().efficiency_table();
  const double p = motor_torque_nm * d.motor_speed_radps;
  const double eta = eff.Eval(d.motor_speed_cell, eff.y().Locate(motor_torque_nm));
  return p >= 0 ? p / eta : p * eta;
}

double Powertrain::MotorTorqueForBatteryPower(const StepDemand& d, double battery_power_w) const {
  if (!d.moving) return 0.0;
  return vehicle_->motor().TorqueForElectricalPower(d.motor_speed_radps, battery_power_w - aux_w_);
}

MechanicalPoint Powertrain::Mechanical(const StepDemand& d, const GearPoint& g, double motor_torque_nm,
                                       bool engine_on) const {
  const Vehicle& veh = *vehicle_;
  MechanicalPoint m;
  m.engine_on = engine_on;
  m.motor_torque_nm = motor_torque_nm;
  uint32_t viol = kViolationNone;
  if (motor_torque_nm < d.motor_min_torque_nm - kTorqueTolNm ||
      motor_torque_nm > d.motor_max_torque_nm + kTorqueTolNm) {
    viol |= kViolationMotorTorque;
  }
  const double out_m = veh.MotorToOutput(motor_torque_nm);
  double te = 0.0;
  if (d.traction) {
    if (engine_on) {
      te = (d.output_torque_nm - out_m) / g.engine_to_output;
      if (!g.engine_speed_valid) viol |= kViolationEngineSpeed;
      if (te < -kTorqueTolNm || te > g.engine_max_torque_nm + kTorqueTolNm) viol |= kViolationEngineTorque;
      m.output_torque_nm = d.output_torque_nm;
    } else {
      const double tol = kTorqueTolNm * std::max(1.0, std::abs(d.output_torque_nm));
      if (std::abs(out_m - d.output_torque_nm) > tol) viol |= kViolationDemand;
      m.output_torque_nm = out_m;
    }
  } else {
    // Braking, coasting or standing: the engine gives nothing; the motor may absorb up to
    // the demand and the friction brakes take the rest.
    if (engine_on && d.moving && !g.engine_speed_valid) viol |= kViolationEngineSpeed;
    if (out_m > kTorqueTolNm) viol |= kViolationDemand;
    if (out_m < d.output_torque_nm - kTorqueTolNm) viol |= kViolationDemand;
    m.output_torque_nm = out_m;
    m.friction_wheel_torque_nm = std::min(0.0, d.wheel_torque_nm - veh.OutputToWheel(out_m));
  }
  m.engine_torque_nm = te;
  if (engine_on) {
    const EngineModel& e = veh.engine();
    m.engine_speed_radps = g.engine_speed_radps;
    m.fuel_gps = e.FuelRate(g.engine_speed_cell, e.torque_axis().Locate(te));
  }
  m.motor_electrical_w = d.moving ? MotorElectricalPower(d, motor_torque_nm) : 0.0;
  m.battery_power_w = m.motor_electrical_w + aux_w_;
  m.violations = viol;
  return m;
}

double Powertrain::RegenTorque(const StepDemand& d, const BatteryPoint& b) const {
  if (!d.moving || d.traction) return 0.0;
  double tm = std::max(vehicle_->OutputToMotor(d.output_torque_nm), d.motor_min_torque_nm);
  tm = std::min(tm, 0.0);
  if (MotorElectricalPower(d, tm) + aux_w_ < b.min_power_w - kPowerTolW) {
    tm = std::clamp(MotorTorqueForBatteryPower(d, b.min_power_w), tm, 0.0);
  }
  return tm;
}

MechanicalPoint Powertrain::EngineOff(const StepDemand& d, const BatteryPoint& b) const {
  const double tm = d.traction ? vehicle_->OutputToMotor(d.output_torque_nm) : RegenTorque(d, b);
  static const GearPoint kUnused;
  return Mechanical(d, kUnused, tm, false);
}

Powertrain::MaxDelivery Powertrain::MaxMotorOutput(const StepDemand& d, const BatteryPoint& b) const {
  MaxDelivery out;
  if (!d.moving) return out;
  double tm = d.motor_max_torque_nm;
  if (MotorElectricalPower(d, tm) + aux_w_ > b.max_power_w + kPowerTolW) {
    tm = std::clamp(MotorTorqueForBatteryPower(d, b.max_power_w), d.motor_min_torque_nm, d.motor_max_torque_nm);
  }
  out.motor_torque_nm = tm;
  out.output_torque_nm = vehicle_->MotorToOutput(tm);
  return out;
}

Powertrain::MaxDelivery Powertrain::MaxOutput(const StepDemand& d, const GearPoint& g,
                                              const BatteryPoint& b) const {
  if (!d.moving) return MaxDelivery{};
  return WithEngine(MaxMotorOutput(d, b), g);
}

StepOutcome Powertrain::Complete(const StepDemand& d, const GearPoint& g, const BatteryPoint& b,
                                 const MechanicalPoint& m) const {
  const Vehicle& veh = *vehicle_;
  const BatteryModel& bat = veh.battery();
  StepOutcome o;
  o.mech = m;
  uint32_t viol = m.violations;

  const double p = m.battery_power_w;
  const double r = p > 0 ? b.r_discharge_ohm : b.r_charge_ohm;
  const double disc = b.ocv_v * b.ocv_v - 4.0 * r * p;
  double i;
  if (disc < 0) {
    viol |= kViolationBatteryPower;
    i = b.ocv_v / (2.0 * r);
  } else {
    i = 2.0 * p / (b.ocv_v + std::sqrt(disc));
  }
  if (i > bat.max_discharge_a() + 1e-9 || i < -bat.max_charge_a() - 1e-9) viol |= kViolationBatteryPower;
  o.battery_current_a = i;
  o.battery_voltage_v = b.ocv_v - i * r;
  o.soc_start = b.soc;
  o.soc_end = b.soc - i * d.dt_s / capacity_as_;
  const double floor_current_a = std::max((b.soc - bat.soc_min()) * capacity_as_ / d.dt_s, b.accessory_current_a);
  if ((i > 0 && o.soc_end < bat.soc_min() - 1e-12 && i > floor_current_a + 1e-9) ||
      (i < 0 && o.soc_end > bat.soc_max() + 1e-12)) {
    viol |= kViolationSoc;
  }
  o.violations = viol;

  o.battery_chemical_w = b.ocv_v * i;
  o.battery_loss_w = i * i * r;
  o.aux_w = aux_w_;
  o.fuel_power_w = m.fuel_gps * lhv_j_per_g_;
  const double te = m.engine_on ? m.engine_torque_nm : 0.0;
  o.engine_power_w = te * m.engine_speed_radps;
  o.engine_loss_w = o.fuel_power_w - o.engine_power_w;
  const double engine_out = te * g.engine_to_output;  // at the output shaft
  if (d.moving && m.engine_on) {
    o.launch_slip_loss_w = te * (m.engine_speed_radps - g.engine_kinematic_speed_radps);
    o.gearbox_loss_w = te * g.engine_kinematic_speed_radps - engine_out * d.output_speed_radps;
  }
  o.motor_mechanical_w = m.motor_torque_nm * d.motor_speed_radps;
  o.motor_loss_w = m.motor_electrical_w - o.motor_mechanical_w;
  const double motor_out = veh.MotorToOutput(m.motor_torque_nm);
  o.motor_ratio_loss_w = o.motor_mechanical_w - motor_out * d.output_speed_radps;
  const double t_out = engine_out + motor_out;
  const double wheel_pt = veh.OutputToWheel(t_out);
  o.final_drive_loss_w = t_out * d.output_speed_radps - wheel_pt * d.wheel_speed_radps;
  o.wheel_torque_nm = wheel_pt + m.friction_wheel_torque_nm;
  o.friction_brake_w = -m.friction_wheel_torque_nm * d.wheel_speed_radps;
  o.wheel_power_w = o.wheel_torque_nm * d.wheel_speed_radps;
  return o;
}

}  // namespace hevcal
