// The CDFX export (ASAM CDF 2.0, XML, UTF-8), the objects of the label profile's model
// (server/export/ecu_model.h). Layout (element order as the CDF 2.0 DTD has it):
//   MSRSW (SHORT-NAME <name>_v<version>, CATEGORY CDF20)
//     SW-SYSTEMS / SW-SYSTEM (SHORT-NAME hevcal)
//       SW-INSTANCE-SPEC / SW-INSTANCE-TREE (SHORT-NAME = the calibration's name as an
//         identifier starting with a letter, LONG-NAME "<name> v<version>", CATEGORY NO_VCD)
//         SW-CS-COLLECTIONS  one SW-CS-COLLECTION (CATEGORY FEATURE) per function with the
//                            SW-CS-HISTORY of the version: a CS-ENTRY "draft" (created: who,
//                            when, note) and, once released, a CS-ENTRY "released" (who,
//                            when, the release note)
//         SW-INSTANCE  CATEGORY VALUE     one per parameter
//         SW-INSTANCE  CATEGORY COM_AXIS  one per shared axis a table uses
//         SW-INSTANCE  CATEGORY MAP       the gear maps (axis 1 speed, axis 2 APP); with
//                                         map_per_line the shift maps (axis 1 APP, 2 SOC)
//         SW-INSTANCE  CATEGORY CURVE     the shift lines over APP (curve_per_layer)
// Each SW-INSTANCE has SHORT-NAME, LONG-NAME, CATEGORY, SW-FEATURE-REF, SW-VALUE-CONT
// (UNIT-DISPLAY-NAME, SW-ARRAYSIZE, SW-VALUES-PHYS), for CURVE and MAP SW-AXIS-CONTS with one
// SW-AXIS-CONT per axis (CATEGORY STD_AXIS, or COM_AXIS with SW-INSTANCE-REF naming the axis
// instance; UNIT-DISPLAY-NAME, SW-ARRAYSIZE, SW-VALUES-PHYS), and a SW-CS-HISTORY with the
// version's current state. A MAP's SW-VALUES-PHYS holds one VG per point of the first axis
// (LABEL = that point) with one V per point of the second axis.
#include "server/export/ecu_model.h"
#include "server/export/export_tables.h"

