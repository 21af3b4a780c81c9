// /api/v1/calibrations: immutable numbered calibration versions (made by generate jobs or
// uploaded), the draft -> released workflow, the vehicle's download of the newest released
// version, exports (server/export; ?profile= through a stored label profile) with ETag =
// SHA-256 of the bytes (gzip when Accept-Encoding allows it, ETag "<sha256>-gzip"), the signed
// manifest of a release and its signature (server/service/releases.h), SVG plots and the
// diff of two versions, and hand edits of a version into the next draft. Vehicle tokens
// read released versions only.
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <utility>

#include "server/api/calibration_diff.h"
#include "server/api/route_util.h"
#include "server/api/routes.h"
#include "core/schedule_edit.h"
#include "server/codec/calibration_json.h"
#include "server/codec/schedule_edit_json.h"
#include "server/export/calibration_export.h"
#include "server/export/export_input.h"
#include "server/export/svg_plots.h"
#include "server/http/problem.h"
#include "server/service/catalog.h"
#include "server/service/export_cache.h"
#include "server/service/releases.h"
#include "server/storage/calibration_repository.h"
#include "server/storage/repositories.h"
#include "server/storage/validation_repository.h"
#include "server/util/etag.h"

namespace hevcal::api {
namespace {

using http::RequestContext;
using http::Response;
using field = http::beast_http::field;
using service::CachedBytes;
using service::IfNoneMatchMatches;
using service::MakeCachedBytes;

constexpr std::string_view kImmutable = "private, max-age=31536000, immutable";
constexpr std::string_view kRevalidate = "private, no-cache";

Json VersionJson(const storage::CalibrationInfo& info) {
  auto text_or_null = [](const std::string& s) { return s.empty() ? Json(nullptr) : Json(s); };
  return Json{{"name", info.name},
              {"version", info.version},
              {"state", info.state},
              {"sha256", info.sha256},
              {"created_by", info.created_by},
              {"created_at", info.created_at},
              {"released_by", text_or_null(info.released_by)},
              {"released_at", text_or_null(info.released_at)},
              {"release_note", text_or_null(info.release_note)},
              {"job_id", info.job_id > 0 ? Json(info.job_id) : Json(nullptr)},
              {"note", text_or_null(info.note)},
              {"source", Json::parse(info.source, nullptr, false)}};
}

bool IsVehicle(const RequestContext& context) {
  return context.principal() != nullptr && context.principal()->role == auth::Role::kVehicle;
}

// A draft does not exist for a vehicle token: the same 404 as a version that is not there,
// so that a vehicle cannot learn which drafts exist.
Status VehicleMayRead(const RequestContext& context, bool released, std::string_view name, std::int64_t version) {
  if (released || !IsVehicle(context)) return Status::Ok();
  return Status::NotFound("calibration '" + std::string(name) + "' version " + std::to_string(version) +
                          " not found");
}

Result<exports::ExportFormat> FormatParam(const RequestContext& context) {
  // Without ?format=, Accept may ask for text/csv.
  const std::string_view text = context.HasQuery("format") ? context.Query("format") : NegotiatedFormat(context, {"json", "csv"});
  const auto format = exports::ParseExportFormat(text);
  if (!format) return Status::FieldError("format", "must be one of " + exports::ExportFormatList());
  return *format;
}

Result<std::optional<double>> SocParam(const RequestContext& context) { return NumberQuery(context, "soc_pct", 0, 100); }

// Serves cached bytes, gzip when the entry has it and Accept-Encoding allows it (else
// identity). 304 when If-None-Match matches the ETag of a representation the request
// accepts: the gzip one, or the identity one (the client has those bytes already), each
// answered with the ETag that matched.
Response BytesResponse(const RequestContext& context, const CachedBytes& entry, std::int64_t version,
                       std::string_view cache_control, bool accept_chose_format = false) {
  const std::string_view accept_encoding = http::HeaderValue(context.request(), field::accept_encoding);
  const bool negotiated = entry.gzip_bytes != nullptr;
  const bool gzip = negotiated && http::AcceptEncodingQuality(accept_encoding, "gzip") > 0;
  const auto set_common = [&](Response& response, const std::string& etag) {
    response.set(field::etag, etag);
    response.set(field::cache_control, cache_control);
    if (negotiated || accept_chose_format) {
      response.set(field::vary, !accept_chose_format ? "Accept-Encoding"
                                : negotiated         ? "Accept-Encoding, Accept"
                                                     : "Accept");
    }
  };
  const std::string_view if_none_match = http::HeaderValue(context.request(), field::if_none_match);
  if (!if_none_match.empty()) {
    const std::string* matched = nullptr;
    if (gzip && IfNoneMatchMatches(if_none_match, entry.gzip_etag)) {
      matched = &entry.gzip_etag;
    } else if ((!gzip || http::AcceptEncodingQuality(accept_encoding, "identity") > 0) &&
               IfNoneMatchMatches(if_none_match, entry.etag)) {
      matched = &entry.etag;
    }
    if (matched != nullptr) {
      Response response(http::HttpStatus::not_modified, 11);
      set_common(response, *matched);
      return response;
    }
  }
  Response response =
      http::MakeSharedResponse(http::HttpStatus::ok, gzip ? entry.gzip_bytes : entry.bytes, entry.content_type);
  set_common(response, gzip ? entry.gzip_etag : entry.etag);
  if (gzip) response.set(field::content_encoding, "gzip");
  response.set("X-Hevcal-Version", std::to_string(version));
  if (!entry.file_name.empty()) {
    response.set(field::content_disposition, "attachment; filename=\"" + entry.file_name + "\"");
  }
  return response;
}

// ?profile=NAME[&profile_version=N]: a stored label profile (its latest version without
// profile_version), or "default" for the built-in one; nullopt when absent.
Result<std::optional<codec::VersionReference>> ProfileParam(const RequestContext& context) {
  if (!context.HasQuery("profile")) {
    if (context.HasQuery("profile_version")) return Status::FieldError("profile_version", "needs ?profile=NAME");
    return std::optional<codec::VersionReference>();
  }
  codec::VersionReference ref;
  ref.name = std::string(context.Query("profile"));
  if (ref.name != service::kDefaultProfileName) {
    const Status valid = storage::ValidateResourceName(ref.name);
    if (!valid.ok()) return Status::FieldError("profile", valid.message());
  }
  HEVCAL_ASSIGN_OR_RETURN(ref.version, IntegerQuery(context, "profile_version", 0, 1,
                                                    std::numeric_limits<std::int64_t>::max()));
  return std::optional<codec::VersionReference>(std::move(ref));
}

struct Shared {
  storage::DatabasePool* pool = nullptr;
  service::Catalog* catalog = nullptr;
  service::ExportCache& cache;

