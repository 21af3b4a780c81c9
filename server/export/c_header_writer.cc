// The typed C pair (issue 15): `h` declares, `c` defines. Both compile as C99 and as C++
// (extern "C"), with -Wall -Wextra -pedantic. With the label profile's C prefix P (default
// "hevcal"; macros upper-case):
//   P_app_pct[P_NUM_APP], P_speed_kph[P_NUM_SPEED], P_soc_pct[P_NUM_SOC]      breakpoints
//   P_gear_map[P_NUM_SOC][P_NUM_APP][P_NUM_SPEED]                             gears 1..K
//   P_upshift_kph[P_NUM_SOC][P_NUM_PAIRS][P_NUM_APP]                          k -> k+1
//   P_downshift_kph[P_NUM_SOC][P_NUM_PAIRS][P_NUM_APP]                        k+1 -> k
//   P_param_<label>                                                           parameters
// Each array has the data type the profile gives its table or axis (uint8_t ... double, from
// <stdint.h>) and holds the raw values the ECU holds; P_<ARRAY>_FACTOR and P_<ARRAY>_OFFSET
// (P_APP_PCT_FACTOR, P_UPSHIFT_KPH_OFFSET, P_PARAM_<LABEL>_FACTOR, ...) give
// physical = raw * factor + offset (1 and 0 under the default profile, whose types are
// double but for the uint8_t gear map). The header has the sizes, the identification, the
// never-shift speed (P_NEVER_SHIFT_KPH) and extern declarations, so the tables exist once
// (in the .c, which includes the header by its file name) however many files include it.
// The include guard is P_CALIBRATION_<NAME>_H_ (no "__", not starting with '_').
#include <cctype>
#include <charconv>

#include "server/export/ecu_model.h"
#include "server/export/export_tables.h"

