#include "server/codec/model_json.h"

#include <algorithm>
#include <functional>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "core/limits.h"
#include "core/units.h"
#include "server/codec/csv.h"
#include "server/codec/json_parse.h"
#include "server/codec/json_reader.h"

namespace hevcal::codec {
namespace {

double Rpm2Radps(double rpm) { return units::RpmToRadps(rpm); }
double Pct2Frac(double pct) { return units::PctToFraction(pct); }

Json Rounded(const std::vector<double>& v, double (*f)(double) = nullptr) {
  Json a = Json::array();
  for (double x : v) a.push_back(RoundSignificant(f ? f(x) : x));
  return a;
}

Json RoundedGrid(const std::vector<std::vector<double>>& g) {
  Json a = Json::array();
  for (const auto& row : g) a.push_back(Rounded(row));
  return a;
}

double ToRpm(double radps) { return units::RadpsToRpm(radps); }
double ToPct(double f) { return units::FractionToPct(f); }

void CheckKind(ObjectReader& r, std::string_view expected) {
  if (!r.Has("kind")) return;
  const std::string kind = r.String("kind");
  if (r.ok() && kind != expected) r.Fail("kind", "expected \"" + std::string(expected) + "\", got \"" + kind + "\"");
}

// Required: every fuel figure (mass, energy, mpgge, CO2) depends on it, and a default would
// silently price a gasoline map as another fuel.
void ReadFuel(ObjectReader& r, FuelProperties& fuel) {
  if (r.ok() && !r.Has("fuel")) {
    r.Fail("fuel",
           "missing: give the fuel's name, lhv_j_per_g, density_g_per_l and carbon_mass_fraction (E85: 28260, "
           "781, 0.57; gasoline: 42600, 749, 0.866)");
    return;
  }
  r.Object("fuel", true, [&](ObjectReader& f) {
    fuel.name = f.StringOr("name", "fuel");
    fuel.lhv_j_per_g = f.Number("lhv_j_per_g");
    fuel.density_g_per_l = f.Number("density_g_per_l");
    fuel.carbon_mass_fraction = f.Number("carbon_mass_fraction");
  });
}

void ReadEngine(ObjectReader& r, EngineSpec& s) {
  CheckKind(r, "engine");
  s.name = r.StringOr("name", "");
  s.description = r.StringOr("description", "");
  s.speed_radps = r.Numbers("speed_rpm", Rpm2Radps);
  s.torque_nm = r.Numbers("torque_nm");
  if (r.Has("efficiency") && !r.Has("fuel_gps")) {
    s.efficiency = r.Grid("efficiency");
  } else {
    s.fuel_gps = r.Grid("fuel_gps");
    if (r.Has("efficiency")) r.Fail("efficiency", "give either fuel_gps or efficiency, not both");
  }
  s.max_torque_nm = r.Numbers("max_torque_nm");
  s.min_radps = Rpm2Radps(r.Number("min_rpm"));
  s.max_radps = Rpm2Radps(r.Number("max_rpm"));
  s.idle_radps = r.Has("idle_rpm") ? Rpm2Radps(r.Number("idle_rpm")) : s.min_radps;
  ReadFuel(r, s.fuel);
}

void ReadMotor(ObjectReader& r, MotorSpec& s) {
  CheckKind(r, "motor");
  s.name = r.StringOr("name", "");
  s.description = r.StringOr("description", "");
  s.speed_radps = r.Numbers("speed_rpm", Rpm2Radps);
  s.torque_nm = r.Numbers("torque_nm");
  s.efficiency = r.Grid("efficiency");
  s.max_torque_nm = r.Numbers("max_torque_nm");
  s.min_torque_nm = r.OptNumbers("min_torque_nm");
  const auto max_rpm = r.OptNumber("max_rpm");
  s.max_radps = max_rpm ? Rpm2Radps(*max_rpm) : (s.speed_radps.empty() ? 0.0 : s.speed_radps.back());
}

void ReadBattery(ObjectReader& r, BatterySpec& s) {
  CheckKind(r, "battery");
  s.name = r.StringOr("name", "");
  s.description = r.StringOr("description", "");
  s.soc = r.Numbers("soc_pct", Pct2Frac);
  s.ocv_v = r.Numbers("ocv_v");
  s.r_discharge_ohm = r.Numbers("r_discharge_ohm");
  s.r_charge_ohm = r.Numbers("r_charge_ohm");
  s.capacity_ah = r.Number("capacity_ah");
  s.nominal_v = r.Number("nominal_v");
  s.soc_min = Pct2Frac(r.Number("soc_min_pct"));
  s.soc_max = Pct2Frac(r.Number("soc_max_pct"));
  s.max_discharge_a = r.Number("max_discharge_a");
  s.max_charge_a = r.Number("max_charge_a");
}

template <typename Spec, typename Fn>
Result<Spec> ReadTop(const Json& j, Fn fn) {
  ObjectReader r(j, "");
  Spec s;
  if (r.ok()) fn(r, s);
  HEVCAL_RETURN_IF_ERROR(r.Finish());
  return s;
}

// The data lines from `first` on (not blank) against the cycle_points limit, before any is
// parsed: a body of a million lines is refused in milliseconds.
Status CheckCycleLines(const std::vector<TextLine>& lines, size_t first) {
  double count = 0;
  for (size_t i = first; i < lines.size(); ++i) {
    if (lines[i].text.find_first_not_of(" \t\r") != std::string_view::npos) ++count;
  }
  return CheckLimit("/time_s", &Limits::cycle_points, count);
}

}  // namespace

std::optional<MapKind> ParseMapKind(std::string_view name) {
  if (name == "engine") return MapKind::kEngine;
  if (name == "motor") return MapKind::kMotor;
  if (name == "battery") return MapKind::kBattery;
  return std::nullopt;
}

std::string_view MapKindName(MapKind kind) {
  switch (kind) {
    case MapKind::kEngine: return "engine";
    case MapKind::kMotor: return "motor";
    case MapKind::kBattery: return "battery";
  }
  return "?";
}

double RoundSignificant(double x, int digits) {
  if (x == 0 || !std::isfinite(x)) return x;
  // %.<digits>g and back, both correctly rounded (what an ostream with precision(digits)
  // writes, without its cost: canonical forms round every value of a map).
  char buffer[64];
  const auto written = std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::general, digits);
  double rounded = x;
  std::from_chars(buffer, written.ptr, rounded);
  return rounded;
}

