// The physics of one time step of the P3 hybrid powertrain (MODEL.md §1, §5): the one
// implementation that the drive-cycle simulator and the dynamic-programming optimum
// (issue 7) both call.
//
// A step is evaluated in phases, so that what does not depend on the control is computed
// once and the candidate loop stays short:
//   Demand(v_start, v_end, dt)       the trace's needs: speeds, road load, wheel and
//                                    output-shaft torque, motor speed and its limits
//   AtGear(demand, k)                engine speed (launch slip in gear 1, idle at
//                                    standstill), WOT torque, speed validity
//   Battery(soc, dt)                 OCV and R at this SOC and the terminal-power window
//                                    allowed by the current limits, the circuit and the
//                                    SOC window over dt
//   Mechanical(d, g, T_m, engine_on) engine torque from the torque balance, fuel, motor
//                                    electrical power, battery terminal power, friction
//                                    brake torque, the engine/motor limit flags
//   Complete(d, g, b, mech)          battery current, voltage, SOC after the step, the
//                                    battery flags and every loss of the energy balance
// Evaluate() is Mechanical() followed by Complete(). All are const, pure and allocate
// nothing.
//
// Conventions and choices (MODEL.md is silent on these):
// - The step runs from v_start to v_end over dt with constant acceleration; every speed
//   inside the step (wheel, engine, motor) is taken at the mean speed (v_start+v_end)/2,
//   so wheel work F·v̄·dt equals the kinetic-energy change plus the road-load work exactly.
// - Torque balance at the transmission output shaft (see core/vehicle.h): the required
//   output torque T_out = WheelToOutput(T_W); engine on: T_E = OutputToEngine(T_out −
//   MotorToOutput(T_m)), which must lie in [0, WOT]; engine off: the engine is decoupled
//   (no drag, no fuel) and the motor alone must meet T_out.
// - Braking (T_out ≤ 0): the engine gives no torque (T_E = 0); the motor may absorb up to
//   the demand (T_out ≤ MotorToOutput(T_m) ≤ 0) and the friction brakes take the rest.
//   A motoring torque while braking is rejected.
// - An engine that is on burns the map's fuel at T_E (the map is clamped, so T_E = 0 reads
//   its lowest torque column); it turns at the gear's speed, at min_rpm in gear 1 below it
//   (launch slip, the slip power T_E·(ω_eval − ω_kinematic) is a loss), and at idle_rpm
//   at standstill, where it is decoupled. Coasting or braking in a gear above the first
//   below min_rpm, the launch device opens too: the engine idles decoupled (the gear is
//   speed-valid for that step), so the shift logic need not force downshifts while the
//   vehicle slows (core/shift_schedule.h). No deceleration fuel cut-off is modelled.
// - At standstill (mean speed 0) the motor gives no torque: only T_m = 0 is feasible.
// - Aux power (vehicle aux_power_w) is drawn from the battery terminals every step.
// - The SOC window (Battery()): the floor soc_min forbids the *motor* to discharge the
//   battery below it, never the accessories, engine-only driving or charging. The
//   largest current of a step is the one that ends it at soc_min, but never less than
//   the accessories' own current (a P3 motor cannot charge at standstill, and the
//   accessories must be served), so the SOC may dip below soc_min by the accessory load;
//   at and below the floor every candidate whose motor does not discharge (engine-only,
//   charging, regeneration, standing) stays feasible, and none has to restore the floor
//   within one step. The ceiling soc_max forbids charging above it (there the motor may
//   still generate up to the accessory load). A step flags kViolationSoc only when it
//   discharges below soc_min by more than the accessories draw, or charges above soc_max.
// - Feasibility is checked with a tolerance of 1e-6 N·m on torques and 1e-6 W on powers,
//   so an operating point placed exactly on a limit is feasible.
//
// Immutable after Create(); safe to share across threads.
#ifndef HEVCAL_CORE_POWERTRAIN_STEP_H_
#define HEVCAL_CORE_POWERTRAIN_STEP_H_

