// Every route of the service. Each resource file (map_routes.cc, vehicle_routes.cc, ...)
// defines one Register...Routes function; RegisterAllRoutes() calls those listed in the
// table in routes.cc. To add a resource: write server/api/<resource>_routes.cc with
// `void Register<Resource>Routes(http::Router&, const ApiServices&)`, declare it below and
// add one line to the table. Each route carries its Access and OpenAPI operation, so
// GET /api/v1/openapi.json documents it with no further work.
//
// Free functions; thread-compatible (call at start-up, before serving).
#ifndef HEVCAL_SERVER_API_ROUTES_H_
#define HEVCAL_SERVER_API_ROUTES_H_

#include "server/api/services.h"
#include "server/http/router.h"

namespace hevcal::api {

void RegisterSystemRoutes(http::Router& router, const ApiServices& services);   // healthz, metrics, openapi
void RegisterMapRoutes(http::Router& router, const ApiServices& services);      // /api/v1/maps
void RegisterVehicleRoutes(http::Router& router, const ApiServices& services);  // /api/v1/vehicles
void RegisterCycleRoutes(http::Router& router, const ApiServices& services);    // /api/v1/cycles
void RegisterProfileRoutes(http::Router& router, const ApiServices& services);  // /api/v1/profiles
void RegisterTokenRoutes(http::Router& router, const ApiServices& services);    // /api/v1/tokens
void RegisterJobRoutes(http::Router& router, const ApiServices& services);      // /api/v1/jobs
void RegisterCalibrationRoutes(http::Router& router, const ApiServices& services);  // /api/v1/calibrations
void RegisterSigningKeyRoutes(http::Router& router, const ApiServices& services);  // /api/v1/signing-keys
void RegisterRunRoutes(http::Router& router, const ApiServices& services);      // /api/v1/runs
void RegisterTestRunRoutes(http::Router& router, const ApiServices& services);  // /api/v1/testruns
void RegisterStaticFiles(http::Router& router, const ApiServices& services);    // web/ (fallback)

// All of the above, in the order of the table in routes.cc.
void RegisterAllRoutes(http::Router& router, const ApiServices& services);

}  // namespace hevcal::api

#endif  // HEVCAL_SERVER_API_ROUTES_H_
