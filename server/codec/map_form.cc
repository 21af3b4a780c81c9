#include "server/codec/map_form.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>
#include <optional>
#include <set>

#include "server/codec/csv.h"
#include "server/util/utf8.h"

namespace hevcal::codec {
namespace {

using Json = nlohmann::json;

Status CellError(const TextLine& line, std::size_t column, std::string_view cell) {
  return Status::InvalidArgument("line " + std::to_string(line.number) + ", column " +
                                 std::to_string(column + 1) + ": not a number ('" +
                                 std::string(cell) + "')");
}

Result<std::vector<double>> ParseRow(const TextLine& line, const std::vector<std::string>& fields,
                                     std::size_t first) {
  std::vector<double> values;
  values.reserve(fields.size() - std::min(first, fields.size()));
  for (std::size_t c = first; c < fields.size(); ++c) {
    const auto value = ParseNumber(fields[c]);
    if (!value) return CellError(line, c, fields[c]);
    // "nan", "inf" and 1e999 parse, but no map holds them: said here, at the file's line
    // and column, instead of as a JSON index after the conversion (and the form's JSON stays
    // JSON: NaN has no JSON text; the multipart fuzz target).
    if (!std::isfinite(*value)) {
      return Status::InvalidArgument("line " + std::to_string(line.number) + ", column " + std::to_string(c + 1) +
                                     ": not a finite number ('" + fields[c] + "')");
    }
    values.push_back(*value);
  }
  return values;
}

}  // namespace

Result<GridCsv> ParseGridCsv(std::string_view text) {
  const std::vector<TextLine> lines = ContentLines(text);
  if (lines.empty()) return Status::InvalidArgument("empty file");
  const std::vector<std::string> header = SplitCsvLine(lines[0].text);
  const std::size_t backslash = header[0].find('\\');
  if (backslash == std::string::npos) {
    return Status::InvalidArgument("line " + std::to_string(lines[0].number) +
                                   ", column 1: the corner cell must name both axes as "
                                   "rowaxis\\colaxis (e.g. speed_rad_s\\torque_Nm)");
  }
  GridCsv grid;
  grid.row_axis = header[0].substr(0, backslash);
  grid.col_axis = header[0].substr(backslash + 1);
  if (header.size() < 2) return Status::InvalidArgument("line 1: the header has no column breakpoints");
  HEVCAL_ASSIGN_OR_RETURN(grid.cols, ParseRow(lines[0], header, 1));
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> fields = SplitCsvLine(lines[i].text);
    if (fields.size() != header.size()) {
      return Status::InvalidArgument("line " + std::to_string(lines[i].number) + ": expected " +
                                     std::to_string(header.size()) + " cells like the header, got " +
                                     std::to_string(fields.size()));
    }
    HEVCAL_ASSIGN_OR_RETURN(std::vector<double> row, ParseRow(lines[i], fields, 0));
    grid.rows.push_back(row.front());
    row.erase(row.begin());
    grid.values.push_back(std::move(row));
  }
  if (grid.rows.empty()) return Status::InvalidArgument("the grid has no rows");
  return grid;
}

Result<TableCsv> ParseTableCsv(std::string_view text) {
  const std::vector<TextLine> lines = ContentLines(text);
  if (lines.empty()) return Status::InvalidArgument("empty file");
  TableCsv table;
  table.names = SplitCsvLine(lines[0].text);
  table.columns.resize(table.names.size());
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> fields = SplitCsvLine(lines[i].text);
    if (fields.size() != table.names.size()) {
      return Status::InvalidArgument("line " + std::to_string(lines[i].number) + ": expected " +
                                     std::to_string(table.names.size()) + " cells like the header, got " +
                                     std::to_string(fields.size()));
    }
    HEVCAL_ASSIGN_OR_RETURN(const std::vector<double> row, ParseRow(lines[i], fields, 0));
    for (std::size_t c = 0; c < row.size(); ++c) table.columns[c].push_back(row[c]);
  }
  if (lines.size() < 2) return Status::InvalidArgument("the table has no rows");
  return table;
}