#include <cmath>
#include <cstdint>
#include <memory>
#include <string_view>

#include "core/status.h"
#include "core/table.h"
#include "core/vehicle.h"

namespace hevcal {

// Why an operating point is infeasible (bit flags).
enum StepViolation : uint32_t {
  kViolationNone = 0,
  kViolationEngineSpeed = 1u << 0,    // engine on in a gear where it over- or under-speeds
  kViolationEngineTorque = 1u << 1,   // T_E < 0 or T_E > WOT
  kViolationMotorTorque = 1u << 2,    // T_m outside the motor's limits at ω_m
  kViolationDemand = 1u << 3,         // engine off and the motor does not meet the demand,
                                      // or motoring / over-regenerating while braking
  kViolationBatteryPower = 1u << 4,   // terminal power outside the current/circuit window
  kViolationSoc = 1u << 5,            // the step would leave [soc_min, soc_max] (below
                                      // soc_min: by more than the accessories draw)
};

// What the trace needs over one step. Independent of gear and control.
struct StepDemand {
  double dt_s = 0.0;
  double v_start_mps = 0.0;
  double v_end_mps = 0.0;
  double v_mps = 0.0;                 // mean speed over the step
  double accel_mps2 = 0.0;
  double road_load_force_n = 0.0;     // F0 + F1·v + F2·v² at the mean speed (0 at rest)
  double tractive_force_n = 0.0;      // road load + (m + m_rot)·a
  double wheel_speed_radps = 0.0;
  double wheel_torque_nm = 0.0;       // T_W the trace needs
  double output_speed_radps = 0.0;    // transmission output shaft
  double output_torque_nm = 0.0;      // required at the output shaft
  double motor_speed_radps = 0.0;
  double motor_min_torque_nm = 0.0;   // generating limit at ω_m (≤ 0)
  double motor_max_torque_nm = 0.0;   // motoring limit at ω_m (≥ 0)
  Axis::Cell motor_speed_cell;        // ω_m on the motor map's speed axis
  bool moving = false;                // mean speed > 0
  bool traction = false;              // output_torque_nm > 0
};

// The engine side of a step in one gear. Independent of the control.
struct GearPoint {
  int gear = 1;
  bool engine_speed_valid = false;      // the engine may run (V_S of MODEL.md §3, or
                                        // decoupled below min_rpm outside traction)
  double engine_speed_radps = 0.0;      // speed when on: gear speed, min_rpm in launch slip,
                                        // idle_rpm at standstill and when decoupled
  double engine_kinematic_speed_radps = 0.0;  // output speed × G_k
  double engine_max_torque_nm = 0.0;    // WOT at engine_speed_radps
  double engine_to_output = 0.0;        // G_k·η_k
  Axis::Cell engine_speed_cell;         // engine_speed_radps on the engine map's axis
};

// The battery at the start of a step.
struct BatteryPoint {
  double soc = 0.0;
  double ocv_v = 0.0;
  double r_discharge_ohm = 0.0;
  double r_charge_ohm = 0.0;
  double min_current_a = 0.0;         // most negative allowed (charge limit, SOC max)
  double max_current_a = 0.0;         // largest allowed (discharge limit, circuit, SOC min
                                      // but never below accessory_current_a)
  double accessory_current_a = 0.0;   // the accessory load's current (always allowed)
  double min_power_w = 0.0;           // terminal power at min_current_a (≤ 0)
  double max_power_w = 0.0;           // terminal power at max_current_a
};

// The battery-independent part of an operating point.
struct MechanicalPoint {
  uint32_t violations = kViolationNone;
  bool engine_on = false;
  double engine_speed_radps = 0.0;    // 0 when off
  double engine_torque_nm = 0.0;
  double fuel_gps = 0.0;
  double motor_torque_nm = 0.0;
  double motor_electrical_w = 0.0;    // DC side, positive = drawn (Eq 5–6)
  double battery_power_w = 0.0;       // terminal: motor electrical + aux
  double output_torque_nm = 0.0;      // what the powertrain delivers at the output shaft
  double friction_wheel_torque_nm = 0.0;  // ≤ 0, at the wheels
  bool feasible() const { return violations == kViolationNone; }
};

// A complete operating point: mechanical part, battery and the energy-balance terms
// (all powers in W, averaged over the step).
struct StepOutcome {
  MechanicalPoint mech;
  uint32_t violations = kViolationNone;  // mech.violations plus the battery's
  double battery_current_a = 0.0;        // positive = discharge
  double battery_voltage_v = 0.0;
  double soc_start = 0.0;
  double soc_end = 0.0;
  double wheel_torque_nm = 0.0;          // delivered at the wheels, friction included
  double fuel_power_w = 0.0;             // ṁ_f·LHV
  double engine_power_w = 0.0;           // T_E·ω_e at the crank
  double engine_loss_w = 0.0;            // fuel power − engine power
  double launch_slip_loss_w = 0.0;       // T_E·(ω_e − ω_kinematic), gear 1 launch
  double gearbox_loss_w = 0.0;
  double motor_mechanical_w = 0.0;       // T_m·ω_m
  double motor_loss_w = 0.0;             // P_el − T_m·ω_m (≥ 0)
  double motor_ratio_loss_w = 0.0;
  double final_drive_loss_w = 0.0;
  double battery_chemical_w = 0.0;       // OCV·I
  double battery_loss_w = 0.0;           // I²·R
  double aux_w = 0.0;
  double friction_brake_w = 0.0;         // ≥ 0, absorbed by the friction brakes
  double wheel_power_w = 0.0;            // T_W·ω_W (negative when braking)
  bool feasible() const { return violations == kViolationNone; }
};

// What the powertrain does in a step (the time series' "mode" column).
enum class StepMode : uint8_t {
  kStop,     // standing still
  kEv,       // engine off, motor drives
  kEngine,   // engine drives alone
  kAssist,   // engine and motor drive
  kCharge,   // engine drives and charges through the motor
  kRegen,    // braking or coasting, the motor regenerates
  kBrake,    // braking or coasting without regeneration
};
std::string_view StepModeName(StepMode mode);  // "stop", "ev", "engine", ...
StepMode ClassifyMode(const StepDemand& d, const MechanicalPoint& m);

class Powertrain {
 public:
  static Result<Powertrain> Create(std::shared_ptr<const Vehicle> vehicle);
  static Result<Powertrain> Create(Vehicle vehicle);
  Powertrain() = default;

