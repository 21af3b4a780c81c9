#include "server/auth/authenticator.h"

#include "server/storage/token_repository.h"
#include "server/util/sha256.h"

namespace hevcal::auth {

Result<Principal> Authenticator::Authenticate(std::string_view header) {
  constexpr std::string_view kScheme = "Bearer ";
  if (header.empty()) return Status::Unauthenticated("missing Authorization: Bearer token");
  if (header.size() <= kScheme.size() || header.substr(0, kScheme.size()) != kScheme) {
    return Status::Unauthenticated("Authorization must be 'Bearer TOKEN'");
  }
  std::string_view token = header.substr(kScheme.size());
  while (!token.empty() && token.back() == ' ') token.remove_suffix(1);
  if (token.empty() || token.size() > 256) return Status::Unauthenticated("malformed token");
  const std::string digest = util::Sha256Hex(token);
  const auto now = std::chrono::steady_clock::now();
  {
    MutexLock lock(&mutex_);
    auto it = cache_.find(digest);
    if (it != cache_.end()) {
      if (it->second.expires > now) return it->second.principal;
      cache_.erase(it);
    }
  }
  storage::DatabasePool::Lease db = pool_->Acquire();
  HEVCAL_ASSIGN_OR_RETURN(const storage::TokenRecord record,
                          storage::FindTokenBySha256(*db, digest));
  HEVCAL_ASSIGN_OR_RETURN(const Role role, ParseRole(record.role));
  Principal principal{record.id, record.name, role};
  MutexLock lock(&mutex_);
  if (cache_.size() >= kMaxCacheEntries) cache_.clear();
  cache_[digest] = Entry{principal, now + cache_ttl_};
  return principal;
}

void Authenticator::ClearCache() {
  MutexLock lock(&mutex_);
  cache_.clear();
}

}  // namespace hevcal::auth
