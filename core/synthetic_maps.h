// Synthetic component maps from a few physical parameters, so that the product can seed a
// demo and an engineer can study a component before measured maps exist. Each builder
// returns the core Spec struct (validated by its model's Create), on a regular grid.
//
// SI engine (Willans line with friction and pumping mean effective pressures):
//   BMEP = 4π·T / V_d; FMEP(n) = f0 + f1·(n/1000) + f2·(n/1000)² bar;
//   PMEP = p_pump·(1 − T/T_wot(n)) bar (throttling, gone at WOT);
//   indicated efficiency η_i(n) = η_i,max·(1 − h·(n_h/n)^0.5)·(1 − s·(n/n_max)²) (heat
//   loss at low speed, shorter combustion time at high speed); enrichment near WOT
//   (component protection) multiplies the fuel by 1 + e·ramp(load; l_e..1)·(1 + n/n_max)/2;
//   fuel power = (BMEP + FMEP + PMEP)·V_d·n/(4π) / η_i, fuel = fuel power / LHV.
//   WOT torque: a quadratic rise from 0.8·T_peak at idle to T_peak at peak_torque_rpm,
//   then a quadratic fall that meets peak power at peak_power_rpm.
//   The defaults give the shape of a modern port-injected SI engine: a peak-efficiency
//   island of about 34–36 % near 2000–3000 rpm at 70–90 % load.
// PM motor + inverter: torque limit T_peak up to the base speed, P_peak/ω above it (field
//   weakening); losses P_loss = k_cu·T²·(1 + c_fw·max(0, ω/ω_b − 1)) (copper, with the extra
//   field-weakening current) + k_fe·ω^1.5 (iron: hysteresis and eddy currents) + k_m·ω²
//   (bearings and windage) + P_0 (inverter); the loss coefficients are set from fractions
//   of the peak power so that they scale with the machine. Efficiency
//   η = Tω/(Tω + P_loss) motoring and 1 − P_loss/|Tω| generating, clamped to [0.5, 0.98];
//   the zero-speed row and zero-torque column, where η is undefined, copy their neighbours
//   (as ADVISOR's maps do).
// Li-ion pack: N_s cells in series, N_p in parallel: OCV_pack = N_s·OCV_cell(SOC),
//   R_pack = R_cell(SOC)·N_s/N_p with R_cell rising at low SOC, Ah_pack = N_p·Ah_cell,
//   nominal voltage = OCV_pack at 50 % SOC, current limits from C-rates.
//
// Free functions; thread-safe.
#ifndef HEVCAL_CORE_SYNTHETIC_MAPS_H_
#define HEVCAL_CORE_SYNTHETIC_MAPS_H_

#include <string>
#include <vector>

#include "core/battery.h"
#include "core/engine.h"
#include "core/motor.h"
#include "core/status.h"
#include "core/vehicle.h"

