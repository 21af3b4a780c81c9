// Calibration exports (CONTRACT.md "exports", issues 5 and 15): one calibration version
// written as json, a tidy csv (one value per row), the sectioned csv of before
// (csv-sections), a MATLAB/Octave script (.m), a typed C pair (.h declarations and .c
// definitions), a DCM file (KONSERVIERUNG_FORMAT 2.0), a CDFX file (ASAM CDF 2.0) or an
// ASAP2 1.7 description (.a2l) of exactly the parameters the DCM and CDFX carry.
//
// The input is CalibrationExport, a plain model decoupled from storage: the HTTP layer
// fills it from a stored calibration version, `hevcal export` from a calibration JSON file.
// Export() is deterministic: the same input gives the same bytes (no clock, no locale, no
// hash-ordered containers), so the SHA-256 of the bytes serves as the HTTP ETag and
// `hevcal export` writes what the HTTP export serves.
//
// A label profile (server/codec/label_profile.h; ExportOptions, default: the default
// profile) decides the labels, data types, conversions, shared axes and shift-line layout of
// the csv, h, c, dcm, cdfx and a2l formats (through one model, server/export/ecu_model.h, so
// they agree label by label); values are quantized as the ECU holds them and the largest
// quantization error is reported in the file header. json, .m and csv-sections are hevcal's
// own layouts and ignore the profile's labels and types.
//
// Units in every format but json: APP and SOC in %, speeds in kph (the schedule is SI
// inside). Every format except json and csv opens with a header comment: calibration name,
// version, source versions, content hash, the generator "hevcal", how numbers were rounded;
// the csv says the same in its "meta" rows. JSON has no comments; the json format is the
// calibration document itself (its canonical bytes), so that the file is again a valid
// calibration input and its SHA-256 is content_sha256.
//
// Never shifts: a shift that never happens on the grid (NaN in ShiftSchedule, null in JSON)
// is the profile's never_shift_kph (default kNeverShiftKph, 999) in every format but json
// and the legacy csv-sections (an empty cell there, as before). At run time the value
// behaves like the NaN it replaces (read as +infinity): an upshift at that speed never
// happens, a downshift always does. Every such file says so in its header.
//
// Numbers: by default table values and axes are fixed-point with at most six decimals and
// parameters the shortest text that reads back as the same double; precision kFull writes
// every number that way (at most 17 significant digits).
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_EXPORT_CALIBRATION_EXPORT_H_
#define HEVCAL_SERVER_EXPORT_CALIBRATION_EXPORT_H_

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/shift_schedule.h"
#include "core/status.h"
#include "server/codec/label_profile.h"

namespace hevcal::exports {

// The speed written for "never shifts" where a format has no null (kph).
inline constexpr double kNeverShiftKph = 999.0;

// One calibratable scalar: a torque-split or generation parameter.
struct ExportScalar {
  std::string name;         // identifier-like ("w_eta"); other characters become '_'
  double value = 0.0;       // finite
  std::string unit;         // "-", "A", "%", "kph", ...
  std::string description;  // free text, one line
};

// The state of a calibration version and who made and released it, for the CDFX's
// SW-CS-HISTORY (and the release manifest). Times are ISO 8601 UTC ("2024-05-01T12:00:00Z").
struct ReleaseInfo {
  std::string state = "draft";  // "draft" | "released"
  std::string created_by, created_at, note;  // empty = unknown
  std::string released_by, released_at, release_note;  // for state "released"
  // The release gate at release (service/releases.h): the validation relied on (0: none)
  // and the override reason (empty: the gate passed). Only the signed manifest shows them.
  std::int64_t validation_job_id = 0;
  std::string override_reason;
  bool released() const { return state == "released"; }
};

// Everything an export needs. Plain data; thread-compatible.
struct CalibrationExport {
  std::string name;            // calibration name ("p3-demo")
  int version = 0;             // calibration version (>= 0; 0 = not stored yet)
  std::string content_sha256;  // SHA-256 (hex) of the calibration JSON's canonical bytes
  nlohmann::json source = nlohmann::json::object();  // versions of vehicle and maps it came from
  nlohmann::json document;     // the calibration JSON (canonical); required by the json format only
  ShiftSchedule schedule;      // SI, validated by ValidateShiftSchedule; at least 2 gears
  std::vector<ExportScalar> params;  // torque-split and generation parameters, in this order
  std::vector<std::string> notes;    // extra header-comment lines ("torque split: cost_function")
  ReleaseInfo release;               // the version's state and history (CDFX SW-CS-HISTORY)
};

enum class ExportFormat { kJson, kCsv, kCsvSections, kMatlab, kCHeader, kCSource, kDcm, kCdfx, kA2l };

// Every format, in the order the documentation lists them.
inline constexpr ExportFormat kAllExportFormats[] = {
    ExportFormat::kJson,    ExportFormat::kCsv, ExportFormat::kCsvSections, ExportFormat::kMatlab, ExportFormat::kCHeader,
    ExportFormat::kCSource, ExportFormat::kDcm, ExportFormat::kCdfx,        ExportFormat::kA2l};

// "json" | "csv" | "csv-sections" | "m" | "h" | "c" | "dcm" | "cdfx" | "a2l"; nullopt for
// anything else.
std::optional<ExportFormat> ParseExportFormat(std::string_view name);
// The inverse of ParseExportFormat.
std::string_view ExportFormatName(ExportFormat format);
// "json, csv, csv-sections, m, h, c, dcm, cdfx, a2l" (for messages and usage lines).
std::string ExportFormatList(std::string_view separator = ", ");
// The file extension: the format's name, "sections.csv" for csv-sections.
std::string_view ExportFileExtension(ExportFormat format);
// The HTTP Content-Type of the bytes ("text/plain; charset=utf-8" for DCM, ...).
std::string_view ExportContentType(ExportFormat format);

// A file name for Content-Disposition and `hevcal export`: "p3-demo_v3.dcm". Characters
// outside [A-Za-z0-9._-] become '_'; for .m the name is a MATLAB identifier
// ("p3_demo_v3.m", prefixed "cal_" when it would not start with a letter) so that the
// script can be run by name.
std::string FileName(std::string_view name, int version, ExportFormat format);

// How to export: the label profile and the precision of the numbers.
struct ExportOptions {
  const codec::LabelProfile* profile = nullptr;  // null: codec::DefaultLabelProfile()
  std::optional<codec::Precision> precision;     // null: the profile's
};

// Checks what Export() relies on: a valid schedule with at least two gears, a name,
// finite parameters with distinct identifiers, and a document for the json format.
Status ValidateCalibrationExport(const CalibrationExport& calibration, ExportFormat format);

// The bytes of `calibration` in `format`; InvalidArgument when validation fails or when the
// profile cannot hold the calibration (the pointer is then the profile's field:
// "/tables/upshift: ShftUp_1_2 holds 999 km/h (never shifts): raw 99900 is outside UWORD").
Result<std::string> Export(const CalibrationExport& calibration, ExportFormat format,
                           const ExportOptions& options = {});

}  // namespace hevcal::exports

#endif  // HEVCAL_SERVER_EXPORT_CALIBRATION_EXPORT_H_