Result<EngineSpec> EngineFromJson(const Json& j) { return ReadTop<EngineSpec>(j, ReadEngine); }
Result<MotorSpec> MotorFromJson(const Json& j) { return ReadTop<MotorSpec>(j, ReadMotor); }
Result<BatterySpec> BatteryFromJson(const Json& j) { return ReadTop<BatterySpec>(j, ReadBattery); }

Json EngineToJson(const EngineSpec& s) {
  Json j;
  j["kind"] = "engine";
  j["name"] = s.name;
  if (!s.description.empty()) j["description"] = s.description;
  j["speed_rpm"] = Rounded(s.speed_radps, ToRpm);
  j["torque_nm"] = Rounded(s.torque_nm);
  if (!s.fuel_gps.empty()) {
    j["fuel_gps"] = RoundedGrid(s.fuel_gps);
  } else {
    j["efficiency"] = RoundedGrid(s.efficiency);
  }
  j["max_torque_nm"] = Rounded(s.max_torque_nm);
  j["idle_rpm"] = RoundSignificant(ToRpm(s.idle_radps));
  j["min_rpm"] = RoundSignificant(ToRpm(s.min_radps));
  j["max_rpm"] = RoundSignificant(ToRpm(s.max_radps));
  j["fuel"] = {{"name", s.fuel.name},
               {"lhv_j_per_g", s.fuel.lhv_j_per_g},
               {"density_g_per_l", s.fuel.density_g_per_l},
               {"carbon_mass_fraction", s.fuel.carbon_mass_fraction}};
  return j;
}

Json MotorToJson(const MotorSpec& s) {
  Json j;
  j["kind"] = "motor";
  j["name"] = s.name;
  if (!s.description.empty()) j["description"] = s.description;
  j["speed_rpm"] = Rounded(s.speed_radps, ToRpm);
  j["torque_nm"] = Rounded(s.torque_nm);
  j["efficiency"] = RoundedGrid(s.efficiency);
  j["max_torque_nm"] = Rounded(s.max_torque_nm);
  if (!s.min_torque_nm.empty()) j["min_torque_nm"] = Rounded(s.min_torque_nm);
  j["max_rpm"] = RoundSignificant(ToRpm(s.max_radps));
  return j;
}

