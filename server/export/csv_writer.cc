// The csv export (issue 15): tidy, long format, one value per row, RFC 4180, every row the
// same ten columns, a header row and nothing else, so that a spreadsheet or
// pandas.read_csv(path) reads it with no options:
//   table,label,soc_pct,app_pct,speed_kph,from_gear,to_gear,value,unit,text
//   meta       label = key (calibration, version, content_sha256, source, profile, rounding,
//              quantization, never_shift_kph, state, note ...), `text` the value (`value`
//              too when it is a number)
//   parameter  label = the ECU label, value, unit, text = the description
//   axis       the points of a shared axis object: label, the axis' own coordinate column
//              (app_pct, speed_kph or soc_pct) and value = the point
//   gear_map   label (per SOC layer), soc_pct, app_pct, speed_kph, value = gear
//   upshift,   label, soc_pct, app_pct, from_gear, to_gear, value = speed km/h; the
//   downshift  never-shift speed where the shift never happens (text "never shifts")
// Labels, coordinates and values are those of the DCM and CDFX of the same label profile
// (the model of server/export/ecu_model.h); empty cells are columns that do not apply.
#include "server/export/ecu_model.h"
#include "server/export/export_tables.h"

namespace hevcal::exports::internal {
namespace {

struct Row {
  std::string table, label, soc, app, speed, from, to, value, unit, text;
  std::string Line() const {
    return CsvField(table) + "," + CsvField(label) + "," + soc + "," + app + "," + speed + "," + from + "," + to + "," +
           value + "," + CsvField(unit) + "," + CsvField(text) + "\n";
  }
};

}  // namespace

std::string WriteCsv(const CalibrationExport& c, const ExportTables& t, const EcuModel& m, const WriteContext& context) {
  const TextStyle& style = context.style;
  std::string out = "table,label,soc_pct,app_pct,speed_kph,from_gear,to_gear,value,unit,text\n";
  auto meta = [&](const std::string& key, const std::string& text, const std::string& value = "",
                  const std::string& unit = "") { out += Row{"meta", key, "", "", "", "", "", value, unit, text}.Line(); };
  meta("format", "hevcal tidy csv: one value per row (table, label, coordinates, value, unit)");
  meta("calibration", c.name);
  meta("version", std::to_string(c.version), std::to_string(c.version));
  meta("content_sha256", c.content_sha256.empty() ? "not given" : c.content_sha256);
  meta("source", SourceSummary(c.source));
  meta("generator", "hevcal");
  meta("state", c.release.state);
  meta("gears", std::to_string(t.gears), std::to_string(t.gears));
  meta("soc_dependent", t.soc_dependent ? "true" : "false", t.soc_dependent ? "1" : "0");
  meta("profile", m.profile->name);
  meta("rounding", context.style.RoundingLine());
  meta("quantization", m.QuantizationSummary());
  meta("never_shift_kph", "the speed written where a shift never happens on the grid (JSON null): read it as +infinity",
       FormatScalar(m.never_kph), "km/h");
  for (const std::string& note : c.notes) meta("note", note);

  for (const EcuObject& o : m.objects) {
    if (o.table != TableKind::kParameter) continue;
    out += Row{"parameter", o.label, "", "", "", "", "", FormatScalar(o.written[0]), o.encoding.unit, o.long_name}.Line();
  }
  for (const EcuAxis& a : m.axes) {
    if (!a.shared || !a.used) continue;
    for (double v : a.written) {
      Row r{"axis", a.label, "", "", "", "", "", style.Table(v), a.encoding.unit, a.long_name};
      (a.key == AxisKey::kApp ? r.app : a.key == AxisKey::kSpeed ? r.speed : r.soc) = style.Table(v);
      out += r.Line();
    }
  }
  const EcuAxis& app = m.axes[static_cast<int>(AxisKey::kApp)];
  const EcuAxis& speed = m.axes[static_cast<int>(AxisKey::kSpeed)];
  const EcuAxis& soc = m.axes[static_cast<int>(AxisKey::kSoc)];
  for (const EcuObject& o : m.objects) {
    if (o.table == TableKind::kParameter) continue;
    const std::string table = o.table == TableKind::kGearMap ? "gear_map"
                              : o.table == TableKind::kUpshift ? "upshift"
                                                               : "downshift";
    for (size_t y = 0; y < o.ny; ++y) {
      for (size_t x = 0; x < o.nx; ++x) {
        const size_t i = o.value(x, y);
        Row r{table, o.label, "", "", "", "", "", style.Table(o.written[i]), o.encoding.unit, ""};
        if (o.table == TableKind::kGearMap) {
          r.soc = style.Table(soc.written[*o.layer]);
          r.app = style.Table(app.written[y]);
          r.speed = style.Table(speed.written[x]);
        } else {
          r.soc = style.Table(soc.written[o.layer ? *o.layer : y]);
          r.app = style.Table(app.written[x]);
          r.from = std::to_string(o.from_gear);
          r.to = std::to_string(o.to_gear);
          if (o.never[i]) r.text = "never shifts";
        }
        out += r.Line();
      }
    }
  }
  return out;
}

}  // namespace hevcal::exports::internal