  // The newest released version (from the cache while fresh).
  Result<std::int64_t> ReleasedVersion(std::string_view name) {
    if (const auto cached = cache.Released(name)) return *cached;
    auto db = pool->Acquire();
    HEVCAL_ASSIGN_OR_RETURN(const storage::CalibrationInfo info, storage::LatestReleasedCalibrationInfo(*db, name));
    cache.SetReleased(name, info.version);
    return info.version;
  }

  // Cached bytes of (name, version, what), built by `make` from the decoded version on a
  // miss (the version's state comes from storage: it may have been released since).
  template <typename Make>
  Result<std::shared_ptr<const CachedBytes>> Bytes(std::string_view name, std::int64_t version, const std::string& what,
                                                   Make make) {
    if (auto hit = cache.Find(name, version, what)) return hit;
    std::shared_ptr<const service::CalibrationVersion> decoded;
    bool released = false;
    {
      auto db = pool->Acquire();
      HEVCAL_ASSIGN_OR_RETURN(const storage::CalibrationInfo info, storage::GetCalibrationInfo(*db, name, version));
      released = info.released();
      HEVCAL_ASSIGN_OR_RETURN(decoded, catalog->Calibration(*db, name, version));
    }
    HEVCAL_ASSIGN_OR_RETURN(CachedBytes built, make(*decoded));
    built.released = released;
    auto entry = std::make_shared<const CachedBytes>(std::move(built));
    cache.Insert(name, version, what, entry);
    return entry;
  }

  // The export of (name, version) in `format` through `profile` (nullopt: the profile the
  // version was released with, else the built-in one). The bytes carry the version's state
  // and history (the CDFX's SW-CS-HISTORY), so a cached draft's bytes are served only while
  // the version is still a draft: a hit on a draft entry re-reads the state, and a version
  // released since is exported again.
  Result<std::shared_ptr<const CachedBytes>> Export(std::string_view name, std::int64_t version,
                                                    exports::ExportFormat format,
                                                    std::optional<codec::VersionReference> profile) {
    std::string what(exports::ExportFormatName(format));
    if (profile) {
      if (profile->name != service::kDefaultProfileName && profile->version == 0) {
        // The latest profile version changes when one is stored: the key pins it.
        auto db = pool->Acquire();
        auto latest = storage::LabelProfileRepository().Latest(*db, "", profile->name);
        if (!latest.ok()) {
          if (latest.status().code() != StatusCode::kNotFound) return latest.status();
          return Status::FieldError("profile", latest.status().message() + "; store it with POST /api/v1/profiles/" +
                                                   profile->name);
        }
        profile->version = latest->info.version;
      }
      what += "?profile=" + profile->name + ":" + std::to_string(profile->version);
    }
    std::shared_ptr<const CachedBytes> hit = cache.Find(name, version, what);
    if (hit && hit->released) return hit;
    auto db = pool->Acquire();
    HEVCAL_ASSIGN_OR_RETURN(const storage::CalibrationInfo info, storage::GetCalibrationInfo(*db, name, version));
    if (hit && !info.released()) return hit;
    HEVCAL_ASSIGN_OR_RETURN(const auto decoded, catalog->Calibration(*db, name, version));
    HEVCAL_ASSIGN_OR_RETURN(const auto chosen, service::ExportProfile(*catalog, *db, info, profile, "profile"));
    HEVCAL_ASSIGN_OR_RETURN(const exports::CalibrationExport input, service::ExportInput(*decoded, info));
    exports::ExportOptions options;
    if (chosen) options.profile = &chosen->profile;
    auto bytes = exports::Export(input, format, options);
    if (!bytes.ok()) {
      if (!chosen) return bytes.status();
      return bytes.status().WithContext("label profile '" + chosen->info.name + "' version " +
                                        std::to_string(chosen->info.version));
    }
    CachedBytes built = MakeCachedBytes(std::move(bytes).value(), std::string(exports::ExportContentType(format)),
                                        exports::FileName(decoded->name, static_cast<int>(decoded->version), format));
    built.released = info.released();
    auto entry = std::make_shared<const CachedBytes>(std::move(built));
    cache.Insert(name, version, what, entry);
    return entry;
  }

