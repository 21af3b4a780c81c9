// The a2l export: an ASAP2 1.7 (ASAM MCD-2 MC, ASAP2_VERSION 1 71) description of exactly
// the objects the DCM and CDFX of the same label profile carry (server/export/ecu_model.h),
// so that INCA, CANape or vCDM load those files against it:
//   /begin PROJECT, /begin HEADER, /begin MODULE
//     MOD_COMMON      DEPOSIT ABSOLUTE, BYTE_ORDER (MSB_LAST little-endian, MSB_FIRST
//                     big-endian), natural alignments
//     MOD_PAR         VERSION, SYSTEM_CONSTANTs naming the calibration, version and hash
//     COMPU_METHOD    one per profile entry in use: IDENTICAL, or LINEAR with
//                     COEFFS_LINEAR factor offset (physical = factor * raw + offset)
//     RECORD_LAYOUT   RL_FNC_<type> (FNC_VALUES only: values and tables on shared axes),
//                     RL_AXIS_<type> (AXIS_PTS_X), RL_CURVE_<x>_<type>, RL_MAP_<x>_<y>_<type>
//                     (inline axis points first, then FNC_VALUES; ROW_DIR: x varies fastest)
//     AXIS_PTS        one per shared axis a table uses
//     CHARACTERISTIC  VALUE per parameter, CURVE / MAP per table with one AXIS_DESCR per
//                     axis (STD_AXIS, or COM_AXIS with AXIS_PTS_REF)
//     FUNCTION        the profile's shift and parameter functions with DEF_CHARACTERISTIC
// Addresses are the profile's (memory.base_address lays the objects out in this order);
// without them every address is 0 and the file describes the data for offline use. Limits
// are the physical range of each data type under its conversion.
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "server/export/ecu_model.h"
#include "server/export/export_tables.h"

namespace hevcal::exports::internal {
namespace {

using codec::EcuType;
using codec::Encoding;

std::string Quoted(std::string_view text) {
  std::string out;
  for (char c : Ascii(text.substr(0, 255))) out.push_back(c == '"' ? '\'' : c == '\\' ? '/' : c);
  return "\"" + out + "\"";
}

std::string Hex(std::optional<std::uint64_t> address) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "0x%08llX", static_cast<unsigned long long>(address.value_or(0)));
  return buf;
}

std::string TypeName(EcuType t) { return std::string(codec::EcuTypeName(t)); }

// The physical range of the type under the conversion.
std::pair<double, double> Limits(const Encoding& e) {
  const double a = codec::EcuTypeMin(e.type) * e.conversion.factor + e.conversion.offset;
  const double b = codec::EcuTypeMax(e.type) * e.conversion.factor + e.conversion.offset;
  return {std::min(a, b), std::max(a, b)};
}

// "%Length.Layout": decimals enough for one raw step of an integer type, 6 for floats.
std::string Format(const Encoding& e) {
  int decimals = 6;
  if (codec::EcuTypeIsInteger(e.type)) {
    decimals = 0;
    const double step = std::fabs(e.conversion.factor);
    while (decimals < 9 && std::fabs(step * std::pow(10.0, decimals) - std::round(step * std::pow(10.0, decimals))) > 1e-9) {
      ++decimals;
    }
  }
  return "\"%" + std::to_string(decimals + 10) + "." + std::to_string(decimals) + "\"";
}

std::string CommentText(std::string_view s) {
  std::string out = Ascii(s);
  for (size_t p = out.find("*/"); p != std::string::npos; p = out.find("*/")) out.replace(p, 2, "* /");
  return out;
}

class Writer {
 public:
  Writer(const EcuModel& m) : m_(m) {}

  // The COMPU_METHOD of a profile entry (made once).
  std::string CompuMethod(const std::string& key, const std::string& long_name, const Encoding& e) {
    const std::string name = "CM_" + key;
    if (!compu_seen_.insert(name).second) return name;
    compu_ += "    /begin COMPU_METHOD " + name + " " + Quoted(long_name) + " " +
              (e.conversion.identity() ? "IDENTICAL" : "LINEAR") + " " + Format(e) + " " + Quoted(e.unit) + "\n";
    if (!e.conversion.identity()) {
      compu_ += "      COEFFS_LINEAR " + FormatScalar(e.conversion.factor) + " " + FormatScalar(e.conversion.offset) + "\n";
    }
    compu_ += "    /end COMPU_METHOD\n\n";
    return name;
  }

