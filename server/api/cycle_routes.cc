// /api/v1/cycles[/{name}[/versions/{version}]]: drive cycles as JSON, CSV or EPA text.
#include "server/api/route_util.h"
#include "server/api/routes.h"
#include "server/api/versioned_routes.h"
#include "server/codec/form_part.h"
#include "server/http/multipart.h"
#include "server/storage/repositories.h"

namespace hevcal::api {

void RegisterCycleRoutes(http::Router& router, const ApiServices& services) {
  VersionedResource cycles;
  cycles.base = "/api/v1/cycles";
  cycles.noun = "cycle";
  cycles.list_key = "cycles";
  cycles.repository = &storage::CycleRepository();
  service::Catalog* catalog = services.catalog;
  cycles.store = [catalog](storage::Database& db, const http::RequestContext& context, std::string_view,
                           std::string_view name) -> Result<storage::PutOutcome> {
    const std::string media = http::MediaType(context.request());
    if (media == "multipart/form-data") {
      // One file part (curl -F cycle=@udds.csv): its bytes are stored as if sent as the body,
      // JSON when the part says so or the file is *.json.
      HEVCAL_ASSIGN_OR_RETURN(
          const auto parts,
          http::ParseMultipart(http::HeaderValue(context.request(), http::beast_http::field::content_type),
                               context.request().body()));
      const codec::FormPart* file = nullptr;
      for (const codec::FormPart& part : parts) {
        if (!part.is_file()) return Status::FieldError("/" + part.name, "unknown field (send one file part, the cycle)");
        if (file != nullptr) return Status::FieldError("/" + part.name, "one file part only (the cycle)");
        file = &part;
      }
      if (file == nullptr) return Status::InvalidArgument("no file part: send the cycle as one (-F cycle=@udds.csv)");
      const bool json = file->content_type == "application/json" ||
                        (file->filename.size() > 5 && file->filename.ends_with(".json"));
      if (json) {
        const Json body = Json::parse(file->body, nullptr, false);
        if (body.is_discarded()) return Status::FieldError("/" + file->name, "not valid JSON");
        return catalog->StoreCycle(db, name, body, context.CallerName());
      }
      if (file->body.empty()) return Status::FieldError("/" + file->name, "empty file");
      return catalog->StoreCycleText(db, name, file->body, context.CallerName());
    }
    if (media == "application/json") {
      HEVCAL_ASSIGN_OR_RETURN(const Json body, ParseJsonBody(context));
      return catalog->StoreCycle(db, name, body, context.CallerName());
    }
    if (!media.empty() && media != "text/csv" && media != "text/plain" &&
        media != "application/octet-stream") {
      return Status::InvalidArgument("unsupported Content-Type '" + media +
                                     "' (use application/json, text/csv, text/plain or multipart/form-data)");
    }
    if (context.request().body().empty()) return Status::InvalidArgument("empty body");
    return catalog->StoreCycleText(db, name, context.request().body(), context.CallerName());
  };
  cycles.request_body = {
      {"required", true},
      {"description",
       "JSON {\"name\",\"time_s\":[..],\"speed_mps\":[..]} (speed_kph, speed_mph accepted); CSV "
       "with header time_s,speed_mps (or speed_kph, speed_mph); or the EPA two-line-header text "
       "(Test Time, secs / Target Speed, mph); or multipart/form-data with one file part holding any of "
       "these (JSON when its Content-Type is application/json or its file name ends in .json)."},
      {"content",
       {{"application/json", {{"schema", {{"$ref", "#/components/schemas/Cycle"}}}}},
        {"text/csv", {{"schema", {{"type", "string"}}}}},
        {"text/plain", {{"schema", {{"type", "string"}}}}},
        {"multipart/form-data", {{"schema", {{"type", "object"}}}}}}}};
  cycles.content_schema = openapi::Ref("Cycle");
  RegisterVersionedRoutes(router, services, std::move(cycles));
}

}  // namespace hevcal::api
