#include "server/storage/versioned_repository.h"

#include "core/limits.h"
#include "server/util/sha256.h"

namespace hevcal::storage {

Status ValidateResourceName(std::string_view name) {
  if (name.empty() || name.size() > 128) {
    return Status::FieldError("/name", "must be 1 to 128 characters");
  }
  const auto is_alnum = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
  };
  if (!is_alnum(name.front())) {
    return Status::FieldError("/name", "must start with a letter or digit");
  }
  for (const char c : name) {
    if (!is_alnum(c) && c != '.' && c != '_' && c != '-') {
      return Status::FieldError("/name", "may hold only letters, digits, '.', '_' and '-'");
    }
  }
  return Status::Ok();
}

VersionedRepository::VersionedRepository(std::string_view table, bool has_kind)
    : table_(table), has_kind_(has_kind) {
  const std::string kind_column = has_kind_ ? "kind" : "''";
  key_where_ = has_kind_ ? "kind = ?1 AND name = ?2" : "name = ?1";
  const std::string next = has_kind_ ? "?3" : "?2";
  select_columns_ = kind_column + ", name, version, sha256, created_by, created_at";
  sql_find_sha_ = "SELECT version, created_by, created_at FROM " + table_ + " WHERE " +
                  key_where_ + " AND sha256 = " + next;
  sql_max_version_ = "SELECT COALESCE(MAX(version), 0) FROM " + table_ + " WHERE " + key_where_;
  sql_insert_ = has_kind_ ? "INSERT INTO " + table_ +
                                " (kind, name, version, sha256, content, created_by, created_at)"
                                " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)"
                          : "INSERT INTO " + table_ +
                                " (name, version, sha256, content, created_by, created_at)"
                                " VALUES (?1, ?2, ?3, ?4, ?5, ?6)";
  sql_get_ = "SELECT " + select_columns_ + ", content FROM " + table_ + " WHERE " + key_where_ +
             " AND version = " + next;
  sql_latest_ = "SELECT " + select_columns_ + ", content FROM " + table_ + " WHERE " +
                key_where_ + " ORDER BY version DESC LIMIT 1";
  sql_versions_ = "SELECT " + select_columns_ + " FROM " + table_ + " WHERE " + key_where_ +
                  " ORDER BY version";
  // The latest row per name: the row whose version is the group's maximum.
  const std::string group_key = has_kind_ ? "kind, name" : "name";
  sql_list_ = "SELECT " + std::string(has_kind_ ? "t.kind" : "''") +
              ", t.name, t.version, c.n, t.sha256, t.created_at FROM " + table_ +
              " t JOIN (SELECT " + group_key + ", MAX(version) AS v, COUNT(*) AS n FROM " +
              table_ + (has_kind_ ? " WHERE kind = ?1" : "") + " GROUP BY " + group_key +
              ") c ON " + (has_kind_ ? "t.kind = c.kind AND " : "") +
              "t.name = c.name AND t.version = c.v ORDER BY t.name";
}

int VersionedRepository::BindKey(Statement& statement, std::string_view kind,
                                 std::string_view name) const {
  if (has_kind_) {
    statement.Bind(1, kind).Bind(2, name);
    return 3;
  }
  statement.Bind(1, name);
  return 2;
}

Status VersionedRepository::NotFound(std::string_view kind, std::string_view name,
                                     std::int64_t version) const {
  std::string what = has_kind_ ? std::string(kind) + " map" : table_.substr(0, table_.size() - 1);
  what += " '" + std::string(name) + "'";
  if (version > 0) what += " version " + std::to_string(version);
  return Status::NotFound(what + " not found");
}