  // A RECORD_LAYOUT by its parts: inline axis types (0, 1 or 2) and the value type.
  std::string RecordLayout(const std::vector<EcuType>& axis_types, EcuType value_type, bool axis_only) {
    std::string name = axis_only ? "RL_AXIS" : axis_types.empty() ? "RL_FNC" : axis_types.size() == 1 ? "RL_CURVE" : "RL_MAP";
    for (EcuType t : axis_types) name += "_" + TypeName(t);
    if (!axis_only) name += "_" + TypeName(value_type);
    if (!layout_seen_.insert(name).second) return name;
    layouts_ += "    /begin RECORD_LAYOUT " + name + "\n";
    int position = 1;
    const char* axis_keywords[] = {"AXIS_PTS_X", "AXIS_PTS_Y"};
    for (size_t i = 0; i < axis_types.size(); ++i) {
      layouts_ += "      " + std::string(axis_keywords[i]) + " " + std::to_string(position++) + " " +
                  TypeName(axis_types[i]) + " INDEX_INCR DIRECT\n";
    }
    if (!axis_only) layouts_ += "      FNC_VALUES " + std::to_string(position) + " " + TypeName(value_type) + " ROW_DIR DIRECT\n";
    layouts_ += "    /end RECORD_LAYOUT\n\n";
    return name;
  }

  std::string AxisCompu(const EcuAxis& a) { return CompuMethod("axis_" + a.name, a.long_name, a.encoding); }

  std::string AxisDescr(const EcuAxis& a) {
    const auto [lo, hi] = Limits(a.encoding);
    std::string out = "      /begin AXIS_DESCR " + std::string(a.shared ? "COM_AXIS" : "STD_AXIS") + " NO_INPUT_QUANTITY " +
                      AxisCompu(a) + " " + std::to_string(a.written.size()) + " " + FormatScalar(lo) + " " +
                      FormatScalar(hi) + "\n";
    if (a.shared) out += "        AXIS_PTS_REF " + a.label + "\n";
    out += "        FORMAT " + Format(a.encoding) + "\n";
    out += "      /end AXIS_DESCR\n";
    return out;
  }

  std::string Objects() {
    std::string out;
    for (const EcuAxis& a : m_.axes) {
      if (!a.shared || !a.used) continue;
      const auto [lo, hi] = Limits(a.encoding);
      out += "    /begin AXIS_PTS " + a.label + " " + Quoted(a.long_name) + " " + Hex(a.address) +
             " NO_INPUT_QUANTITY " + RecordLayout({a.encoding.type}, a.encoding.type, true) + " 0 " + AxisCompu(a) + " " +
             std::to_string(a.written.size()) + " " + FormatScalar(lo) + " " + FormatScalar(hi) + "\n";
      out += "      FORMAT " + Format(a.encoding) + "\n";
      out += "    /end AXIS_PTS\n\n";
      functions_[m_.profile->shift_function].push_back(a.label);
    }
    for (const EcuObject& o : m_.objects) {
      std::vector<EcuType> inline_axes;
      for (int index : {o.x_axis, o.y_axis}) {
        if (index >= 0 && !m_.axis(index).shared) inline_axes.push_back(m_.axis(index).encoding.type);
      }
      // Distinct prefixes, so that a parameter label never names another entry's method.
      const std::string key = o.table == TableKind::kParameter ? "par_" + o.label
                              : o.table == TableKind::kGearMap ? "tab_gear_map"
                              : o.table == TableKind::kUpshift ? "tab_upshift"
                                                               : "tab_downshift";
      const std::string compu =
          CompuMethod(key, o.table == TableKind::kParameter ? o.long_name : key.substr(4) + " conversion", o.encoding);
      const auto [lo, hi] = Limits(o.encoding);
      const char* type = o.kind == ObjectKind::kValue ? "VALUE" : o.kind == ObjectKind::kCurve ? "CURVE" : "MAP";
      out += "    /begin CHARACTERISTIC " + o.label + " " + Quoted(o.long_name) + " " + type + " " + Hex(o.address) + " " +
             RecordLayout(inline_axes, o.encoding.type, false) + " 0 " + compu + " " + FormatScalar(lo) + " " +
             FormatScalar(hi) + "\n";
      if (o.x_axis >= 0) out += AxisDescr(m_.axis(o.x_axis));
      if (o.y_axis >= 0) out += AxisDescr(m_.axis(o.y_axis));
      out += "      FORMAT " + Format(o.encoding) + "\n";
      out += "    /end CHARACTERISTIC\n\n";
      functions_[o.function].push_back(o.label);
    }
    return out;
  }