namespace {

struct KindLayout {
  std::string_view axis_field;             // "speed_rpm" | "soc_pct"
  std::vector<std::string_view> grids;     // fields that take a 2-D grid over (axis, torque)
  std::vector<std::string_view> tables;    // fields that take a 1-D table over the axis
  bool temperature_grids;                  // battery: grids over (soc, temp_C) -> 1-D
};

const KindLayout* LayoutFor(std::string_view kind) {
  static const KindLayout kEngine{"speed_rpm", {"fuel_gps", "efficiency"}, {"max_torque_nm"}, false};
  static const KindLayout kMotor{"speed_rpm", {"efficiency"}, {"max_torque_nm", "min_torque_nm"}, false};
  static const KindLayout kBattery{"soc_pct", {}, {"ocv_v", "r_discharge_ohm", "r_charge_ohm"}, true};
  if (kind == "engine") return &kEngine;
  if (kind == "motor") return &kMotor;
  if (kind == "battery") return &kBattery;
  return nullptr;
}

// Converts an axis named `axis` to the contract unit of `axis_field`; nullopt when the
// name is not an axis of that kind.
std::optional<std::vector<double>> ToContractAxis(std::string_view axis_field, std::string_view axis,
                                                  const std::vector<double>& values) {
  const std::string name = AsciiLower(axis);
  double scale = 0;
  if (axis_field == "speed_rpm") {
    if (name == "speed_rad_s" || name == "speed_radps") scale = 30.0 / std::numbers::pi;
    if (name == "speed_rpm") scale = 1.0;
  } else {
    if (name == "soc") scale = 100.0;
    if (name == "soc_pct") scale = 1.0;
  }
  if (scale == 0) return std::nullopt;
  std::vector<double> out(values);
  if (scale != 1.0) {
    for (double& v : out) v *= scale;
  }
  return out;
}

bool SameBreakpoints(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::abs(a[i] - b[i]) > 1e-9 * std::max({1.0, std::abs(a[i]), std::abs(b[i])})) return false;
  }
  return true;
}

std::string AxisNames(std::string_view axis_field) {
  return axis_field == "speed_rpm" ? "speed_rad_s or speed_rpm" : "soc (fraction) or soc_pct";
}

bool IsStringField(std::string_view key) {
  return key == "description" || key == "name" || key == "kind" || key == "fuel.name";
}

void SetDotted(Json& target, std::string_view key, Json value) {
  Json* node = &target;
  while (true) {
    const std::size_t dot = key.find('.');
    if (dot == std::string_view::npos) {
      (*node)[std::string(key)] = std::move(value);
      return;
    }
    Json& child = (*node)[std::string(key.substr(0, dot))];
    if (!child.is_object()) child = Json::object();
    node = &child;
    key.remove_prefix(dot + 1);
  }
}

// Collects the file parts of one map form into the map JSON, checking that all tables
// share their axes. Thread-compatible.
class FormBuilder {
 public:
  FormBuilder(std::string_view kind, const KindLayout& layout,
              const std::map<std::string, std::string>& fields)
      : kind_(kind), layout_(layout), fields_(fields) {}

  Status AddFile(const FormPart& part, Json& map) {
    const std::string pointer = "/" + part.name;
    const bool is_grid_field = std::find(layout_.grids.begin(), layout_.grids.end(), part.name) != layout_.grids.end();
    const bool is_table_field = std::find(layout_.tables.begin(), layout_.tables.end(), part.name) != layout_.tables.end();
    if (!is_grid_field && !is_table_field) {
      std::string expected;
      for (const auto list : {&layout_.grids, &layout_.tables}) {
        for (const auto f : *list) expected += (expected.empty() ? "" : ", ") + std::string(f);
      }
      return Status::FieldError(pointer, "not a table of a " + std::string(kind_) +
                                             " map (expected one of " + expected + ")");
    }
    const std::vector<TextLine> lines = ContentLines(part.body);
    const bool looks_like_grid =
        !lines.empty() && SplitCsvLine(lines[0].text)[0].find('\\') != std::string::npos;
    Status status = looks_like_grid && is_grid_field    ? AddGrid(part, map)
                    : looks_like_grid                   ? AddTemperatureGrid(part, map)
                    : is_table_field                    ? AddTable(part, map)
                                                        : Status::InvalidArgument(
                                                              "expected a 2-D grid CSV whose corner cell names both axes "
                                                              "(e.g. speed_rad_s\\torque_Nm)");
    return status.Prefixed(pointer);
  }

