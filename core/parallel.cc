#include "core/parallel.h"

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace hevcal {
namespace {

int g_thread_cap = 0;

}  // namespace

void SetThreadCreationCapForTesting(int max_extra_threads) { g_thread_cap = std::max(0, max_extra_threads); }

int RunOnThreads(int requested, const std::function<void(int workers)>& ready,
                 const std::function<void(int worker)>& fn) {
  std::mutex mutex;
  std::condition_variable go;
  bool released = false;  // guarded by mutex
  std::vector<std::thread> pool;
  const int wanted = std::max(1, requested) - 1;
  pool.reserve(static_cast<size_t>(wanted));
  for (int w = 1; w <= wanted; ++w) {
    if (g_thread_cap > 0 && w > g_thread_cap) break;
    try {
      pool.emplace_back([&, w] {
        {
          std::unique_lock<std::mutex> lock(mutex);
          go.wait(lock, [&] { return released; });
        }
        fn(w);
      });
    } catch (const std::system_error&) {
      break;  // the OS refused: run with the threads we have
    }
  }
  const int workers = static_cast<int>(pool.size()) + 1;
  if (ready) ready(workers);
  {
    std::lock_guard<std::mutex> lock(mutex);
    released = true;
  }
  go.notify_all();
  fn(0);
  for (std::thread& thread : pool) thread.join();
  return workers;
}

Status ParallelFor(size_t n, int threads, const std::function<Status(size_t task)>& fn,
                   const std::atomic<bool>* cancel) {
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mu;
  Status first_error;  // guarded by mu
  auto fail = [&](Status s) {
    std::lock_guard<std::mutex> lock(mu);
    if (first_error.ok()) first_error = std::move(s);
    failed = true;
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const size_t count = std::min(n, static_cast<size_t>(threads > 0 ? static_cast<unsigned>(threads) : hw));
  RunOnThreads(static_cast<int>(std::max<size_t>(1, count)), nullptr, [&](int) {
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
  });
  std::lock_guard<std::mutex> lock(mu);
  return first_error;
}

}  // namespace hevcal
