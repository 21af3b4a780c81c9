// A parallel loop over independent tasks on a pool of std::threads (the calling thread
// included): tasks 0..n−1 are handed out in order, each runs once; the first error to
// occur stops the hand-out (running tasks finish) and is returned; the cancel flag is
// polled before each task (→ kCancelled).
//
// ParallelFor is thread-safe; fn is called concurrently from up to `threads` threads
// (0 = std::thread::hardware_concurrency()).
#ifndef HEVCAL_CORE_PARALLEL_H_
#define HEVCAL_CORE_PARALLEL_H_

#include <atomic>
#include <cstddef>
#include <functional>

#include "core/status.h"

namespace hevcal {

Status ParallelFor(size_t n, int threads, const std::function<Status(size_t task)>& fn,
                   const std::atomic<bool>* cancel = nullptr);

}  // namespace hevcal

#endif  // HEVCAL_CORE_PARALLEL_H_