  void Finish(Json& map) const {
    if (axis_) map[std::string(layout_.axis_field)] = *axis_;
  }

 private:
  Status SetAxis(std::vector<double> values, const std::string& source) {
    if (!axis_) {
      axis_ = std::move(values);
      axis_source_ = source;
      return Status::Ok();
    }
    if (!SameBreakpoints(*axis_, values)) {
      return Status::InvalidArgument(std::string(layout_.axis_field) +
                                     " breakpoints differ from those of " + axis_source_);
    }
    return Status::Ok();
  }

  Status AddGrid(const FormPart& part, Json& map) {
    HEVCAL_ASSIGN_OR_RETURN(const GridCsv grid, ParseGridCsv(part.body));
    auto rows = ToContractAxis(layout_.axis_field, grid.row_axis, grid.rows);
    if (!rows) {
      return Status::InvalidArgument("row axis '" + grid.row_axis + "' is not " + AxisNames(layout_.axis_field));
    }
    if (AsciiLower(grid.col_axis) != "torque_nm") {
      return Status::InvalidArgument("column axis '" + grid.col_axis + "' is not torque_Nm");
    }
    HEVCAL_RETURN_IF_ERROR(SetAxis(std::move(*rows), part.name));
    if (!torque_) {
      torque_ = grid.cols;
      torque_source_ = part.name;
    } else if (!SameBreakpoints(*torque_, grid.cols)) {
      return Status::InvalidArgument("torque_nm breakpoints differ from those of " + torque_source_);
    }
    map["torque_nm"] = grid.cols;
    map[part.name] = grid.values;
    return Status::Ok();
  }

  Status AddTemperatureGrid(const FormPart& part, Json& map) {
    HEVCAL_ASSIGN_OR_RETURN(const GridCsv grid, ParseGridCsv(part.body));
    if (!layout_.temperature_grids || AsciiLower(grid.col_axis) != "temp_c") {
      return Status::InvalidArgument("expected a 1-D table with a header row, not a grid");
    }
    auto rows = ToContractAxis(layout_.axis_field, grid.row_axis, grid.rows);
    if (!rows) {
      return Status::InvalidArgument("row axis '" + grid.row_axis + "' is not " + AxisNames(layout_.axis_field));
    }
    const auto field = fields_.find("temperature_c");
    const auto temperature = field == fields_.end() ? std::nullopt : ParseNumber(field->second);
    if (!temperature) {
      return Status::InvalidArgument("a soc\\temp_C grid needs the form field temperature_c to pick its column");
    }
    std::string have;
    for (std::size_t c = 0; c < grid.cols.size(); ++c) {
      if (std::abs(grid.cols[c] - *temperature) <= 1e-9) {
        HEVCAL_RETURN_IF_ERROR(SetAxis(std::move(*rows), part.name));
        Json column = Json::array();
        for (const auto& row : grid.values) column.push_back(row[c]);
        map[part.name] = std::move(column);
        return Status::Ok();
      }
      have += (have.empty() ? "" : ", ") + Json(grid.cols[c]).dump();
    }
    return Status::InvalidArgument("no column for temperature_c=" + field->second + " (have " + have + ")");
  }

