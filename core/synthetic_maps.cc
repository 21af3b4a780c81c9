#include "core/synthetic_maps.h"

#include <algorithm>
#include <cmath>

#include "core/schedule_generator.h"
#include "core/table.h"
#include "core/units.h"

namespace hevcal {
namespace {

using units::RpmToRadps;

constexpr double kPaPerBar = 1e5;

// 0 below a, 1 above b, linear between.
double Ramp(double x, double a, double b) { return std::clamp((x - a) / (b - a), 0.0, 1.0); }

double WotTorque(const SyntheticEngineParams& p, double rpm) {
  const double t_at_power = p.peak_power_w / RpmToRadps(p.peak_power_rpm);
  if (rpm <= p.peak_torque_rpm) {
    const double x = (p.peak_torque_rpm - rpm) / (p.peak_torque_rpm - p.idle_rpm);
    return p.peak_torque_nm * (1.0 - 0.2 * std::min(x * x, 1.5));
  }
  const double x = (rpm - p.peak_torque_rpm) / (p.peak_power_rpm - p.peak_torque_rpm);
  return std::max(0.2 * p.peak_torque_nm, p.peak_torque_nm - (p.peak_torque_nm - t_at_power) * x * x);
}

// Fuel (g/s) at speed rpm and brake torque t (N·m).
double EngineFuelGps(const SyntheticEngineParams& p, double rpm, double t, double t_wot) {
  const double vd_m3 = p.displacement_l * 1e-3;
  const double n = rpm / 1000.0;
  const double fmep_pa = (p.fmep0_bar + p.fmep1_bar * n + p.fmep2_bar * n * n) * kPaPerBar;
  const double load = std::clamp(t / t_wot, 0.0, 1.0);
  const double pmep_pa = p.pmep_bar * (1.0 - load) * kPaPerBar;
  const double bmep_pa = 4.0 * units::kPi * std::max(t, 0.0) / vd_m3;
  const double eta_i = p.indicated_efficiency * (1.0 - p.heat_loss * std::sqrt(p.heat_loss_rpm / rpm)) *
                       (1.0 - p.speed_loss * (rpm / p.max_rpm) * (rpm / p.max_rpm));
  const double enrich = 1.0 + p.enrichment * Ramp(std::max(t, 0.0) / t_wot, p.enrichment_load, 1.0) *
                                  0.5 * (1.0 + rpm / p.max_rpm);
  const double indicated_w = (bmep_pa + fmep_pa + pmep_pa) * vd_m3 * RpmToRadps(rpm) / (4.0 * units::kPi);
  return indicated_w / eta_i * enrich / p.fuel.lhv_j_per_g;
}

}  // namespace

Result<EngineSpec> SyntheticEngine(const SyntheticEngineParams& p) {
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/displacement_l", p.displacement_l, 0.05, 20));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/peak_torque_nm", p.peak_torque_nm, 1, 1e5));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/peak_power_w", p.peak_power_w, 1e3, 1e7));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/idle_rpm", p.idle_rpm, 100, 3000));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/min_rpm", p.min_rpm, p.idle_rpm, 5000));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/peak_torque_rpm", p.peak_torque_rpm, p.idle_rpm, p.max_rpm, false, false));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/peak_power_rpm", p.peak_power_rpm, p.peak_torque_rpm, 30000, false, true));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/max_rpm", p.max_rpm, p.min_rpm, 30000, false, true));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/speed_step_rpm", p.speed_step_rpm, 10, 2000));
  if (p.torque_points < 3 || p.torque_points > 200) return Status::FieldError("/torque_points", "must be 3..200");
  if (p.peak_power_w / RpmToRadps(p.peak_power_rpm) > p.peak_torque_nm) {
    return Status::FieldError("/peak_power_w", "needs more than peak torque at peak_power_rpm");
  }
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/indicated_efficiency", p.indicated_efficiency, 0.05, 0.6));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/heat_loss", p.heat_loss, 0, 0.9));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/speed_loss", p.speed_loss, 0, 0.9));

  EngineSpec e;
  e.name = p.name;
  e.description = "synthetic SI engine: Willans line with FMEP/PMEP, " + std::to_string(p.displacement_l) + " L";
  std::vector<double> rpms = UniformGrid(500.0, p.max_rpm, p.speed_step_rpm);
  if (rpms.back() < p.max_rpm) rpms.push_back(p.max_rpm);
  const double t_top = 1.05 * p.peak_torque_nm;
  for (int j = 0; j < p.torque_points; ++j) e.torque_nm.push_back(t_top * j / (p.torque_points - 1));
  for (double rpm : rpms) {
    e.speed_radps.push_back(RpmToRadps(rpm));
    const double t_wot = WotTorque(p, rpm);
    e.max_torque_nm.push_back(t_wot);
    std::vector<double> row;
    for (double t : e.torque_nm) row.push_back(EngineFuelGps(p, rpm, t, t_wot));
    e.fuel_gps.push_back(std::move(row));
  }
  e.idle_radps = RpmToRadps(p.idle_rpm);
  e.min_radps = RpmToRadps(p.min_rpm);
  e.max_radps = RpmToRadps(p.max_rpm);
  e.fuel = p.fuel;
  HEVCAL_RETURN_IF_ERROR(EngineModel::Create(e).status());
  return e;
}

