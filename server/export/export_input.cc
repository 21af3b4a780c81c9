#include "server/export/export_input.h"

#include <array>
#include <utility>

#include "server/codec/calibration_json.h"
#include "server/util/sha256.h"

namespace hevcal::exports {
namespace {

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

std::string UnitOf(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 11> kSuffixes = {{
      {"_per_nm", "1/Nm"},
      {"_pct", "%"},
      {"_kph", "km/h"},
      {"_mps", "m/s"},
      {"_ohm", "ohm"},
      {"_nm", "Nm"},
      {"_a", "A"},
      {"_s", "s"},
      {"_w", "W"},
      {"_v", "V"},
      {"_rpm", "rpm"},
  }};
  for (const auto& [suffix, unit] : kSuffixes) {
    if (EndsWith(name, suffix)) return std::string(unit);
  }
  return "-";
}

// Descriptions of the generation parameters (core/schedule_generator.h); others are
// described by their path.
std::string Describe(const std::string& name) {
  static const std::array<std::pair<std::string_view, std::string_view>, 23> kKnown = {{
      {"soc_target_pct", "target state of charge"},
      {"motor_torque_candidates", "motor torques tried per step"},
      {"motor_torque_refinements", "halvings of their spacing around the best engine-on one"},
      {"min_engine_state_s", "least time between engine on/off changes"},
      {"cost_function_w1_ev_loss", "W1: weight of the normalized motor/battery loss (Eq 3)"},
      {"cost_function_w2_ic_loss", "W2: weight of the normalized engine loss (Eq 3)"},
      {"cost_function_w3_charge_sustaining", "W3: weight of the charge-sustaining term (Eq 8)"},
      {"cost_function_w4_transient", "W4: weight of the transient term (Eq 9)"},
      {"cost_function_cs_k_norm", "K_norm of the charge-sustaining term (Eq 8)"},
      {"cost_function_cs_k_exp", "exponent of the charge-sustaining term (Eq 8)"},
      {"cost_function_trns_k_sat_nm", "K_sat of the transient term (Eq 9)"},
      {"cost_function_trns_k_norm_per_nm", "K_norm of the transient term (Eq 9)"},
      {"cost_function_engine_off_cost", "cost added to the engine-off candidate"},
      {"ecms_equivalence_factor", "ECMS equivalence factor (Eq 1)"},
      {"weight_efficiency", "W_eta: weight of engine efficiency in the gear fitness (Eq 11)"},
      {"weight_power_loss", "W_PL: weight of engine power loss in the gear fitness (Eq 11)"},
      {"hysteresis_kph", "upshift minus downshift speed"},
      {"current_saturation_a", "I_sat: saturation of the minimum battery current sigmoid"},
      {"soc_sigma_pct", "sigma: width of the minimum battery current sigmoid"},
      {"min_time_in_gear_s", "least time between two shifts"},
      {"kickdown_horizon_s", "battery discharge time the kickdown counts on"},
      {"upshift_torque_reserve", "torque margin the next gear needs for an upshift in traction"},
      {"first_gear_at_standstill", "1: gear 1 at once at standstill, whatever the clock"},
  }};
  for (const auto& [key, text] : kKnown) {
    if (name == key) return std::string(text);
  }
  return name;
}

void Flatten(const nlohmann::json& j, const std::string& prefix, std::vector<ExportScalar>& out) {
  for (const auto& [key, value] : j.items()) {
    const std::string name = prefix.empty() ? key : prefix + "_" + key;
    if (value.is_object()) {
      Flatten(value, name, out);
    } else if (value.is_number()) {
      out.push_back({name, value.get<double>(), UnitOf(name), Describe(name)});
    } else if (value.is_boolean()) {
      out.push_back({name, value.get<bool>() ? 1.0 : 0.0, "-", Describe(name)});
    }
  }
}

ExportScalar Prefixed(std::string_view prefix, ExportScalar p) {
  p.name = std::string(prefix) + p.name;
  return p;
}

}  // namespace

std::vector<ExportScalar> ScalarsFromParams(const nlohmann::json& params) {
  std::vector<ExportScalar> out;
  if (params.is_object()) Flatten(params, "", out);
  return out;
}

Result<CalibrationExport> CalibrationExportFromJson(const nlohmann::json& document, std::string name, int version) {
  HEVCAL_ASSIGN_OR_RETURN(codec::CalibrationDocument d, codec::CalibrationDocumentFromJson(document));
  return CalibrationExportFromDocument(std::move(d), std::move(name), version);
}

Result<CalibrationExport> CalibrationExportFromDocument(codec::CalibrationDocument d, std::string name, int version) {
  if (!name.empty()) d.calibration.name = std::move(name);
  if (d.calibration.name.empty()) return Status::FieldError("/name", "missing: the calibration needs a name");
  if (version < 0) return Status::FieldError("/version", "must be >= 0");
  CalibrationExport c;
  c.name = d.calibration.name;
  c.version = version;
  c.document = codec::CalibrationToJson(d.calibration, d.source, d.schedule_params);
  c.content_sha256 = util::Sha256Hex(c.document.dump());
  c.source = d.source;
  const nlohmann::json split = codec::TorqueSplitParamsToJson(d.calibration.torque_split);
  for (ExportScalar& p : ScalarsFromParams(split)) c.params.push_back(Prefixed("ts_", std::move(p)));
  for (ExportScalar& p : ScalarsFromParams(codec::ShiftLogicParamsToJson(d.calibration.shift_logic))) {
    c.params.push_back(Prefixed("shift_", std::move(p)));
  }
  for (ExportScalar& p : ScalarsFromParams(d.schedule_params)) c.params.push_back(Prefixed("gen_", std::move(p)));
  if (split.contains("strategy") && split["strategy"].is_string()) {
    c.notes.push_back("torque split strategy: " + split["strategy"].get<std::string>() +
                      " (parameters ts_*), shift logic shift_*, schedule generation gen_*");
  }
  c.schedule = std::move(d.calibration.schedule);
  return c;
}

}  // namespace hevcal::exports