  // The signed manifest of a release ("manifest") or its signature ("manifest.sig").
  Result<std::shared_ptr<const CachedBytes>> Manifest(std::string_view name, std::int64_t version,
                                                      bool signature) {
    const std::string what = signature ? "manifest.sig" : "manifest";
    if (auto hit = cache.Find(name, version, what)) return hit;
    auto db = pool->Acquire();
    HEVCAL_ASSIGN_OR_RETURN(const storage::ReleaseRecord record, storage::GetReleaseRecord(*db, name, version));
    const std::string stem = exports::FileName(name, static_cast<int>(version), exports::ExportFormat::kJson);
    const std::string base = stem.substr(0, stem.size() - std::string_view(".json").size());
    CachedBytes built = signature ? MakeCachedBytes(record.signature + "\n", "text/plain; charset=utf-8",
                                                    base + ".manifest.sig")
                                  : MakeCachedBytes(record.manifest, "application/json", base + ".manifest.json");
    built.released = true;
    auto entry = std::make_shared<const CachedBytes>(std::move(built));
    cache.Insert(name, version, what, entry);
    return entry;
  }
};

// A stored validation as the version shows it: the report of the validate job
// (server/jobs/validate_job.cc: passed, failures, vehicle, vehicle_mismatch, cases with
// their checks and runs) with the job and when it ran.
Json ValidationJson(const storage::ValidationRecord& v) {
  Json out = Json::parse(v.report, nullptr, false);
  if (!out.is_object()) out = Json::object();
  out["job_id"] = v.job_id;
  out["job"] = "/api/v1/jobs/" + std::to_string(v.job_id);
  out["passed"] = v.passed;
  out["created_by"] = v.created_by;
  out["created_at"] = v.created_at;
  return out;
}

// What the release gate (server/service/releases.h) knows of a version: "validation", its
// latest validation (null when none), and once released "release_validation_job_id" (the
// validation it was released on) and "release_override_reason" (why it was released
// without a passed one); null otherwise.
Result<Json> GateJson(storage::Database& db, const storage::CalibrationInfo& info) {
  Json out = {{"validation", nullptr}, {"release_validation_job_id", nullptr}, {"release_override_reason", nullptr}};
  auto latest = storage::LatestValidation(db, info.name, info.version);
  if (latest.ok()) {
    out["validation"] = ValidationJson(*latest);
  } else if (latest.status().code() != StatusCode::kNotFound) {
    return latest.status();
  }
  if (info.released()) {
    auto record = storage::GetReleaseRecord(db, info.name, info.version);
    if (record.ok()) {
      if (record->validation_job_id > 0) out["release_validation_job_id"] = record->validation_job_id;
      if (!record->override_reason.empty()) out["release_override_reason"] = record->override_reason;
    } else if (record.status().code() != StatusCode::kNotFound) {
      return record.status();
    }
  }
  return out;
}

// {metadata..., the gate's fields, "calibration": content} without re-parsing the content.
Result<Response> VersionWithContent(storage::Database& db, const storage::CalibrationRecord& record) {
  Json meta = VersionJson(record.info);
  HEVCAL_ASSIGN_OR_RETURN(const Json gate, GateJson(db, record.info));
  meta.update(gate);
  std::string body = meta.dump();
  body.pop_back();
  body += ",\"calibration\":";
  body += record.content;
  body.push_back('}');
  Response response = http::RawJsonResponse(http::HttpStatus::ok, std::move(body));
  response.set("X-Hevcal-Version", std::to_string(record.info.version));
  return response;
}

Result<Response> PlotResponse(const RequestContext& context, Shared& shared, const std::string& kind) {
  const std::string name(context.Param("name"));
  HEVCAL_ASSIGN_OR_RETURN(const std::int64_t version, VersionParam(context));
  HEVCAL_ASSIGN_OR_RETURN(const std::optional<double> soc_pct, SocParam(context));
  const std::string what = kind + (soc_pct ? "@" + std::to_string(*soc_pct) : "");
  HEVCAL_ASSIGN_OR_RETURN(
      const auto entry,
      shared.Bytes(name, version, what, [&](const service::CalibrationVersion& decoded) -> Result<CachedBytes> {
        const ShiftSchedule& schedule = decoded.document.calibration.schedule;
        exports::SchedulePlotOptions options;
        options.calibration_name = decoded.name;
        options.version = static_cast<int>(decoded.version);
        options.soc_pct = soc_pct;
        HEVCAL_ASSIGN_OR_RETURN(std::string svg, kind == "shift-lines" ? exports::ShiftLinesSvg(schedule, options)
                                                                       : exports::GearMapSvg(schedule, options));
        return MakeCachedBytes(std::move(svg), "image/svg+xml");
      }));
  return BytesResponse(context, *entry, version, kImmutable);
}

// 412 unless If-Match (when given) lists the version's ETag "<sha256>" (or *); nullopt
// when the request may go on.
std::optional<Response> IfMatchFails(const RequestContext& context, const std::string& sha256, std::int64_t version) {
  const std::string_view if_match = http::HeaderValue(context.request(), field::if_match);
  if (if_match.empty()) return std::nullopt;
  const std::string etag = "\"" + sha256 + "\"";
  if (util::EtagListMatches(if_match, etag, util::EtagComparison::kStrong)) return std::nullopt;
  return http::ProblemResponse(Status::FailedPrecondition("If-Match " + std::string(if_match) +
                                                          " does not match version " + std::to_string(version) +
                                                          ", whose ETag is " + etag),
                               http::HttpStatus::precondition_failed, "precondition-failed");
}

// A stored version's answer: 201 with Location when new, 200 when the content existed.
Response StoredVersionResponse(const storage::CalibrationPut& put) {
  Response response =
      http::JsonResponse(put.created ? http::HttpStatus::created : http::HttpStatus::ok, VersionJson(put.info));
  response.set(field::location,
               "/api/v1/calibrations/" + put.info.name + "/versions/" + std::to_string(put.info.version));
  return response;
}

// The vehicle a calibration was made for (its source.vehicle), when stored and of the
// schedule's gear count; nullptr otherwise (the edit check then leaves engine speeds out).
std::shared_ptr<const Vehicle> CalibrationVehicle(storage::Database& db, service::Catalog& catalog,
                                                  const codec::CalibrationDocument& document) {
  const Json& source = document.source;
  const auto vehicle = source.find("vehicle");
  if (vehicle == source.end() || !vehicle->is_object()) return nullptr;
  const auto name = vehicle->find("name");
  const auto version = vehicle->find("version");
  if (name == vehicle->end() || !name->is_string() || version == vehicle->end() || !version->is_number_integer()) {
    return nullptr;
  }
  auto stored = catalog.Vehicle(db, name->get<std::string>(), version->get<std::int64_t>());
  if (!stored.ok() || (*stored)->model->gear_count() != document.calibration.schedule.gears) return nullptr;
  return (*stored)->model;
}

// The next version made by the edit request `body` on `base` (server/codec/schedule_edit_json.h),
// or the field errors that refuse it.
Result<storage::NewCalibration> EditedCalibration(storage::Database& db, service::Catalog& catalog,
                                                  const service::CalibrationVersion& base, const Json& body,
                                                  const std::string& caller) {
  const codec::CalibrationDocument& document = base.document;
  HEVCAL_ASSIGN_OR_RETURN(const codec::EditRequest request,
                          codec::EditRequestFromJson(body, document.calibration.schedule));
  const std::shared_ptr<const Vehicle> vehicle = CalibrationVehicle(db, catalog, document);
  // The properties the calibration's shaping asks for, checked even when its generation
  // ran without shaping: only values an edit changed are judged.
  const ShapingParams shaping = codec::ScheduleShapingParams(document);
  HEVCAL_ASSIGN_OR_RETURN(EditedSchedule edited, ApplyScheduleEdits(document.calibration.schedule, request.edits,
                                                                    vehicle.get(), shaping));
  Calibration calibration = document.calibration;
  calibration.name = base.name;
  calibration.schedule = std::move(edited.schedule);
  Json source = document.source.is_object() ? document.source : Json::object();
  source["edit"] = {{"from_version", base.version},
                    {"from_sha256", base.sha256},
                    {"by", caller},
                    {"note", request.note},
                    {"edits", codec::AppliedEditsToJson(request.edits, edited.applied, document.calibration.schedule)}};
  storage::NewCalibration out;
  out.name = base.name;
  out.content = codec::CalibrationToJson(calibration, source, document.schedule_params).dump();
  out.source = source.dump();
  out.note = request.note;
  out.created_by = caller;
  return out;
}

Json ExportOperationParameters() {
  return Json::array(
      {openapi::QueryParameter("format",
                               "json (default), csv (tidy: one value per row), csv-sections (the sectioned csv of "
                               "before), m, h (typed C declarations), c (their definitions), dcm, cdfx or a2l (ASAP2 "
                               "1.7 description of the dcm and cdfx parameters); without it, Accept: text/csv (ranked above "
                                "application/json) gets csv",
                               [] {
                                 Json names = Json::array();
                                 for (exports::ExportFormat f : exports::kAllExportFormats) {
                                   names.push_back(exports::ExportFormatName(f));
                                 }
                                 return Json{{"enum", names}};
                               }()),
       openapi::QueryParameter("profile",
                               "a stored label profile (GET /api/v1/profiles) for the csv, h, c, dcm, cdfx and a2l "
                               "formats, its latest version unless profile_version is given; \"default\" is the "
                               "built-in profile. Without it: the profile the version was released with (what its "
                               "signed manifest covers), else the built-in one",
                               Json{{"type", "string"}}),
       openapi::QueryParameter("profile_version", "the profile's version (with profile)", Json{{"type", "integer"}}),
       Json{{"name", "Accept-Encoding"},
            {"in", "header"},
            {"required", false},
            {"description",
             "gzip (q > 0, or * without a gzip entry) gets the gzip representation, compressed once per "
             "version and format; anything else, or none, gets the identity bytes"},
            {"schema", {{"type", "string"}}}},
       Json{{"name", "If-None-Match"},
            {"in", "header"},
            {"required", false},
            {"description",
             "304 when it lists the ETag of the gzip representation (gzip requests) or of the identity "
             "one (unless identity;q=0); the 304 carries the ETag that matched"},
            {"schema", {{"type", "string"}}}}});
}

// One media type per export format, as served (ExportContentType without parameters): the
// json format is the calibration document, the others are text or XML.
Json ExportContent() {
  Json content = Json::object();
  for (const char* name : {"json", "csv", "m", "h", "dcm", "cdfx"}) {
    const exports::ExportFormat format = *exports::ParseExportFormat(name);
    std::string media(exports::ExportContentType(format));
    media = media.substr(0, media.find(';'));
    const Json schema = format == exports::ExportFormat::kJson ? openapi::Ref("Calibration") : Json{{"type", "string"}};
    if (content.contains(media)) {
      content[media]["schema"]["description"] = content[media]["schema"].value("description", std::string()) + ", " + name;
      continue;
    }
    content[media] = Json{{"schema", schema}};
    if (format != exports::ExportFormat::kJson) content[media]["schema"]["description"] = std::string("format ") + name;
  }
  return content;
}

Json ExportResponses(std::string_view not_found) {
  const auto header = [](std::string_view description) {
    return Json{{"description", description}, {"schema", {{"type", "string"}}}};
  };
  const Json etag = header(
      "Identity: the quoted SHA-256 of the bytes, \"<sha256>\"; gzip: \"<sha256>-gzip\" (the same hash of the "
      "identity bytes, a different validator per content coding)");
  const Json vary = header("Accept-Encoding (the representation depends on it)");
  return Json{{"200",
               {{"description",
                 "The bytes, gzip-compressed (Content-Encoding: gzip) when Accept-Encoding allows it; "
                 "Content-Disposition names the file <name>_v<version>.<ext> (m: a MATLAB script name, "
                 "'-' and '.' as '_', cal_ before a name not starting with a letter)"},
                {"headers",
                 {{"ETag", etag},
                  {"Vary", vary},
                  {"Content-Encoding", header("gzip for the gzip representation, absent for identity")}}},
                {"content", ExportContent()}}},
              {"304",
               {{"description", "If-None-Match matched the ETag of an acceptable representation"},
                {"headers", {{"ETag", etag}, {"Vary", vary}}}}},
              {"400", openapi::ProblemResponse("Unknown format, unknown profile, or a profile that cannot hold the values")},
              {"404", openapi::ProblemResponse(not_found)}};
}

}  // namespace

void RegisterCalibrationRoutes(http::Router& router, const ApiServices& services) {
  auto shared = std::make_shared<Shared>(Shared{services.db, services.catalog, services.catalog->exports()});
  service::Catalog* catalog = services.catalog;
  storage::DatabasePool* pool = services.db;
  const std::string base = "/api/v1/calibrations";

  router.Add({http::Verb::get, base, auth::Access::kReleasedRead,
              [pool](const RequestContext& context) -> Result<Response> {
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const auto names, storage::ListCalibrations(*db));
                // A vehicle token sees the names with a released version, and no drafts:
                // its latest version is the newest released one.
                const bool vehicle = IsVehicle(context);
                // The latest version's latest validation, small (issue 17): no report.
                std::map<std::pair<std::string, std::int64_t>, Json> validations;
                if (!vehicle) {
                  HEVCAL_ASSIGN_OR_RETURN(const auto overviews, storage::LatestValidationOverviews(*db));
                  for (const storage::ValidationOverview& o : overviews) {
                    validations[{o.name, o.version}] = {{"job_id", o.job_id},
                                                        {"passed", o.passed},
                                                        {"own_vehicle", o.own_vehicle},
                                                        {"cases", o.cases},
                                                        {"failed_cases", o.failed_cases},
                                                        {"created_at", o.created_at},
                                                        {"gap_to_dp", Json::parse(o.gaps, nullptr, false)}};
                  }
                }
                Json items = Json::array();
                for (const storage::CalibrationName& n : names) {
                  if (vehicle && n.released_version <= 0) continue;
                  // The overview of the latest version (a vehicle token's: none, it may not read drafts).
                  Json source = vehicle ? Json() : Json::parse(n.latest_source, nullptr, false);
                  const bool has_vehicle = source.is_object() && source.contains("vehicle") && source["vehicle"].is_object();
                  items.push_back({{"name", n.name},
                                   {"latest_version", vehicle ? n.released_version : n.latest_version},
                                   {"released_version", n.released_version > 0 ? Json(n.released_version) : Json(nullptr)},
                                   {"updated_at", n.updated_at},
                                   {"state", vehicle ? "released" : n.latest_state},
                                   {"soc_dependent", vehicle ? Json(nullptr) : Json(n.soc_dependent)},
                                   {"vehicle", has_vehicle ? source["vehicle"] : Json(nullptr)},
                                   {"validation", Json(nullptr)}});
                  if (const auto it = validations.find({n.name, n.latest_version}); it != validations.end()) {
                    items.back()["validation"] = it->second;
                  }
                }
                return http::JsonResponse(http::HttpStatus::ok, Json{{"calibrations", std::move(items)}});
              },
              openapi::Operation("listCalibrations", "List calibrations",
                                 "Every calibration name with its latest and newest released version, and the latest version's "
                                 "state, vehicle (source), whether it is SOC-dependent (3-D) and its latest validation "
                                 "(validate job, pass/fail, cases and failed cases, the gap to the DP optimum of the "
                                 "cases that recorded one; null when never validated; the report itself is on the "
                                 "version). Vehicle tokens: the names with a released version only, latest_version = "
                                 "the newest released one (vehicle, soc_dependent and validation null).",
                                 {{"200", openapi::JsonResponse("The names", openapi::Ref("CalibrationList"))}})});

