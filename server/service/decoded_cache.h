// The cache of decoded stored versions: immutable domain objects keyed by
// (kind, name, version), decoded at most once per process while they stay cached (a
// version never changes). Concurrent requests for the same key wait for one decode
// instead of decoding in parallel; a failed decode is not cached. The cache holds at most
// `max_entries` entries per kind and starts over when full.
//
// Thread-safe.
#ifndef HEVCAL_SERVER_SERVICE_DECODED_CACHE_H_
#define HEVCAL_SERVER_SERVICE_DECODED_CACHE_H_

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>

#include "core/mutex.h"
#include "core/status.h"

namespace hevcal::service {

template <typename T>
class DecodedCache {
 public:
  using Loader = std::function<Result<std::shared_ptr<const T>>()>;

  explicit DecodedCache(std::size_t max_entries = 1024) : max_entries_(max_entries) {}

  // The cached object, or nullptr.
  std::shared_ptr<const T> Find(const std::string& key) {
    std::shared_ptr<Slot> slot;
    {
      MutexLock lock(&mu_);
      const auto it = slots_.find(key);
      if (it == slots_.end()) return nullptr;
      slot = it->second;
    }
    MutexLock lock(&slot->mu);
    return slot->value;
  }

  // The cached object, or what `load` returns (cached when it succeeds).
  Result<std::shared_ptr<const T>> Get(const std::string& key, const Loader& load) {
    std::shared_ptr<Slot> slot;
    {
      MutexLock lock(&mu_);
      auto it = slots_.find(key);
      if (it == slots_.end()) {
        if (slots_.size() >= max_entries_) slots_.clear();
        it = slots_.emplace(key, std::make_shared<Slot>()).first;
      }
      slot = it->second;
    }
    MutexLock lock(&slot->mu);
    if (slot->value) return slot->value;
    Result<std::shared_ptr<const T>> loaded = load();
    if (loaded.ok()) slot->value = *loaded;
    return loaded;
  }

 private:
  struct Slot {
    Mutex mu;
    std::shared_ptr<const T> value GUARDED_BY(mu);
  };

  const std::size_t max_entries_;
  Mutex mu_;
  std::unordered_map<std::string, std::shared_ptr<Slot>> slots_ GUARDED_BY(mu_);
};

}  // namespace hevcal::service

#endif  // HEVCAL_SERVER_SERVICE_DECODED_CACHE_H_