Result<MotorSpec> SyntheticMotor(const SyntheticMotorParams& p) {
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/peak_torque_nm", p.peak_torque_nm, 1, 1e5));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/peak_power_w", p.peak_power_w, 100, 1e7));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/max_rpm", p.max_rpm, 100, 50000));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/base_rpm", p.base_rpm, 0, p.max_rpm));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/speed_step_rpm", p.speed_step_rpm, 10, 5000));
  if (p.torque_points_per_side < 2 || p.torque_points_per_side > 100) {
    return Status::FieldError("/torque_points_per_side", "must be 2..100");
  }
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/copper_loss_fraction", p.copper_loss_fraction, 0, 0.5));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/iron_loss_fraction", p.iron_loss_fraction, 0, 0.5));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/mechanical_loss_fraction", p.mechanical_loss_fraction, 0, 0.5));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/inverter_loss_fraction", p.inverter_loss_fraction, 0, 0.5));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/field_weakening_loss", p.field_weakening_loss, 0, 5));

  const double base_radps = p.base_rpm > 0 ? RpmToRadps(p.base_rpm) : p.peak_power_w / p.peak_torque_nm;
  const double max_radps = RpmToRadps(p.max_rpm);
  if (!(base_radps < max_radps)) return Status::FieldError("/base_rpm", "must be below max_rpm");
  const double k_cu = p.copper_loss_fraction * p.peak_power_w / (p.peak_torque_nm * p.peak_torque_nm);
  const double k_fe = p.iron_loss_fraction * p.peak_power_w / std::pow(max_radps, 1.5);
  const double k_m = p.mechanical_loss_fraction * p.peak_power_w / (max_radps * max_radps);
  const double p0 = p.inverter_loss_fraction * p.peak_power_w;

  MotorSpec m;
  m.name = p.name;
  m.description = "synthetic PM motor + inverter: copper, iron, mechanical and inverter losses";
  std::vector<double> rpms = UniformGrid(0.0, p.max_rpm, p.speed_step_rpm);
  if (rpms.back() < p.max_rpm) rpms.push_back(p.max_rpm);
  const int n = p.torque_points_per_side;
  for (int j = -n; j <= n; ++j) m.torque_nm.push_back(p.peak_torque_nm * j / n);
  for (double rpm : rpms) {
    const double w = RpmToRadps(rpm);
    m.speed_radps.push_back(w);
    const double t_max = w > base_radps ? std::min(p.peak_torque_nm, p.peak_power_w / w) : p.peak_torque_nm;
    m.max_torque_nm.push_back(t_max);
    m.min_torque_nm.push_back(-t_max);
    std::vector<double> row;
    for (double t : m.torque_nm) {
      const double mech_w = std::abs(t) * w;
      if (mech_w == 0) {
        row.push_back(0.0);  // filled from the neighbours below
        continue;
      }
      const double fw = 1.0 + p.field_weakening_loss * std::max(0.0, w / base_radps - 1.0);
      const double loss_w = k_cu * t * t * fw + k_fe * std::pow(w, 1.5) + k_m * w * w + p0;
      const double eta = t > 0 ? mech_w / (mech_w + loss_w) : 1.0 - loss_w / mech_w;
      row.push_back(std::clamp(eta, 0.5, 0.98));
    }
    m.efficiency.push_back(std::move(row));
  }
  // Zero torque column: the mean of its two neighbours; zero speed row: the next row.
  const size_t zero = static_cast<size_t>(n);
  for (auto& row : m.efficiency) row[zero] = 0.5 * (row[zero - 1] + row[zero + 1]);
  m.efficiency[0] = m.efficiency[1];
  m.max_radps = max_radps;
  HEVCAL_RETURN_IF_ERROR(MotorModel::Create(m).status());
  return m;
}

