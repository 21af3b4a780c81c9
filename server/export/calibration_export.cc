#include "server/export/calibration_export.h"

#include <cmath>
#include <set>

#include "server/export/ecu_model.h"
#include "server/export/export_tables.h"

namespace hevcal::exports {

std::optional<ExportFormat> ParseExportFormat(std::string_view name) {
  for (ExportFormat f : kAllExportFormats) {
    if (ExportFormatName(f) == name) return f;
  }
  return std::nullopt;
}

std::string_view ExportFormatName(ExportFormat format) {
  switch (format) {
    case ExportFormat::kJson: return "json";
    case ExportFormat::kCsv: return "csv";
    case ExportFormat::kCsvSections: return "csv-sections";
    case ExportFormat::kMatlab: return "m";
    case ExportFormat::kCHeader: return "h";
    case ExportFormat::kCSource: return "c";
    case ExportFormat::kDcm: return "dcm";
    case ExportFormat::kCdfx: return "cdfx";
    case ExportFormat::kA2l: return "a2l";
  }
  return "json";
}

std::string ExportFormatList(std::string_view separator) {
  std::string out;
  for (ExportFormat f : kAllExportFormats) {
    if (!out.empty()) out += separator;
    out += ExportFormatName(f);
  }
  return out;
}

std::string_view ExportFileExtension(ExportFormat format) {
  return format == ExportFormat::kCsvSections ? "sections.csv" : ExportFormatName(format);
}

std::string_view ExportContentType(ExportFormat format) {
  switch (format) {
    case ExportFormat::kJson: return "application/json";
    case ExportFormat::kCsv:
    case ExportFormat::kCsvSections: return "text/csv; charset=utf-8";
    case ExportFormat::kMatlab: return "text/x-matlab; charset=utf-8";
    case ExportFormat::kCHeader: return "text/x-c; charset=utf-8";
    case ExportFormat::kCSource: return "text/x-c; charset=utf-8";
    case ExportFormat::kDcm: return "text/plain; charset=utf-8";
    case ExportFormat::kCdfx: return "application/xml";
    case ExportFormat::kA2l: return "text/plain; charset=utf-8";
  }
  return "application/octet-stream";
}

std::string FileName(std::string_view name, int version, ExportFormat format) {
  std::string stem;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-';
    stem.push_back(ok ? c : '_');
  }
  if (stem.empty()) stem = "calibration";
  stem += "_v" + std::to_string(version);
  if (format == ExportFormat::kMatlab) {
    for (char& c : stem) {
      if (c == '.' || c == '-') c = '_';
    }
    const char first = stem.front();
    if (!((first >= 'a' && first <= 'z') || (first >= 'A' && first <= 'Z'))) stem = "cal_" + stem;
  }
  return stem + "." + std::string(ExportFileExtension(format));
}

Status ValidateCalibrationExport(const CalibrationExport& c, ExportFormat format) {
  if (c.name.empty()) return Status::FieldError("/name", "must not be empty");
  if (c.version < 0) return Status::FieldError("/version", "must be >= 0");
  HEVCAL_RETURN_IF_ERROR(ValidateShiftSchedule(c.schedule).Prefixed("/schedule"));
  if (c.schedule.gears < 2) {
    return Status::FieldError("/schedule/gears", "an export needs at least 2 gears (a shift to export)");
  }
  std::set<std::string> seen;
  for (size_t i = 0; i < c.params.size(); ++i) {
    const ExportScalar& p = c.params[i];
    const std::string where = "/params/" + std::to_string(i);
    if (p.name.empty()) return Status::FieldError(where + "/name", "must not be empty");
    if (!std::isfinite(p.value)) return Status::FieldError(where + "/value", "'" + p.name + "' is not finite");
    if (!seen.insert(internal::Identifier(p.name)).second) {
      return Status::FieldError(where + "/name", "'" + p.name + "' repeats another parameter's identifier");
    }
  }
  if (format == ExportFormat::kJson && c.document.is_null()) {
    return Status::FieldError("/document", "the json export needs the calibration document");
  }
  return Status::Ok();
}

Result<std::string> Export(const CalibrationExport& c, ExportFormat format, const ExportOptions& options) {
  HEVCAL_RETURN_IF_ERROR(ValidateCalibrationExport(c, format));
  if (format == ExportFormat::kJson) return c.document.dump();
  const codec::LabelProfile& profile = options.profile != nullptr ? *options.profile : codec::DefaultLabelProfile();
  const internal::ExportTables t = internal::MakeTables(c.schedule);
  internal::WriteContext context;
  context.style.full = options.precision.value_or(profile.precision) == codec::Precision::kFull;
  context.never_kph = profile.never_shift_kph;
  switch (format) {
    case ExportFormat::kCsvSections: return internal::WriteCsvSections(c, t, context);
    case ExportFormat::kMatlab: return internal::WriteMatlab(c, t, context);
    default: break;
  }
  HEVCAL_ASSIGN_OR_RETURN(const internal::EcuModel model, internal::BuildEcuModel(c, t, profile));
  context.header_extra.push_back("label profile: " + profile.name +
                                 (profile.description.empty() ? "" : " (" + profile.description + ")"));
  context.header_extra.push_back("quantization: " + model.QuantizationSummary());
  switch (format) {
    case ExportFormat::kCsv: return internal::WriteCsv(c, t, model, context);
    case ExportFormat::kCHeader: return internal::WriteCHeader(c, t, model, context);
    case ExportFormat::kCSource: return internal::WriteCSource(c, t, model, context);
    case ExportFormat::kDcm: return internal::WriteDcm(c, t, model, context);
    case ExportFormat::kCdfx: return internal::WriteCdfx(c, t, model, context);
    case ExportFormat::kA2l: return internal::WriteA2l(c, t, model, context);
    case ExportFormat::kJson:
    case ExportFormat::kCsvSections:
    case ExportFormat::kMatlab: break;
  }
  return Status::Internal("unhandled export format");
}

}  // namespace hevcal::exports
