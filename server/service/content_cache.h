// An in-memory cache of stored versions' bytes (their info and canonical content), for
// the hot read path GET .../versions/{v}, which serves the bytes without decoding them.
// Versions are immutable, so an entry never goes stale; the cache only bounds its size
// (when full, it starts over).
//
// Thread-safe.
#ifndef HEVCAL_SERVER_SERVICE_CONTENT_CACHE_H_
#define HEVCAL_SERVER_SERVICE_CONTENT_CACHE_H_

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>

#include "core/mutex.h"
#include "server/storage/versioned_repository.h"

namespace hevcal::service {

class ContentCache {
 public:
  explicit ContentCache(std::size_t max_bytes = 64u << 20) : max_bytes_(max_bytes) {}

  // nullptr when absent.
  std::shared_ptr<const storage::VersionRecord> Find(std::string_view table, std::string_view kind,
                                                     std::string_view name, std::int64_t version) const;
  // Returns the cached entry (the record, shared).
  std::shared_ptr<const storage::VersionRecord> Insert(std::string_view table, storage::VersionRecord record);

 private:
  static std::string Key(std::string_view table, std::string_view kind, std::string_view name,
                         std::int64_t version);

  const std::size_t max_bytes_;
  mutable Mutex mutex_;
  std::size_t bytes_ GUARDED_BY(mutex_) = 0;
  std::unordered_map<std::string, std::shared_ptr<const storage::VersionRecord>> entries_ GUARDED_BY(mutex_);
};

}  // namespace hevcal::service

#endif  // HEVCAL_SERVER_SERVICE_CONTENT_CACHE_H_
