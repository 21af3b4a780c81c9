// Run metrics (MODEL.md §6): every row of the paper's Table 1 (SAE J1711 style, Eq 13–17),
// fuel, distances, shifts, engine starts, the energy balance of MODEL.md §5, the SAE J2951
// drive-quality ratings of the driven trace, and the carbon-balance fuel economy (Eq 18).
//
// RunTotals accumulates step outcomes (no allocation); Summarize() turns totals into a
// RunSummary. Definitions and choices:
// - EC_ESS [Wh/km] = (SOC_i − SOC_f)·Ah·V_nom / distance (Eq 13; Ah and V_nom of the battery).
// - EC_fuel [Wh/km] = fuel_g·LHV / distance (Eq 14; LHV of the engine's fuel, E85 by default).
// - EC_fuel,corr = EC_fuel + c·EC_ESS, c = 0.25 (Eq 15).
// - FE_veh [mpgge] = LHV_gasoline / (EC_fuel,corr + EC_ESS), LHV_gasoline 33 705 Wh/gal,
//   converted from km to miles (Eq 16).
// - FE_eng [mpg] = engine-on distance / fuel volume (Eq 17; volume from the fuel density).
// - Engine efficiency = engine work at the crank / fuel energy. Motor discharge efficiency =
//   mechanical out / electrical in over the motoring steps; motor charge efficiency =
//   electrical out / mechanical in over the generating steps (motor + inverter).
// - Vehicle efficiency = positive wheel work / (fuel energy + net battery energy out),
//   with the battery term of Eq 13 (ΔSOC·Ah·V_nom) so that it matches the fuel economy.
// - Energy balance (MODEL.md §5): sources (fuel energy, battery chemical energy OCV·I) and
//   sinks (engine, launch-slip, gearbox, motor, motor-ratio, final-drive and battery I²R
//   losses, aux, friction braking, road-load work Σ F_RL(v̄)·v̄·dt and the kinetic-energy
//   change of the driven trace). The error is (sources − sinks) / (fuel + battery energy
//   out + kinetic energy given back) in %. The vehicle side is computed from the motion
//   alone, so the check fails when the torque the powertrain delivers is not the torque the
//   motion needs.
// - Engine starts count off→on transitions; shifts count gear changes (schedule and
//   protection shifts alike).
// - Zero denominators give 0 (e.g. no motoring step → motor discharge efficiency 0).
//
// SAE J2951 (FACTS.md §7): both speed traces resampled to 10 Hz (linear), each smoothed
// twice with a centred 5-point moving average (shortened at the ends), speeds ≤ 0.03 m/s
// set to 0 (each trace by its own speed, not the REVS typo), a_i = (v_{i+1} − v_{i−1})/0.2 s
// (one-sided at the ends), d_i = v_i·0.1 s; F_RL = A + B·v + C·v² with the vehicle's
// road-load coefficients, F_I = M_e·a with M_e = 1.015·mass_kg (the test mass as ETW);
// CE = Σ max(0, F_RL + F_I)·d_i; ER, DR, EER, ASCR, IWR in %, RMSSE in m/s.
//
// Value types and pure functions; thread-safe.
#ifndef HEVCAL_CORE_METRICS_H_
#define HEVCAL_CORE_METRICS_H_

#include <span>
#include <string_view>
#include <vector>

#include "core/engine.h"
#include "core/powertrain_step.h"
#include "core/vehicle.h"

namespace hevcal {

struct MetricsParams {
  double ess_correction_factor = 0.25;       // c of Eq 15
  double lhv_gasoline_wh_per_gal = 33705.0;  // LHV_E10 of Eq 16
};

// Sums over the steps of a run (or of a segment of it). J in joules, m, s, g.
struct RunTotals {
  int steps = 0;
  double duration_s = 0.0;
  double distance_m = 0.0;
  double target_distance_m = 0.0;
  double engine_on_distance_m = 0.0;
  double engine_on_time_s = 0.0;
  double initial_soc = 0.0;
  double soc_change = 0.0;                   // Σ ΔSOC (final − initial)
  double fuel_g = 0.0;
  double fuel_energy_j = 0.0;
  double engine_work_j = 0.0;
  double engine_loss_j = 0.0;
  double launch_slip_loss_j = 0.0;
  double gearbox_loss_j = 0.0;
  double motor_loss_j = 0.0;
  double motor_ratio_loss_j = 0.0;
  double final_drive_loss_j = 0.0;
  double motoring_mechanical_j = 0.0;        // motor shaft work while motoring
  double motoring_electrical_j = 0.0;        // electrical energy in while motoring
  double generating_mechanical_j = 0.0;      // |shaft work| while generating
  double generating_electrical_j = 0.0;      // |electrical energy out| while generating
  double regen_electrical_j = 0.0;           // generating while braking
  double battery_chemical_out_j = 0.0;       // Σ max(0, OCV·I)·dt
  double battery_chemical_in_j = 0.0;        // Σ max(0, −OCV·I)·dt
  double battery_loss_j = 0.0;
  double aux_j = 0.0;
  double friction_brake_j = 0.0;
  double positive_wheel_work_j = 0.0;
  double negative_wheel_work_j = 0.0;        // |Σ min(0, wheel power)·dt|
  double road_load_work_j = 0.0;             // Σ F_RL(v̄)·v̄·dt of the driven motion
  double kinetic_energy_change_j = 0.0;      // Σ ½·m_eff·(v_end² − v_start²)
  int shifts = 0;
  int engine_starts = 0;
  int miss_steps = 0;
  double miss_time_s = 0.0;
  double max_speed_error_mps = 0.0;          // largest target − driven at a step's end
  int limit_violation_steps = 0;             // steps run outside a battery/SOC limit

