#include "server/codec/schedule_json.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/units.h"
#include "server/codec/json_reader.h"
#include "server/codec/model_json.h"

namespace hevcal::codec {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string At(const std::string& pointer, size_t i) { return pointer + "/" + std::to_string(i); }

// Every number and boolean of a schedule's params becomes an export parameter whose label
// is the path of its key, nested objects joined with '_' (gen_shaping_min_gap_kph): a key
// that cannot be part of a label, or two paths that make the same one, would store a
// calibration no export can write (found by the calibration_json fuzz target). So a key
// has letters, digits and single '_' between them, and a path at most kMaxParamPath
// characters (an export label holds 128 with its prefixes); each failing key is named.
constexpr size_t kMaxParamPath = 64;

std::string ParamKeyProblem(const std::string& key) {
  if (key.empty()) return "a parameter name must not be empty";
  for (char c : key) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') {
      return std::string("a parameter name has only letters, digits and '_' (it is part of an export label), "
                         "got '") + c + "'";
    }
  }
  if (key.front() == '_' || key.back() == '_' || key.find("__") != std::string::npos) {
    return "a parameter name has single '_' between letters or digits (it is part of an export label)";
  }
  return "";
}

void CheckParamKeys(const Json& params, const std::string& path, const std::string& pointer,
                    std::vector<std::string>& paths, Status& status) {
  for (const auto& [key, value] : params.items()) {
    const std::string where = pointer + "/" + PointerEscape(key);
    if (const std::string problem = ParamKeyProblem(key); !problem.empty()) {
      status.Update(Status::FieldError(where, problem));
      continue;
    }
    const std::string name = path.empty() ? key : path + "_" + key;
    if (value.is_object()) {
      CheckParamKeys(value, name, where, paths, status);
    } else if (value.is_number() || value.is_boolean()) {
      if (name.size() > kMaxParamPath) {
        status.Update(Status::FieldError(where, "the parameter's path " + name + " is longer than " +
                                                    std::to_string(kMaxParamPath) + " characters"));
      } else if (std::find(paths.begin(), paths.end(), name) != paths.end()) {
        status.Update(Status::FieldError(where, "the parameter's path " + name + " is another parameter's too"));
      } else {
        paths.push_back(name);
      }
    }
  }
}

Json Scaled(const std::vector<double>& v, double factor) {
  Json a = Json::array();
  for (double x : v) a.push_back(RoundSignificant(x * factor));
  return a;
}

// [layer][pair][app] in m/s → kph with null for NaN.
Json Lines(const std::vector<std::vector<std::vector<double>>>& lines) {
  Json layers = Json::array();
  for (const auto& layer : lines) {
    Json pairs = Json::array();
    for (const auto& pair : layer) {
      Json row = Json::array();
      for (double v : pair) {
        if (std::isnan(v)) {
          row.push_back(nullptr);
        } else {
          row.push_back(RoundSignificant(units::MpsToKph(v)));
        }
      }
      pairs.push_back(std::move(row));
    }
    layers.push_back(std::move(pairs));
  }
  return layers;
}

// Reads an array nested `depth` deep (depth 3 = [[[x]]]) of leaves via `leaf`, which
// returns an error Status or OK.
template <typename T, typename Leaf>
Status ReadNested3(const Json& j, const std::string& pointer, Leaf leaf,
                   std::vector<std::vector<std::vector<T>>>& out) {
  auto expect_array = [](const Json& a, const std::string& p) {
    return a.is_array() ? Status::Ok() : Status::FieldError(p, "expected an array, got " + JsonTypeName(a));
  };
  HEVCAL_RETURN_IF_ERROR(expect_array(j, pointer));
  out.assign(j.size(), {});
  for (size_t a = 0; a < j.size(); ++a) {
    const std::string pa = At(pointer, a);
    HEVCAL_RETURN_IF_ERROR(expect_array(j[a], pa));
    out[a].assign(j[a].size(), {});
    for (size_t b = 0; b < j[a].size(); ++b) {
      const std::string pb = At(pa, b);
      HEVCAL_RETURN_IF_ERROR(expect_array(j[a][b], pb));
      out[a][b].resize(j[a][b].size());
      for (size_t c = 0; c < j[a][b].size(); ++c) {
        HEVCAL_RETURN_IF_ERROR(leaf(j[a][b][c], At(pb, c), out[a][b][c]));
      }
    }
  }
  return Status::Ok();
}

Status ReadGear(const Json& e, const std::string& pointer, int& out) {
  if (!e.is_number_integer()) return Status::FieldError(pointer, "expected a gear number, got " + JsonTypeName(e));
  const auto g = e.get<long long>();
  if (g < 1 || g > 64) return Status::FieldError(pointer, "gear " + std::to_string(g) + " is outside 1..64");
  out = static_cast<int>(g);
  return Status::Ok();
}

