// The OpenAPI 3.1 document of every registered route, built from each Route's operation
// object: path parameters, bearer security, the roles (x-hevcal-roles) and the 401/403
// answers are added here, so a route file only describes what is particular to it. The
// components' schemas come from the codecs (codec/schemas.h, run_json.h) and the job
// types' field lists (server/jobs/job_runner.h), so they are not written twice.
//
// Free functions; thread-safe once the Router is built.
#ifndef HEVCAL_SERVER_API_OPENAPI_H_
#define HEVCAL_SERVER_API_OPENAPI_H_

#include <string_view>

#include <nlohmann/json.hpp>

#include "server/http/router.h"

namespace hevcal::api {

// `host` (the request's Host header, may be empty) becomes the first server URL.
nlohmann::json BuildOpenApiDocument(const http::Router& router, std::string_view host);

}  // namespace hevcal::api

#endif  // HEVCAL_SERVER_API_OPENAPI_H_
