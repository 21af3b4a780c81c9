// Running one function on a team of std::threads, safely when the OS refuses threads.
//
// RunOnThreads(requested, ready, fn) starts up to requested − 1 threads and runs fn(w) on
// each, w = 1 .., and fn(0) on the calling thread. When the OS refuses a thread
// (std::system_error from the std::thread constructor: EAGAIN, an RLIMIT_NPROC or memory
// limit), the team is the threads started so far plus the caller: no joinable std::thread
// is ever destroyed, so a refused thread never ends the process (std::terminate). The
// threads wait until the team is complete; then ready(n) runs once on the calling thread,
// with n the team's size, before any fn runs, so that the work can be split n ways (e.g. a
// std::barrier of n). Returns n (≥ 1). Every thread is joined before it returns.
//
// fn must not throw (an exception escaping a thread ends the process).
//
// ParallelFor(n, threads, fn, cancel): a parallel loop over independent tasks on such a team
// (the calling thread included; threads 0 = std::thread::hardware_concurrency()): tasks
// 0..n−1 are handed out in order, each runs once; the first error to occur stops the
// hand-out (running tasks finish) and is returned; the cancel flag is polled before each
// task (→ kCancelled). fn is called concurrently from up to `threads` threads.
//
// Free functions; thread-safe.
#ifndef HEVCAL_CORE_PARALLEL_H_
#define HEVCAL_CORE_PARALLEL_H_

#include <atomic>
#include <cstddef>
#include <functional>

#include "core/status.h"

namespace hevcal {

int RunOnThreads(int requested, const std::function<void(int workers)>& ready,
                 const std::function<void(int worker)>& fn);

Status ParallelFor(size_t n, int threads, const std::function<Status(size_t task)>& fn,
                   const std::atomic<bool>* cancel = nullptr);

// Test hook: while set (> 0), RunOnThreads starts at most this many extra threads and
// treats the next one as refused by the OS. 0 = no cap. Not thread-safe (tests).
void SetThreadCreationCapForTesting(int max_extra_threads);

}  // namespace hevcal

#endif  // HEVCAL_CORE_PARALLEL_H_
