#include "server/export/export_tables.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include "core/units.h"
#include "server/codec/model_json.h"

namespace hevcal::exports::internal {
namespace {

double Round(double x) { return codec::RoundSignificant(x, 12); }

std::vector<std::vector<std::vector<double>>> LinesKph(
    const std::vector<std::vector<std::vector<double>>>& lines_mps) {
  std::vector<std::vector<std::vector<double>>> out = lines_mps;
  for (auto& layer : out) {
    for (auto& line : layer) {
      for (double& v : line) v = std::isnan(v) ? v : Round(units::MpsToKph(v));
    }
  }
  return out;
}

}  // namespace

ExportTables MakeTables(const ShiftSchedule& s) {
  ExportTables t;
  t.gears = s.gears;
  t.soc_dependent = s.soc_dependent;
  for (double a : s.app) t.app_pct.push_back(Round(units::FractionToPct(a)));
  for (double v : s.speed_mps) t.speed_kph.push_back(Round(units::MpsToKph(v)));
  for (double soc : s.soc) t.soc_pct.push_back(Round(units::FractionToPct(soc)));
  t.gear_map = s.gear_map;
  t.upshift_kph = LinesKph(s.upshift_mps);
  t.downshift_kph = LinesKph(s.downshift_mps);
  return t;
}

std::string FormatNumber(double x, int decimals) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x, std::chars_format::fixed, decimals);
  std::string s = r.ec == std::errc() ? std::string(buf, r.ptr) : std::string("0");
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

std::string FormatScalar(double x) {
  if (x == 0) return "0";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x);
  return r.ec == std::errc() ? std::string(buf, r.ptr) : std::string("0");
}

double KphOrSentinel(double kph) { return std::isnan(kph) ? kNeverShiftKph : kph; }
std::string FormatKph(double kph) { return FormatNumber(KphOrSentinel(kph)); }

std::string TextStyle::Kph(double kph, double never_kph) const { return Table(std::isnan(kph) ? never_kph : kph); }

std::string TextStyle::RoundingLine() const {
  return full ? "rounding: none (precision=full): every number is the shortest text that reads back as the same "
                "double (at most 17 significant digits)"
              : "rounding: table values and axes fixed-point with at most 6 decimals, parameters in full; "
                "precision=full writes every number in full";
}

std::string LetterIdentifier(std::string_view text) {
  std::string id = Identifier(text);
  if (!((id[0] >= 'a' && id[0] <= 'z') || (id[0] >= 'A' && id[0] <= 'Z'))) id = "cal" + (id[0] == '_' ? id : "_" + id);
  return id;
}

std::string Identifier(std::string_view text) {
  std::string out;
  for (char c : text) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    out.push_back(ok ? c : '_');
  }
  if (out.empty() || (out[0] >= '0' && out[0] <= '9')) out.insert(out.begin(), '_');
  return out;
}

std::string LayerSuffix(const ExportTables& t, size_t layer) {
  if (!t.soc_dependent) return "";
  std::string n = FormatNumber(t.soc_pct[layer], 3);
  for (char& c : n) {
    if (c == '.') c = 'p';
  }
  return "_Soc" + n;
}

std::string UpshiftName(const ExportTables& t, size_t layer, int k) {
  return "ShftUp_" + std::to_string(k) + "_" + std::to_string(k + 1) + LayerSuffix(t, layer);
}

std::string DownshiftName(const ExportTables& t, size_t layer, int k) {
  return "ShftDn_" + std::to_string(k + 1) + "_" + std::to_string(k) + LayerSuffix(t, layer);
}

std::string GearMapName(const ExportTables& t, size_t layer) { return "GearMap" + LayerSuffix(t, layer); }

std::string LayerText(const ExportTables& t, size_t layer) {
  return t.soc_dependent ? ", SOC " + FormatNumber(t.soc_pct[layer]) + " %" : "";
}

std::string GearMapLongName(const ExportTables& t, size_t layer) {
  return "Gear map: gear over vehicle speed and APP" + LayerText(t, layer);
}

void ForEachShiftCurve(const ExportTables& t, size_t layer,
                       const std::function<void(const std::string& name, const std::string& long_name,
                                                const std::vector<double>& kph)>& fn) {
  for (int k = 1; k <= t.pairs(); ++k) {
    const auto pair = static_cast<size_t>(k - 1);
    const std::string up = std::to_string(k) + "->" + std::to_string(k + 1);
    const std::string down = std::to_string(k + 1) + "->" + std::to_string(k);
    fn(UpshiftName(t, layer, k), "Upshift " + up + " speed over APP" + LayerText(t, layer), t.upshift_kph[layer][pair]);
    fn(DownshiftName(t, layer, k), "Downshift " + down + " speed over APP" + LayerText(t, layer),
       t.downshift_kph[layer][pair]);
  }
}

