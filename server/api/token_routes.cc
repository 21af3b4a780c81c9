// /api/v1/tokens: admin-only token management (the secret is shown once, on creation).
#include <optional>

#include "server/api/route_util.h"
#include "server/api/routes.h"
#include "server/storage/token_repository.h"

namespace hevcal::api {
namespace {

Json TokenJson(const storage::TokenRecord& record) {
  Json j{{"id", record.id},
         {"name", record.name},
         {"role", record.role},
         {"created_by", record.created_by},
         {"created_at", record.created_at}};
  if (!record.revoked_at.empty()) j["revoked_at"] = record.revoked_at;
  return j;
}

}  // namespace

void RegisterTokenRoutes(http::Router& router, const ApiServices& services) {
  storage::DatabasePool* pool = services.db;
  auth::Authenticator* authenticator = services.authenticator;

  Json create = openapi::Operation(
      "createToken", "Create a token", "Creates an API token; the response holds the secret, which is not stored.",
      {{"201", openapi::JsonResponse("The token and its secret", openapi::Ref("CreatedToken"))},
       {"400", openapi::ProblemResponse("Unknown role or bad name")},
       {"409", openapi::ProblemResponse("The name is taken")}});
  create["requestBody"] = {
      {"required", true},
      {"content",
       {{"application/json",
         {{"schema",
           {{"type", "object"},
            {"required", {"role"}},
            {"properties",
             {{"role", {{"enum", {"viewer", "engineer", "releaser", "admin", "vehicle"}}}},
              {"name", {{"type", "string"}}}}}}}}}}}};
  router.Add({http::Verb::post, "/api/v1/tokens", auth::Access::kAdmin,
              [pool](const http::RequestContext& context) -> Result<http::Response> {
                HEVCAL_ASSIGN_OR_RETURN(const Json body, ParseJsonBody(context));
                if (!body.is_object()) return Status::InvalidArgument("expected a JSON object");
                for (const auto& [key, value] : body.items()) {
                  if (key != "role" && key != "name") return Status::FieldError("/" + key, "unknown field");
                }
                if (!body.contains("role") || !body["role"].is_string()) {
                  return Status::FieldError("/role", "missing (viewer, engineer, releaser, admin or vehicle)");
                }
                if (body.contains("name") && !body["name"].is_string()) {
                  return Status::FieldError("/name", "expected a string");
                }
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(
                    const storage::CreatedToken created,
                    storage::CreateToken(*db, body["role"].get<std::string>(), body.value("name", std::string()),
                                         context.CallerName()));
                Json answer = TokenJson(created.record);
                answer["token"] = created.token;
                return http::JsonResponse(http::HttpStatus::created, answer);
              },
              std::move(create)});

  router.Add({http::Verb::get, "/api/v1/tokens", auth::Access::kAdmin,
              [pool](const http::RequestContext&) -> Result<http::Response> {
                auto db = pool->Acquire();
                HEVCAL_ASSIGN_OR_RETURN(const auto tokens, storage::ListTokens(*db));
                Json list = Json::array();
                for (const auto& record : tokens) list.push_back(TokenJson(record));
                return http::JsonResponse(http::HttpStatus::ok, Json{{"tokens", std::move(list)}});
              },
              openapi::Operation("listTokens", "List tokens", "Every token's id, name, role and dates (no secrets).",
                                 {{"200", openapi::JsonResponse("The tokens", openapi::Ref("TokenList"))}})});

  router.Add({http::Verb::delete_, "/api/v1/tokens/{id}", auth::Access::kAdmin,
              [pool, authenticator](const http::RequestContext& context) -> Result<http::Response> {
                const std::optional<std::int64_t> parsed = PositiveIntegerParam(context, "id");
                if (!parsed) return Status::NotFound("no token '" + std::string(context.Param("id")) + "'");
                const std::int64_t id = *parsed;
                auto db = pool->Acquire();
                HEVCAL_RETURN_IF_ERROR(storage::RevokeToken(*db, id));
                if (authenticator != nullptr) authenticator->ClearCache();
                http::Response response(http::HttpStatus::no_content, 11);
                return response;
              },
              openapi::Operation("revokeToken", "Revoke a token", "The token stops working at once.",
                                 {{"204", Json{{"description", "Revoked"}}},
                                  {"404", openapi::ProblemResponse("No such valid token")}})});

  // Who the bearer token belongs to (the web page shows the role and hides what it may not do).
  router.Add({http::Verb::get, "/api/v1/whoami", auth::Access::kReleasedRead,
              [](const http::RequestContext& context) -> Result<http::Response> {
                const auth::Principal* caller = context.principal();
                if (caller == nullptr) return Status::Unauthenticated("no token");
                return http::JsonResponse(http::HttpStatus::ok,
                                          Json{{"name", caller->name},
                                               {"role", std::string(auth::RoleName(caller->role))},
                                               {"access", auth::AccessNames(caller->role)}});
              },
              openapi::Operation("whoami", "The caller",
                                 "The name and role of the bearer token, and the access levels that role has "
                                 "(the page shows what it may do from them); every role may ask.",
                                 {{"200", openapi::JsonResponse("The caller", openapi::Ref("Whoami"))}})});
}

}  // namespace hevcal::api