Result<BatterySpec> SyntheticBattery(const SyntheticBatteryParams& p) {
  if (p.cells_series < 1 || p.cells_series > 10000) return Status::FieldError("/cells_series", "must be 1..10000");
  if (p.cells_parallel < 1 || p.cells_parallel > 1000) return Status::FieldError("/cells_parallel", "must be 1..1000");
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/cell_capacity_ah", p.cell_capacity_ah, 0, 1e4, false, true));
  HEVCAL_ASSIGN_OR_RETURN(Axis soc, Axis::Create("/soc", p.soc));
  HEVCAL_RETURN_IF_ERROR(CheckRange("/soc", p.soc, 0, 1));
  if (p.cell_ocv_v.size() != p.soc.size()) return Status::FieldError("/cell_ocv_v", "needs one value per SOC");
  HEVCAL_ASSIGN_OR_RETURN(Axis ocv, Axis::Create("/cell_ocv_v", p.cell_ocv_v));  // increasing with SOC
  (void)ocv;
  HEVCAL_RETURN_IF_ERROR(CheckRange("/cell_ocv_v", p.cell_ocv_v, 0.5, 6));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/cell_r_discharge_ohm", p.cell_r_discharge_ohm, 0, 10, false, true));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/cell_r_charge_ohm", p.cell_r_charge_ohm, 0, 10, false, true));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/max_discharge_c", p.max_discharge_c, 0, 100, false, true));
  HEVCAL_RETURN_IF_ERROR(CheckScalar("/max_charge_c", p.max_charge_c, 0, 100, false, true));

  BatterySpec b;
  b.name = p.name;
  b.description = "synthetic Li-ion pack " + std::to_string(p.cells_series) + "s" + std::to_string(p.cells_parallel) + "p";
  const double ns = p.cells_series;
  const double np = p.cells_parallel;
  b.soc = p.soc;
  for (size_t i = 0; i < p.soc.size(); ++i) {
    const double rise = 1.0 + p.low_soc_resistance_rise * std::pow(1.0 - p.soc[i], 4);
    b.ocv_v.push_back(ns * p.cell_ocv_v[i]);
    b.r_discharge_ohm.push_back(p.cell_r_discharge_ohm * rise * ns / np);
    b.r_charge_ohm.push_back(p.cell_r_charge_ohm * rise * ns / np);
  }
  b.capacity_ah = p.cell_capacity_ah * np;
  HEVCAL_ASSIGN_OR_RETURN(Table1D ocv_pack, Table1D::Create("/cell_ocv_v", soc, b.ocv_v));
  b.nominal_v = std::round(ocv_pack.Eval(0.5));
  b.soc_min = p.soc_min;
  b.soc_max = p.soc_max;
  b.max_discharge_a = p.max_discharge_c * b.capacity_ah;
  b.max_charge_a = p.max_charge_c * b.capacity_ah;
  HEVCAL_RETURN_IF_ERROR(BatteryModel::Create(b).status());
  return b;
}