std::vector<std::string> FormatAll(const std::vector<double>& values, bool kph) {
  std::vector<std::string> out;
  for (double x : values) out.push_back(kph ? FormatKph(x) : FormatNumber(x));
  return out;
}

std::string SourceSummary(const nlohmann::json& source) {
  if (source.is_null() || (source.is_object() && source.empty())) return "none";
  if (!source.is_object()) return source.dump();
  std::string out;
  for (const auto& [key, value] : source.items()) {
    if (!out.empty()) out += ", ";
    out += key;
    if (value.is_object() && value.contains("name") && value.at("name").is_string()) {
      out += " " + value.at("name").get<std::string>();
      if (value.contains("version")) out += " v" + value.at("version").dump();
      if (value.size() > (value.contains("version") ? 2u : 1u)) {
        nlohmann::json rest = value;
        rest.erase("name");
        rest.erase("version");
        out += " " + rest.dump();
      }
    } else {
      out += " " + value.dump();
    }
  }
  return out;
}

std::string CsvField(std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(s);
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  return out + "\"";
}

std::string Ascii(std::string_view text) {
  std::string out;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    out.push_back(u >= 0x20 && u < 0x7f ? c : '?');
  }
  return out;
}

namespace {

// The length of the well-formed UTF-8 sequence at text[i], or 0 when it is not one.
size_t Utf8Length(std::string_view text, size_t i) {
  const auto b = static_cast<unsigned char>(text[i]);
  if (b < 0x80) return 1;
  size_t n = 0;
  if (b >= 0xc2 && b <= 0xdf) {
    n = 2;
  } else if (b >= 0xe0 && b <= 0xef) {
    n = 3;
  } else if (b >= 0xf0 && b <= 0xf4) {
    n = 4;
  } else {
    return 0;
  }
  unsigned int cp = b & (0x7fu >> n);
  if (i + n > text.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    const auto c = static_cast<unsigned char>(text[i + k]);
    if ((c & 0xc0) != 0x80) return 0;
    cp = (cp << 6) | (c & 0x3f);
  }
  const bool overlong = (n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000);
  const bool surrogate = cp >= 0xd800 && cp <= 0xdfff;
  return overlong || surrogate || cp > 0x10ffff ? 0 : n;
}

}  // namespace

std::string XmlEscape(std::string_view text) {
  std::string out;
  for (size_t i = 0; i < text.size();) {
    const char c = text[i];
    const size_t n = Utf8Length(text, i);
    if (n == 0) {
      out.push_back('?');  // not UTF-8: the document must stay well-formed
      ++i;
      continue;
    }
    if (n > 1) {
      out.append(text.substr(i, n));
      i += n;
      continue;
    }
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out.push_back(static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' ? ' ' : c);
    }
    ++i;
  }
  return out;
}

std::vector<std::string> HeaderLines(const CalibrationExport& c, const ExportTables& t, bool with_sentinel,
                                     const WriteContext& context) {
  std::string layers;
  for (double soc : t.soc_pct) layers += (layers.empty() ? "" : " ") + FormatNumber(soc);
  std::vector<std::string> lines = {
      "hevcal calibration export (generator: hevcal)",
      "calibration: " + c.name,
      "version: " + std::to_string(c.version),
      "source: " + SourceSummary(c.source),
      "content_sha256: " + (c.content_sha256.empty() ? std::string("not given") : c.content_sha256),
      "schedule: " + std::to_string(t.gears) + " gears, " + std::to_string(t.app_pct.size()) + " APP x " +
          std::to_string(t.speed_kph.size()) + " speed points, " +
          (t.soc_dependent ? "SOC-dependent (3-D), " : "SOC-independent (2-D), ") + "SOC layers [%]: " + layers,
      "units: APP in %, vehicle speed in kph, SOC in %",
  };
  for (const std::string& note : c.notes) lines.push_back(note);
  lines.push_back(context.style.RoundingLine());
  for (const std::string& extra : context.header_extra) lines.push_back(extra);
  if (with_sentinel) {
    lines.push_back("never-shift sentinel: " + FormatNumber(context.never_kph) +
                    " kph marks a shift that never happens on the grid (JSON null);");
    lines.push_back("  read it like +infinity: never upshift there, always downshift out of that gear.");
  }
  for (std::string& line : lines) {
    for (char& ch : line) {
      if (ch == '\n' || ch == '\r') ch = ' ';
    }
  }
  return lines;
}

}  // namespace hevcal::exports::internal
