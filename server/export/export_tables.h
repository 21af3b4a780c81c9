// Internals shared by the calibration writers (server/export/*_writer.cc): the schedule in
// export units, locale-independent number formatting, identifiers and the header comment.
// Not part of the public API (see calibration_export.h).
//
// Free functions and plain data; thread-safe / thread-compatible.
#ifndef HEVCAL_SERVER_EXPORT_EXPORT_TABLES_H_
#define HEVCAL_SERVER_EXPORT_EXPORT_TABLES_H_

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "server/export/calibration_export.h"

namespace hevcal::exports::internal {

// The schedule converted once to export units, rounded to 12 significant digits so that
// kph → m/s → kph gives back the grid a user wrote (3.125, not 3.1250000000000004).
// NaN stays NaN (never shifts).
struct ExportTables {
  int gears = 0;
  bool soc_dependent = false;
  std::vector<double> app_pct;
  std::vector<double> speed_kph;
  std::vector<double> soc_pct;
  std::vector<std::vector<std::vector<int>>> gear_map;        // [layer][app][speed]
  std::vector<std::vector<std::vector<double>>> upshift_kph;  // [layer][k-1][app], NaN = never
  std::vector<std::vector<std::vector<double>>> downshift_kph;
  int pairs() const { return gears - 1; }
};
ExportTables MakeTables(const ShiftSchedule& schedule);

// Fixed notation, at most `decimals` decimals, trailing zeros and a trailing '.' removed,
// never an exponent, never "-0": 37.5 → "37.5", 100 → "100", 1/3 → "0.333333".
// Locale-independent (std::to_chars).
std::string FormatNumber(double x, int decimals = 6);
// Parameters: the shortest text that reads back as the same double ("0.5", "45",
// "1e-12"), locale-independent; valid in every format written here.
std::string FormatScalar(double x);
// NaN → the sentinel kNeverShiftKph.
std::string FormatKph(double kph);
double KphOrSentinel(double kph);

// How a writer prints numbers: FormatNumber (six decimals) or, with `full`, FormatScalar
// (the shortest text that reads back as the same double).
struct TextStyle {
  bool full = false;
  std::string Table(double x) const { return full ? FormatScalar(x) : FormatNumber(x); }
  // NaN → never_kph.
  std::string Kph(double kph, double never_kph) const;
  // The header line that says how numbers were rounded.
  std::string RoundingLine() const;
};

// What every writer takes besides the calibration and its tables.
struct WriteContext {
  TextStyle style;
  double never_kph = kNeverShiftKph;
  std::vector<std::string> header_extra;  // profile and quantization lines
};

// An identifier: [A-Za-z0-9_], other characters → '_', a leading digit gets a '_' prefix.
std::string Identifier(std::string_view text);
// The suffix that names a SOC layer: "Soc35", "Soc35p5"; empty for a 2-D schedule.
std::string LayerSuffix(const ExportTables& t, size_t layer);
// Calibration-engineer names: "ShftUp_1_2_Soc35", "ShftDn_2_1_Soc35", "GearMap_Soc35"
// (no suffix in a 2-D schedule).
std::string UpshiftName(const ExportTables& t, size_t layer, int k);
std::string DownshiftName(const ExportTables& t, size_t layer, int k);
std::string GearMapName(const ExportTables& t, size_t layer);

// ", SOC 35 %" in a 3-D schedule, empty in a 2-D one (for long names).
std::string LayerText(const ExportTables& t, size_t layer);
std::string GearMapLongName(const ExportTables& t, size_t layer);
// Calls fn(name, long name, kph) for the upshift and then the downshift curve of every
// pair k = 1..K-1 of `layer`, in that order.
void ForEachShiftCurve(const ExportTables& t, size_t layer,
                       const std::function<void(const std::string& name, const std::string& long_name,
                                                const std::vector<double>& kph)>& fn);
// FormatNumber (or FormatKph when `kph`) of every value.
std::vector<std::string> FormatAll(const std::vector<double>& values, bool kph);

// The header comment lines, without comment markers: name, version, source versions,
// content hash, generator, shape, units, the calibration's notes, how numbers were rounded,
// the context's extra lines, and the sentinel note when `with_sentinel`. One line each:
// callers add their comment markers.
std::vector<std::string> HeaderLines(const CalibrationExport& c, const ExportTables& t, bool with_sentinel,
                                     const WriteContext& context);
// "engine saturn-1p9l v1, vehicle p3-camaro-demo v2" from {"engine":{"name":..,"version":..},..};
// other values as compact JSON; "none" when empty.
std::string SourceSummary(const nlohmann::json& source);

// An RFC 4180 field: quoted (with '"' doubled) when it holds ',', '"', CR or LF.
std::string CsvField(std::string_view s);

// Replaces bytes outside printable ASCII with '?' (DCM and C comments are ASCII).
std::string Ascii(std::string_view text);

// Escapes &, <, >, " and ' for XML text and attribute values; control characters other
// than tab and newline (not allowed in XML 1.0) become spaces, bytes that are not
// well-formed UTF-8 become '?'.
std::string XmlEscape(std::string_view text);

// An identifier that starts with a letter ("cal_" in front otherwise): CDF SHORT-NAMEs,
// MATLAB names.
std::string LetterIdentifier(std::string_view text);

// The formats of hevcal's own layouts; the input is already validated.
std::string WriteCsvSections(const CalibrationExport& c, const ExportTables& t, const WriteContext& context);
std::string WriteMatlab(const CalibrationExport& c, const ExportTables& t, const WriteContext& context);

}  // namespace hevcal::exports::internal

namespace hevcal::exports::internal {

struct EcuModel;

// The formats written through a label profile's model (server/export/ecu_model.h).
std::string WriteCsv(const CalibrationExport& c, const ExportTables& t, const EcuModel& m, const WriteContext& context);
std::string WriteCHeader(const CalibrationExport& c, const ExportTables& t, const EcuModel& m,
                         const WriteContext& context);
std::string WriteCSource(const CalibrationExport& c, const ExportTables& t, const EcuModel& m,
                         const WriteContext& context);
std::string WriteDcm(const CalibrationExport& c, const ExportTables& t, const EcuModel& m, const WriteContext& context);
std::string WriteCdfx(const CalibrationExport& c, const ExportTables& t, const EcuModel& m, const WriteContext& context);
std::string WriteA2l(const CalibrationExport& c, const ExportTables& t, const EcuModel& m, const WriteContext& context);

}  // namespace hevcal::exports::internal

#endif  // HEVCAL_SERVER_EXPORT_EXPORT_TABLES_H_
