// Resolves "Authorization: Bearer TOKEN" to a Principal by the token's SHA-256. Recent
// answers are cached for `cache_ttl` so that a hot read path costs no database query;
// a revoked token therefore stops working within that time (default 5 s).
//
// Thread-safe.
#ifndef HEVCAL_SERVER_AUTH_AUTHENTICATOR_H_
#define HEVCAL_SERVER_AUTH_AUTHENTICATOR_H_

#include <chrono>
#include <string>
#include <string_view>
#include <unordered_map>

#include "core/mutex.h"
#include "core/status.h"
#include "server/auth/roles.h"
#include "server/storage/database.h"

namespace hevcal::auth {

class Authenticator {
 public:
  explicit Authenticator(storage::DatabasePool* pool,
                         std::chrono::milliseconds cache_ttl = std::chrono::seconds(5))
      : pool_(pool), cache_ttl_(cache_ttl) {}

  // kUnauthenticated for a missing, malformed, unknown or revoked token.
  Result<Principal> Authenticate(std::string_view authorization_header);
  // Drops cached answers (after a token was revoked).
  void ClearCache();

 private:
  struct Entry {
    Principal principal;
    std::chrono::steady_clock::time_point expires;
  };
  static constexpr std::size_t kMaxCacheEntries = 4096;

  storage::DatabasePool* pool_;
  std::chrono::milliseconds cache_ttl_;
  Mutex mutex_;
  std::unordered_map<std::string, Entry> cache_ GUARDED_BY(mutex_);  // key: token SHA-256
};

}  // namespace hevcal::auth

#endif  // HEVCAL_SERVER_AUTH_AUTHENTICATOR_H_
