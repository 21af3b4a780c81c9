#include "core/parallel.h"

#include <algorithm>
#include <mutex>
#include <thread>
#include <vector>

namespace hevcal {

Status ParallelFor(size_t n, int threads, const std::function<Status(size_t task)>& fn,
                   const std::atomic<bool>* cancel) {
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mu;
  Status first_error;
  auto fail = [&](Status s) {
    std::lock_guard<std::mutex> lock(mu);
    if (first_error.ok()) first_error = std::move(s);
    failed = true;
  };
  auto worker = [&] {
    while (!failed.load(std::memory_order_relaxed)) {
      if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) {
        fail(Status::Cancelled("cancelled"));
        return;
      }
      const size_t k = next.fetch_add(1);
      if (k >= n) return;
      Status s = fn(k);
      if (!s.ok()) {
        fail(std::move(s));
        return;
      }
    }
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const size_t count = std::min(n, static_cast<size_t>(threads > 0 ? static_cast<unsigned>(threads) : hw));
  std::vector<std::thread> pool;
  for (size_t i = 1; i < count; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return first_error;
}

}  // namespace hevcal