Json BatteryToJson(const BatterySpec& s) {
  Json j;
  j["kind"] = "battery";
  j["name"] = s.name;
  if (!s.description.empty()) j["description"] = s.description;
  j["soc_pct"] = Rounded(s.soc, ToPct);
  j["ocv_v"] = Rounded(s.ocv_v);
  j["r_discharge_ohm"] = Rounded(s.r_discharge_ohm);
  j["r_charge_ohm"] = Rounded(s.r_charge_ohm);
  j["capacity_ah"] = s.capacity_ah;
  j["nominal_v"] = s.nominal_v;
  j["soc_min_pct"] = RoundSignificant(ToPct(s.soc_min));
  j["soc_max_pct"] = RoundSignificant(ToPct(s.soc_max));
  j["max_discharge_a"] = s.max_discharge_a;
  j["max_charge_a"] = s.max_charge_a;
  return j;
}

Status ValidateMap(MapKind kind, const Json& j) {
  switch (kind) {
    case MapKind::kEngine: {
      HEVCAL_ASSIGN_OR_RETURN(EngineSpec s, EngineFromJson(j));
      return EngineModel::Create(std::move(s)).status();
    }
    case MapKind::kMotor: {
      HEVCAL_ASSIGN_OR_RETURN(MotorSpec s, MotorFromJson(j));
      return MotorModel::Create(std::move(s)).status();
    }
    case MapKind::kBattery: {
      HEVCAL_ASSIGN_OR_RETURN(BatterySpec s, BatteryFromJson(j));
      return BatteryModel::Create(std::move(s)).status();
    }
  }
  return Status::Internal("unknown map kind");
}

bool IsMapReference(const Json& j) {
  if (!j.is_object() || !j.contains("name")) return false;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() != "name" && it.key() != "version" && it.key() != "kind") return false;
  }
  return true;
}

namespace {

// Reads a reference's map into `s` (or records why not in `r`).
using ReferenceReader = std::function<void(ObjectReader& r, const std::string& key, MapKind kind,
                                           const std::string& name, std::optional<int> version, VehicleSpec& s)>;

Result<VehicleSpec> ReadVehicle(const Json& j, const ReferenceReader& read_reference) {
  ObjectReader r(j, "");
  VehicleSpec s;
  if (!r.ok()) return r.Finish();
  s.name = r.StringOr("name", "");
  s.description = r.StringOr("description", "");
  s.mass_kg = r.Number("mass_kg");
  s.rotating_mass_kg = r.OptNumber("rotating_mass_kg");
  s.f0_n = r.OptNumber("f0_n");
  s.f1_n_per_mps = r.OptNumber("f1_n_per_mps");
  s.f2_n_per_mps2 = r.OptNumber("f2_n_per_mps2");
  s.cd = r.OptNumber("cd");
  s.frontal_area_m2 = r.OptNumber("frontal_area_m2");
  s.crr = r.OptNumber("crr");
  s.air_density_kg_per_m3 = r.NumberOr("air_density", 1.2);
  s.wheel_radius_m = r.Number("wheel_radius_m");
  s.aux_power_w = r.NumberOr("aux_power_w", 0.0);
  s.gear_ratios = r.Numbers("gear_ratios");
  s.gear_efficiency = r.OptNumbers("gear_efficiency");
  s.final_drive = r.Number("final_drive");
  s.final_drive_efficiency = r.NumberOr("final_drive_efficiency", 1.0);
  s.motor_ratio = r.NumberOr("motor_ratio", 1.0);
  s.motor_ratio_efficiency = r.NumberOr("motor_ratio_efficiency", 1.0);

  auto component = [&](const std::string& key, MapKind kind, auto read) {
    const Json* m = r.Raw(key);
    if (!m) {
      r.Fail(key, "missing");
      return;
    }
    if (IsMapReference(*m)) {
      if (!read_reference) {
        r.Fail(key, "is a reference to a stored map; inline the map to use it here");
        return;
      }
      if (m->contains("kind") && (*m)["kind"] != std::string(MapKindName(kind))) {
        r.FailStatus(Status::FieldError("/" + key + "/kind", "expected \"" + std::string(MapKindName(kind)) + "\""));
        return;
      }
      const Json& name = (*m)["name"];
      if (!name.is_string()) {
        r.FailStatus(Status::FieldError("/" + key + "/name", "expected a string, got " + JsonTypeName(name)));
        return;
      }
      std::optional<int> version;
      if (m->contains("version")) {
        const Json& v = (*m)["version"];
        if (!v.is_number_integer() || v.get<std::int64_t>() < 1 || v.get<std::int64_t>() > 1'000'000'000) {
          r.FailStatus(Status::FieldError("/" + key + "/version", "expected a version number >= 1"));
          return;
        }
        version = v.get<int>();
      }
      read_reference(r, key, kind, name.get<std::string>(), version, s);
      return;
    }
    ObjectReader sub(*m, "/" + key);
    if (sub.ok()) read(sub);
    r.FailStatus(sub.Finish());
  };
  component("engine", MapKind::kEngine, [&](ObjectReader& sub) { ReadEngine(sub, s.engine); });
  component("motor", MapKind::kMotor, [&](ObjectReader& sub) { ReadMotor(sub, s.motor); });
  component("battery", MapKind::kBattery, [&](ObjectReader& sub) { ReadBattery(sub, s.battery); });
  HEVCAL_RETURN_IF_ERROR(r.Finish());
  return s;
}

}  // namespace

