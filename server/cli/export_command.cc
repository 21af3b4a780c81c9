// hevcal export --calibration CALIBRATION.json --format FORMAT [--out FILE] [--name NAME]
//              [--version N] [--profile PROFILE.json] [--precision default|full]
//
// Writes the bytes Export() makes (server/export/calibration_export.h) to FILE or, without
// --out, to stdout; FORMAT is one of ExportFormatList(). The calibration (or schedule) JSON
// is read as export_input.h says. Its name is --name, else the document's "name", else the
// file's stem; its version --version, else 0 (a file is not a stored version). With the
// name and version of a stored version, the bytes equal the HTTP export of it:
// `GET .../versions/3/export?format=json` saved and exported with --version 3 gives the DCM
// the server gives. The body of `GET .../versions/3` (metadata and "calibration") is read
// too: its version, state, who and when become the CDFX history (else the file is a draft).
// --profile is a label profile JSON (server/codec/label_profile_json.h; default: the
// default profile); its errors name the profile file and field.
// Exit 0 on success; 2 with "FILE: /field: reason" on bad input; 1 when the output cannot
// be written.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "server/cli/args.h"
#include "server/cli/command.h"
#include "server/cli/run_inputs.h"
#include "server/codec/label_profile_json.h"
#include "server/export/calibration_export.h"
#include "server/export/export_input.h"

namespace hevcal::cli {

int RunExport(const std::vector<std::string>& argv) {
  constexpr const char* kWhere = "hevcal export";
  auto args = Args::Parse(argv, {"calibration", "format", "out", "name", "version", "profile", "precision"});
  if (!args.ok()) return ReportError(args.status(), kWhere);
  auto path = args->Require("calibration");
  if (!path.ok()) return ReportError(path.status(), kWhere);
  auto format_name = args->Require("format");
  if (!format_name.ok()) return ReportError(format_name.status(), kWhere);
  const auto format = exports::ParseExportFormat(*format_name);
  if (!format) {
    return ReportError(
        Status::InvalidArgument("--format '" + *format_name + "' is not one of " + exports::ExportFormatList()), kWhere);
  }
  exports::ExportOptions options;
  if (const auto precision = args->Get("precision")) {
    if (*precision != "default" && *precision != "full") {
      return ReportError(Status::InvalidArgument("--precision must be default or full"), kWhere);
    }
    options.precision = *precision == "full" ? codec::Precision::kFull : codec::Precision::kDefault;
  }
  std::optional<codec::LabelProfile> profile;
  if (const auto profile_path = args->Get("profile")) {
    auto profile_json = LoadJson(*profile_path);
    if (!profile_json.ok()) return ReportStatus(profile_json.status(), std::cerr);
    auto decoded = codec::LabelProfileFromJson(*profile_json);
    if (!decoded.ok()) return ReportError(decoded.status(), *profile_path);
    profile = std::move(decoded).value();
    options.profile = &*profile;
  }

  auto parsed = LoadJson(*path);
  if (!parsed.ok()) return ReportStatus(parsed.status(), std::cerr);
  // The body of GET .../versions/{v}: metadata around the calibration.
  exports::ReleaseInfo release;
  std::optional<long long> stored_version;
  std::string stored_name;  // the version body's "name"
  auto document = std::move(parsed);
  if (document->is_object() && document->contains("calibration") && document->contains("state") &&
      (*document)["calibration"].is_object()) {
    const nlohmann::json meta = *document;
    auto text_of = [&](const char* key) {
      return meta.contains(key) && meta[key].is_string() ? meta[key].get<std::string>() : std::string();
    };
    release.state = text_of("state");
    release.created_by = text_of("created_by");
    release.created_at = text_of("created_at");
    release.note = text_of("note");
    release.released_by = text_of("released_by");
    release.released_at = text_of("released_at");
    release.release_note = text_of("release_note");
    if (meta.contains("version") && meta["version"].is_number_integer()) stored_version = meta["version"].get<long long>();
    stored_name = text_of("name");
    document = meta["calibration"];
  }
  auto version = args->GetInt("version");
  if (!version.ok()) return ReportError(version.status(), kWhere);
  if (version->value_or(0) < 0 || version->value_or(0) > 1'000'000'000) {
    return ReportError(Status::InvalidArgument("--version must be within 0..1000000000"), kWhere);
  }
  std::string name = args->GetOr("name", stored_name);
  const auto own_name = document->find("name");
  const bool has_own_name = own_name != document->end() && own_name->is_string() && !own_name->empty();
  if (name.empty() && !has_own_name) name = std::filesystem::path(*path).stem().string();
  auto calibration = exports::CalibrationExportFromJson(
      *document, name, static_cast<int>(version->has_value() ? **version : stored_version.value_or(0)));
  if (!calibration.ok()) return ReportError(calibration.status(), *path);
  calibration->release = release;
  auto bytes = exports::Export(*calibration, *format, options);
  if (!bytes.ok()) {
    // A profile that cannot hold the calibration: the pointer is the profile's.
    const bool profile_field = options.profile != nullptr &&
                               (bytes.status().Pointer().rfind("/tables", 0) == 0 ||
                                bytes.status().Pointer().rfind("/axes", 0) == 0 ||
                                bytes.status().Pointer().rfind("/parameters", 0) == 0 ||
                                bytes.status().Pointer().rfind("/default_parameter", 0) == 0 ||
                                bytes.status().Pointer().rfind("/memory", 0) == 0 ||
                                bytes.status().Pointer().rfind("/never_shift_kph", 0) == 0);
    return ReportError(bytes.status(), profile_field ? *args->Get("profile") : *path);
  }

  const auto out_path = args->Get("out");
  if (!out_path) {
    std::cout << *bytes << std::flush;
    return std::cout ? kExitOk : kExitFailure;
  }
  std::ofstream out(*out_path, std::ios::binary | std::ios::trunc);
  out << *bytes;
  out.close();
  if (!out) return ReportError(Status::Unavailable("cannot be written"), *out_path);
  return kExitOk;
}

}  // namespace hevcal::cli
