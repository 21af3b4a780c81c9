#include "server/codec/schemas.h"

#include <string>

namespace hevcal::codec {
namespace {

using Json = nlohmann::json;

Json Numbers() { return Json{{"type", "array"}, {"items", {{"type", "number"}}}}; }
Json Grid() { return Json{{"type", "array"}, {"items", Numbers()}}; }
Json Number() { return Json{{"type", "number"}}; }
Json Text() { return Json{{"type", "string"}}; }

Json Object(Json properties, Json required) {
  return Json{{"type", "object"}, {"properties", std::move(properties)}, {"required", std::move(required)}};
}

}  // namespace

Json EngineSchema() {
  return Object({{"kind", {{"const", "engine"}}},
                 {"name", Text()},
                 {"description", Text()},
                 {"speed_rpm", Numbers()},
                 {"torque_nm", Numbers()},
                 {"fuel_gps", Grid()},
                 {"efficiency", Grid()},
                 {"max_torque_nm", Numbers()},
                 {"idle_rpm", Number()},
                 {"min_rpm", Number()},
                 {"max_rpm", Number()},
                 {"fuel",
                  Object({{"name", Text()},
                          {"lhv_j_per_g", Number()},
                          {"density_g_per_l", Number()},
                          {"carbon_mass_fraction", Number()}},
                         {"lhv_j_per_g", "density_g_per_l", "carbon_mass_fraction"})}},
                {"speed_rpm", "torque_nm", "max_torque_nm", "min_rpm", "max_rpm"});
}

Json MotorSchema() {
  return Object({{"kind", {{"const", "motor"}}},
                 {"name", Text()},
                 {"description", Text()},
                 {"speed_rpm", Numbers()},
                 {"torque_nm", Numbers()},
                 {"efficiency", Grid()},
                 {"max_torque_nm", Numbers()},
                 {"min_torque_nm", Numbers()},
                 {"max_rpm", Number()}},
                {"speed_rpm", "torque_nm", "efficiency", "max_torque_nm"});
}

Json BatterySchema() {
  return Object({{"kind", {{"const", "battery"}}},
                 {"name", Text()},
                 {"description", Text()},
                 {"soc_pct", Numbers()},
                 {"ocv_v", Numbers()},
                 {"r_discharge_ohm", Numbers()},
                 {"r_charge_ohm", Numbers()},
                 {"capacity_ah", Number()},
                 {"nominal_v", Number()},
                 {"soc_min_pct", Number()},
                 {"soc_max_pct", Number()},
                 {"max_discharge_a", Number()},
                 {"max_charge_a", Number()}},
                {"soc_pct", "ocv_v", "r_discharge_ohm", "r_charge_ohm", "capacity_ah", "nominal_v", "soc_min_pct",
                 "soc_max_pct", "max_discharge_a", "max_charge_a"});
}

Json MapSchema() {
  Json schema{{"anyOf", {EngineSchema(), MotorSchema(), BatterySchema()}}};
  schema["description"] = "an engine, motor or battery map (CONTRACT.md); field names carry their units";
  return schema;
}

Json VehicleSchema(bool stored) {
  const Json reference = Object({{"name", Text()}, {"version", {{"type", "integer"}, {"minimum", 1}}}}, {"name"});
  const auto map = [&](const Json& inline_schema) {
    return stored ? Object({{"name", Text()}, {"version", {{"type", "integer"}, {"minimum", 1}}}}, {"name", "version"})
                  : Json{{"anyOf", {inline_schema, reference}}};
  };
  Json schema = Object({{"name", Text()},
                        {"description", Text()},
                        {"mass_kg", Number()},
                        {"rotating_mass_kg", Number()},
                        {"f0_n", Number()},
                        {"f1_n_per_mps", Number()},
                        {"f2_n_per_mps2", Number()},
                        {"cd", Number()},
                        {"frontal_area_m2", Number()},
                        {"crr", Number()},
                        {"air_density", Number()},
                        {"wheel_radius_m", Number()},
                        {"aux_power_w", Number()},
                        {"gear_ratios", Numbers()},
                        {"gear_efficiency", Numbers()},
                        {"final_drive", Number()},
                        {"final_drive_efficiency", Number()},
                        {"motor_ratio", Number()},
                        {"motor_ratio_efficiency", Number()},
                        {"engine", map(EngineSchema())},
                        {"motor", map(MotorSchema())},
                        {"battery", map(BatterySchema())}},
                       {"mass_kg", "wheel_radius_m", "gear_ratios", "final_drive", "engine", "motor", "battery"});
  schema["description"] = stored ? "a stored vehicle: its maps as pinned references {name, version}"
                                 : "a vehicle (MODEL.md section 1) with its maps inline or as references";
  return schema;
}

Json CycleSchema() {
  return Object({{"name", Text()},
                 {"description", Text()},
                 {"time_s", Numbers()},
                 {"speed_mps", Numbers()},
                 {"speed_kph", Numbers()},
                 {"speed_mph", Numbers()}},
                {"time_s"});
}

Json ScheduleSchema() {
  const Json lines{{"type", "array"},
                   {"items", {{"type", "array"}, {"items", {{"type", "array"}, {"items", {{"type", {"number", "null"}}}}}}}}};
  return Object({{"kind", {{"const", "shift_schedule"}}},
                 {"soc_dependent", {{"type", "boolean"}}},
                 {"gears", {{"type", "integer"}, {"minimum", 1}}},
                 {"app_pct", Numbers()},
                 {"speed_kph", Numbers()},
                 {"soc_pct", Numbers()},
                 {"gear_map",
                  {{"type", "array"},
                   {"items", {{"type", "array"}, {"items", {{"type", "array"}, {"items", {{"type", "integer"}}}}}}}}},
                 {"upshift_kph", lines},
                 {"downshift_kph", lines},
                 {"params", {{"type", "object"}}},
                 {"source", {{"type", "object"}}}},
                {"kind", "gears", "app_pct", "speed_kph", "soc_pct", "gear_map", "upshift_kph", "downshift_kph"});
}

Json CalibrationSchema() {
  Json schema = Object({{"kind", {{"const", "calibration"}}},
                        {"name", Text()},
                        {"schedule", ScheduleSchema()},
                        {"shift_logic", Object({{"min_time_in_gear_s", Number()}}, Json::array())},
                        {"torque_split",
                         Object({{"strategy", {{"enum", {"cost_function", "ecms"}}}},
                                 {"soc_target_pct", Number()},
                                 {"motor_torque_candidates", {{"type", "integer"}}},
                                 {"motor_torque_refinements", {{"type", "integer"}}},
                                 {"min_engine_state_s", Number()},
                                 {"cost_function", {{"type", "object"}}},
                                 {"ecms", {{"type", "object"}}}},
                                Json::array())},
                        {"source", {{"type", "object"}}}},
                       {"kind", "schedule"});
  schema["description"] = "a calibration (CONTRACT.md \"Calibration JSON\"): schedule, shift logic, torque split, source";
  return schema;
}

}  // namespace hevcal::codec