namespace hevcal::exports::internal {
namespace {

// A C comment must not contain "*/".
std::string CommentText(std::string_view s) {
  std::string out = Ascii(s);
  for (size_t p = out.find("*/"); p != std::string::npos; p = out.find("*/")) out.replace(p, 2, "* /");
  return out;
}

// A C string literal's contents.
std::string CString(std::string_view s) {
  std::string out;
  for (char c : Ascii(s)) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  return out;
}

// A double literal: always with a '.' or an exponent, so that it reads as a double.
std::string DoubleLiteral(const std::string& number) {
  return number.find_first_of(".e") == std::string::npos ? number + ".0" : number;
}

std::string Upper(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return s;
}

// Identifier() with runs of '_' folded into one and no '_' at either end: a guard part.
std::string GuardPart(std::string_view name) {
  std::string out;
  for (char c : Identifier(name)) {
    if (c == '_' && (out.empty() || out.back() == '_')) continue;
    out.push_back(c);
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out.empty() ? "CALIBRATION" : Upper(out);
}

// One raw value as a literal of the type.
std::string Literal(double raw, codec::EcuType type, const TextStyle& style) {
  if (codec::EcuTypeIsInteger(type)) {
    const auto v = static_cast<long long>(raw);
    if (type == codec::EcuType::kSlong && v == -2147483648LL) return "(-2147483647 - 1)";
    return std::to_string(v) + (type == codec::EcuType::kUlong ? "u" : "");
  }
  if (type == codec::EcuType::kFloat32) {
    if (!style.full) return DoubleLiteral(style.Table(raw)) + "f";
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof(buf), static_cast<float>(raw));
    return DoubleLiteral(std::string(buf, r.ptr)) + "f";
  }
  return DoubleLiteral(style.full ? FormatScalar(raw) : style.Table(raw));
}

std::string List(const std::vector<double>& raw, codec::EcuType type, const TextStyle& style) {
  std::string out = "{";
  for (size_t i = 0; i < raw.size(); ++i) out += (i ? ", " : "") + Literal(raw[i], type, style);
  return out + "}";
}

// The C view of the model: the arrays in hevcal's layout, each with its type and values.
struct CArray {
  std::string name, dims, comment;
  codec::EcuType type = codec::EcuType::kFloat64;
  codec::Conversion conversion;
  std::string macro;  // conversion macro stem ("UPSHIFT_KPH"); empty for parameters
  std::string body;   // the initializer
};

std::vector<CArray> Arrays(const ExportTables& t, const EcuModel& m, const std::string& prefix,
                           const TextStyle& style) {
  const std::string P = Upper(prefix);
  std::vector<CArray> out;
  const char* axis_names[] = {"app_pct", "speed_kph", "soc_pct"};
  const char* axis_sizes[] = {"_NUM_APP", "_NUM_SPEED", "_NUM_SOC"};
  const char* axis_comments[] = {"Accelerator pedal position [%]", "Vehicle speed [kph]",
                                 "State of charge of each layer [%]"};
  for (int a = 0; a < 3; ++a) {
    const EcuAxis& axis = m.axes[a];
    out.push_back({prefix + "_" + axis_names[a], "[" + P + axis_sizes[a] + "]", axis_comments[a], axis.encoding.type,
                   axis.encoding.conversion, Upper(axis_names[a]), "  " + List(axis.raw, axis.encoding.type, style)});
  }
  // Gear maps and shift lines from the model's objects, into [layer][...] order.
  const size_t layers = t.soc_pct.size(), pairs = static_cast<size_t>(t.pairs()), n_app = t.app_pct.size();
  std::vector<std::vector<double>> gear(layers);
  std::vector<std::vector<std::vector<double>>> up(layers, std::vector<std::vector<double>>(pairs)), dn = up;
  codec::Encoding gear_enc, up_enc, dn_enc;
  for (const EcuObject& o : m.objects) {
    if (o.table == TableKind::kGearMap) {
      gear[*o.layer] = o.raw;
      gear_enc = o.encoding;
    } else if (o.table == TableKind::kUpshift || o.table == TableKind::kDownshift) {
      const bool is_up = o.table == TableKind::kUpshift;
      auto& lines = is_up ? up : dn;
      (is_up ? up_enc : dn_enc) = o.encoding;
      const size_t pair = static_cast<size_t>(std::min(o.from_gear, o.to_gear) - 1);
      for (size_t l = 0; l < layers; ++l) {
        if (o.layer && *o.layer != l) continue;
        const size_t row = o.layer ? 0 : l;  // map_per_line: one row of APP values per layer
        lines[l][pair].assign(o.raw.begin() + static_cast<long>(row * n_app),
                              o.raw.begin() + static_cast<long>((row + 1) * n_app));
      }
    }
  }
  auto nested = [&](const std::vector<std::vector<double>>& rows, codec::EcuType type, const std::string& indent) {
    std::string s = indent + "{\n";
    for (size_t i = 0; i < rows.size(); ++i) s += indent + "  " + List(rows[i], type, style) + (i + 1 < rows.size() ? ",\n" : "\n");
    return s + indent + "}";
  };
  std::string gear_body = "{\n";
  for (size_t l = 0; l < layers; ++l) {
    std::vector<std::vector<double>> rows;
    for (size_t j = 0; j < n_app; ++j) {
      rows.emplace_back(gear[l].begin() + static_cast<long>(j * t.speed_kph.size()),
                        gear[l].begin() + static_cast<long>((j + 1) * t.speed_kph.size()));
    }
    gear_body += nested(rows, gear_enc.type, "  ") + (l + 1 < layers ? ",\n" : "\n");
  }
  gear_body += "}";
  out.push_back({prefix + "_gear_map", "[" + P + "_NUM_SOC][" + P + "_NUM_APP][" + P + "_NUM_SPEED]",
                 "Gear map [soc layer][app][speed], gears 1.." + P + "_NUM_GEARS", gear_enc.type, gear_enc.conversion,
                 "GEAR_MAP", gear_body});
  for (const bool is_up : {true, false}) {
    std::string body = "{\n";
    const auto& lines = is_up ? up : dn;
    for (size_t l = 0; l < layers; ++l) body += nested(lines[l], (is_up ? up_enc : dn_enc).type, "  ") + (l + 1 < layers ? ",\n" : "\n");
    body += "}";
    out.push_back({prefix + (is_up ? "_upshift_kph" : "_downshift_kph"),
                   "[" + P + "_NUM_SOC][" + P + "_NUM_PAIRS][" + P + "_NUM_APP]",
                   is_up ? "Upshift speed k -> k+1 [kph], [soc layer][k - 1][app]"
                         : "Downshift speed k+1 -> k [kph], [soc layer][k - 1][app]",
                   (is_up ? up_enc : dn_enc).type, (is_up ? up_enc : dn_enc).conversion,
                   is_up ? "UPSHIFT_KPH" : "DOWNSHIFT_KPH", body});
  }
  for (const EcuObject& o : m.objects) {
    if (o.table != TableKind::kParameter) continue;
    std::string comment = "[" + o.encoding.unit + "] " + o.long_name;
    if (!o.encoding.conversion.identity()) {
      comment += "; physical = raw * " + FormatScalar(o.encoding.conversion.factor) + " + " +
                 FormatScalar(o.encoding.conversion.offset);
    }
    out.push_back({prefix + "_param_" + o.label, "", comment, o.encoding.type, o.encoding.conversion,
                   "PARAM_" + Upper(o.label), Literal(o.raw[0], o.encoding.type, style)});
  }
  return out;
}

std::string Header(const CalibrationExport& c, const ExportTables& t, const WriteContext& context,
                   const std::string& what) {
  std::string out = "/*\n";
  for (const std::string& line : HeaderLines(c, t, true, context)) out += " * " + CommentText(line) + "\n";
  out += " *\n" + what + " */\n";
  return out;
}

}  // namespace

std::string WriteCHeader(const CalibrationExport& c, const ExportTables& t, const EcuModel& m,
                         const WriteContext& context) {
  const std::string& prefix = m.profile->c_prefix;
  const std::string P = Upper(prefix);
  const std::string guard = P + "_CALIBRATION_" + GuardPart(c.name) + "_H_";
  std::string out = Header(c, t, context,
                           " * C99 and C++ declarations; the definitions are the `c` export (" +
                               FileName(c.name, c.version, ExportFormat::kCSource) +
                               "): compile it once.\n"
                               " * " + P + "_NEVER_SHIFT_KPH stands for JSON null (C has none). Lines are indexed\n"
                               " * [soc layer][k - 1][app] for the shift k -> k+1 (upshift) and k+1 -> k (downshift);\n"
                               " * the gear map [soc layer][app][speed]. Interpolate shift speeds linearly in APP and\n"
                               " * SOC, clamped at the ends. Arrays hold raw values: physical = raw * _FACTOR + _OFFSET.\n");
  out += "#ifndef " + guard + "\n#define " + guard + "\n\n#include <stdint.h>\n\n";
  out += "#define " + P + "_CALIBRATION_NAME \"" + CString(c.name) + "\"\n";
  out += "#define " + P + "_CALIBRATION_VERSION " + std::to_string(c.version) + "\n";
  out += "#define " + P + "_CONTENT_SHA256 \"" + CString(c.content_sha256) + "\"\n";
  out += "#define " + P + "_NUM_GEARS " + std::to_string(t.gears) + "\n";
  out += "#define " + P + "_NUM_PAIRS " + std::to_string(t.pairs()) + "\n";
  out += "#define " + P + "_NUM_APP " + std::to_string(t.app_pct.size()) + "\n";
  out += "#define " + P + "_NUM_SPEED " + std::to_string(t.speed_kph.size()) + "\n";
  out += "#define " + P + "_NUM_SOC " + std::to_string(t.soc_pct.size()) + "\n";
  out += "#define " + P + "_SOC_DEPENDENT " + std::string(t.soc_dependent ? "1" : "0") + "\n";
  out += "#define " + P + "_NEVER_SHIFT_KPH " + DoubleLiteral(FormatScalar(m.never_kph)) + "\n";
  const std::vector<CArray> arrays = Arrays(t, m, prefix, context.style);
  for (const CArray& a : arrays) {
    if (a.macro.empty()) continue;
    out += "#define " + P + "_" + a.macro + "_FACTOR " + DoubleLiteral(FormatScalar(a.conversion.factor)) + "\n";
    out += "#define " + P + "_" + a.macro + "_OFFSET " + DoubleLiteral(FormatScalar(a.conversion.offset)) + "\n";
  }
  out += "\n#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
  for (const CArray& a : arrays) {
    out += "/* " + CommentText(a.comment) + " */\nextern const " + std::string(codec::EcuTypeCName(a.type)) + " " +
           a.name + a.dims + ";\n";
  }
  out += "\n#ifdef __cplusplus\n}\n#endif\n\n#endif /* " + guard + " */\n";
  return out;
}

std::string WriteCSource(const CalibrationExport& c, const ExportTables& t, const EcuModel& m,
                         const WriteContext& context) {
  const std::string header = FileName(c.name, c.version, ExportFormat::kCHeader);
  std::string out = Header(c, t, context,
                           " * C99 and C++ definitions of the tables declared in " + header +
                               " (the `h` export); compile this file once.\n");
  out += "#include \"" + CString(header) + "\"\n\n";
  for (const CArray& a : Arrays(t, m, m.profile->c_prefix, context.style)) {
    out += "const " + std::string(codec::EcuTypeCName(a.type)) + " " + a.name + a.dims + " =" +
           (a.dims.empty() ? " " : "\n") + a.body + ";\n\n";
  }
  return out;
}

}  // namespace hevcal::exports::internal