Result<PutOutcome> VersionedRepository::Put(Database& db, std::string_view kind,
                                            std::string_view name, std::string_view content,
                                            std::string_view created_by) const {
  if (!db.InTransaction()) {
    return Status::Internal("VersionedRepository::Put needs a write transaction");
  }
  HEVCAL_RETURN_IF_ERROR(ValidateResourceName(name));
  HEVCAL_RETURN_IF_ERROR(CheckLimit("/", &Limits::document_bytes, static_cast<double>(content.size())));
  PutOutcome outcome;
  outcome.info.kind = has_kind_ ? std::string(kind) : std::string();
  outcome.info.name = std::string(name);
  outcome.info.sha256 = util::Sha256Hex(content);
  {
    HEVCAL_ASSIGN_OR_RETURN(Statement find, db.Prepare(sql_find_sha_));
    find.Bind(BindKey(find, kind, name), outcome.info.sha256);
    HEVCAL_ASSIGN_OR_RETURN(const bool found, find.Step());
    if (found) {
      outcome.info.version = find.ColumnInt(0);
      outcome.info.created_by = find.ColumnString(1);
      outcome.info.created_at = find.ColumnString(2);
      outcome.created = false;
      return outcome;
    }
  }
  {
    HEVCAL_ASSIGN_OR_RETURN(Statement max, db.Prepare(sql_max_version_));
    BindKey(max, kind, name);
    HEVCAL_ASSIGN_OR_RETURN(const bool row, max.Step());
    outcome.info.version = (row ? max.ColumnInt(0) : 0) + 1;
  }
  outcome.info.created_by = std::string(created_by);
  outcome.info.created_at = db.clock().NowRfc3339();
  HEVCAL_ASSIGN_OR_RETURN(Statement insert, db.Prepare(sql_insert_));
  const int index = BindKey(insert, kind, name);
  insert.Bind(index, outcome.info.version);
  insert.Bind(index + 1, outcome.info.sha256);
  insert.Bind(index + 2, content);
  insert.Bind(index + 3, outcome.info.created_by);
  insert.Bind(index + 4, outcome.info.created_at);
  HEVCAL_RETURN_IF_ERROR(insert.Run());
  outcome.created = true;
  return outcome;
}

namespace {

VersionInfo ReadInfo(const Statement& row) {
  VersionInfo info;
  info.kind = row.ColumnString(0);
  info.name = row.ColumnString(1);
  info.version = row.ColumnInt(2);
  info.sha256 = row.ColumnString(3);
  info.created_by = row.ColumnString(4);
  info.created_at = row.ColumnString(5);
  return info;
}

}  // namespace

Result<VersionRecord> VersionedRepository::GetWhere(Database& db, const std::string& sql,
                                                    std::string_view kind, std::string_view name,
                                                    std::int64_t version) const {
  HEVCAL_ASSIGN_OR_RETURN(Statement get, db.Prepare(sql));
  const int index = BindKey(get, kind, name);
  if (version > 0) get.Bind(index, version);
  HEVCAL_ASSIGN_OR_RETURN(const bool found, get.Step());
  if (!found) return NotFound(kind, name, version);
  VersionRecord record;
  record.info = ReadInfo(get);
  record.content = get.ColumnString(6);
  return record;
}

Result<VersionRecord> VersionedRepository::Get(Database& db, std::string_view kind,
                                               std::string_view name,
                                               std::int64_t version) const {
  if (version < 1) return NotFound(kind, name, version);
  return GetWhere(db, sql_get_, kind, name, version);
}

Result<VersionRecord> VersionedRepository::Latest(Database& db, std::string_view kind,
                                                  std::string_view name) const {
  return GetWhere(db, sql_latest_, kind, name, 0);
}

Result<std::vector<VersionInfo>> VersionedRepository::Versions(Database& db,
                                                               std::string_view kind,
                                                               std::string_view name) const {
  HEVCAL_ASSIGN_OR_RETURN(Statement select, db.Prepare(sql_versions_));
  BindKey(select, kind, name);
  std::vector<VersionInfo> versions;
  while (true) {
    HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
    if (!row) break;
    versions.push_back(ReadInfo(select));
  }
  if (versions.empty()) return NotFound(kind, name, 0);
  return versions;
}

Result<std::vector<NameSummary>> VersionedRepository::List(Database& db,
                                                           std::string_view kind) const {
  HEVCAL_ASSIGN_OR_RETURN(Statement select, db.Prepare(sql_list_));
  if (has_kind_) select.Bind(1, kind);
  std::vector<NameSummary> names;
  while (true) {
    HEVCAL_ASSIGN_OR_RETURN(const bool row, select.Step());
    if (!row) break;
    NameSummary summary;
    summary.kind = select.ColumnString(0);
    summary.name = select.ColumnString(1);
    summary.latest_version = select.ColumnInt(2);
    summary.version_count = select.ColumnInt(3);
    summary.latest_sha256 = select.ColumnString(4);
    summary.updated_at = select.ColumnString(5);
    names.push_back(std::move(summary));
  }
  return names;
}

}  // namespace hevcal::storage