namespace hevcal::exports::internal {
namespace {

std::string Escape(std::string_view s) { return XmlEscape(s); }

// An XML comment must not contain "--" nor end with '-'.
std::string CommentText(std::string_view s) {
  std::string out = Escape(s);
  for (size_t p = out.find("--"); p != std::string::npos; p = out.find("--")) out.replace(p, 2, "- -");
  if (!out.empty() && out.back() == '-') out.push_back(' ');
  return out;
}

std::string Pad(int depth) { return std::string(static_cast<size_t>(depth) * 2, ' '); }

std::string Element(int depth, std::string_view tag, std::string_view text) {
  return Pad(depth) + "<" + std::string(tag) + ">" + Escape(text) + "</" + std::string(tag) + ">\n";
}

void AppendArraySize(std::string& out, int depth, const std::vector<size_t>& sizes) {
  out += Pad(depth) + "<SW-ARRAYSIZE>";
  for (size_t n : sizes) out += "<V>" + std::to_string(n) + "</V>";
  out += "</SW-ARRAYSIZE>\n";
}

void AppendValues(std::string& out, int depth, const std::vector<double>& values, const TextStyle& style) {
  out += Pad(depth) + "<SW-VALUES-PHYS>";
  for (double v : values) out += "<V>" + style.Table(v) + "</V>";
  out += "</SW-VALUES-PHYS>\n";
}

void AppendAxisCont(std::string& out, const EcuAxis& a, const TextStyle& style) {
  out += Pad(7) + "<SW-AXIS-CONT>\n";
  out += Element(8, "CATEGORY", a.shared ? "COM_AXIS" : "STD_AXIS");
  out += Element(8, "UNIT-DISPLAY-NAME", a.encoding.unit);
  if (a.shared) out += Element(8, "SW-INSTANCE-REF", a.label);
  AppendArraySize(out, 8, {a.written.size()});
  AppendValues(out, 8, a.written, style);
  out += Pad(7) + "</SW-AXIS-CONT>\n";
}

struct HistoryEntry {
  std::string state, date, user, remark;
};

std::vector<HistoryEntry> History(const ReleaseInfo& r) {
  auto or_unknown = [](const std::string& s, const char* fallback) { return s.empty() ? std::string(fallback) : s; };
  std::vector<HistoryEntry> entries = {{"draft", or_unknown(r.created_at, "1970-01-01T00:00:00Z"),
                                        or_unknown(r.created_by, "unknown"),
                                        r.note.empty() ? "draft version (not released)" : r.note}};
  if (r.released()) {
    entries.push_back({"released", or_unknown(r.released_at, "1970-01-01T00:00:00Z"),
                       or_unknown(r.released_by, "unknown"), r.release_note.empty() ? "released" : r.release_note});
  }
  return entries;
}

void AppendHistory(std::string& out, int depth, const std::vector<HistoryEntry>& entries, const std::string& data_id) {
  out += Pad(depth) + "<SW-CS-HISTORY>\n";
  for (const HistoryEntry& e : entries) {
    out += Pad(depth + 1) + "<CS-ENTRY>\n";
    out += Element(depth + 2, "STATE", e.state);
    out += Element(depth + 2, "DATE", e.date);
    out += Element(depth + 2, "CSUS", e.user);
    out += Element(depth + 2, "CSTO", "hevcal");
    out += Element(depth + 2, "CSDI", data_id);
    out += Pad(depth + 2) + "<REMARK>\n" + Element(depth + 3, "P", e.remark) + Pad(depth + 2) + "</REMARK>\n";
    out += Pad(depth + 1) + "</CS-ENTRY>\n";
  }
  out += Pad(depth) + "</SW-CS-HISTORY>\n";
}

void OpenInstance(std::string& out, const std::string& name, const std::string& longname, const char* category,
                  const std::string& feature) {
  out += Pad(5) + "<SW-INSTANCE>\n";
  out += Element(6, "SHORT-NAME", name);
  out += Element(6, "LONG-NAME", longname);
  out += Element(6, "CATEGORY", category);
  out += Element(6, "SW-FEATURE-REF", feature);
}

void CloseInstance(std::string& out, const std::vector<HistoryEntry>& history, const std::string& data_id) {
  AppendHistory(out, 6, {history.back()}, data_id);
  out += Pad(5) + "</SW-INSTANCE>\n";
}

}  // namespace

std::string WriteCdfx(const CalibrationExport& c, const ExportTables& t, const EcuModel& m,
                      const WriteContext& context) {
  const TextStyle& style = context.style;
  const codec::LabelProfile& p = *m.profile;
  const std::string data_id = c.name + " v" + std::to_string(c.version);
  const std::vector<HistoryEntry> history = History(c.release);
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<!DOCTYPE MSRSW PUBLIC \"-//ASAM//DTD CALIBRATION DATA FORMAT:V2.0.0:LAI:IAI:XML:CDF200.XSD//EN\" "
      "\"cdf_v2.0.0.sl.dtd\">\n<!--\n";
  for (const std::string& line : HeaderLines(c, t, true, context)) out += "  " + CommentText(line) + "\n";
  out += "-->\n<MSRSW>\n";
  out += Element(1, "SHORT-NAME", LetterIdentifier(c.name) + "_v" + std::to_string(c.version));
  out += Element(1, "CATEGORY", "CDF20");
  out += Pad(1) + "<SW-SYSTEMS>\n" + Pad(2) + "<SW-SYSTEM>\n";
  out += Element(3, "SHORT-NAME", "hevcal");
  out += Pad(3) + "<SW-INSTANCE-SPEC>\n" + Pad(4) + "<SW-INSTANCE-TREE>\n";
  out += Element(5, "SHORT-NAME", LetterIdentifier(c.name));
  out += Element(5, "LONG-NAME", data_id);
  out += Element(5, "CATEGORY", "NO_VCD");
  bool any_param = false;
  for (const EcuObject& o : m.objects) any_param = any_param || o.table == TableKind::kParameter;
  out += Pad(5) + "<SW-CS-COLLECTIONS>\n";
  for (const std::string& feature : {p.shift_function, p.param_function}) {
    if (feature == p.param_function && !any_param) continue;
    out += Pad(6) + "<SW-CS-COLLECTION>\n";
    out += Element(7, "CATEGORY", "FEATURE");
    out += Element(7, "SW-FEATURE-REF", feature);
    out += Element(7, "REVISION", "v" + std::to_string(c.version));
    AppendHistory(out, 7, history, data_id);
    out += Pad(6) + "</SW-CS-COLLECTION>\n";
  }
  out += Pad(5) + "</SW-CS-COLLECTIONS>\n";

  bool axes_written = false;
  for (const EcuObject& o : m.objects) {
    if (o.kind == ObjectKind::kValue) {
      OpenInstance(out, o.label, o.long_name, "VALUE", o.function);
      out += Pad(6) + "<SW-VALUE-CONT>\n";
      out += Element(7, "UNIT-DISPLAY-NAME", o.encoding.unit);
      out += Pad(7) + "<SW-VALUES-PHYS><V>" + FormatScalar(o.written[0]) + "</V></SW-VALUES-PHYS>\n";
      out += Pad(6) + "</SW-VALUE-CONT>\n";
      CloseInstance(out, history, data_id);
      continue;
    }
    if (!axes_written) {
      for (const EcuAxis& a : m.axes) {
        if (!a.shared || !a.used) continue;
        OpenInstance(out, a.label, a.long_name, "COM_AXIS", p.shift_function);
        out += Pad(6) + "<SW-VALUE-CONT>\n";
        out += Element(7, "UNIT-DISPLAY-NAME", a.encoding.unit);
        AppendArraySize(out, 7, {a.written.size()});
        AppendValues(out, 7, a.written, style);
        out += Pad(6) + "</SW-VALUE-CONT>\n";
        CloseInstance(out, history, data_id);
      }
      axes_written = true;
    }
    const EcuAxis& x = m.axis(o.x_axis);
    OpenInstance(out, o.label, o.long_name, o.kind == ObjectKind::kMap ? "MAP" : "CURVE", o.function);
    out += Pad(6) + "<SW-VALUE-CONT>\n";
    out += Element(7, "UNIT-DISPLAY-NAME", o.encoding.unit);
    if (o.kind == ObjectKind::kCurve) {
      AppendArraySize(out, 7, {o.nx});
      AppendValues(out, 7, o.written, style);
    } else {
      AppendArraySize(out, 7, {o.nx, o.ny});
      out += Pad(7) + "<SW-VALUES-PHYS>\n";
      for (size_t i = 0; i < o.nx; ++i) {
        out += Pad(8) + "<VG><LABEL>" + style.Table(x.written[i]) + "</LABEL>";
        for (size_t j = 0; j < o.ny; ++j) out += "<V>" + style.Table(o.written[o.value(i, j)]) + "</V>";
        out += "</VG>\n";
      }
      out += Pad(7) + "</SW-VALUES-PHYS>\n";
    }
    out += Pad(6) + "</SW-VALUE-CONT>\n";
    out += Pad(6) + "<SW-AXIS-CONTS>\n";
    AppendAxisCont(out, x, style);
    if (o.kind == ObjectKind::kMap) AppendAxisCont(out, m.axis(o.y_axis), style);
    out += Pad(6) + "</SW-AXIS-CONTS>\n";
    CloseInstance(out, history, data_id);
  }

  out += Pad(4) + "</SW-INSTANCE-TREE>\n" + Pad(3) + "</SW-INSTANCE-SPEC>\n";
  out += Pad(2) + "</SW-SYSTEM>\n" + Pad(1) + "</SW-SYSTEMS>\n</MSRSW>\n";
  return out;
}

}  // namespace hevcal::exports::internal