namespace hevcal {

// Plain data; thread-compatible.
struct SyntheticEngineParams {
  std::string name = "synthetic-si-2p4l";
  double displacement_l = 2.4;          // swept volume, L
  double peak_torque_nm = 233.0;        // N·m (GM 2.4 L LEA: 172 lb·ft)
  double peak_torque_rpm = 4900.0;      // rpm
  double peak_power_w = 136000.0;       // W (LEA: 182 hp)
  double peak_power_rpm = 6700.0;       // rpm
  double idle_rpm = 800.0;              // rpm
  double min_rpm = 1000.0;              // lowest driving speed, rpm
  double max_rpm = 7000.0;              // rpm
  double speed_step_rpm = 250.0;        // map grid step, rpm (grid from 500 rpm to max_rpm)
  int torque_points = 16;               // map grid: 0 .. 1.05·peak torque
  // Friction MEP f0 + f1·(n/1000) + f2·(n/1000)², bar.
  double fmep0_bar = 0.75;
  double fmep1_bar = 0.06;
  double fmep2_bar = 0.025;
  double pmep_bar = 0.5;                // pumping MEP at closed throttle, bar
  double indicated_efficiency = 0.45;   // η_i,max
  double heat_loss = 0.2;               // h: η_i falls by h·sqrt(n_h/n)
  double heat_loss_rpm = 1000.0;        // n_h
  double speed_loss = 0.14;             // s: η_i falls by s·(n/n_max)²
  double enrichment = 0.14;             // e: extra fuel at WOT and max speed (half of it at 0 rpm)
  double enrichment_load = 0.8;         // enrichment starts above this fraction of WOT torque
  FuelProperties fuel;                  // default E85 (the paper's)
};

struct SyntheticMotorParams {
  std::string name = "synthetic-pm-120kw";
  double peak_torque_nm = 320.0;        // N·m
  double peak_power_w = 120000.0;       // W
  double base_rpm = 0.0;                // corner speed, rpm; 0 = peak power / peak torque
  double max_rpm = 10000.0;             // rpm
  double speed_step_rpm = 250.0;        // map grid step, rpm (from 0)
  int torque_points_per_side = 12;      // map grid: −T_peak .. T_peak in 2·n + 1 points
  double copper_loss_fraction = 0.08;   // copper loss at peak torque / peak power
  double field_weakening_loss = 0.35;   // c_fw
  double iron_loss_fraction = 0.016;    // iron loss at max speed / peak power
  double mechanical_loss_fraction = 0.008;  // bearing + windage loss at max speed / peak power
  double inverter_loss_fraction = 0.003;    // constant inverter loss / peak power
};

struct SyntheticBatteryParams {
  std::string name = "synthetic-li-96s2p";
  int cells_series = 96;
  int cells_parallel = 2;
  double cell_capacity_ah = 19.6;       // pack 39.2 Ah, as the paper's
  std::vector<double> soc = {0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  // NMC-like cell OCV at those SOCs, V.
  std::vector<double> cell_ocv_v = {3.00, 3.30, 3.45, 3.55, 3.60, 3.64, 3.68, 3.75, 3.84, 3.94, 4.05, 4.18};
  double cell_r_discharge_ohm = 0.0030; // at mid SOC
  double cell_r_charge_ohm = 0.0027;
  double low_soc_resistance_rise = 1.5; // R·(1 + rise·(1 − SOC)^4)
  double soc_min = 0.20;
  double soc_max = 0.80;
  double max_discharge_c = 8.0;         // discharge current limit, C-rate of the pack
  double max_charge_c = 5.0;
};

Result<EngineSpec> SyntheticEngine(const SyntheticEngineParams& p);
Result<MotorSpec> SyntheticMotor(const SyntheticMotorParams& p);
Result<BatterySpec> SyntheticBattery(const SyntheticBatteryParams& p);

// The synthetic demo vehicle "p3-synthetic-demo": a P3 parallel hybrid on the 8L45 ratios
// (FACTS.md §1), EPA road load of the 2016 Camaro V6 A8 at 3750 lb (f0 133.9 N,
// f1 4.358 N/(m/s), f2 0.4084 N/(m/s)²), r = 0.34 m, final drive 2.77, 1900 kg, with the
// default synthetic 2.4 L engine (E85), 120 kW motor (ratio 3 to the transmission output)
// and 96s2p pack.
Result<VehicleSpec> SyntheticDemoVehicle();

// "p3-synthetic-compact", a vehicle unlike the demo in every component, for checking that
// calibrations are found rather than remembered: a 1450 kg compact P3 hybrid with a
// 6-speed gearbox (4.46, 2.61, 1.72, 1.25, 1.0, 0.77; final drive 3.5) and aerodynamic road
// load (Cd 0.29, 2.2 m², Crr 0.0095), a 1.6 L gasoline engine (95 kW, 160 N·m), a 60 kW /
// 200 N·m motor (ratio 2.5) and a small 72s1p 26 Ah pack (≈ 265 V, 6.9 kWh, window
// 20–80 %).
Result<VehicleSpec> SyntheticCompactVehicle();

}  // namespace hevcal

#endif  // HEVCAL_CORE_SYNTHETIC_MAPS_H_
