// The .m export: a MATLAB/Octave script that builds one struct, `hevcal`, holding the
// breakpoint and table arrays a Simulink n-D Lookup Table takes:
//   hevcal.app_pct, hevcal.speed_kph, hevcal.soc_pct    breakpoints (row vectors)
//   hevcal.gear_map                                      APP x speed x SOC (3-D array)
//   hevcal.ShftUp_1_2, ..., hevcal.ShftDn_2_1, ...       APP x SOC shift speeds in kph
//   hevcal.params.<name>                                 parameters (unit in the comment)
// and the identification (name, version, source, content_sha256, never_shift_kph).
#include "server/export/export_tables.h"

namespace hevcal::exports::internal {
namespace {

std::string Quote(std::string_view s) {
  std::string out = "'";
  for (char c : Ascii(s)) {
    if (c == '\'') out.push_back('\'');
    out.push_back(c);
  }
  return out + "'";
}

std::string RowVector(const std::vector<double>& v, const TextStyle& style) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) out += (i ? " " : "") + style.Table(v[i]);
  return out + "]";
}

// Rows = APP, columns = SOC layers: lines[layer][k-1][app].
std::string AppBySoc(const std::vector<std::vector<std::vector<double>>>& lines, size_t pair, size_t n_app,
                     const WriteContext& context) {
  std::string out = "[\n";
  for (size_t j = 0; j < n_app; ++j) {
    out += "  ";
    for (size_t l = 0; l < lines.size(); ++l) {
      out += (l ? " " : "") + context.style.Kph(lines[l][pair][j], context.never_kph);
    }
    out += "\n";
  }
  return out + "];\n";
}

// A struct field name starts with a letter.
std::string FieldName(std::string_view name) {
  std::string id = Identifier(name);
  if (!((id[0] >= 'a' && id[0] <= 'z') || (id[0] >= 'A' && id[0] <= 'Z'))) id = "p" + id;
  return id;
}

}  // namespace

std::string WriteMatlab(const CalibrationExport& c, const ExportTables& t, const WriteContext& context) {
  const TextStyle& style = context.style;
  std::string out;
  for (const std::string& line : HeaderLines(c, t, true, context)) out += "% " + Ascii(line) + "\n";
  out +=
      "%\n"
      "% Simulink n-D Lookup Table: the gear is a 3-D table hevcal.gear_map with breakpoints\n"
      "% hevcal.app_pct, hevcal.speed_kph, hevcal.soc_pct (use nearest/flat: gears are discrete);\n"
      "% each shift line is a 2-D table, e.g. hevcal.ShftUp_1_2, with breakpoints hevcal.app_pct\n"
      "% and hevcal.soc_pct (linear, clamped at the ends).\n";
  if (t.soc_pct.size() == 1) {
    out += "% One SOC layer: use 1-D tables over hevcal.app_pct for the shift lines and a 2-D table\n"
           "% over hevcal.app_pct, hevcal.speed_kph for the gear map.\n";
  }
  out += "hevcal = struct();\n";
  out += "hevcal.name = " + Quote(c.name) + ";\n";
  out += "hevcal.version = " + std::to_string(c.version) + ";\n";
  out += "hevcal.content_sha256 = " + Quote(c.content_sha256) + ";\n";
  out += "hevcal.source = " + Quote(SourceSummary(c.source)) + ";\n";
  out += "hevcal.gears = " + std::to_string(t.gears) + ";\n";
  out += "hevcal.soc_dependent = " + std::string(t.soc_dependent ? "true" : "false") + ";\n";
  out += "hevcal.never_shift_kph = " + FormatNumber(context.never_kph) + ";\n";
  out += "hevcal.app_pct = " + RowVector(t.app_pct, style) + ";\n";
  out += "hevcal.speed_kph = " + RowVector(t.speed_kph, style) + ";\n";
  out += "hevcal.soc_pct = " + RowVector(t.soc_pct, style) + ";\n";
  out += "hevcal.gear_map = zeros(" + std::to_string(t.app_pct.size()) + ", " + std::to_string(t.speed_kph.size()) +
         ", " + std::to_string(t.soc_pct.size()) + ");\n";
  for (size_t l = 0; l < t.soc_pct.size(); ++l) {
    out += "% gear map at SOC " + style.Table(t.soc_pct[l]) + " %: rows APP, columns speed\n";
    out += "hevcal.gear_map(:, :, " + std::to_string(l + 1) + ") = [\n";
    for (const auto& row : t.gear_map[l]) {
      out += " ";
      for (int g : row) out += " " + std::to_string(g);
      out += "\n";
    }
    out += "];\n";
  }
  const ExportTables plain = [&t] {
    ExportTables p = t;
    p.soc_dependent = false;  // names without a SOC suffix: SOC is the table's 2nd dimension
    return p;
  }();
  for (int k = 1; k <= t.pairs(); ++k) {
    out += "% upshift " + std::to_string(k) + "->" + std::to_string(k + 1) + " [kph]: rows APP, columns SOC\n";
    out += "hevcal." + UpshiftName(plain, 0, k) + " = " + AppBySoc(t.upshift_kph, static_cast<size_t>(k - 1), t.app_pct.size(), context);
    out += "% downshift " + std::to_string(k + 1) + "->" + std::to_string(k) + " [kph]: rows APP, columns SOC\n";
    out += "hevcal." + DownshiftName(plain, 0, k) + " = " +
           AppBySoc(t.downshift_kph, static_cast<size_t>(k - 1), t.app_pct.size(), context);
  }
  out += "hevcal.params = struct();\n";
  for (const ExportScalar& p : c.params) {
    out += "hevcal.params." + FieldName(p.name) + " = " + FormatScalar(p.value) + ";  % [" + Ascii(p.unit) + "] " +
           Ascii(p.description) + "\n";
  }
  return out;
}

}  // namespace hevcal::exports::internal
