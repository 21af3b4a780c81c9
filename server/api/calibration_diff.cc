#include "server/api/calibration_diff.h"

#include <cmath>
#include <map>
#include <string>

#include "core/units.h"
#include "server/codec/model_json.h"

namespace hevcal::api {
namespace {

using Json = nlohmann::json;

double Rounded(double x) { return codec::RoundSignificant(x, 12); }

// The layer index of `soc` in `layers`, or -1.
int LayerOf(const std::vector<double>& layers, double soc) {
  for (std::size_t i = 0; i < layers.size(); ++i) {
    if (std::abs(layers[i] - soc) < 1e-9) return static_cast<int>(i);
  }
  return -1;
}

void Flatten(const Json& j, const std::string& prefix, std::map<std::string, Json>& out) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) Flatten(value, prefix.empty() ? key : prefix + "/" + key, out);
  } else {
    out[prefix] = j;
  }
}

std::map<std::string, Json> Parameters(const codec::CalibrationDocument& d) {
  std::map<std::string, Json> out;
  Flatten(d.schedule_params, "params", out);
  Flatten(codec::ShiftLogicParamsToJson(d.calibration.shift_logic), "shift_logic", out);
  Flatten(codec::TorqueSplitParamsToJson(d.calibration.torque_split), "torque_split", out);
  return out;
}

Json Percentages(const std::vector<double>& fractions) {
  Json out = Json::array();
  for (const double f : fractions) out.push_back(Rounded(f * 100));
  return out;
}

// Appends the changes of one direction's lines of one layer.
void DiffLines(const std::vector<std::vector<double>>& from, const std::vector<std::vector<double>>& to,
               const std::vector<double>& app, double soc_pct, const char* direction, Json& out) {
  const std::size_t pairs = std::min(from.size(), to.size());
  for (std::size_t k = 0; k < pairs; ++k) {
    double max_change_mps = 0.0;
    std::size_t at = 0;
    int changed = 0;
    bool appears = false;
    for (std::size_t j = 0; j < app.size() && j < from[k].size() && j < to[k].size(); ++j) {
      const double a = from[k][j];
      const double b = to[k][j];
      if (std::isnan(a) && std::isnan(b)) continue;
      if (std::isnan(a) != std::isnan(b)) {
        ++changed;
        if (!appears) at = j;
        appears = true;
        continue;
      }
      const double change = std::abs(b - a);
      if (Rounded(units::MpsToKph(change)) == 0.0) continue;
      ++changed;
      if (!appears && change > max_change_mps) {
        max_change_mps = change;
        at = j;
      }
    }
    if (changed == 0) continue;
    const std::string pair = direction[0] == 'u' ? std::to_string(k + 1) + "-" + std::to_string(k + 2)
                                                 : std::to_string(k + 2) + "-" + std::to_string(k + 1);
    out.push_back({{"soc_pct", soc_pct},
                   {"pair", pair},
                   {"direction", direction},
                   {"max_change_kph", appears ? Json(nullptr) : Json(Rounded(units::MpsToKph(max_change_mps)))},
                   {"appears_or_disappears", appears},
                   {"at_app_pct", Rounded(app[at] * 100)},
                   {"changed_points", changed}});
  }
}

}  // namespace

Json DiffCalibrations(const codec::CalibrationDocument& from_doc, std::int64_t from_version,
                      const codec::CalibrationDocument& to_doc, std::int64_t to_version) {
  const ShiftSchedule& from = from_doc.calibration.schedule;
  const ShiftSchedule& to = to_doc.calibration.schedule;
  const bool same_grid = from.app == to.app && from.speed_mps == to.speed_mps;
  Json diff{{"from", from_version},
            {"to", to_version},
            {"grid_changed", !same_grid || from.soc != to.soc || from.gears != to.gears},
            {"gears", {{"from", from.gears}, {"to", to.gears}}},
            {"soc_pct", {{"from", Percentages(from.soc)}, {"to", Percentages(to.soc)}}}};
  Json gear_map = Json::array();
  Json shift_lines = Json::array();
  if (same_grid) {
    for (std::size_t l = 0; l < to.soc.size(); ++l) {
      const int fl = LayerOf(from.soc, to.soc[l]);
      if (fl < 0) continue;
      const double soc_pct = Rounded(to.soc[l] * 100);
      const auto& a = from.gear_map[static_cast<std::size_t>(fl)];
      const auto& b = to.gear_map[l];
      Json cells = Json::array();
      int changed = 0;
      for (std::size_t j = 0; j < to.app.size(); ++j) {
        for (std::size_t i = 0; i < to.speed_mps.size(); ++i) {
          if (a[j][i] == b[j][i]) continue;
          ++changed;
          if (cells.size() < kMaxListedCells) {
            cells.push_back({{"app_pct", Rounded(to.app[j] * 100)},
                             {"speed_kph", Rounded(units::MpsToKph(to.speed_mps[i]))},
                             {"from", a[j][i]},
                             {"to", b[j][i]}});
          }
        }
      }
      if (changed > 0) {
        gear_map.push_back({{"soc_pct", soc_pct}, {"changed_cells", changed}, {"cells", std::move(cells)}});
      }
      DiffLines(from.upshift_mps[static_cast<std::size_t>(fl)], to.upshift_mps[l], to.app, soc_pct, "up",
                shift_lines);
      DiffLines(from.downshift_mps[static_cast<std::size_t>(fl)], to.downshift_mps[l], to.app, soc_pct, "down",
                shift_lines);
    }
  }
  diff["gear_map"] = std::move(gear_map);
  diff["shift_lines"] = std::move(shift_lines);

  const std::map<std::string, Json> a = Parameters(from_doc);
  const std::map<std::string, Json> b = Parameters(to_doc);
  Json params = Json::array();
  std::map<std::string, int> names;
  for (const auto& [name, value] : a) names[name] = 0;
  for (const auto& [name, value] : b) names[name] = 0;
  for (const auto& [name, unused] : names) {
    const auto ia = a.find(name);
    const auto ib = b.find(name);
    const Json va = ia == a.end() ? Json(nullptr) : ia->second;
    const Json vb = ib == b.end() ? Json(nullptr) : ib->second;
    if (va != vb) params.push_back({{"name", name}, {"from", va}, {"to", vb}});
  }
  diff["params"] = std::move(params);
  return diff;
}

}  // namespace hevcal::api