  Json upload = openapi::Operation(
      "storeCalibration", "Store a calibration version",
      "A calibration JSON (or a schedule JSON: default shift-logic and torque-split parameters) becomes "
      "the next version of the name, a draft (201); the same canonical content again answers 200 with "
      "the existing version. ?note= adds a note. Generate jobs store versions the same way.",
      {{"201", openapi::JsonResponse("A new draft version", openapi::Ref("CalibrationVersion"))},
       {"200", openapi::JsonResponse("The same content was already stored", openapi::Ref("CalibrationVersion"))},
       {"400", openapi::ProblemResponse("Invalid calibration; `errors` lists every bad field at once (a name other than the URL's, unknown members, the schedule's, torque split's and shift logic's fields)")}});
  upload["requestBody"] = {{"required", true}, {"content", {{"application/json", {{"schema", {{"type", "object"}}}}}}}};
  upload["parameters"] = Json::array({openapi::QueryParameter("note", "a note stored with the version", Json{{"type", "string"}})});
  router.Add({http::Verb::post, base + "/{name}", auth::Access::kWrite,
              [pool, catalog](const RequestContext& context) -> Result<Response> {
                const std::string name(context.Param("name"));
                HEVCAL_RETURN_IF_ERROR(storage::ValidateResourceName(name));
                HEVCAL_ASSIGN_OR_RETURN(const Json body, ParseJsonBody(context));
                // Every bad field at once: the name against the URL's, then the document's.
                Status errors;
                if (body.is_object() && body.contains("name") && body["name"].is_string() && body["name"] != name) {
                  errors = Status::FieldError("/name", "the document names '" + body["name"].get<std::string>() +
                                                          "'; must equal the name in the URL ('" + name + "')");
                }
                auto decoded = codec::CalibrationDocumentFromJson(body);
                errors.Update(decoded.status());
                HEVCAL_RETURN_IF_ERROR(errors);
                codec::CalibrationDocument document = std::move(decoded).value();
                document.calibration.name = name;
                storage::NewCalibration calibration;
                calibration.name = name;
                calibration.content =
                    codec::CalibrationToJson(document.calibration, document.source, document.schedule_params).dump();
                calibration.source = document.source.dump();
                calibration.note = std::string(context.Query("note"));
                calibration.created_by = context.CallerName();
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const storage::CalibrationPut put, catalog->StoreCalibration(*db, calibration));
                return StoredVersionResponse(put);
              },
              std::move(upload)});

  router.Add({http::Verb::get, base + "/{name}", auth::Access::kRead,
              [pool](const RequestContext& context) -> Result<Response> {
                const std::string name(context.Param("name"));
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const auto versions, storage::CalibrationVersions(*db, name));
                Json list = Json::array();
                std::int64_t released = 0;
                for (const storage::CalibrationInfo& info : versions) {
                  list.push_back(VersionJson(info));
                  if (info.released()) released = info.version;
                }
                return http::JsonResponse(http::HttpStatus::ok,
                                          Json{{"name", name},
                                               {"latest_version", versions.back().version},
                                               {"released_version", released > 0 ? Json(released) : Json(nullptr)},
                                               {"versions", std::move(list)}});
              },
              openapi::Operation("getCalibration", "Get a calibration", "Every version's metadata, oldest first.",
                                 {{"200", openapi::JsonResponse("The versions", openapi::Ref("CalibrationVersions"))},
                                  {"404", openapi::ProblemResponse("No such calibration")}})});

  router.Add({http::Verb::get, base + "/{name}/versions/{version}", auth::Access::kReleasedRead,
              [pool](const RequestContext& context) -> Result<Response> {
                const std::string name(context.Param("name"));
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t version, VersionParam(context));
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const storage::CalibrationRecord record,
                                        storage::GetCalibration(*db, name, version));
                HEVCAL_RETURN_IF_ERROR(VehicleMayRead(context, record.info.released(), name, version));
                return VersionWithContent(*db, record);
              },
              openapi::Operation("getCalibrationVersion", "Get a calibration version",
                                 "Its metadata (state, who released it and why, source versions, job), the release "
                                 "gate's `validation` (the latest validate job's checklist: each case's checks and "
                                 "run; null when never validated), `release_validation_job_id` and "
                                 "`release_override_reason` (what a release relied on), and `calibration`, the "
                                 "calibration JSON. Vehicle tokens: released versions only.",
                                 {{"200", openapi::JsonResponse("The version", openapi::Ref("CalibrationVersionWithContent"))},
                                  {"404", openapi::ProblemResponse("No such calibration or version")}})});

  router.Add({http::Verb::get, base + "/{name}/released", auth::Access::kReleasedRead,
              [pool, shared](const RequestContext& context) -> Result<Response> {
                const std::string name(context.Param("name"));
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t version, shared->ReleasedVersion(name));
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const storage::CalibrationRecord record,
                                        storage::GetCalibration(*db, name, version));
                return VersionWithContent(*db, record);
              },
              openapi::Operation("getReleasedCalibration", "Get the newest released version",
                                 "The same answer as versions/{version} for the newest released version: what a "
                                 "vehicle downloads.",
                                 {{"200", openapi::JsonResponse("The version", openapi::Ref("CalibrationVersionWithContent"))},
                                  {"404", openapi::ProblemResponse("No such calibration, or none released")}})});

  Json edit = openapi::Operation(
      "editCalibrationVersion", "Edit a version into a new draft",
      "Hand edits of the version's schedule (core/schedule_edit.h): `shift_point` moves one point of an "
      "upshift or downshift line (the gear map's cells in that APP row follow an upshift), `gear_cells` sets "
      "a range of gear-map cells of a SOC layer to a gear (the upshift lines follow the row, the downshifts "
      "keep their distance). Edits apply in order; the result must keep the driveability shaping "
      "properties of the calibration's generation params (lines non-decreasing in APP, pairs ordered, the "
      "minimum up/down gap, no islands, the engine within its speed range on the calibration's vehicle) "
      "wherever an edit changed a value. The new version is the next draft of the same name; its `source` "
      "is the edited version's plus `edit`: {from_version, from_sha256, by, note, edits[]} with each edit's "
      "old and new values. A refused edit stores nothing: 400 whose `errors` name every failing field "
      "(\"/edits/0/speed_kph\": \"upshift 2→3 at 40 % APP would fall below the 38 % APP point (52 km/h): 45 "
      "km/h\"). With If-Match, only when it lists the edited version's ETag \"<sha256>\" (or *): otherwise "
      "412.",
      {{"201", openapi::JsonResponse("The new draft version; Location names it", openapi::Ref("CalibrationVersion"))},
       {"200", openapi::JsonResponse("The same edited content was already stored", openapi::Ref("CalibrationVersion"))},
       {"400", openapi::ProblemResponse("A bad edit or a broken shaping property; `errors` names every field")},
       {"404", openapi::ProblemResponse("No such calibration or version")},
       {"412", openapi::ProblemResponse("If-Match does not list the version's ETag")}});
  edit["requestBody"] = {{"required", true},
                         {"content", {{"application/json", {{"schema", codec::EditRequestSchema()}}}}}};
  router.Add({http::Verb::post, base + "/{name}/versions/{version}/edits", auth::Access::kWrite,
              [pool, catalog](const RequestContext& context) -> Result<Response> {
                const std::string name(context.Param("name"));
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t version, VersionParam(context));
                HEVCAL_ASSIGN_OR_RETURN(const Json body, ParseJsonBody(context));
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const auto base_version, catalog->Calibration(*db, name, version));
                // If-Match: edit only the content the caller saw.
                if (auto failed = IfMatchFails(context, base_version->sha256, version)) return *std::move(failed);
                HEVCAL_ASSIGN_OR_RETURN(storage::NewCalibration calibration,
                                        EditedCalibration(*db, *catalog, *base_version, body, context.CallerName()));
                HEVCAL_ASSIGN_OR_RETURN(const storage::CalibrationPut put, catalog->StoreCalibration(*db, calibration));
                return StoredVersionResponse(put);
              },
              std::move(edit)});

  Json release = openapi::Operation(
      "releaseCalibrationVersion", "Release a version",
      "draft -> released, once, with a note saying why, and `profile` (a stored label profile's name, or "
      "{\"name\", \"version\"}; absent or \"default\": the built-in one) that the release's exports go "
      "through. The server signs a manifest of every export format (SHA-256 and size of each file) with its "
      "Ed25519 key, in the same transaction: GET .../versions/{version}/manifest and manifest.sig serve it. "
      "The version's content never changes. The release gate: only when the version's latest validation "
      "(a validate job) passed on the calibration's own vehicle, else 409 listing the failing checks (errors[], "
      "pointers into the version's `validation`); `override_reason` (a non-empty string) releases anyway and "
      "is stored with the release (release_override_reason). With If-Match, only when it lists the version's "
      "ETag, \"<sha256>\" (its sha256 field; also the ETag of its json export), or *: otherwise 412 and "
      "nothing changes.",
      {{"200", openapi::JsonResponse("The released version's metadata, its profile and signing key",
                                     openapi::Ref("CalibrationRelease"))},
       {"400", openapi::ProblemResponse("The note is missing, the profile is not stored or cannot hold the values")},
       {"404", openapi::ProblemResponse("No such calibration or version")},
       {"409", openapi::ProblemResponse("Released already, or the release gate is closed: no passed validation "
                                        "(errors[] lists the failing checks) and no override_reason")},
       {"412", openapi::ProblemResponse("If-Match does not list the version's ETag")}});
  release["requestBody"] = {
      {"required", true},
      {"content",
       {{"application/json",
         {{"schema",
           {{"type", "object"},
            {"required", {"note"}},
            {"properties",
             {{"note", {{"type", "string"}}},
              {"profile", codec::VersionReferenceSchema(false)},
              {"override_reason",
               {{"type", "string"},
                {"minLength", 1},
                {"description", "release without a passed validation, saying why (stored with the release)"}}}}}}}}}}}};
  const service::Releases* releases = services.releases;
  router.Add({http::Verb::post, base + "/{name}/versions/{version}/release", auth::Access::kRelease,
              [pool, shared, releases](const RequestContext& context) -> Result<Response> {
                const std::string name(context.Param("name"));
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t version, VersionParam(context));
                HEVCAL_ASSIGN_OR_RETURN(const Json body, ParseJsonBody(context));
                const auto note = body.is_object() ? body.find("note") : body.end();
                if (!body.is_object() || note == body.end() || !note->is_string() ||
                    note->get<std::string>().find_first_not_of(" \t\r\n") == std::string::npos) {
                  return Status::FieldError("/note", "a release needs a note saying why (a non-empty string)");
                }
                std::optional<codec::VersionReference> profile;
                if (const auto it = body.find("profile"); it != body.end() && !it->is_null()) {
                  HEVCAL_ASSIGN_OR_RETURN(profile, codec::VersionReferenceFromJson(*it, "/profile", false));
                }
                std::string override_reason;
                if (const auto it = body.find("override_reason"); it != body.end() && !it->is_null()) {
                  if (!it->is_string() || it->get<std::string>().find_first_not_of(" \t\r\n") == std::string::npos) {
                    return Status::FieldError("/override_reason",
                                              "expected a non-empty string: why the version is released without "
                                              "a passed validation");
                  }
                  override_reason = it->get<std::string>();
                }
                if (releases == nullptr) return Status::Unavailable("this server has no signing key; releases are off");
                auto db = pool->Acquire();
                // If-Match (RFC 9110 section 13.1.1): release only the content the caller saw.
                if (!http::HeaderValue(context.request(), field::if_match).empty()) {
                  HEVCAL_ASSIGN_OR_RETURN(const storage::CalibrationInfo current,
                                          storage::GetCalibrationInfo(*db, name, version));
                  if (auto failed = IfMatchFails(context, current.sha256, version)) return *std::move(failed);
                }
                HEVCAL_ASSIGN_OR_RETURN(const service::ReleaseOutcome outcome,
                                        releases->Release(*db, name, version, context.CallerName(),
                                                          note->get<std::string>(), profile, override_reason));
                HEVCAL_ASSIGN_OR_RETURN(const storage::CalibrationInfo newest,
                                        storage::LatestReleasedCalibrationInfo(*db, name));
                shared->cache.SetReleased(name, newest.version);
                Json answer = VersionJson(outcome.info);
                answer["profile"] = outcome.record.profile_name.empty()
                                        ? Json(nullptr)
                                        : Json{{"name", outcome.record.profile_name},
                                               {"version", outcome.record.profile_version}};
                answer["key_id"] = outcome.record.key_id;
                HEVCAL_ASSIGN_OR_RETURN(Json gate, GateJson(*db, outcome.info));
                gate.erase("validation");  // the version's GET shows it; the answer says what was relied on
                answer.update(gate);
                return http::JsonResponse(http::HttpStatus::ok, answer);
              },
              std::move(release)});

  const auto manifest_operation = [](std::string id, std::string summary, std::string description, bool signature,
                                     std::string_view not_found) {
    Json content = signature ? Json{{"text/plain", {{"schema", {{"type", "string"},
                                                                 {"description", "base64 of the 64 signature bytes"}}}}}}
                             : Json{{"application/json", {{"schema", openapi::Ref("ReleaseManifest")}}}};
    return openapi::Operation(
        id, summary, description,
        {{"200", {{"description", signature ? "The signature, one base64 line" : "The manifest bytes, as signed"},
                  {"content", std::move(content)}}},
         {"304", {{"description", "If-None-Match matched"}}},
         {"404", openapi::ProblemResponse(not_found)}});
  };
  for (const bool signature : {false, true}) {
    const std::string file = signature ? "manifest.sig" : "manifest";
    const std::string what = signature ? "ManifestSignature" : "Manifest";
    const std::string signed_text =
        signature ? "The base64 Ed25519 signature (by the key `key_id` of GET /api/v1/signing-keys) over exactly "
                    "the bytes of the manifest route."
                  : "The signed release manifest: calibration, version, state, released_by, released_at, note, "
                    "profile, key_id and the file_name, SHA-256 and size of every export format. Verify the "
                    "signature over these exact bytes (README \"Verifying a release\").";
    router.Add({http::Verb::get, base + "/{name}/versions/{version}/" + file, auth::Access::kReleasedRead,
                [shared, signature](const RequestContext& context) -> Result<Response> {
                  const std::string name(context.Param("name"));
                  HEVCAL_ASSIGN_OR_RETURN(const std::int64_t version, VersionParam(context));
                  HEVCAL_ASSIGN_OR_RETURN(const auto entry, shared->Manifest(name, version, signature));
                  return BytesResponse(context, *entry, version, kImmutable);
                },
                manifest_operation("getCalibrationVersion" + what, "A released version's " + file, signed_text,
                                   signature, "No such version, a draft, or released before releases were signed")});
    router.Add({http::Verb::get, base + "/{name}/released/" + file, auth::Access::kReleasedRead,
                [shared, signature](const RequestContext& context) -> Result<Response> {
                  const std::string name(context.Param("name"));
                  HEVCAL_ASSIGN_OR_RETURN(const std::int64_t version, shared->ReleasedVersion(name));
                  HEVCAL_ASSIGN_OR_RETURN(const auto entry, shared->Manifest(name, version, signature));
                  return BytesResponse(context, *entry, version, kRevalidate);
                },
                manifest_operation("getReleased" + what, "The newest released version's " + file,
                                   signed_text + " X-Hevcal-Version names the version.", signature,
                                   "No such calibration, none released, or released before releases were signed")});
  }

  Json version_export = openapi::Operation(
      "exportCalibrationVersion", "Export a version",
      "The calibration as json (its canonical calibration JSON), csv, m (MATLAB/Octave), h (C99), dcm "
      "(KONSERVIERUNG_FORMAT 2.0) or cdfx (ASAM CDF 2.0); `hevcal export` writes the same bytes. Vehicle "
      "tokens: released versions only.",
      {});
  version_export["responses"] = ExportResponses("No such calibration or version");
  version_export["parameters"] = ExportOperationParameters();
  router.Add({http::Verb::get, base + "/{name}/versions/{version}/export", auth::Access::kReleasedRead,
              [shared](const RequestContext& context) -> Result<Response> {
                const std::string name(context.Param("name"));
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t version, VersionParam(context));
                HEVCAL_ASSIGN_OR_RETURN(const exports::ExportFormat format, FormatParam(context));
                HEVCAL_ASSIGN_OR_RETURN(const auto profile, ProfileParam(context));
                HEVCAL_ASSIGN_OR_RETURN(const auto entry, shared->Export(name, version, format, profile));
                HEVCAL_RETURN_IF_ERROR(VehicleMayRead(context, entry->released, name, version));
                return BytesResponse(context, *entry, version, kImmutable, !context.HasQuery("format"));
              },
              std::move(version_export)});

  Json released_export = openapi::Operation(
      "downloadReleasedCalibration", "Download the newest released version",
      "The vehicle's download: the export of the newest released version. Revalidate with If-None-Match "
      "(304 while the released version and format are the same); X-Hevcal-Version names the version.",
      {});
  released_export["responses"] = ExportResponses("No such calibration, or none released");
  released_export["parameters"] = ExportOperationParameters();
  router.Add({http::Verb::get, base + "/{name}/released/export", auth::Access::kReleasedRead,
              [shared](const RequestContext& context) -> Result<Response> {
                const std::string name(context.Param("name"));
                HEVCAL_ASSIGN_OR_RETURN(const exports::ExportFormat format, FormatParam(context));
                HEVCAL_ASSIGN_OR_RETURN(const auto profile, ProfileParam(context));
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t version, shared->ReleasedVersion(name));
                HEVCAL_ASSIGN_OR_RETURN(const auto entry, shared->Export(name, version, format, profile));
                return BytesResponse(context, *entry, version, kRevalidate, !context.HasQuery("format"));
              },
              std::move(released_export)});

  Json soc_parameter = Json::array({openapi::QueryParameter(
      "soc_pct", "the SOC layer (3-D schedules: shift lines interpolated, gear map nearest layer); default the middle",
      Json{{"type", "number"}})});
  const auto svg_responses = [](std::string_view what) {
    return Json{{"200", {{"description", what}, {"content", {{"image/svg+xml", {{"schema", {{"type", "string"}}}}}}}}},
                {"400", openapi::ProblemResponse("Bad soc_pct")},
                {"404", openapi::ProblemResponse("No such calibration or version")}};
  };
  Json shift_plot = openapi::Operation("plotShiftLines", "Shift-line plot", "Upshift solid, downshift dashed, per gear pair over APP x speed.", {});
  shift_plot["responses"] = svg_responses("SVG");
  shift_plot["parameters"] = soc_parameter;
  router.Add({http::Verb::get, base + "/{name}/versions/{version}/plots/shift-lines.svg", auth::Access::kRead,
              [shared](const RequestContext& context) { return PlotResponse(context, *shared, "shift-lines"); },
              std::move(shift_plot)});
  Json gear_plot = openapi::Operation("plotGearMap", "Gear-map heat map", "The gear of every APP x speed cell of a SOC layer.", {});
  gear_plot["responses"] = svg_responses("SVG");
  gear_plot["parameters"] = soc_parameter;
  router.Add({http::Verb::get, base + "/{name}/versions/{version}/plots/gear-map.svg", auth::Access::kRead,
              [shared](const RequestContext& context) { return PlotResponse(context, *shared, "gear-map"); },
              std::move(gear_plot)});

  Json diff = openapi::Operation(
      "diffCalibrationVersions", "Diff two versions",
      "What changed from version `against` to this one: gear-map cells per SOC layer, the largest change "
      "of each shift line, and the parameters.",
      {{"200", openapi::JsonResponse("The changes", openapi::Ref("CalibrationDiff"))},
       {"400", openapi::ProblemResponse("`against` is missing")},
       {"404", openapi::ProblemResponse("No such calibration or version")}});
  diff["parameters"] = Json::array({openapi::QueryParameter("against", "the version to compare with", Json{{"type", "integer"}})});
  router.Add({http::Verb::get, base + "/{name}/versions/{version}/diff", auth::Access::kRead,
              [pool, catalog](const RequestContext& context) -> Result<Response> {
                const std::string name(context.Param("name"));
                HEVCAL_ASSIGN_OR_RETURN(const std::int64_t version, VersionParam(context));
                HEVCAL_ASSIGN_OR_RETURN(
                    const std::int64_t against,
                    IntegerQuery(context, "against", std::nullopt, 1, std::numeric_limits<std::int64_t>::max(),
                                 "expected the version to compare with (an integer >= 1)"));
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const auto to, catalog->Calibration(*db, name, version));
                HEVCAL_ASSIGN_OR_RETURN(const auto from, catalog->Calibration(*db, name, against));
                Json body = DiffCalibrations(from->document, against, to->document, version);
                body["name"] = name;
                return http::JsonResponse(http::HttpStatus::ok, body);
              },
              std::move(diff)});
}

}  // namespace hevcal::api
