#include "server/api/openapi.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "server/api/route_util.h"
#include "server/codec/label_profile_json.h"
#include "server/codec/reference_json.h"
#include "server/codec/run_json.h"
#include "server/codec/schemas.h"

namespace hevcal::api {
namespace {

Json Object(Json properties, Json required) {
  return Json{{"type", "object"}, {"properties", std::move(properties)}, {"required", std::move(required)}};
}

Json Text() { return Json{{"type", "string"}}; }
Json Integer() { return Json{{"type", "integer"}}; }
Json TextOrNull() { return Json{{"type", {"string", "null"}}}; }
Json ArrayOf(Json items) { return Json{{"type", "array"}, {"items", std::move(items)}}; }

Json CalibrationVersionSchema() {
  return Object({{"name", Text()},
                 {"version", {{"type", "integer"}, {"minimum", 1}}},
                 {"state", {{"enum", {"draft", "released"}}}},
                 {"sha256", Text()},
                 {"created_by", Text()},
                 {"created_at", Text()},
                 {"released_by", TextOrNull()},
                 {"released_at", TextOrNull()},
                 {"release_note", TextOrNull()},
                 {"job_id", {{"type", {"integer", "null"}}}},
                 {"note", TextOrNull()},
                 {"source", {{"type", {"object", "null"}}}}},
                {"name", "version", "state", "sha256", "created_by", "created_at"});
}

Json TokenSchema() {
  return Object({{"id", Integer()},
                 {"name", Text()},
                 {"role", {{"enum", {"viewer", "engineer", "releaser", "admin", "vehicle"}}}},
                 {"created_by", Text()},
                 {"created_at", Text()},
                 {"revoked_at", Text()}},
                {"id", "name", "role", "created_by", "created_at"});
}

Json RunSchema() {
  const Json reference = Object({{"name", Text()}, {"version", Integer()}}, {"name", "version"});
  return Object({{"id", Integer()},
                 {"location", Text()},
                 {"title", {{"type", "string"},
                            {"description", "\"Run 7: eec2 from 35 %, p3-demo v1 on p3-camaro-demo v1\""}}},
                 {"job_id", Integer()},
                 {"job_part", {{"type", "integer"}, {"description", "the run's number within its job (validate: the case)"}}},
                 {"vehicle_mismatch",
                  {{"type", {"string", "null"}},
                   {"description", "set when the run's vehicle is not the one its calibration was made for"}}},
                 {"vehicle", reference},
                 {"calibration", reference},
                 {"cycle", Text()},
                 {"cycle_inputs", codec::ResolvedCycleSchema()},
                 {"initial_soc_pct", {{"type", "number"}}},
                 {"created_by", Text()},
                 {"created_at", Text()},
                 {"summary", codec::SimulationSummarySchema()}},
                {"id", "job_id", "vehicle", "calibration", "cycle", "initial_soc_pct", "summary"});
}

Json Components() {
  // The release gate's fields of a version (calibration_routes.cc GateJson).
  const Json gate_fields = {
      {"validation",
       {{"type", {"object", "null"}},
        {"description",
         "the latest validation (validate job): passed, failures, vehicle, vehicle_mismatch, cases [{cycle, "
         "initial_soc_pct, passed, run_id, run, checks [{name, gated, passed, measured, threshold, unit, "
         "detail}]}], job_id, job, created_by, created_at; null when never validated"}}},
      {"release_validation_job_id",
       {{"type", {"integer", "null"}}, {"description", "the passed validation the release relied on"}}},
      {"release_override_reason",
       {{"type", {"string", "null"}}, {"description", "why it was released without a passed validation"}}}};
  Json calibration_with_content = CalibrationVersionSchema();
  calibration_with_content["properties"].update(gate_fields);
  calibration_with_content["properties"]["calibration"] = codec::CalibrationSchema();
  calibration_with_content["required"].push_back("calibration");
  Json created_token = TokenSchema();
  created_token["properties"]["token"] = Json{{"type", "string"}, {"description", "the secret, shown once"}};
  created_token["required"].push_back("token");
  Json calibration_versions_item = CalibrationVersionSchema();
  Json calibration_release = CalibrationVersionSchema();
  calibration_release["properties"]["profile"] = {
      {"oneOf", {Object({{"name", Text()}, {"version", Integer()}}, {"name", "version"}), {{"type", "null"}}}},
      {"description", "the label profile of the signed exports; null: the built-in one"}};
  calibration_release["properties"]["key_id"] = {{"type", "string"}, {"description", "the signing key (JWK kid)"}};
  calibration_release["required"].push_back("profile");
  calibration_release["required"].push_back("key_id");
  calibration_release["properties"]["release_validation_job_id"] = gate_fields["release_validation_job_id"];
  calibration_release["properties"]["release_override_reason"] = gate_fields["release_override_reason"];
  const Json manifest_file = Object({{"file_name", Text()}, {"sha256", Text()}, {"size", Integer()}},
                                    {"file_name", "sha256", "size"});
  Json manifest = Object({{"kind", {{"const", "hevcal_release_manifest"}}},
                          {"manifest_version", Integer()},
                          {"calibration", Text()},
                          {"version", Integer()},
                          {"state", {{"const", "released"}}},
                          {"released_by", Text()},
                          {"released_at", Text()},
                          {"note", Text()},
                          {"profile", {{"type", {"object", "null"}}}},
                          {"key_id", Text()},
                          {"release_gate",
                           Object({{"validation_job_id", {{"type", {"integer", "null"}}}},
                                   {"override_reason", TextOrNull()}},
                                  {"validation_job_id", "override_reason"})},
                          {"files", {{"type", "object"}, {"additionalProperties", manifest_file}}}},
                         {"kind", "manifest_version", "calibration", "version", "state", "released_by",
                          "released_at", "note", "profile", "key_id", "files"});
  const Json jwk = Object({{"kty", {{"const", "OKP"}}},
                           {"crv", {{"const", "Ed25519"}}},
                           {"x", Text()},
                           {"kid", Text()},
                           {"use", Text()},
                           {"alg", Text()}},
                          {"kty", "crv", "x", "kid"});
  Json signal = Object({{"name", Text()},
                        {"unit", Text()},
                        {"label", Text()},
                        {"chart", Text()},
                        {"stepped", {{"type", "boolean"}}}},
                       {"name", "unit", "label", "chart", "stepped"});
  return Json{
      {"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}},
      {"schemas",
       {{"Problem",
         {{"type", "object"},
          {"description", "RFC 9457 problem details; errors[] lists every field issue"},
          {"required", {"type", "title", "status", "detail"}},
          {"properties",
           {{"type", Text()},
            {"title", Text()},
            {"status", Integer()},
            {"detail", Text()},
            {"errors", ArrayOf(Object({{"pointer", Text()}, {"detail", Text()}}, {"pointer", "detail"}))}}}}},
        {"VersionInfo",
         {{"type", "object"},
          {"required", {"name", "version", "sha256", "created_by", "created_at"}},
          {"properties",
           {{"kind", Text()},
            {"name", Text()},
            {"version", {{"type", "integer"}, {"minimum", 1}}},
            {"sha256", Text()},
            {"created_by", Text()},
            {"created_at", {{"type", "string"}, {"format", "date-time"}}}}}}},
        {"Map", codec::MapSchema()},
        {"Vehicle", codec::VehicleSchema(false)},
        {"StoredVehicle", codec::VehicleSchema(true)},
        {"Cycle", codec::CycleSchema()},
        {"Calibration", codec::CalibrationSchema()},
        {"LabelProfile", codec::LabelProfileSchema()},
        {"CalibrationVersion", CalibrationVersionSchema()},
        {"CalibrationVersionWithContent", std::move(calibration_with_content)},
        {"CalibrationRelease", std::move(calibration_release)},
        {"ReleaseManifest", std::move(manifest)},
        {"Jwks", Object({{"keys", ArrayOf(jwk)}}, {"keys"})},
        {"CalibrationVersions",
         Object({{"name", Text()},
                 {"latest_version", Integer()},
                 {"released_version", {{"type", {"integer", "null"}}}},
                 {"versions", ArrayOf(std::move(calibration_versions_item))}},
                {"name", "latest_version", "released_version", "versions"})},
        {"CalibrationList",
         Object({{"calibrations",
                  ArrayOf(Object({{"name", Text()},
                                  {"latest_version", Integer()},
                                  {"released_version", {{"type", {"integer", "null"}}}},
                                  {"updated_at", Text()},
                                  {"state", {{"enum", {"draft", "released"}}}},
                                  {"soc_dependent", {{"type", {"boolean", "null"}}}},
                                  {"vehicle", {{"type", {"object", "null"}}, {"description", "the source vehicle {name, version}"}}},
                                  {"validation",
                                   {{"type", {"object", "null"}},
                                    {"description", "the latest version's latest validation; null: never validated"},
                                    {"required", {"job_id", "passed", "own_vehicle", "cases", "failed_cases", "created_at", "gap_to_dp"}},
                                    {"properties",
                                     {{"job_id", Integer()},
                                      {"passed", {{"type", "boolean"}}},
                                      {"own_vehicle", {{"type", "boolean"}, {"description", "false: run on another vehicle (does not open the release gate)"}}},
                                      {"cases", Integer()},
                                      {"failed_cases", Integer()},
                                      {"created_at", Text()},
                                      {"gap_to_dp",
                                       ArrayOf(Object({{"cycle", Text()},
                                                       {"initial_soc_pct", {{"type", "number"}}},
                                                       {"gap_to_dp_pct", {{"type", "number"}}}},
                                                      {"cycle", "initial_soc_pct", "gap_to_dp_pct"}))}}}}}},
                                 {"name", "latest_version", "released_version", "updated_at", "state"}))}},
                {"calibrations"})},
        {"CalibrationDiff",
         Object({{"name", Text()},
                 {"from", Integer()},
                 {"to", Integer()},
                 {"grid_changed", {{"type", "boolean"}}},
                 {"gear_map", ArrayOf({{"type", "object"}})},
                 {"shift_lines", ArrayOf({{"type", "object"}})},
                 {"params", ArrayOf({{"type", "object"}})}},
                {"from", "to", "grid_changed", "gear_map", "shift_lines", "params"})},
        {"Run", RunSchema()},
        {"RunList", Object({{"runs", ArrayOf(RunSchema())}, {"next", {{"type", {"string", "null"}}}}}, {"runs", "next"})},
        {"TimeSeries",
         Object({{"signals", ArrayOf(Object({{"name", Text()}, {"unit", Text()}}, {"name", "unit"}))},
                 {"data", ArrayOf({{"type", "array"}})}},
                {"signals", "data"})},
        {"Signals", Object({{"signals", ArrayOf(std::move(signal))}, {"charts", ArrayOf(Text())}}, {"signals", "charts"})},
        {"Token", TokenSchema()},
        {"TokenList", Object({{"tokens", ArrayOf(TokenSchema())}}, {"tokens"})},
        {"CreatedToken", std::move(created_token)},
        {"Whoami",
         Object({{"name", Text()},
                 {"role", {{"enum", {"viewer", "engineer", "releaser", "admin", "vehicle"}}}},
                 {"access", ArrayOf({{"enum", {"read", "write", "release", "admin", "released-read"}}})}},
                {"name", "role", "access"})},
        {"Health", Object({{"status", {{"const", "ok"}}}, {"schema_version", Integer()}}, {"status", "schema_version"})}}}};
}

// Whether a Host header is one to put in a URL: RFC 9110's uri-host [":" port] by its
// characters (reg-name, IPv4 or a bracketed IPv6 literal), at most 255 of them. Anything
// else — invalid UTF-8 would make the document unwritable (a 500, found by the
// http_request fuzz target), spaces or quotes a broken URL — leaves the document with
// the relative server only.
bool IsHostHeader(std::string_view host) {
  if (host.empty() || host.size() > 255) return false;
  for (char c : host) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) ||
                    std::string_view("-._~!$&'()*+,;=:%[]").find(c) != std::string_view::npos;
    if (!ok) return false;
  }
  return true;
}

std::string LowerMethod(http::Verb verb) {
  std::string method(http::beast_http::to_string(verb));
  std::transform(method.begin(), method.end(), method.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return method;
}

}  // namespace

Json BuildOpenApiDocument(const http::Router& router, std::string_view host) {
  Json paths = Json::object();
  for (const http::Route& route : router.routes()) {
    Json operation = route.openapi.is_object() ? route.openapi : Json::object();
    if (!operation.contains("responses")) operation["responses"] = Json::object();
    Json parameters = operation.value("parameters", Json::array());
    std::size_t pos = 0;
    while ((pos = route.path.find('{', pos)) != std::string::npos) {
      const std::size_t close = route.path.find('}', pos);
      const std::string name = route.path.substr(pos + 1, close - pos - 1);
      Json schema = name == "version" ? Json{{"type", "integer"}, {"minimum", 1}} : Json{{"type", "string"}};
      if (name == "kind") schema = Json{{"enum", {"engine", "motor", "battery"}}};
      parameters.push_back(Json{{"name", name}, {"in", "path"}, {"required", true}, {"schema", schema}});
      pos = close;
    }
    if (!parameters.empty()) operation["parameters"] = std::move(parameters);
    operation["x-hevcal-roles"] = auth::AccessRoles(route.access);
    if (route.access == auth::Access::kPublic) {
      operation["security"] = Json::array();
    } else {
      operation["security"] = Json::array({Json{{"bearer", Json::array()}}});
      operation["responses"]["401"] = openapi::ProblemResponse("Missing or invalid token");
      operation["responses"]["403"] = openapi::ProblemResponse("The token's role may not do this");
    }
    paths[route.path][LowerMethod(route.method)] = std::move(operation);
  }
  Json servers = Json::array();
  if (IsHostHeader(host)) servers.push_back({{"url", "http://" + std::string(host)}, {"description", "this server"}});
  servers.push_back({{"url", "/"}, {"description", "relative to where this document was read"}});
  return Json{{"openapi", "3.1.0"},
              {"servers", std::move(servers)},
              {"info",
               {{"title", "hevcal"},
                {"version", "0.1.0"},
                {"description",
                 "Hybrid-electric vehicle calibration service. Every /api/v1 route except this "
                 "document needs Authorization: Bearer TOKEN. Errors are application/problem+json "
                 "(RFC 9457) with an errors[] array of {pointer, detail}."}}},
              {"paths", std::move(paths)},
              {"components", Components()}};
}

}  // namespace hevcal::api