  // Adds one step. `target_v_start/end` are the trace's speeds over the step; `shifted` the
  // number of gear changes at its start; `started` whether the engine started.
  void Add(const StepDemand& d, const StepOutcome& o, double effective_mass_kg, double target_v_start_mps,
           double target_v_end_mps, int shifted, bool started);
};

// Table 1 and the rest, in the units their names say (SOC and efficiencies as fractions).
struct RunSummary {
  double initial_soc = 0.0;
  double final_soc = 0.0;
  double fuel_g = 0.0;
  double fuel_l = 0.0;
  double duration_s = 0.0;
  double distance_m = 0.0;
  double target_distance_m = 0.0;
  double engine_on_distance_m = 0.0;
  double engine_on_time_s = 0.0;
  double engine_fuel_economy_mpg = 0.0;      // Eq 17
  double engine_efficiency = 0.0;
  double motor_discharge_efficiency = 0.0;
  double motor_charge_efficiency = 0.0;
  double ec_ess_wh_per_km = 0.0;             // Eq 13
  double ec_fuel_wh_per_km = 0.0;            // Eq 14
  double ec_fuel_corrected_wh_per_km = 0.0;  // Eq 15
  double vehicle_fuel_economy_mpgge = 0.0;   // Eq 16
  double vehicle_efficiency = 0.0;
  int shifts = 0;
  double shifts_per_km = 0.0;
  int engine_starts = 0;
  double energy_balance_error_pct = 0.0;
  double fuel_energy_j = 0.0;
  double engine_work_j = 0.0;
  double battery_net_chemical_j = 0.0;       // out − in
  double positive_wheel_work_j = 0.0;
  double regen_energy_j = 0.0;
  double friction_brake_energy_j = 0.0;
  double aux_energy_j = 0.0;
  int trace_miss_steps = 0;
  double trace_miss_time_s = 0.0;
  double max_speed_error_mps = 0.0;
  double distance_short_m = 0.0;
  int limit_violation_steps = 0;
  // SAE J2951 of the driven trace against the target (all 0 when it followed exactly).
  double j2951_er_pct = 0.0;
  double j2951_dr_pct = 0.0;
  double j2951_eer_pct = 0.0;
  double j2951_ascr_pct = 0.0;
  double j2951_iwr_pct = 0.0;
  double j2951_rmsse_mps = 0.0;
};

RunSummary Summarize(const RunTotals& t, const Vehicle& vehicle, const MetricsParams& params = {});

// Residual of the energy balance in % (see the header comment).
double EnergyBalanceErrorPct(const RunTotals& t);

struct J2951RoadLoad {
  double a_n = 0.0;
  double b_n_per_mps = 0.0;
  double c_n_per_mps2 = 0.0;
  double equivalent_mass_kg = 0.0;  // M_e = 1.015·ETW
};
// The vehicle's road-load coefficients (f0/f1/f2, or m·g·Crr and ½ρ·Cd·A) and 1.015·mass.
J2951RoadLoad J2951RoadLoadFor(const Vehicle& vehicle);

struct DriveQuality {
  double er_pct = 0.0;
  double dr_pct = 0.0;
  double eer_pct = 0.0;
  double ascr_pct = 0.0;
  double iwr_pct = 0.0;
  double rmsse_mps = 0.0;
};
// The J2951 ratings of `driven` against `target`, both sampled at time_s.
DriveQuality ComputeJ2951(std::span<const double> time_s, std::span<const double> target_mps,
                          std::span<const double> driven_mps, const J2951RoadLoad& road_load);
// Copies the ratings into a summary's j2951_* fields.
void SetDriveQuality(const DriveQuality& q, RunSummary* s);

// Eq 18: engine fuel economy (mpg) from measured tailpipe emissions (grams over the run)
// and the distance in km (the paper's Table 3 matches the engine-on distance):
// FE = FCC / ((hc_carbon_fraction·HC + 0.429·CO + 0.273·CO₂) / distance_mi), FCC the
// fuel's carbon per gallon (g/gal).
double CarbonBalanceFuelEconomyMpg(double hc_g, double co_g, double co2_g, double distance_km,
                                   double fuel_carbon_g_per_gal, double hc_carbon_fraction = 0.817);
// FCC = carbon_mass_fraction · density_g_per_l · 3.785 411 784 L/gal.
double FuelCarbonGramsPerGallon(const FuelProperties& fuel);

// The weighted result of a composite cycle's segments: energy consumptions weighted by
// distance-independent segment weights (Σ w = 1), fuel economies from the weighted
// consumptions (harmonic weighting).
struct WeightedSummary {
  double ec_fuel_wh_per_km = 0.0;
  double ec_ess_wh_per_km = 0.0;
  double ec_fuel_corrected_wh_per_km = 0.0;
  double vehicle_fuel_economy_mpgge = 0.0;
  double engine_fuel_economy_mpg = 0.0;
  double fuel_g_per_km = 0.0;
};
WeightedSummary CombineWeighted(std::span<const RunSummary> segments, std::span<const double> weights,
                                const MetricsParams& params = {});

// The stable list of summary metrics: JSON name (units in the name), the label and unit
// of a Table-1 style report, and the value in those units. Used by the summary JSON and
// by sweep tables, so both always agree.
struct MetricField {
  std::string_view name;   // "final_soc_pct"
  std::string_view label;  // "Final SOC"
  std::string_view unit;   // "%"
  double (*value)(const RunSummary&);
};
std::span<const MetricField> MetricFields();
const MetricField* FindMetricField(std::string_view name);

}  // namespace hevcal

#endif  // HEVCAL_CORE_METRICS_H_