  Status AddTable(const FormPart& part, Json& map) {
    HEVCAL_ASSIGN_OR_RETURN(const TableCsv table, ParseTableCsv(part.body));
    std::optional<std::size_t> axis_column;
    std::optional<std::vector<double>> axis;
    std::vector<std::size_t> candidates;
    for (std::size_t c = 0; c < table.names.size(); ++c) {
      auto converted = ToContractAxis(layout_.axis_field, table.names[c], table.columns[c]);
      if (converted) {
        // Prefer the column already in the contract unit (speed_rpm over speed_rad_s).
        const bool exact = AsciiLower(table.names[c]) == layout_.axis_field;
        if (!axis_column || exact) {
          axis_column = c;
          axis = std::move(converted);
        }
        continue;
      }
      candidates.push_back(c);
    }
    if (!axis_column) {
      return Status::InvalidArgument("no axis column (" + AxisNames(layout_.axis_field) + ")");
    }
    std::optional<std::size_t> value_column;
    const auto chosen = fields_.find("columns." + part.name);
    if (chosen != fields_.end()) {
      for (const std::size_t c : candidates) {
        if (AsciiLower(table.names[c]) == AsciiLower(chosen->second)) value_column = c;
      }
      if (!value_column) return Status::InvalidArgument("no column named '" + chosen->second + "'");
    } else {
      for (const std::size_t c : candidates) {
        if (AsciiLower(table.names[c]) == part.name) value_column = c;
      }
      if (!value_column && candidates.size() == 1) value_column = candidates.front();
      if (!value_column) {
        std::string names;
        for (const std::size_t c : candidates) names += (names.empty() ? "" : ", ") + table.names[c];
        return Status::InvalidArgument("several value columns (" + names +
                                       "); name one with the form field columns." + part.name);
      }
    }
    HEVCAL_RETURN_IF_ERROR(SetAxis(std::move(*axis), part.name));
    map[part.name] = table.columns[*value_column];
    return Status::Ok();
  }

  std::string_view kind_;
  const KindLayout& layout_;
  const std::map<std::string, std::string>& fields_;
  std::optional<std::vector<double>> axis_;
  std::string axis_source_;
  std::optional<std::vector<double>> torque_;
  std::string torque_source_;
};

}  // namespace

Result<Json> MapJsonFromForm(std::string_view kind, std::string_view name,
                             const std::vector<FormPart>& parts) {
  const KindLayout* layout = LayoutFor(kind);
  if (layout == nullptr) return Status::FieldError("/kind", "must be engine, motor or battery");
  Json map = Json::object();
  map["kind"] = std::string(kind);
  map["name"] = std::string(name);
  std::map<std::string, std::string> fields;
  std::set<std::string> files;
  for (const FormPart& part : parts) {
    // Names and values end up in the JSON document, which holds UTF-8 only.
    if (!util::IsValidUtf8(part.name)) return Status::InvalidArgument("a form part's name is not valid UTF-8");
    if (part.is_file()) {
      // Like a scalar field, a table may be given once (no silent "last one wins").
      if (!files.insert(part.name).second) return Status::FieldError("/" + part.name, "file part given twice");
      continue;
    }
    if (!util::IsValidUtf8(part.body)) return Status::FieldError("/" + part.name, "not valid UTF-8");
    if (!fields.emplace(part.name, part.body).second) {
      return Status::FieldError("/" + part.name, "given twice");
    }
  }
  for (const auto& [key, text] : fields) {
    if (key.starts_with("columns.") || key == "temperature_c") continue;
    std::string_view value = text;
    while (!value.empty() && (value.back() == '\r' || value.back() == '\n')) value.remove_suffix(1);
    // A value that is no finite number ("nan") stays text, which the map's reader then
    // refuses as not a number.
    const auto number = IsStringField(key) ? std::nullopt : ParseNumber(value);
    SetDotted(map, key, number && std::isfinite(*number) ? Json(*number) : Json(std::string(value)));
  }
  FormBuilder builder(kind, *layout, fields);
  bool any_file = false;
  for (const FormPart& part : parts) {
    if (!part.is_file()) continue;
    any_file = true;
    HEVCAL_RETURN_IF_ERROR(builder.AddFile(part, map));
  }
  if (!any_file) {
    return Status::InvalidArgument("multipart/form-data map upload has no CSV file part");
  }
  builder.Finish(map);
  return map;
}

}  // namespace hevcal::codec