Result<VehicleSpec> VehicleFromJson(const Json& j, const MapResolver& resolver) {
  if (!resolver) return ReadVehicle(j, {});
  return ReadVehicle(j, [&resolver](ObjectReader& r, const std::string& key, MapKind kind, const std::string& name,
                                    std::optional<int> version, VehicleSpec& s) {
    auto resolved = resolver(kind, name, version);
    if (!resolved.ok()) {
      r.FailStatus(resolved.status().Prefixed("/" + key));
      return;
    }
    ObjectReader sub(*resolved, "/" + key);
    switch (kind) {
      case MapKind::kEngine: ReadEngine(sub, s.engine); break;
      case MapKind::kMotor: ReadMotor(sub, s.motor); break;
      case MapKind::kBattery: ReadBattery(sub, s.battery); break;
    }
    r.FailStatus(sub.Finish());
  });
}

Result<VehicleSpec> VehicleFromJsonWithSpecs(const Json& j, const MapSpecResolver& resolver) {
  return ReadVehicle(j, [&resolver](ObjectReader& r, const std::string& key, MapKind kind, const std::string& name,
                                    std::optional<int> version, VehicleSpec& s) {
    r.FailStatus(resolver(kind, name, version, s).Prefixed("/" + key));
  });
}

Json VehicleToJson(const VehicleSpec& s) {
  Json j;
  j["name"] = s.name;
  if (!s.description.empty()) j["description"] = s.description;
  j["mass_kg"] = s.mass_kg;
  if (s.rotating_mass_kg) j["rotating_mass_kg"] = *s.rotating_mass_kg;
  if (s.f0_n) {
    j["f0_n"] = *s.f0_n;
    j["f1_n_per_mps"] = *s.f1_n_per_mps;
    j["f2_n_per_mps2"] = *s.f2_n_per_mps2;
  } else {
    if (s.cd) j["cd"] = *s.cd;
    if (s.frontal_area_m2) j["frontal_area_m2"] = *s.frontal_area_m2;
    if (s.crr) j["crr"] = *s.crr;
    j["air_density"] = s.air_density_kg_per_m3;
  }
  j["wheel_radius_m"] = s.wheel_radius_m;
  j["aux_power_w"] = s.aux_power_w;
  j["gear_ratios"] = s.gear_ratios;
  if (!s.gear_efficiency.empty()) j["gear_efficiency"] = s.gear_efficiency;
  j["final_drive"] = s.final_drive;
  j["final_drive_efficiency"] = s.final_drive_efficiency;
  j["motor_ratio"] = s.motor_ratio;
  j["motor_ratio_efficiency"] = s.motor_ratio_efficiency;
  j["engine"] = EngineToJson(s.engine);
  j["motor"] = MotorToJson(s.motor);
  j["battery"] = BatteryToJson(s.battery);
  return j;
}