  std::string Functions(const std::string& name) {
    std::string out;
    for (const std::string& function : {m_.profile->shift_function, m_.profile->param_function}) {
      const auto it = functions_.find(function);
      if (it == functions_.end()) continue;
      out += "    /begin FUNCTION " + function + " " +
             Quoted(name + (function == m_.profile->shift_function ? ": shift schedule"
                                                                    : ": torque-split and generation parameters")) +
             "\n      /begin DEF_CHARACTERISTIC\n";
      for (const std::string& label : it->second) out += "        " + label + "\n";
      out += "      /end DEF_CHARACTERISTIC\n    /end FUNCTION\n\n";
    }
    return out;
  }

  const std::string& compu() const { return compu_; }
  const std::string& layouts() const { return layouts_; }

 private:
  const EcuModel& m_;
  std::string compu_, layouts_;
  std::set<std::string> compu_seen_, layout_seen_;
  std::map<std::string, std::vector<std::string>> functions_;
};

}  // namespace

std::string WriteA2l(const CalibrationExport& c, const ExportTables& t, const EcuModel& m, const WriteContext& context) {
  std::string out = "/*\n";
  for (const std::string& line : HeaderLines(c, t, true, context)) out += " * " + CommentText(line) + "\n";
  out += " * " +
         std::string(m.addressed ? "addresses: laid out from the profile's memory.base_address"
                                 : "addresses: the profile gives none (0x00000000): a description for offline data") +
         "\n */\n\n";
  const std::string ident = LetterIdentifier(c.name);
  const std::string version = "v" + std::to_string(c.version);
  Writer w(m);
  const std::string objects = w.Objects();
  const std::string functions = w.Functions(c.name);

  out += "ASAP2_VERSION 1 71\n";
  out += "/begin PROJECT " + ident + " " + Quoted("hevcal calibration " + c.name + " " + version) + "\n";
  out += "  /begin HEADER " + Quoted("generated by hevcal from " + c.name + " " + version) + "\n";
  out += "    VERSION " + Quoted(version) + "\n";
  out += "  /end HEADER\n\n";
  out += "  /begin MODULE " + ident + " " + Quoted(c.name + " " + version + " (label profile " + m.profile->name + ")") +
         "\n\n";
  out += "    /begin MOD_COMMON " + Quoted("hevcal") + "\n";
  out += "      DEPOSIT ABSOLUTE\n";
  out += std::string("      BYTE_ORDER ") + (m.profile->byte_order == codec::ByteOrder::kBigEndian ? "MSB_FIRST" : "MSB_LAST") +
         "\n";
  out += "      ALIGNMENT_BYTE 1\n      ALIGNMENT_WORD 2\n      ALIGNMENT_LONG 4\n";
  out += "      ALIGNMENT_FLOAT32_IEEE 4\n      ALIGNMENT_FLOAT64_IEEE 8\n";
  out += "    /end MOD_COMMON\n\n";
  out += "    /begin MOD_PAR " + Quoted("hevcal calibration " + c.name) + "\n";
  out += "      VERSION " + Quoted(version) + "\n";
  out += "      SYSTEM_CONSTANT \"hevcal_calibration\" " + Quoted(c.name) + "\n";
  out += "      SYSTEM_CONSTANT \"hevcal_version\" " + Quoted(std::to_string(c.version)) + "\n";
  out += "      SYSTEM_CONSTANT \"hevcal_content_sha256\" " + Quoted(c.content_sha256) + "\n";
  out += "      SYSTEM_CONSTANT \"hevcal_never_shift_kph\" " + Quoted(FormatScalar(m.never_kph)) + "\n";
  out += "    /end MOD_PAR\n\n";
  out += w.compu();
  out += w.layouts();
  out += objects;
  out += functions;
  out += "  /end MODULE\n/end PROJECT\n";
  return out;
}

}  // namespace hevcal::exports::internal
