#include "server/auth/roles.h"

namespace hevcal::auth {
namespace {

constexpr Role kAllRoles[] = {Role::kViewer, Role::kEngineer, Role::kReleaser, Role::kAdmin,
                              Role::kVehicle};

}  // namespace

std::string_view RoleName(Role role) {
  switch (role) {
    case Role::kViewer: return "viewer";
    case Role::kEngineer: return "engineer";
    case Role::kReleaser: return "releaser";
    case Role::kAdmin: return "admin";
    case Role::kVehicle: return "vehicle";
  }
  return "unknown";
}

Result<Role> ParseRole(std::string_view name) {
  for (const Role role : kAllRoles) {
    if (RoleName(role) == name) return role;
  }
  return Status::FieldError("/role", "must be one of viewer, engineer, releaser, admin, vehicle");
}

std::string_view AccessName(Access access) {
  switch (access) {
    case Access::kPublic: return "public";
    case Access::kRead: return "read";
    case Access::kWrite: return "write";
    case Access::kRelease: return "release";
    case Access::kAdmin: return "admin";
    case Access::kReleasedRead: return "released-read";
  }
  return "unknown";
}

bool Allows(Role role, Access access) {
  switch (access) {
    case Access::kPublic:
    case Access::kReleasedRead:
      return true;
    case Access::kRead:
      return role != Role::kVehicle;
    case Access::kWrite:
      return role == Role::kEngineer || role == Role::kReleaser || role == Role::kAdmin;
    case Access::kRelease:
      return role == Role::kReleaser || role == Role::kAdmin;
    case Access::kAdmin:
      return role == Role::kAdmin;
  }
  return false;
}

std::vector<std::string> AccessNames(Role role) {
  std::vector<std::string> names;
  for (const Access access : {Access::kRead, Access::kWrite, Access::kRelease, Access::kAdmin, Access::kReleasedRead}) {
    if (Allows(role, access)) names.emplace_back(AccessName(access));
  }
  return names;
}

std::string AccessRoles(Access access) {
  if (access == Access::kPublic) return "none (public)";
  std::string roles;
  for (const Role role : kAllRoles) {
    if (!Allows(role, access)) continue;
    if (!roles.empty()) roles += ", ";
    roles += RoleName(role);
  }
  return roles;
}

}  // namespace hevcal::auth
