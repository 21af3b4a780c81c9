// The numeric calibration parameters a search can tune, by name (the JSON names of their
// fields): one table that the calibration optimizer (calibration_optimizer.h) and the
// strategy calibration (strategy_calibration.h) both read.
//
//   cost function   w1_ev_loss, w2_ic_loss, w3_charge_sustaining, w4_transient, cs_k_norm,
//                   engine_off_cost                                   (core/torque_split.h)
//   ECMS            equivalence_factor
//   adaptive ECMS   equivalence_factor, kp_per_pct, k3_per_pct3, ki_per_pct_s,
//                   start_threshold_gps, stop_threshold_gps, min_engine_on_s,
//                   min_engine_off_s, kinetic_energy_share, integral_band_pct
//                                                                     (core/adaptive_ecms.h)
//   any strategy    min_engine_state_s
//   shift logic     min_time_in_gear_s
//   generation      current_saturation_a, soc_sigma_pct (in %), weight_efficiency_share
//                   (W_η/(W_η + W_PL), their sum kept), hysteresis_kph (in kph; also the
//                   DP-derived schedule's)                        (core/schedule_generator.h)
// A strategy's parameter read or written on a calibration of another strategy is an error
// (kInvalidArgument naming the parameter and the strategy).
//
// Plain data and free functions; thread-safe.
#ifndef HEVCAL_SERVER_OPTIMIZE_SEARCH_PARAMETERS_H_
#define HEVCAL_SERVER_OPTIMIZE_SEARCH_PARAMETERS_H_

#include <string_view>

#include "core/schedule_generator.h"
#include "core/simulator.h"
#include "core/status.h"

namespace hevcal::optimize {

// The calibration and generation parameters a search point stands for (the schedule is
// regenerated from `generation` by whoever evaluates it). Plain data.
struct CalibrationPoint {
  Calibration calibration;
  GenerationParams generation;
};

bool IsSearchParameter(std::string_view name);
// Whether `name` shapes the generated schedule (then an evaluation must regenerate it).
bool IsGenerationParameter(std::string_view name);
Result<double> GetSearchParameter(const CalibrationPoint& point, std::string_view name);
Status SetSearchParameter(CalibrationPoint* point, std::string_view name, double value);

}  // namespace hevcal::optimize

#endif  // HEVCAL_SERVER_OPTIMIZE_SEARCH_PARAMETERS_H_
