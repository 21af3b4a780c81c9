#include "server/service/content_cache.h"

namespace hevcal::service {

std::string ContentCache::Key(std::string_view table, std::string_view kind, std::string_view name,
                              std::int64_t version) {
  std::string key;
  key.reserve(table.size() + kind.size() + name.size() + 24);
  key += table;
  key += '/';
  key += kind;
  key += '/';
  key += name;
  key += '/';
  key += std::to_string(version);
  return key;
}

std::shared_ptr<const storage::VersionRecord> ContentCache::Find(std::string_view table, std::string_view kind,
                                                                 std::string_view name,
                                                                 std::int64_t version) const {
  const std::string key = Key(table, kind, name, version);
  MutexLock lock(&mutex_);
  const auto it = entries_.find(key);
  return it == entries_.end() ? nullptr : it->second;
}

std::shared_ptr<const storage::VersionRecord> ContentCache::Insert(std::string_view table,
                                                                   storage::VersionRecord record) {
  const std::size_t size = record.content.size() + record.info.name.size() + 256;
  std::string key = Key(table, record.info.kind, record.info.name, record.info.version);
  auto entry = std::make_shared<const storage::VersionRecord>(std::move(record));
  if (size > max_bytes_ / 4) return entry;
  MutexLock lock(&mutex_);
  if (bytes_ + size > max_bytes_) {
    entries_.clear();
    bytes_ = 0;
  }
  const auto [it, inserted] = entries_.emplace(std::move(key), entry);
  if (inserted) bytes_ += size;
  return it->second;
}

}  // namespace hevcal::service
