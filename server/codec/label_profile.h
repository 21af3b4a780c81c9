// Label profiles (issue 15): how hevcal's calibration parameters are named, typed and laid
// out in an ECU's terms, for the exports that an ECU toolchain loads (DCM, CDFX, A2L, the
// typed C pair, the tidy CSV; server/export/calibration_export.h).
//
// A profile maps every hevcal object to an ECU label, a data type (UBYTE, SBYTE, UWORD,
// SWORD, ULONG, SLONG, FLOAT32_IEEE, FLOAT64_IEEE) and a conversion (identity, or linear:
// physical = raw * factor + offset, with a unit name). Its objects:
//   axes        app (APP %), speed (vehicle speed km/h), soc (SOC %): inline (STD_AXIS, the
//               points stored with every table) or shared (one axis object, COM_AXIS /
//               AXIS_PTS / STUETZSTELLENVERTEILUNG, referenced by the tables)
//   tables      gear_map (gear over speed x APP, one map per SOC layer), upshift and
//               downshift (the shift lines); labels are templates with {from} and {to} (the
//               gears of the shift), {soc} (the layer's SOC, "35", "35p5") and {layer}
//               ("_Soc35" in a SOC-dependent schedule, "" in a 2-D one)
//   parameters  one entry per hevcal scalar (by its export name, "ts_cost_function_w1_ev_loss");
//               scalars without an entry are exported with their own name and
//               `default_parameter`'s type, or left out (`other_parameters: "omit"`)
// and the layout of 3-D shift lines (`curve_per_layer`: one curve over APP per line and SOC
// layer, as hevcal always wrote them; `map_per_line`: one APP x SOC map per shift line), the
// "never shifts" value (never_shift_kph, default 999: read as +infinity), the text precision
// (default: six decimals; full: the shortest text that reads back as the same double) and
// optional ECU addresses (memory.base_address: objects laid out one after another in file
// order, each aligned to its element size; an entry's own `address` pins it).
//
// DefaultLabelProfile() is what hevcal exported before profiles existed: its labels
// (ShftUp_1_2_Soc35, GearMap_Soc35, ts_*), inline axes, curve_per_layer, FLOAT64_IEEE
// identity everywhere, 999 for never, six decimals.
//
// Labels must be legal C99, C++17 and ASAP2 identifiers: a letter, then letters, digits
// and '_', no "__", at most kMaxLabelLength characters, not a C/C++ keyword nor an ASAP2
// keyword. ValidateLabelProfile() checks every field and that no two labels can collide
// (the templates expanded for a probe schedule); the values (does a data type hold them
// after conversion?) are checked when a calibration is exported through the profile.
//
// Plain data (value types); thread-compatible. Functions are thread-safe.
#ifndef HEVCAL_SERVER_CODEC_LABEL_PROFILE_H_
#define HEVCAL_SERVER_CODEC_LABEL_PROFILE_H_

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "core/status.h"

namespace hevcal::codec {

inline constexpr size_t kMaxLabelLength = 128;

// The ASAP2 data types.
enum class EcuType { kUbyte, kSbyte, kUword, kSword, kUlong, kSlong, kFloat32, kFloat64 };

// "UBYTE" ... "FLOAT64_IEEE"; nullopt for anything else.
std::optional<EcuType> ParseEcuType(std::string_view name);
std::string_view EcuTypeName(EcuType type);
// Bytes of one value (1, 2, 4 or 8).
int EcuTypeSize(EcuType type);
bool EcuTypeIsInteger(EcuType type);
// The raw range an integer type holds ([-128, 127] for SBYTE); +-FLT_MAX / DBL_MAX for floats.
double EcuTypeMin(EcuType type);
double EcuTypeMax(EcuType type);
// The C99 <stdint.h> type: "uint8_t" ... "float", "double".
std::string_view EcuTypeCName(EcuType type);

// physical = raw * factor + offset. Identity when factor 1 and offset 0.
struct Conversion {
  double factor = 1.0;  // finite, != 0
  double offset = 0.0;  // finite
  bool identity() const { return factor == 1.0 && offset == 0.0; }
};

// How one object (or one family of table objects) is held by the ECU.
struct Encoding {
  EcuType type = EcuType::kFloat64;
  Conversion conversion;
  std::string unit;  // display name of the physical unit; empty = hevcal's ("km/h", "%", "-")
};

// One axis: inline (STD_AXIS) unless `shared`.
struct AxisProfile {
  bool shared = false;
  std::string label;  // the shared axis object's label; required when shared
  std::string long_name;  // empty = hevcal's description
  Encoding encoding;
  std::optional<std::uint64_t> address;  // of the shared axis object
};

// A family of table objects (one per SOC layer and/or shift pair).
struct TableProfile {
  std::string label;      // a template ({from}, {to}, {soc}, {layer})
  std::string long_name;  // empty = hevcal's description (a template too)
  Encoding encoding;
  std::optional<std::uint64_t> address;  // of the first object; the others follow it
};

struct ParameterProfile {
  std::string label;  // empty = the parameter's own export name
  std::string long_name;
  Encoding encoding;
  std::optional<std::uint64_t> address;
};

enum class ShiftLineLayout { kCurvePerLayer, kMapPerLine };
enum class Precision { kDefault, kFull };
enum class ByteOrder { kLittleEndian, kBigEndian };

struct LabelProfile {
  std::string name = "default";
  std::string description;
  ShiftLineLayout shift_line_layout = ShiftLineLayout::kCurvePerLayer;
  double never_shift_kph = 999.0;  // > every speed of the grid; held by the shift-line types
  Precision precision = Precision::kDefault;
  std::string shift_function = "HevcalShift";    // DCM FUNKTION, CDFX SW-FEATURE-REF, A2L FUNCTION
  std::string param_function = "HevcalParams";
  std::optional<std::uint64_t> base_address;     // memory.base_address
  ByteOrder byte_order = ByteOrder::kLittleEndian;
  AxisProfile app, speed, soc;
  TableProfile gear_map, upshift, downshift;
  std::map<std::string, ParameterProfile> parameters;  // by hevcal export name
  Encoding default_parameter;
  bool omit_other_parameters = false;
  // The C prefix of the typed .h/.c pair ("hevcal_": hevcal_upshift_kph, HEVCAL_NUM_APP).
  std::string c_prefix = "hevcal";
};

// hevcal's own labels and doubles (see the file comment).
const LabelProfile& DefaultLabelProfile();

// Every field, with the JSON pointer of the profile document ("/tables/upshift/label:
// 'ShftUp' repeats for every shift pair: add {from} or {to}").
Status ValidateLabelProfile(const LabelProfile& profile);

// A legal label (see the file comment); the reason when not.
std::optional<std::string> LabelProblem(std::string_view label);

// A table label template expanded: {from}, {to}, {soc}, {layer} (see TableProfile).
// `soc` is the layer's SOC text ("35", "35p5"); `layer` the suffix ("_Soc35" or "").
std::string ExpandLabel(std::string_view templ, int from, int to, std::string_view soc, std::string_view layer);
// The first "{...}" of `templ` that is not {from}, {to}, {soc} or {layer} (or an unmatched
// brace), or empty when there is none.
std::string UnknownPlaceholder(std::string_view templ);

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_LABEL_PROFILE_H_