  const Vehicle& vehicle() const { return *vehicle_; }
  const std::shared_ptr<const Vehicle>& vehicle_ptr() const { return vehicle_; }

  StepDemand Demand(double v_start_mps, double v_end_mps, double dt_s) const;
  GearPoint AtGear(const StepDemand& d, int gear) const;
  BatteryPoint Battery(double soc, double dt_s) const;

  MechanicalPoint Mechanical(const StepDemand& d, const GearPoint& g, double motor_torque_nm,
                             bool engine_on) const;
  // The engine-off operating point: the motor alone meets the demand (in braking it
  // regenerates what it may; see RegenTorque).
  MechanicalPoint EngineOff(const StepDemand& d, const BatteryPoint& b) const;
  StepOutcome Complete(const StepDemand& d, const GearPoint& g, const BatteryPoint& b,
                       const MechanicalPoint& m) const;
  StepOutcome Evaluate(const StepDemand& d, const GearPoint& g, const BatteryPoint& b,
                       double motor_torque_nm, bool engine_on) const {
    return Complete(d, g, b, Mechanical(d, g, motor_torque_nm, engine_on));
  }

  // The battery's terminal-power window check of a mechanical point (no square root).
  static bool BatteryPowerFeasible(const BatteryPoint& b, double battery_power_w) {
    return battery_power_w >= b.min_power_w - kPowerTolW && battery_power_w <= b.max_power_w + kPowerTolW;
  }
  // Battery current for a terminal power (A, positive = discharge); the circuit's
  // maximum-power current when the power is beyond the circuit. Inline: the DP (core/dp.h)
  // calls it once per operating point and SOC grid point.
  static double CurrentForPower(const BatteryPoint& b, double battery_power_w) {
    const double r = battery_power_w > 0 ? b.r_discharge_ohm : b.r_charge_ohm;
    const double disc = b.ocv_v * b.ocv_v - 4.0 * r * battery_power_w;
    if (disc < 0) return b.ocv_v / (2.0 * r);
    return 2.0 * battery_power_w / (b.ocv_v + std::sqrt(disc));
  }
  // The SOC at the end of a step of dt_s that draws battery_power_w at the terminals from
  // state b: what Complete() computes, without the rest of the outcome (for the DP, which
  // needs only SOC' for many SOCs; feasibility is BatteryPowerFeasible()).
  double SocAfter(const BatteryPoint& b, double battery_power_w, double dt_s) const {
    return b.soc - CurrentForPower(b, battery_power_w) * dt_s / capacity_as_;
  }