Status ReadSpeedOrNull(const Json& e, const std::string& pointer, double& out) {
  if (e.is_null()) {
    out = kNaN;
    return Status::Ok();
  }
  if (!e.is_number()) return Status::FieldError(pointer, "expected a speed in kph or null, got " + JsonTypeName(e));
  const double v = e.get<double>();
  if (!std::isfinite(v)) return Status::FieldError(pointer, "not finite");
  if (v < 0) return Status::FieldError(pointer, "must be >= 0");
  out = units::KphToMps(v);
  return Status::Ok();
}

// The required "gear_map", "upshift_kph" and "downshift_kph" of `r` (a schedule or its
// "raw" object).
void ReadMapAndLines(ObjectReader& r, std::vector<std::vector<std::vector<int>>>* gear_map,
                     std::vector<std::vector<std::vector<double>>>* up,
                     std::vector<std::vector<std::vector<double>>>* down) {
  for (const char* key : {"gear_map", "upshift_kph", "downshift_kph"}) {
    const Json* e = r.Raw(key);
    if (e == nullptr) {
      r.Fail(key, "missing");
      continue;
    }
    if (!r.ok()) continue;
    const std::string pointer = r.PointerTo(key);
    if (std::string(key) == "gear_map") {
      r.FailStatus(ReadNested3<int>(*e, pointer, ReadGear, *gear_map));
    } else {
      r.FailStatus(ReadNested3<double>(*e, pointer, ReadSpeedOrNull, std::string(key) == "upshift_kph" ? *up : *down));
    }
  }
}

}  // namespace

Json ScheduleToJson(const ShiftSchedule& s, const Json& params, const Json& source) {
  Json j = Json::object();
  j["kind"] = "shift_schedule";
  j["soc_dependent"] = s.soc_dependent;
  j["gears"] = s.gears;
  j["app_pct"] = Scaled(s.app, 100.0);
  j["speed_kph"] = Scaled(s.speed_mps, 3.6);
  j["soc_pct"] = Scaled(s.soc, 100.0);
  j["gear_map"] = s.gear_map;
  j["upshift_kph"] = Lines(s.upshift_mps);
  j["downshift_kph"] = Lines(s.downshift_mps);
  if (s.raw) {
    j["raw"] = {{"gear_map", s.raw->gear_map},
                {"upshift_kph", Lines(s.raw->upshift_mps)},
                {"downshift_kph", Lines(s.raw->downshift_mps)}};
  }
  j["params"] = params;
  j["source"] = source;
  return j;
}

Result<ScheduleDocument> ScheduleDocumentFromJson(const Json& j) {
  ObjectReader r(j, "");
  ScheduleDocument doc;
  ShiftSchedule& s = doc.schedule;
  const std::string kind = r.String("kind");
  if (r.ok() && kind != "shift_schedule") r.Fail("kind", "expected \"shift_schedule\", got \"" + kind + "\"");
  s.gears = r.Integer("gears");
  s.app = r.Numbers("app_pct", units::PctToFraction);
  s.speed_mps = r.Numbers("speed_kph", units::KphToMps);
  s.soc = r.Numbers("soc_pct", units::PctToFraction);
  s.soc_dependent = r.BoolOr("soc_dependent", s.soc.size() > 1);
  ReadMapAndLines(r, &s.gear_map, &s.upshift_mps, &s.downshift_mps);
  r.Object("raw", false, [&](ObjectReader& o) {
    RawSchedule raw;
    ReadMapAndLines(o, &raw.gear_map, &raw.upshift_mps, &raw.downshift_mps);
    if (o.ok()) s.raw = std::move(raw);
  });
  for (const char* key : {"params", "source"}) {
    const Json* e = r.Raw(key);
    if (e == nullptr) continue;
    if (!e->is_object()) {
      r.Fail(key, "expected an object, got " + JsonTypeName(*e));
    } else {
      (std::string(key) == "params" ? doc.params : doc.source) = *e;
    }
  }
  Status params_status;
  std::vector<std::string> param_paths;
  CheckParamKeys(doc.params, "", "/params", param_paths, params_status);
  Status read = r.Finish();
  read.Update(params_status);
  HEVCAL_RETURN_IF_ERROR(read);
  HEVCAL_RETURN_IF_ERROR(ValidateShiftSchedule(s));
  return doc;
}

Result<ShiftSchedule> ScheduleFromJson(const Json& j) {
  HEVCAL_ASSIGN_OR_RETURN(ScheduleDocument doc, ScheduleDocumentFromJson(j));
  return std::move(doc.schedule);
}

