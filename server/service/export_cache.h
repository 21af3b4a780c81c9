// In-memory cache of the bytes served for calibration versions (exports and plots) and of
// the newest released version per calibration name, so that the vehicle's download path
// (GET .../released/export, 304 or full body) costs no database query while warm.
//
// Versions are immutable, so a cached (name, version, format) entry never goes stale; the
// entry also remembers whether the version was released when it was cached (a draft may
// be released later, never the reverse). The released version of a name changes when a
// version is released: the release route calls SetReleased(), and entries expire after
// `released_ttl` in any case. The cache holds at most `max_entries` entries and is
// emptied when it would grow beyond.
//
// Thread-safe.
#ifndef HEVCAL_SERVER_SERVICE_EXPORT_CACHE_H_
#define HEVCAL_SERVER_SERVICE_EXPORT_CACHE_H_

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>

#include "core/mutex.h"
#include "server/util/clock.h"

namespace hevcal::service {

// The bytes served for one (name, version, what), in two representations: identity and,
// when it is smaller, gzip (Content-Encoding: gzip), each compressed once when cached and
// shared, never copied, by the responses that send them.
struct CachedBytes {
  std::shared_ptr<const std::string> bytes;       // identity; never null
  std::string etag;                               // "\"<sha256 of bytes>\""
  std::shared_ptr<const std::string> gzip_bytes;  // gzip of bytes; null when not smaller
  std::string gzip_etag;                          // "\"<sha256 of bytes>-gzip\""; empty without gzip_bytes
  std::string content_type;
  std::string file_name;     // for Content-Disposition; empty for plots
  bool released = false;     // the version's state when cached
};

// CachedBytes of `bytes`: the ETags and the gzip representation.
CachedBytes MakeCachedBytes(std::string bytes, std::string content_type, std::string file_name = "");

class ExportCache {
 public:
  explicit ExportCache(std::size_t max_entries = 512,
                       std::chrono::milliseconds released_ttl = std::chrono::seconds(2),
                       const util::Clock* clock = &util::SystemClock())
      : max_entries_(max_entries), released_ttl_(released_ttl), clock_(clock) {}

  std::shared_ptr<const CachedBytes> Find(std::string_view name, std::int64_t version, std::string_view what) const;
  void Insert(std::string_view name, std::int64_t version, std::string_view what,
              std::shared_ptr<const CachedBytes> entry);

  // The newest released version of `name`, when known and fresh.
  std::optional<std::int64_t> Released(std::string_view name) const;
  void SetReleased(std::string_view name, std::int64_t version);

 private:
  struct ReleasedEntry {
    std::int64_t version = 0;
    std::chrono::steady_clock::time_point expires;
  };
  static std::string Key(std::string_view name, std::int64_t version, std::string_view what);

  const std::size_t max_entries_;
  const std::chrono::milliseconds released_ttl_;
  const util::Clock* const clock_;
  mutable SharedMutex mutex_;
  std::unordered_map<std::string, std::shared_ptr<const CachedBytes>> entries_ GUARDED_BY(mutex_);
  std::unordered_map<std::string, ReleasedEntry> released_ GUARDED_BY(mutex_);
};

// "\"<hex>\"" for the bytes.
std::string QuotedSha256(std::string_view bytes);
// The ETag of the gzip representation of the bytes whose ETag is `identity_etag`:
// "\"<hex>\"" -> "\"<hex>-gzip\"" (a strong validator differs per content coding,
// RFC 9110 section 8.8.3).
std::string GzipEtag(std::string_view identity_etag);
// True when an If-None-Match header value ("\"a\", W/\"b\"" or "*") matches `etag`.
bool IfNoneMatchMatches(std::string_view header, std::string_view etag);

}  // namespace hevcal::service

#endif  // HEVCAL_SERVER_SERVICE_EXPORT_CACHE_H_