  // Motor electrical power (W) at the demand's motor speed for shaft torque t (Eq 5–6).
  double MotorElectricalPower(const StepDemand& d, double motor_torque_nm) const;
  // The motor torque at ω_m whose battery terminal power (electrical + aux) equals p_w,
  // clamped to the motor's limits at ω_m (bisection; for limits, not the candidate loop).
  double MotorTorqueForBatteryPower(const StepDemand& d, double battery_power_w) const;
  // Braking: the motor torque that regenerates as much of the demand as the motor's
  // generating limit and the battery's window allow (0 when not braking or at rest).
  double RegenTorque(const StepDemand& d, const BatteryPoint& b) const;
  // The largest output-shaft torque the powertrain can deliver in gear g from the battery
  // state b (engine at WOT when speed-valid, motor at the lower of its limit and the
  // battery window), with the motor torque that gives it.
  struct MaxDelivery {
    double output_torque_nm = 0.0;
    double motor_torque_nm = 0.0;
    bool engine_on = false;
  };
  MaxDelivery MaxOutput(const StepDemand& d, const GearPoint& g, const BatteryPoint& b) const;
  // The same in two parts: the motor's (the same in every gear: the motor is after the
  // transmission), then a gear's with the engine added — what the kickdown's look at three
  // gears needs without solving the battery's limit three times.
  MaxDelivery MaxMotorOutput(const StepDemand& d, const BatteryPoint& b) const;
  static MaxDelivery WithEngine(MaxDelivery motor, const GearPoint& g) {
    if (g.engine_speed_valid) {
      motor.engine_on = true;
      motor.output_torque_nm += g.engine_max_torque_nm * g.engine_to_output;
    }
    return motor;
  }

  // The i-th of n motor-torque candidates evenly spaced between the limits at ω_m.
  static double CandidateTorque(const StepDemand& d, int i, int n) {
    if (n <= 1) return 0.0;
    return d.motor_min_torque_nm +
           (d.motor_max_torque_nm - d.motor_min_torque_nm) * static_cast<double>(i) / static_cast<double>(n - 1);
  }

  static constexpr double kTorqueTolNm = 1e-6;
  static constexpr double kPowerTolW = 1e-6;

 private:
  std::shared_ptr<const Vehicle> vehicle_;
  double inv_wheel_radius_ = 0.0;
  double final_drive_ = 0.0;
  double fd_eff_ = 1.0;
  double motor_ratio_ = 1.0;
  double km_eff_ = 1.0;
  double effective_mass_kg_ = 0.0;
  double aux_w_ = 0.0;
  double lhv_j_per_g_ = 0.0;
  double capacity_as_ = 0.0;
};

}  // namespace hevcal

#endif  // HEVCAL_CORE_POWERTRAIN_STEP_H_
