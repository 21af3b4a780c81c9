#include "server/api/routes.h"

namespace hevcal::api {
namespace {

using RegisterFn = void (*)(http::Router&, const ApiServices&);

// One line per resource file. RegisterSystemRoutes builds the OpenAPI document from the
// router when it is requested, so its position does not matter.
constexpr RegisterFn kRouteTable[] = {
    RegisterSystemRoutes,
    RegisterMapRoutes,
    RegisterVehicleRoutes,
    RegisterCycleRoutes,
    RegisterProfileRoutes,
    RegisterTokenRoutes,
    RegisterJobRoutes,
    RegisterCalibrationRoutes,
    RegisterSigningKeyRoutes,
    RegisterRunRoutes,
    RegisterTestRunRoutes,
    RegisterStaticFiles,
};

}  // namespace

void RegisterAllRoutes(http::Router& router, const ApiServices& services) {
  for (const RegisterFn register_routes : kRouteTable) register_routes(router, services);
}

}  // namespace hevcal::api
