#include "server/codec/cycle_text.h"

#include <algorithm>
#include <cmath>

#include "core/limits.h"

#include "server/codec/delimited_text.h"
#include "server/codec/unit_text.h"

namespace hevcal::codec {
namespace {

std::string Lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}

// Lower case with '_' for spaces, so "Vehicle Speed" and "vehicle_speed" compare equal.
std::string Key(std::string_view s) {
  std::string out = Lower(s);
  std::replace(out.begin(), out.end(), ' ', '_');
  return out;
}

bool OneOf(const std::string& key, std::initializer_list<std::string_view> names) {
  return std::find(names.begin(), names.end(), key) != names.end();
}

// The unit of a column: its header or units-row unit, else what its name carries.
std::string ColumnUnit(const DelimitedColumn& c) { return !c.unit.empty() ? c.unit : UnitFromName(c.name); }

// "# step_s: 0.1" / "# step_s = 0.1" among the comment lines.
std::optional<double> StepFromComments(const std::vector<std::string>& comments) {
  for (const std::string& c : comments) {
    const std::string k = Lower(c);
    if (k.rfind("step_s", 0) != 0) continue;
    size_t at = k.find_first_of(":=", 6);
    if (at == std::string::npos) continue;
    const auto v = ParseNumberCell(std::string_view(c).substr(at + 1), false);
    if (v && std::isfinite(*v)) return *v;
  }
  return std::nullopt;
}

}  // namespace

Result<DriveCycle> CycleFromTable(std::string_view text, std::string name, const CycleTextOptions& options) {
  // The lines against the cycle_points limit before any is parsed, so that a body of a million
  // lines is refused in milliseconds; the header and a units row are allowed for, and
  // DriveCycle::Create checks the exact count.
  constexpr double kHeaderLines = 2;
  const auto lines = static_cast<double>(std::count(text.begin(), text.end(), '\n'));
  HEVCAL_RETURN_IF_ERROR(CheckLimit("/time_s", &Limits::cycle_points, std::max(0.0, lines - kHeaderLines)));
  HEVCAL_ASSIGN_OR_RETURN(const DelimitedTable t, ParseDelimitedText(text));
  const std::string at_header = "line " + std::to_string(t.header_line);
  int t_col = -1;
  int v_col = -1;
  int v_rank = 99;
  double v_scale = 1.0;
  int g_col = -1;
  double g_scale = 1.0;
  std::string unitless_speed;
  for (size_t c = 0; c < t.columns.size(); ++c) {
    const DelimitedColumn& col = t.columns[c];
    const std::string key = Key(col.name);
    const std::string unit = ColumnUnit(col);
    const auto scale = ParseUnit(unit);
    if (t_col < 0 && OneOf(key, {"time_s", "time", "t_s", "cycsecs", "secs", "seconds", "test_time", "elapsed_time",
                                 "time_ms", "zeit"})) {
      t_col = static_cast<int>(c);
      continue;
    }
    if (OneOf(key, {"speed_mps", "speed_kph", "speed_kmh", "speed_mph", "speed_m_s", "speed_km_h", "cycmps", "speed",
                    "vehicle_speed", "target_speed", "velocity", "geschwindigkeit"})) {
      if (!scale || scale->quantity != Quantity::kSpeed) {
        if (unitless_speed.empty()) unitless_speed = t.ColumnLabel(c) + (unit.empty() ? "" : " (unit '" + unit + "')");
        continue;
      }
      const int rank = scale->to_si == 1.0 ? 0 : (std::abs(scale->to_si - 1.0 / 3.6) < 1e-12 ? 1 : 2);
      if (rank < v_rank) {
        v_col = static_cast<int>(c);
        v_rank = rank;
        v_scale = scale->to_si;
      }
      continue;
    }
    if (g_col < 0 && OneOf(key, {"grade", "cycgrade", "grade_pct", "road_grade", "gradient", "slope"})) {
      g_col = static_cast<int>(c);
      g_scale = (unit.empty() || (scale && scale->quantity == Quantity::kFraction)) ? (scale ? scale->to_si : 1.0) : -1;
      if (g_scale < 0) {
        return Status::InvalidArgument(at_header + ", " + t.ColumnLabel(c) + ": grade unit '" + unit +
                                       "' (use a fraction, '-' or '%')");
      }
    }
  }
  if (v_col < 0) {
    if (!unitless_speed.empty()) {
      return Status::InvalidArgument(at_header + ", " + unitless_speed +
                                     ": no speed unit (write speed [km/h], speed_kph, speed_mps or a units row)");
    }
    if (t_col < 0) return Status::InvalidArgument(at_header + ": header has no time_s column");
    return Status::InvalidArgument(at_header + ": header has no speed_mps, speed_kph or speed_mph column");
  }
  HEVCAL_ASSIGN_OR_RETURN(const std::vector<double>* speed, t.Numbers(static_cast<size_t>(v_col)));
  const std::vector<double>* time = nullptr;
  double t_scale = 1.0;
  std::optional<double> step;
  if (t_col >= 0) {
    HEVCAL_ASSIGN_OR_RETURN(time, t.Numbers(static_cast<size_t>(t_col)));
    const std::string unit = ColumnUnit(t.columns[static_cast<size_t>(t_col)]);
    if (!unit.empty()) {
      const auto scale = ParseUnit(unit);
      if (!scale || scale->quantity != Quantity::kTime) {
        return Status::InvalidArgument(at_header + ", " + t.ColumnLabel(static_cast<size_t>(t_col)) +
                                       ": time unit '" + unit + "' (use s, ms, min or h)");
      }
      t_scale = scale->to_si;
    }
  } else {
    step = options.step_s ? options.step_s : StepFromComments(t.comments);
    if (!step) {
      return Status::InvalidArgument(at_header +
                                     ": no time column (time_s, time [s], cycSecs, ...); a speed-only trace needs "
                                     "its step: add a line '# step_s: 1' or give step_s");
    }
    if (!(*step > 0) || !std::isfinite(*step)) {
      return Status::InvalidArgument(at_header + ": step_s must be a positive number of seconds");
    }
  }
  const std::vector<double>* grade = nullptr;
  if (g_col >= 0) {
    HEVCAL_ASSIGN_OR_RETURN(grade, t.Numbers(static_cast<size_t>(g_col)));
  }

  std::vector<double> ts;
  std::vector<double> vs;
  std::vector<double> gs;
  ts.reserve(t.rows());
  vs.reserve(t.rows());
  for (size_t r = 0; r < t.rows(); ++r) {
    const std::string at = "line " + std::to_string(t.row_lines[r]);
    if (time != nullptr && std::isnan((*time)[r])) {
      return Status::InvalidArgument(at + ", " + t.ColumnLabel(static_cast<size_t>(t_col)) + ": missing value");
    }
    if (std::isnan((*speed)[r])) {
      return Status::InvalidArgument(at + ", " + t.ColumnLabel(static_cast<size_t>(v_col)) + ": missing value");
    }
    ts.push_back(time != nullptr ? (*time)[r] * t_scale : static_cast<double>(r) * *step);
    vs.push_back((*speed)[r] * v_scale);
    if (grade != nullptr) {
      if (std::isnan((*grade)[r])) {
        return Status::InvalidArgument(at + ", " + t.ColumnLabel(static_cast<size_t>(g_col)) + ": missing value");
      }
      gs.push_back((*grade)[r] * g_scale);
    }
  }
  return DriveCycle::Create(std::move(name), std::move(ts), std::move(vs), std::move(gs));
}

}  // namespace hevcal::codec
