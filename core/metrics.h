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
//   protection shifts alike); forced_shifts the protection shifts among them
//   (core/shift_schedule.h).
// - Driveability (from the shift and engine events the steps report, StepEvents):
//   time in gear = the time between two consecutive shifts (the stints before the first
//   and after the last shift are not complete and not counted); shortest and median over
//   the run, NaN (JSON null) when fewer than two shifts. A hunting event is a shift B→A
//   that reverses the previous shift A→B within hunting_window_s (default 3 s);
//   hunting_per_100km = events / distance. Engine starts per km = starts / distance.
//   Short engine-on events: engine-on periods (start to stop) shorter than
//   short_engine_on_s (default 5 s); a period still running at the end is not counted.
//   A gap in time between two added steps (a segment made of separate pieces) ends every
//   open interval, so segment totals count only what lies inside the segment.
// - Trace tolerance and validity: the EPA dynamometer speed tolerance (40 CFR 86.115-78(b)
//   and 600.109-08(b)(2): at any time the driven speed must lie within 2 mph of the
//   highest/lowest trace point within 1 s of that time; excursions "for less than 2
//   seconds on any occasion" are acceptable). hevcal uses it because it is the rule a
//   dynamometer driver is held to on exactly these cycles, it reads the per-second trace
//   the way the simulator drives it, and it ignores the simulator's tiny
//   catch-up shortfalls, which the J2951 ratings (no pass/fail limits, whole-cycle
//   averages) cannot separate from a vehicle that falls behind. EPA also accepts slower
//   speeds "at maximum available power"; hevcal does not, because a run that does not
//   drive the trace does not measure the same thing as one that does (the simulator
//   only ever misses at maximum available power). TraceExcursions() finds each interval
//   in which the driven speed leaves the band (start and end by linear interpolation of
//   the exceedance between samples); a run with an excursion of max_excursion_s or longer
//   (default 2 s), or with a step outside a battery limit, is invalid (RunSummary::valid
//   false, invalid_reason says why). Comparisons (sweep tables) show invalid runs as
//   invalid, never as a % difference.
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
#include <string>
#include <string_view>
#include <vector>

#include "core/engine.h"
#include "core/powertrain_step.h"
#include "core/vehicle.h"

namespace hevcal {

// The trace tolerance (see the header comment). Plain data.
struct TraceToleranceParams {
  double speed_tolerance_mps = 0.89408;      // 2 mph, either side of the trace
  double time_window_s = 1.0;                // the band spans the trace within ±1 s
  double max_excursion_s = 2.0;              // an excursion this long or longer is a miss
};

struct MetricsParams {
  double ess_correction_factor = 0.25;       // c of Eq 15
  double lhv_gasoline_wh_per_gal = 33705.0;  // LHV_E10 of Eq 16
  double hunting_window_s = 3.0;             // A→B→A within this is a hunting event, s
  double short_engine_on_s = 5.0;            // engine-on events shorter than this, s
  TraceToleranceParams trace_tolerance;
};

// What a step reports besides its energy, for the driveability metrics.
struct StepEvents {
  double time_s = 0.0;                       // the step's start on the cycle's time axis
  int gear_from = 1;                         // the gear of the step before
  int gear = 1;                              // the gear of this step
  bool forced_shift = false;                 // gear_from → gear was a protection shift
  bool engine_started = false;
  int shifts() const { return gear > gear_from ? gear - gear_from : gear_from - gear; }
};

// A shift as the driveability metrics see it.
struct ShiftRecord {
  double time_s = 0.0;
  int from = 1;
  int to = 1;
  bool after_gap = false;                    // time was not continuous since the previous one
};

// An interval in which the driven speed left the trace tolerance band.
struct TraceExcursion {
  double start_s = 0.0;
  double end_s = 0.0;
  double max_error_mps = 0.0;                // the largest distance outside the band
  double duration_s() const { return end_s - start_s; }
};
// The excursions of `driven` from `target`, both sampled at time_s (see the header).
std::vector<TraceExcursion> TraceExcursions(std::span<const double> time_s, std::span<const double> target_mps,
                                            std::span<const double> driven_mps, const TraceToleranceParams& params);

// Sums over the steps of a run (or of a segment of it). J in joules, m, s, g. Add()
// allocates only when a gear changes or the engine stops.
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
  int forced_shifts = 0;
  std::vector<ShiftRecord> shift_records;    // every gear change, in order
  std::vector<double> engine_on_periods_s;   // complete engine-on periods
  // Trace tolerance (set by the simulator from TraceExcursions, not by Add).
  double trace_out_of_tolerance_s = 0.0;     // Σ excursion durations
  double longest_trace_excursion_s = 0.0;
  int long_trace_excursions = 0;             // excursions of max_excursion_s or longer
  double first_long_excursion_s = 0.0;       // start of the first of them

  // Adds one step. `target_v_start/end` are the trace's speeds over the step; `events`
  // its time, gears, a protection shift and an engine start.
  void Add(const StepDemand& d, const StepOutcome& o, double effective_mass_kg, double target_v_start_mps,
           double target_v_end_mps, const StepEvents& events);
  // Folds the excursions that overlap [from_s, to_s] (clipped to it) into the trace
  // tolerance fields.
  void AddTraceExcursions(std::span<const TraceExcursion> excursions, double from_s, double to_s,
                          const TraceToleranceParams& params);

 private:
  double last_end_s_ = -1e300;               // end of the last step added
  bool engine_was_on_ = false;
  double engine_on_since_s_ = -1.0;          // < 0: not known (started before a gap)
  bool gap_since_shift_ = true;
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
  // Driveability (see the header comment).
  int forced_shifts = 0;
  int hunting_events = 0;
  double hunting_per_100km = 0.0;
  double shortest_time_in_gear_s = 0.0;      // NaN: fewer than two shifts
  double median_time_in_gear_s = 0.0;        // NaN: fewer than two shifts
  double engine_starts_per_km = 0.0;
  int short_engine_on_events = 0;
  // Trace tolerance and validity.
  double trace_out_of_tolerance_s = 0.0;
  double longest_trace_excursion_s = 0.0;
  bool valid = true;
  std::string invalid_reason;                // empty when valid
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
