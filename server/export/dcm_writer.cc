// The DCM export (KONSERVIERUNG_FORMAT 2.0), ASCII, '*' comment lines first, the objects of
// the label profile's model (server/export/ecu_model.h) in its order:
//   FUNKTIONEN               the profile's shift function (HevcalShift) and parameter
//                            function (HevcalParams, when there are parameters)
//   FESTWERT                 one per parameter (EINHEIT_W, WERT)
//   STUETZSTELLENVERTEILUNG  one per shared axis a table uses (EINHEIT_X, ST/X)
//   KENNFELD                 a map with inline axes: the gear map of each SOC layer (ST/X
//                            speed, ST/Y APP), with map_per_line the shift maps (ST/X APP,
//                            ST/Y SOC)
//   KENNLINIE                a curve with an inline axis: the shift lines (ST/X APP)
//   GRUPPENKENNFELD,         the same with shared axes: "*SSTX <axis>" ("*SSTY <axis>")
//   GRUPPENKENNLINIE         names the STUETZSTELLENVERTEILUNG, ST/X repeats its points
// At most six numbers follow one ST/X or WERT keyword; a long axis or row repeats the
// keyword. Values are physical, as the ECU holds them after quantization; numbers
// fixed-point with at most six decimals ('.' separator) or in full (precision=full).
#include "server/export/ecu_model.h"
#include "server/export/export_tables.h"

namespace hevcal::exports::internal {
namespace {

constexpr size_t kPerLine = 6;

// A DCM string: ASCII, no double quote inside.
std::string Str(std::string_view s) {
  std::string out = Ascii(s);
  for (char& c : out) {
    if (c == '"') c = '\'';
  }
  return "\"" + out + "\"";
}

void AppendNumbers(std::string& out, const char* keyword, const std::vector<std::string>& numbers) {
  for (size_t i = 0; i < numbers.size(); i += kPerLine) {
    out += "   " + std::string(keyword);
    for (size_t j = i; j < numbers.size() && j < i + kPerLine; ++j) out += " " + numbers[j];
    out += "\n";
  }
}

std::vector<std::string> Texts(const std::vector<double>& values, const TextStyle& style, size_t begin = 0,
                               size_t count = std::string::npos) {
  std::vector<std::string> out;
  for (size_t i = begin; i < values.size() && i - begin < count; ++i) out.push_back(style.Table(values[i]));
  return out;
}

void AppendAxis(std::string& out, const EcuAxis& a, const std::string& function, const TextStyle& style) {
  out += "STUETZSTELLENVERTEILUNG " + a.label + " " + std::to_string(a.written.size()) + "\n";
  out += "   LANGNAME " + Str(a.long_name) + "\n";
  out += "   FUNKTION " + function + "\n";
  out += "   EINHEIT_X " + Str(a.encoding.unit) + "\n";
  AppendNumbers(out, "ST/X", Texts(a.written, style));
  out += "END\n\n";
}

void AppendTable(std::string& out, const EcuModel& m, const EcuObject& o, const TextStyle& style) {
  const EcuAxis& x = m.axis(o.x_axis);
  const bool grouped = x.shared;
  if (o.kind == ObjectKind::kCurve) {
    out += std::string(grouped ? "GRUPPENKENNLINIE " : "KENNLINIE ") + o.label + " " + std::to_string(o.nx) + "\n";
  } else {
    out += std::string(grouped ? "GRUPPENKENNFELD " : "KENNFELD ") + o.label + " " + std::to_string(o.nx) + " " +
           std::to_string(o.ny) + "\n";
  }
  out += "   LANGNAME " + Str(o.long_name) + "\n";
  out += "   FUNKTION " + o.function + "\n";
  out += "   EINHEIT_X " + Str(x.encoding.unit) + "\n";
  if (o.kind == ObjectKind::kMap) out += "   EINHEIT_Y " + Str(m.axis(o.y_axis).encoding.unit) + "\n";
  out += "   EINHEIT_W " + Str(o.encoding.unit) + "\n";
  if (grouped) {
    out += "*SSTX " + x.label + "\n";
    if (o.kind == ObjectKind::kMap) out += "*SSTY " + m.axis(o.y_axis).label + "\n";
  }
  AppendNumbers(out, "ST/X", Texts(x.written, style));
  if (o.kind == ObjectKind::kCurve) {
    AppendNumbers(out, "WERT", Texts(o.written, style));
  } else {
    const EcuAxis& y = m.axis(o.y_axis);
    for (size_t j = 0; j < o.ny; ++j) {
      out += "   ST/Y " + style.Table(y.written[j]) + "\n";
      AppendNumbers(out, "WERT", Texts(o.written, style, j * o.nx, o.nx));
    }
  }
  out += "END\n\n";
}

}  // namespace

std::string WriteDcm(const CalibrationExport& c, const ExportTables& t, const EcuModel& m, const WriteContext& context) {
  const TextStyle& style = context.style;
  const codec::LabelProfile& p = *m.profile;
  std::string out;
  for (const std::string& line : HeaderLines(c, t, true, context)) out += "* " + Ascii(line) + "\n";
  out += "\nKONSERVIERUNG_FORMAT 2.0\n\nFUNKTIONEN\n";
  const std::string version = Str("v" + std::to_string(c.version));
  out += "   FKT " + p.shift_function + " " + version + " " + Str(c.name + ": shift schedule") + "\n";
  bool any_param = false;
  for (const EcuObject& o : m.objects) any_param = any_param || o.table == TableKind::kParameter;
  if (any_param) {
    out += "   FKT " + p.param_function + " " + version + " " + Str(c.name + ": torque-split and generation parameters") +
           "\n";
  }
  out += "END\n\n";

  bool axes_written = false;
  for (const EcuObject& o : m.objects) {
    if (o.kind == ObjectKind::kValue) {
      out += "FESTWERT " + o.label + "\n";
      out += "   LANGNAME " + Str(o.long_name) + "\n";
      out += "   FUNKTION " + o.function + "\n";
      out += "   EINHEIT_W " + Str(o.encoding.unit) + "\n";
      out += "   WERT " + FormatScalar(o.written[0]) + "\n";
      out += "END\n\n";
      continue;
    }
    if (!axes_written) {
      for (const EcuAxis& a : m.axes) {
        if (a.shared && a.used) AppendAxis(out, a, p.shift_function, style);
      }
      axes_written = true;
    }
    AppendTable(out, m, o, style);
  }
  return out;
}

}  // namespace hevcal::exports::internal
