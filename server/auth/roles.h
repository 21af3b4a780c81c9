// Roles of API tokens and the access level each route requires (CONTRACT.md, Auth):
//   viewer   read
//   engineer + upload, run jobs
//   releaser + release
//   admin    + tokens
//   vehicle  read released calibrations only
//
// Value types and free functions; thread-safe.
#ifndef HEVCAL_SERVER_AUTH_ROLES_H_
#define HEVCAL_SERVER_AUTH_ROLES_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"

namespace hevcal::auth {

enum class Role { kViewer, kEngineer, kReleaser, kAdmin, kVehicle };

// What a route needs. kPublic routes take no token (/healthz, /metrics, static files).
enum class Access {
  kPublic,
  kRead,          // viewer, engineer, releaser, admin
  kWrite,         // engineer, releaser, admin: uploads, jobs
  kRelease,       // releaser, admin
  kAdmin,         // admin: tokens
  kReleasedRead,  // every role including vehicle: released calibrations
};

std::string_view RoleName(Role role);
Result<Role> ParseRole(std::string_view name);
std::string_view AccessName(Access access);
// The roles that may use a route, for the OpenAPI description ("viewer, engineer, ...").
std::string AccessRoles(Access access);

bool Allows(Role role, Access access);
// The access levels (AccessName) `role` has, for GET /api/v1/whoami: the page shows what a
// role may do from them instead of ranking roles itself.
std::vector<std::string> AccessNames(Role role);

// The caller of a request, from its token.
struct Principal {
  std::int64_t token_id = 0;
  std::string name;  // recorded as created_by
  Role role = Role::kViewer;
};

}  // namespace hevcal::auth

#endif  // HEVCAL_SERVER_AUTH_ROLES_H_