Json GenerationParamsToJson(const GenerationParams& p) {
  Json j = Json::object();
  j["app_pct"] = Scaled(p.app, 100.0);
  j["speed_kph"] = Scaled(p.speed_mps, 3.6);
  j["weight_efficiency"] = p.weight_efficiency;
  j["weight_power_loss"] = p.weight_power_loss;
  j["hysteresis_kph"] = RoundSignificant(units::MpsToKph(p.hysteresis_mps));
  j["soc_pct"] = Scaled(p.soc_layers, 100.0);
  j["soc_target_pct"] = RoundSignificant(units::FractionToPct(p.soc_target));
  j["current_saturation_a"] = p.current_saturation_a;
  j["soc_sigma_pct"] = RoundSignificant(units::FractionToPct(p.soc_sigma));
  j["shaping"] = {{"enabled", p.shaping.enabled},
                  {"monotone_in_app", p.shaping.monotone_in_app},
                  {"ordered_pairs", p.shaping.ordered_pairs},
                  {"min_gap_kph", RoundSignificant(units::MpsToKph(p.shaping.min_gap_mps))},
                  {"max_island_cells", p.shaping.max_island_cells}};
  return j;
}

Result<GenerationParams> GenerationParamsFromJson(const Json& j) {
  ObjectReader r(j, "");
  GenerationParams p;
  if (r.Has("app_pct") && r.Has("app_step_pct")) r.Fail("app_step_pct", "give app_pct or app_step_pct, not both");
  if (r.Has("app_pct")) p.app = r.Numbers("app_pct", units::PctToFraction);
  if (auto step = r.OptNumber("app_step_pct")) {
    if (!(*step > 0 && *step <= 100)) {
      r.Fail("app_step_pct", "must be in (0, 100]");
    } else {
      p.app = UniformGrid(0.0, 100.0, *step);
      for (double& x : p.app) x = units::PctToFraction(x);
    }
  }
  const bool stepped = r.Has("speed_step_kph") || r.Has("speed_max_kph");
  if (r.Has("speed_kph") && stepped) {
    r.Fail(r.Has("speed_step_kph") ? "speed_step_kph" : "speed_max_kph",
           "give speed_kph or speed_step_kph/speed_max_kph, not both");
  }
  if (r.Has("speed_kph")) p.speed_mps = r.Numbers("speed_kph", units::KphToMps);
  if (stepped) {  // read even after an earlier error, so that their own errors are reported too
    const double step = r.NumberOr("speed_step_kph", 3.125);
    const double max = r.NumberOr("speed_max_kph", 131.25);
    if (!(step > 0 && step <= 200)) r.Fail("speed_step_kph", "must be in (0, 200]");
    if (!(max >= 0 && max <= 200)) r.Fail("speed_max_kph", "must be in [0, 200]");
    if (r.ok()) {
      p.speed_mps = UniformGrid(0.0, max, step);
      for (double& x : p.speed_mps) x = units::KphToMps(x);
    }
  }
  p.weight_efficiency = r.NumberOr("weight_efficiency", p.weight_efficiency);
  p.weight_power_loss = r.NumberOr("weight_power_loss", p.weight_power_loss);
  if (auto h = r.OptNumber("hysteresis_kph")) p.hysteresis_mps = units::KphToMps(*h);
  if (auto t = r.OptNumber("soc_target_pct")) MoveSocTarget(&p, units::PctToFraction(*t));  // before soc_pct
  if (r.Has("soc_pct")) p.soc_layers = r.Numbers("soc_pct", units::PctToFraction);
  p.current_saturation_a = r.NumberOr("current_saturation_a", p.current_saturation_a);
  if (auto s = r.OptNumber("soc_sigma_pct")) p.soc_sigma = units::PctToFraction(*s);
  r.Object("shaping", false, [&](ObjectReader& o) {
    ShapingParams& sp = p.shaping;
    sp.enabled = o.BoolOr("enabled", sp.enabled);
    sp.monotone_in_app = o.BoolOr("monotone_in_app", sp.monotone_in_app);
    sp.ordered_pairs = o.BoolOr("ordered_pairs", sp.ordered_pairs);
    if (auto g = o.OptNumber("min_gap_kph")) sp.min_gap_mps = units::KphToMps(*g);
    sp.max_island_cells = o.OptInteger("max_island_cells").value_or(sp.max_island_cells);
  });
  // Fields the reader refused keep their (valid) defaults, so the range checks add only
  // errors of their own: both kinds are reported at once.
  Status status = r.Finish();
  const Status ranges = ValidateGenerationParams(p);
  for (const FieldIssue& issue : ranges.issues()) {
    const bool known = std::any_of(status.issues().begin(), status.issues().end(),
                                   [&](const FieldIssue& seen) { return seen.pointer == issue.pointer; });
    if (!known) status.Update(Status::FieldError(issue.pointer, issue.reason));
  }
  HEVCAL_RETURN_IF_ERROR(status);
  return p;
}

}  // namespace hevcal::codec
