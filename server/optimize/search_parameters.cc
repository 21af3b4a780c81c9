#include "server/optimize/search_parameters.h"

#include <string>
#include <variant>

namespace hevcal::optimize {
namespace {

// One parameter: where it lives (the torque split, the shift logic or the generation). `field` returns a pointer to it, or nullptr when the
// point's strategy does not have it.
struct Entry {
  const char* name;
  bool generation;
  double* (*field)(CalibrationPoint& p);
};

template <typename S>
S* StrategyOf(CalibrationPoint& p) {
  return std::get_if<S>(&p.calibration.torque_split.strategy);
}

#define HEVCAL_STRATEGY_FIELD(S, f) \
  [](CalibrationPoint& p) -> double* { S* s = StrategyOf<S>(p); return s != nullptr ? &s->f : nullptr; }

constexpr Entry kEntries[] = {
    {"w1_ev_loss", false, HEVCAL_STRATEGY_FIELD(CostFunctionParams, w1_ev_loss)},
    {"w2_ic_loss", false, HEVCAL_STRATEGY_FIELD(CostFunctionParams, w2_ic_loss)},
    {"w3_charge_sustaining", false, HEVCAL_STRATEGY_FIELD(CostFunctionParams, w3_charge_sustaining)},
    {"w4_transient", false, HEVCAL_STRATEGY_FIELD(CostFunctionParams, w4_transient)},
    {"cs_k_norm", false, HEVCAL_STRATEGY_FIELD(CostFunctionParams, cs_k_norm)},
    {"engine_off_cost", false, HEVCAL_STRATEGY_FIELD(CostFunctionParams, engine_off_cost)},
    {"equivalence_factor", false,
     [](CalibrationPoint& p) -> double* {
       if (auto* e = StrategyOf<EcmsParams>(p)) return &e->equivalence_factor;
       if (auto* a = StrategyOf<AdaptiveEcmsParams>(p)) return &a->equivalence_factor;
       return nullptr;
     }},
    {"kp_per_pct", false, HEVCAL_STRATEGY_FIELD(AdaptiveEcmsParams, kp_per_pct)},
    {"kp_outside_band_per_pct", false, HEVCAL_STRATEGY_FIELD(AdaptiveEcmsParams, kp_outside_band_per_pct)},
    {"feedback_band_pct", false, HEVCAL_STRATEGY_FIELD(AdaptiveEcmsParams, feedback_band_pct)},
    {"k3_per_pct3", false, HEVCAL_STRATEGY_FIELD(AdaptiveEcmsParams, k3_per_pct3)},
    {"ki_per_pct_s", false, HEVCAL_STRATEGY_FIELD(AdaptiveEcmsParams, ki_per_pct_s)},
    {"start_threshold_gps", false, HEVCAL_STRATEGY_FIELD(AdaptiveEcmsParams, start_threshold_gps)},
    {"stop_threshold_gps", false, HEVCAL_STRATEGY_FIELD(AdaptiveEcmsParams, stop_threshold_gps)},
    {"min_engine_on_s", false, HEVCAL_STRATEGY_FIELD(AdaptiveEcmsParams, min_engine_on_s)},
    {"min_engine_off_s", false, HEVCAL_STRATEGY_FIELD(AdaptiveEcmsParams, min_engine_off_s)},
    {"kinetic_energy_share", false, HEVCAL_STRATEGY_FIELD(AdaptiveEcmsParams, kinetic_energy_share)},
    {"integral_band_pct", false, HEVCAL_STRATEGY_FIELD(AdaptiveEcmsParams, integral_band_pct)},
    {"min_engine_state_s", false,
     [](CalibrationPoint& p) -> double* { return &p.calibration.torque_split.min_engine_state_s; }},
    {"min_time_in_gear_s", false,
     [](CalibrationPoint& p) -> double* { return &p.calibration.shift_logic.min_time_in_gear_s; }},
    {"current_saturation_a", true, [](CalibrationPoint& p) -> double* { return &p.generation.current_saturation_a; }},
    // The last three are stored in other units or as two fields: handled below.
    {"soc_sigma_pct", true, nullptr},
    {"weight_efficiency_share", true, nullptr},
    {"hysteresis_kph", true, nullptr},
};

#undef HEVCAL_STRATEGY_FIELD

const Entry* Find(std::string_view name) {
  for (const Entry& e : kEntries) {
    if (name == e.name) return &e;
  }
  return nullptr;
}

Status NotOfStrategy(std::string_view name, const CalibrationPoint& p) {
  return Status::InvalidArgument("parameter '" + std::string(name) + "' does not belong to the " +
                                 std::string(StrategyName(p.calibration.torque_split.strategy)) + " strategy");
}

}  // namespace

bool IsSearchParameter(std::string_view name) { return Find(name) != nullptr; }

bool IsGenerationParameter(std::string_view name) {
  const Entry* e = Find(name);
  return e != nullptr && e->generation;
}

Result<double> GetSearchParameter(const CalibrationPoint& point, std::string_view name) {
  const Entry* e = Find(name);
  if (e == nullptr) return Status::InvalidArgument("unknown parameter '" + std::string(name) + "'");
  const GenerationParams& g = point.generation;
  if (name == "soc_sigma_pct") return g.soc_sigma * 100.0;
  if (name == "hysteresis_kph") return g.hysteresis_mps * 3.6;
  if (name == "weight_efficiency_share") {
    const double sum = g.weight_efficiency + g.weight_power_loss;
    return sum > 0 ? g.weight_efficiency / sum : 0.5;
  }
  CalibrationPoint copy;  // the fields live in the torque split and the generation params
  copy.calibration.torque_split = point.calibration.torque_split;
  copy.calibration.shift_logic = point.calibration.shift_logic;
  copy.generation = point.generation;
  const double* f = e->field(copy);
  if (f == nullptr) return NotOfStrategy(name, point);
  return *f;
}

Status SetSearchParameter(CalibrationPoint* point, std::string_view name, double value) {
  const Entry* e = Find(name);
  if (e == nullptr) return Status::InvalidArgument("unknown parameter '" + std::string(name) + "'");
  GenerationParams& g = point->generation;
  if (name == "soc_sigma_pct") {
    g.soc_sigma = value / 100.0;
  } else if (name == "hysteresis_kph") {
    g.hysteresis_mps = value / 3.6;
  } else if (name == "weight_efficiency_share") {
    double sum = g.weight_efficiency + g.weight_power_loss;
    if (!(sum > 0)) sum = 1.0;
    g.weight_efficiency = value * sum;
    g.weight_power_loss = (1.0 - value) * sum;
  } else {
    double* f = e->field(*point);
    if (f == nullptr) return NotOfStrategy(name, *point);
    *f = value;
  }
  return Status::Ok();
}

}  // namespace hevcal::optimize
