#include "server/storage/token_repository.h"

#include "server/util/random.h"
#include "server/util/sha256.h"

namespace hevcal::storage {
namespace {

constexpr std::string_view kRoles[] = {"viewer", "engineer", "releaser", "admin", "vehicle"};

TokenRecord ReadToken(const Statement& row) {
  TokenRecord record;
  record.id = row.ColumnInt(0);
  record.name = row.ColumnString(1);
  record.role = row.ColumnString(2);
  record.created_by = row.ColumnString(3);
  record.created_at = row.ColumnString(4);
  record.revoked_at = row.ColumnIsNull(5) ? std::string() : row.ColumnString(5);
  return record;
}

constexpr char kSelectColumns[] = "id, name, role, created_by, created_at, revoked_at";

}  // namespace

Result<CreatedToken> CreateToken(Database& db, std::string_view role, std::string_view name,
                                 std::string_view created_by) {
  bool known = false;
  for (const auto r : kRoles) known = known || r == role;
  if (!known) {
    return Status::FieldError("/role",
                              "must be one of viewer, engineer, releaser, admin, vehicle");
  }
  CreatedToken created;
  HEVCAL_ASSIGN_OR_RETURN(created.token, util::NewApiToken());
  created.record.role = std::string(role);
  if (name.empty()) {
    HEVCAL_ASSIGN_OR_RETURN(const std::string suffix, util::RandomHex(4));
    created.record.name = std::string(role) + "-" + suffix;
  } else {
    if (name.size() > 128) return Status::FieldError("/name", "must be at most 128 characters");
    created.record.name = std::string(name);
  }
  created.record.created_by = std::string(created_by);
  created.record.created_at = db.clock().NowRfc3339();
  HEVCAL_ASSIGN_OR_RETURN(
      Statement insert,
      db.Prepare("INSERT INTO tokens (name, role, token_sha256, created_by, created_at) "
                 "VALUES (?1, ?2, ?3, ?4, ?5)"));
  insert.BindAll(created.record.name, created.record.role, util::Sha256Hex(created.token),
                 created.record.created_by, created.record.created_at);
  Status inserted = insert.Run();
  if (inserted.code() == StatusCode::kAlreadyExists) {
    return Status::AlreadyExists("a token named '" + created.record.name + "' already exists");
  }
  HEVCAL_RETURN_IF_ERROR(inserted);
  created.record.id = db.LastInsertRowId();
  return created;
}

Result<TokenRecord> FindTokenBySha256(Database& db, std::string_view token_sha256) {
  HEVCAL_ASSIGN_OR_RETURN(Statement select,
                          db.Prepare(std::string("SELECT ") + kSelectColumns +
                                     " FROM tokens WHERE token_sha256 = ?1 AND revoked_at IS NULL"));
  select.Bind(1, token_sha256);
  HEVCAL_ASSIGN_OR_RETURN(const bool found, select.Step());
  if (!found) return Status::Unauthenticated("unknown or revoked token");
  return ReadToken(select);
}

Result<std::vector<TokenRecord>> ListTokens(Database& db) {
  HEVCAL_ASSIGN_OR_RETURN(Statement select, db.Prepare(std::string("SELECT ") + kSelectColumns +
                                                       " FROM tokens ORDER BY id"));
  std::vector<TokenRecord> tokens;
  while (true) {
    HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
    if (!row) break;
    tokens.push_back(ReadToken(select));
  }
  return tokens;
}

Status RevokeToken(Database& db, std::int64_t id) {
  HEVCAL_ASSIGN_OR_RETURN(
      Statement update,
      db.Prepare("UPDATE tokens SET revoked_at = ?1 WHERE id = ?2 AND revoked_at IS NULL"));
  update.BindAll(db.clock().NowRfc3339(), id);
  HEVCAL_RETURN_IF_ERROR(update.Run());
  HEVCAL_ASSIGN_OR_RETURN(const std::int64_t changed, db.QueryInt("SELECT changes()"));
  if (changed == 0) return Status::NotFound("token " + std::to_string(id) + " not found");
  return Status::Ok();
}

}  // namespace hevcal::storage