Result<Vehicle> VehicleModelFromJson(const Json& j, const MapResolver& resolver) {
  HEVCAL_ASSIGN_OR_RETURN(VehicleSpec s, VehicleFromJson(j, resolver));
  return Vehicle::Create(std::move(s));
}

Result<DriveCycle> CycleFromJson(const Json& j, std::string fallback_name) {
  ObjectReader r(j, "");
  if (!r.ok()) return r.Finish();
  std::string name = r.StringOr("name", std::move(fallback_name));
  r.StringOr("description", "");
  std::vector<double> t = r.Numbers("time_s");
  std::vector<double> v;
  if (r.Has("speed_mps")) {
    v = r.Numbers("speed_mps");
  } else if (r.Has("speed_kph")) {
    v = r.Numbers("speed_kph", units::KphToMps);
  } else if (r.Has("speed_mph")) {
    v = r.Numbers("speed_mph", units::MphToMps);
  } else {
    r.Fail("speed_mps", "missing (give speed_mps, speed_kph or speed_mph)");
  }
  // The other speed columns, if present, are accepted and ignored.
  r.Raw("speed_kph");
  r.Raw("speed_mph");
  std::vector<double> grade = r.OptNumbers("grade_pct", Pct2Frac);
  HEVCAL_RETURN_IF_ERROR(r.Finish());
  return DriveCycle::Create(std::move(name), std::move(t), std::move(v), std::move(grade));
}

Json CycleToJson(const DriveCycle& c) {
  Json j{{"name", c.name()}, {"time_s", c.time_s()}, {"speed_mps", Rounded(c.speed_mps())}};
  if (!c.grade().empty()) j["grade_pct"] = Rounded(c.grade(), ToPct);
  return j;
}

Result<DriveCycle> CycleFromCsv(std::string_view text, std::string name, const CycleTextOptions& options) {
  return CycleFromTable(text, std::move(name), options);
}

Result<DriveCycle> CycleFromEpaText(std::string_view text, std::string name) {
  const std::vector<TextLine> lines = AllLines(text);
  size_t i = 0;
  for (; i < lines.size(); ++i) {
    if (AsciiLower(lines[i].text).find("test time") != std::string::npos) break;
  }
  if (i == lines.size()) return Status::InvalidArgument("no header line with \"Test Time, secs\" found");
  const std::string header = AsciiLower(lines[i].text);
  double scale = units::kMpsPerMph;
  if (header.find("km/h") != std::string::npos || header.find("kph") != std::string::npos ||
      header.find("km/hr") != std::string::npos) {
    scale = 1.0 / 3.6;
  } else if (header.find("mph") == std::string::npos) {
    return Status::InvalidArgument("line " + std::to_string(lines[i].number) +
                                   ": header names no speed unit (mph or km/h)");
  }
  HEVCAL_RETURN_IF_ERROR(CheckCycleLines(lines, i + 1));
  std::vector<double> t;
  std::vector<double> v;
  for (++i; i < lines.size(); ++i) {
    if (lines[i].text.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    const std::vector<std::string> f = SplitTextFields(lines[i].text);
    const std::string at = "line " + std::to_string(lines[i].number);
    if (f.size() < 2) return Status::InvalidArgument(at + ": expected a time and a speed");
    const auto tv = ParseNumber(f[0]);
    const auto vv = ParseNumber(f[1]);
    if (!tv || !vv) return Status::InvalidArgument(at + ": not a number");
    t.push_back(*tv);
    v.push_back(*vv * scale);
  }
  return DriveCycle::Create(std::move(name), std::move(t), std::move(v));
}

Result<DriveCycle> CycleFromText(std::string_view text, std::string name, const CycleTextOptions& options) {
  const auto first = text.find_first_not_of(" \t\r\n\xef\xbb\xbf");
  if (first != std::string_view::npos && text[first] == '{') {
    HEVCAL_ASSIGN_OR_RETURN(const Json j, ParseJson(text));
    return CycleFromJson(j, std::move(name));
  }
  if (AsciiLower(text.substr(0, std::min<size_t>(text.size(), 4096))).find("test time") != std::string::npos) {
    return CycleFromEpaText(text, std::move(name));
  }
  return CycleFromCsv(text, std::move(name), options);
}

}  // namespace hevcal::codec