Result<VehicleSpec> SyntheticDemoVehicle() {
  VehicleSpec v;
  v.name = "p3-synthetic-demo";
  v.description =
      "P3 parallel hybrid on the 8L45 ratios with synthetic maps (2.4 L SI on E85, 120 kW PM motor, "
      "96s2p Li-ion); EPA road load of the 2016 Camaro V6 A8 at 3750 lb";
  v.mass_kg = 1900;
  v.rotating_mass_kg = 57;
  v.f0_n = 133.9;
  v.f1_n_per_mps = 4.358;
  v.f2_n_per_mps2 = 0.4084;
  v.wheel_radius_m = 0.34;
  v.aux_power_w = 500;
  v.gear_ratios = {4.615, 3.038, 2.065, 1.658, 1.259, 1.0, 0.849, 0.658};
  v.gear_efficiency = {0.96, 0.965, 0.97, 0.97, 0.975, 0.98, 0.975, 0.97};
  v.final_drive = 2.77;
  v.final_drive_efficiency = 0.97;
  v.motor_ratio = 3.0;
  v.motor_ratio_efficiency = 0.97;
  HEVCAL_ASSIGN_OR_RETURN(v.engine, SyntheticEngine(SyntheticEngineParams{}));
  HEVCAL_ASSIGN_OR_RETURN(v.motor, SyntheticMotor(SyntheticMotorParams{}));
  HEVCAL_ASSIGN_OR_RETURN(v.battery, SyntheticBattery(SyntheticBatteryParams{}));
  HEVCAL_RETURN_IF_ERROR(Vehicle::Create(v).status());
  return v;
}

Result<VehicleSpec> SyntheticCompactVehicle() {
  VehicleSpec v;
  v.name = "p3-synthetic-compact";
  v.description =
      "compact P3 parallel hybrid with synthetic maps (1.6 L SI on gasoline, 60 kW PM motor, 72s1p Li-ion), "
      "6-speed gearbox, aerodynamic road load";
  v.mass_kg = 1450;
  v.cd = 0.29;
  v.frontal_area_m2 = 2.2;
  v.crr = 0.0095;
  v.wheel_radius_m = 0.31;
  v.aux_power_w = 350;
  v.gear_ratios = {4.46, 2.61, 1.72, 1.25, 1.0, 0.77};
  v.gear_efficiency = {0.96, 0.965, 0.97, 0.975, 0.98, 0.975};
  v.final_drive = 3.5;
  v.final_drive_efficiency = 0.97;
  v.motor_ratio = 2.5;
  v.motor_ratio_efficiency = 0.97;
  SyntheticEngineParams e;
  e.name = "synthetic-si-1p6l";
  e.displacement_l = 1.6;
  e.peak_torque_nm = 160.0;
  e.peak_torque_rpm = 4200.0;
  e.peak_power_w = 95000.0;
  e.peak_power_rpm = 6300.0;
  e.idle_rpm = 750.0;
  e.min_rpm = 1100.0;
  e.max_rpm = 6500.0;
  e.indicated_efficiency = 0.43;
  e.fuel = {"gasoline", 42600.0, 745.0, 0.866};
  SyntheticMotorParams m;
  m.name = "synthetic-pm-60kw";
  m.peak_torque_nm = 200.0;
  m.peak_power_w = 60000.0;
  m.max_rpm = 12000.0;
  SyntheticBatteryParams b;
  b.name = "synthetic-li-72s1p";
  b.cells_series = 72;
  b.cells_parallel = 1;
  b.cell_capacity_ah = 26.0;
  b.cell_r_discharge_ohm = 0.0022;
  b.cell_r_charge_ohm = 0.0020;
  b.max_discharge_c = 6.0;
  b.max_charge_c = 4.0;
  HEVCAL_ASSIGN_OR_RETURN(v.engine, SyntheticEngine(e));
  HEVCAL_ASSIGN_OR_RETURN(v.motor, SyntheticMotor(m));
  HEVCAL_ASSIGN_OR_RETURN(v.battery, SyntheticBattery(b));
  HEVCAL_RETURN_IF_ERROR(Vehicle::Create(v).status());
  return v;
}

}  // namespace hevcal
