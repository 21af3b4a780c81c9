#include "server/auth/authenticator.h"

#include <algorithm>
#include <cctype>

#include "server/storage/token_repository.h"
#include "server/util/sha256.h"

namespace hevcal::auth {

Result<Principal> Authenticator::Authenticate(std::string_view header) {
  if (header.empty()) return Status::Unauthenticated("missing Authorization: Bearer token");
  // RFC 9110 section 11.1: the scheme is case-insensitive; one or more spaces follow it.
  const std::size_t space = header.find(' ');
  const std::string_view scheme = header.substr(0, space);
  constexpr std::string_view kScheme = "bearer";
  const bool bearer = space != std::string_view::npos && scheme.size() == kScheme.size() &&
                      std::equal(scheme.begin(), scheme.end(), kScheme.begin(), [](char a, char b) {
                        return std::tolower(static_cast<unsigned char>(a)) == b;
                      });
  if (!bearer) return Status::Unauthenticated("Authorization must be 'Bearer TOKEN'");
  std::string_view token = header.substr(space);
  while (!token.empty() && token.front() == ' ') token.remove_prefix(1);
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
