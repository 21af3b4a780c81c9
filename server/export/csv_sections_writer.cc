// The csv-sections export (the csv of before issue 15, kept for the clients that read it;
// new clients read the tidy csv, csv_writer.cc): '#' comment lines (the header), then one
// section per SOC layer and table,
// each opened by a "# section: ..." line and closed by a blank line:
//   gear_map      rows = APP %, columns = speed kph, cells = gear
//   upshift_kph   rows = APP %, one column per pair "1->2", cells = kph, empty = never
//   downshift_kph rows = APP %, one column per pair "2->1", cells = kph, empty = never
// and a final "params" section (name,value,unit,description). Fields that need it are
// quoted as RFC 4180 says.
#include <cmath>

#include "server/export/export_tables.h"

namespace hevcal::exports::internal {
namespace {

void AppendLines(std::string& out, const ExportTables& t, const TextStyle& style, size_t layer, const char* title,
                 const std::vector<std::vector<double>>& lines, bool up) {
  out += "# section: " + std::string(title) + " soc_pct=" + style.Table(t.soc_pct[layer]) + "\n";
  out += "app_pct";
  for (int k = 1; k <= t.pairs(); ++k) {
    out += up ? "," + std::to_string(k) + "->" + std::to_string(k + 1)
              : "," + std::to_string(k + 1) + "->" + std::to_string(k);
  }
  out += "\n";
  for (size_t j = 0; j < t.app_pct.size(); ++j) {
    out += style.Table(t.app_pct[j]);
    for (const auto& line : lines) {
      out += ",";
      if (!std::isnan(line[j])) out += style.Table(line[j]);
    }
    out += "\n";
  }
  out += "\n";
}

}  // namespace

std::string WriteCsvSections(const CalibrationExport& c, const ExportTables& t, const WriteContext& context) {
  const TextStyle& style = context.style;
  std::string out;
  for (const std::string& line : HeaderLines(c, t, false, context)) out += "# " + line + "\n";
  out += "# shift speeds left empty: that shift never happens on the grid\n\n";
  for (size_t l = 0; l < t.soc_pct.size(); ++l) {
    out += "# section: gear_map soc_pct=" + style.Table(t.soc_pct[l]) + "\n";
    out += "app_pct\\speed_kph";
    for (double v : t.speed_kph) out += "," + style.Table(v);
    out += "\n";
    for (size_t j = 0; j < t.app_pct.size(); ++j) {
      out += style.Table(t.app_pct[j]);
      for (int g : t.gear_map[l][j]) out += "," + std::to_string(g);
      out += "\n";
    }
    out += "\n";
    AppendLines(out, t, style, l, "upshift_kph", t.upshift_kph[l], true);
    AppendLines(out, t, style, l, "downshift_kph", t.downshift_kph[l], false);
  }
  out += "# section: params\nname,value,unit,description\n";
  for (const ExportScalar& p : c.params) {
    out += CsvField(p.name) + "," + FormatScalar(p.value) + "," + CsvField(p.unit) + "," +
           CsvField(p.description) + "\n";
  }
  return out;
}

}  // namespace hevcal::exports::internal
