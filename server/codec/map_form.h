// Builds the contract JSON of a map from the parts of a multipart/form-data upload of grid
// CSVs (the layout of ../shared/data/README.md) and scalar form fields, so that a CSV upload
// and a JSON upload of the same data canonicalise to the same content and SHA-256. The
// HTTP map upload and `hevcal import` both use it. Lines and fields are cut by csv.h.
//
// Parts:
//  - A file part is named after the contract field it fills.
//    2-D grids (corner cell "rowaxis\colaxis"):
//      engine: fuel_gps or efficiency    rows speed_rad_s | speed_rpm, columns torque_Nm
//      motor:  efficiency                 rows speed_rad_s | speed_rpm, columns torque_Nm
//      battery: ocv_v, r_discharge_ohm, r_charge_ohm with rows soc (fraction) | soc_pct and
//               columns temp_C; the form field temperature_c picks the column
//    1-D tables (a header row; the axis column is speed_rad_s | speed_rpm, or soc | soc_pct):
//      engine: max_torque_nm; motor: max_torque_nm, min_torque_nm;
//      battery: ocv_v, r_discharge_ohm, r_charge_ohm
//    The value column of a 1-D table is the one named columns.<field> (a form field, e.g.
//    columns.max_torque_nm=peak_torque_Nm), else the one whose lower-cased name is the field
//    (max_torque_Nm), else the only non-axis column.
//    Every table of one map must share its axis (the grid's speed or SOC breakpoints).
//  - A plain field sets a scalar: idle_rpm=800, capacity_ah=39.2, description=...; dotted
//    names nest (fuel.name=gasoline, fuel.lhv_j_per_g=42600). Values that read as numbers
//    become numbers, except description, name and fuel.name.
// Axis units are converted to the contract's (rad/s -> rpm, SOC fraction -> percent); the
// codec's canonical form rounds them to 12 significant digits.
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_MAP_FORM_H_
#define HEVCAL_SERVER_CODEC_MAP_FORM_H_

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/status.h"
#include "server/codec/form_part.h"

namespace hevcal::codec {

// A parsed 2-D grid CSV.
struct GridCsv {
  std::string row_axis;  // "speed_rad_s"
  std::string col_axis;  // "torque_Nm"
  std::vector<double> rows;
  std::vector<double> cols;
  std::vector<std::vector<double>> values;  // [row][col]
};

// A parsed 1-D CSV: column names and the columns' values.
struct TableCsv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
};

// Errors name the line and column ("line 3, column 5: not a number ('x')").
Result<GridCsv> ParseGridCsv(std::string_view text);
Result<TableCsv> ParseTableCsv(std::string_view text);

// The contract map JSON of `kind` ("engine" | "motor" | "battery") named `name`. Errors
// carry the part as pointer ("/fuel_gps: line 3, column 5: not a number ('x')").
Result<nlohmann::json> MapJsonFromForm(std::string_view kind, std::string_view name,
                                       const std::vector<FormPart>& parts);

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_MAP_FORM_H_
