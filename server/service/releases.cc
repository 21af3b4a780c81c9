#include "server/service/releases.h"

#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/export/export_input.h"
#include "server/signing/release_signer.h"

namespace hevcal::service {

using Json = nlohmann::json;

Result<exports::CalibrationExport> ExportInput(const CalibrationVersion& decoded, const storage::CalibrationInfo& info) {
  HEVCAL_ASSIGN_OR_RETURN(exports::CalibrationExport input,
                          exports::CalibrationExportFromDocument(decoded.document, decoded.name,
                                                                 static_cast<int>(decoded.version)));
  exports::ReleaseInfo& release = input.release;
  release.state = info.state;
  release.created_by = info.created_by;
  release.created_at = info.created_at;
  release.note = info.note;
  release.released_by = info.released_by;
  release.released_at = info.released_at;
  release.release_note = info.release_note;
  return input;
}

Status CheckReleaseGate(std::string_view name, std::int64_t version,
                        const std::optional<storage::ValidationRecord>& latest) {
  const std::string what = "calibration '" + std::string(name) + "' version " + std::to_string(version);
  const std::string otherwise = "; or release with \"override_reason\" saying why it goes out anyway";
  if (!latest) {
    return Status::FieldErrors({{"/validation", what + " has no validation: run a validate job ({\"type\": " +
                                                    "\"validate\", \"calibration\": {\"name\": \"" +
                                                    std::string(name) + "\", \"version\": " +
                                                    std::to_string(version) + "}}) first" + otherwise}},
                               StatusCode::kFailedPrecondition);
  }
  const std::string job = "its latest validation (job " + std::to_string(latest->job_id) + ")";
  if (!latest->vehicle_mismatch.empty()) {
    return Status::FieldErrors({{"/validation", job + " ran on another vehicle (" + latest->vehicle_mismatch +
                                                    "): validate it on its own vehicle" + otherwise}},
                               StatusCode::kFailedPrecondition);
  }
  if (latest->passed) return Status::Ok();
  std::vector<FieldIssue> issues;
  const Json report = Json::parse(latest->report, nullptr, false);
  const Json cases = report.is_object() ? report.value("cases", Json::array()) : Json::array();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Json checks = cases[i].value("checks", Json::array());
    for (std::size_t j = 0; j < checks.size(); ++j) {
      const Json& c = checks[j];
      if (!c.value("gated", true) || c.value("passed", true)) continue;
      issues.push_back({"/validation/cases/" + std::to_string(i) + "/checks/" + std::to_string(j),
                        cases[i].value("cycle", std::string()) + " from " +
                            FormatNumber(cases[i].value("initial_soc_pct", 0.0)) + " %: " +
                            c.value("name", std::string()) + ": " + c.value("detail", std::string())});
    }
  }
  issues.insert(issues.begin(), FieldIssue{"/validation", what + " failed " + job + ": " +
                                                               std::to_string(issues.size()) + " check(s) fail" +
                                                               otherwise});
  return Status::FieldErrors(std::move(issues), StatusCode::kFailedPrecondition);
}

Result<std::shared_ptr<const ProfileVersion>> ExportProfile(Catalog& catalog, storage::Database& db,
                                                            const storage::CalibrationInfo& info,
                                                            const std::optional<codec::VersionReference>& requested,
                                                            const std::string& pointer) {
  codec::VersionReference ref;
  if (requested) {
    ref = *requested;
  } else {
    if (!info.released()) return std::shared_ptr<const ProfileVersion>();
    auto record = storage::GetReleaseRecord(db, info.name, info.version);
    if (!record.ok()) {
      if (record.status().code() == StatusCode::kNotFound) return std::shared_ptr<const ProfileVersion>();
      return record.status();
    }
    if (record->profile_name.empty()) return std::shared_ptr<const ProfileVersion>();
    ref.name = record->profile_name;
    ref.version = record->profile_version;
  }
  if (ref.name == kDefaultProfileName) {
    if (ref.version > 0) return Status::FieldError(pointer, "the built-in profile 'default' has no versions");
    return std::shared_ptr<const ProfileVersion>();
  }
  auto profile = catalog.LabelProfile(db, ref.name, ref.version);
  if (!profile.ok() && profile.status().code() == StatusCode::kNotFound) {
    return Status::FieldError(pointer, profile.status().message() +
                                           "; store it with POST /api/v1/profiles/" + ref.name);
  }
  return profile;
}

Result<ReleaseOutcome> Releases::Release(storage::Database& db, std::string_view name, std::int64_t version,
                                         std::string_view released_by, std::string_view note,
                                         const std::optional<codec::VersionReference>& profile,
                                         std::string_view override_reason) const {
  HEVCAL_ASSIGN_OR_RETURN(storage::Transaction transaction, storage::Transaction::Begin(db));
  HEVCAL_ASSIGN_OR_RETURN(storage::CalibrationInfo info,
                          storage::ReleaseCalibration(db, name, version, released_by, note));
  // The gate, after the version is known to exist and be a draft (404 and "released
  // already" first); a refusal rolls the release back with the transaction.
  std::optional<storage::ValidationRecord> latest;
  {
    auto found = storage::LatestValidation(db, name, version);
    if (found.ok()) {
      latest = std::move(found).value();
    } else if (found.status().code() != StatusCode::kNotFound) {
      return found.status();
    }
  }
  if (override_reason.empty()) HEVCAL_RETURN_IF_ERROR(CheckReleaseGate(name, version, latest));
  codec::VersionReference builtin;
  builtin.name = std::string(kDefaultProfileName);
  HEVCAL_ASSIGN_OR_RETURN(const std::shared_ptr<const ProfileVersion> chosen,
                          ExportProfile(*catalog_, db, info, profile.value_or(builtin), "/profile"));
  HEVCAL_ASSIGN_OR_RETURN(const std::shared_ptr<const CalibrationVersion> decoded,
                          catalog_->Calibration(db, name, version));
  HEVCAL_ASSIGN_OR_RETURN(exports::CalibrationExport input, ExportInput(*decoded, info));
  input.release.validation_job_id = latest ? latest->job_id : 0;  // the manifest's release_gate
  input.release.override_reason = std::string(override_reason);
  exports::ExportOptions options;
  std::optional<std::pair<std::string, std::int64_t>> profile_ref;
  if (chosen) {
    options.profile = &chosen->profile;
    profile_ref.emplace(chosen->info.name, chosen->info.version);
  }
  auto signed_release = signing::SignRelease(input, options, profile_ref, *keys_);
  if (!signed_release.ok()) {
    // The profile's field errors ("/tables/upshift: ... outside UWORD") point into the profile.
    if (chosen && signed_release.status().code() == StatusCode::kInvalidArgument) {
      return signed_release.status().WithContext("label profile '" + chosen->info.name + "' version " +
                                                 std::to_string(chosen->info.version));
    }
    return signed_release.status();
  }
  storage::ReleaseRecord record;
  record.name = info.name;
  record.version = info.version;
  if (chosen) {
    record.profile_name = chosen->info.name;
    record.profile_version = chosen->info.version;
  }
  record.key_id = signed_release->manifest.key_id;
  record.manifest = std::move(signed_release->manifest_bytes);
  record.signature = std::move(signed_release->signature_base64);
  record.validation_job_id = latest ? latest->job_id : 0;
  record.override_reason = std::string(override_reason);
  HEVCAL_RETURN_IF_ERROR(storage::PutReleaseRecord(db, record));
  HEVCAL_RETURN_IF_ERROR(transaction.Commit());
  return ReleaseOutcome{std::move(info), std::move(record)};
}

}  // namespace hevcal::service
