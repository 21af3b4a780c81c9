// Mutexes the thread-safety analysis understands (core/thread_annotations.h): Mutex (a
// std::mutex), SharedMutex (a std::shared_mutex), their scoped locks MutexLock,
// WriterLock and ReaderLock, and CondVar, a condition variable that waits on a Mutex.
//
//   Mutex mu_;
//   std::deque<int> queue_ GUARDED_BY(mu_);
//   CondVar wake_;
//   ...
//   MutexLock lock(&mu_);
//   wake_.Wait(&mu_, [&] { mu_.AssertHeld(); return !queue_.empty(); });
// (The predicate runs with the mutex held; AssertHeld() tells the analysis so.)
//
// Mutex and SharedMutex are thread-safe (they are what makes other things so); the scoped
// locks are thread-compatible and live on one thread's stack.
#ifndef HEVCAL_CORE_MUTEX_H_
#define HEVCAL_CORE_MUTEX_H_

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <shared_mutex>

#include "core/thread_annotations.h"

namespace hevcal {

class CAPABILITY("mutex") Mutex {
 public:
  Mutex() = default;
  Mutex(const Mutex&) = delete;
  Mutex& operator=(const Mutex&) = delete;

  void Lock() ACQUIRE() { mu_.lock(); }
  void Unlock() RELEASE() { mu_.unlock(); }
  // Tells the analysis that the caller holds the mutex (no run-time check).
  void AssertHeld() const ASSERT_CAPABILITY(this) {}

 private:
  friend class CondVar;
  std::mutex mu_;
};

class SCOPED_CAPABILITY MutexLock {
 public:
  explicit MutexLock(Mutex* mu) ACQUIRE(mu) : mu_(mu) { mu_->Lock(); }
  ~MutexLock() RELEASE() { mu_->Unlock(); }
  MutexLock(const MutexLock&) = delete;
  MutexLock& operator=(const MutexLock&) = delete;

 private:
  Mutex* const mu_;
};

// Waits on a Mutex the caller holds; the mutex is held again when a wait returns.
class CondVar {
 public:
  CondVar() = default;
  CondVar(const CondVar&) = delete;
  CondVar& operator=(const CondVar&) = delete;

  void Wait(Mutex* mu) REQUIRES(mu) {
    std::unique_lock<std::mutex> lock(mu->mu_, std::adopt_lock);
    cv_.wait(lock);
    lock.release();
  }
  // Until `ready()` is true (it runs with the mutex held).
  template <typename Predicate>
  void Wait(Mutex* mu, Predicate ready) REQUIRES(mu) {
    while (!ready()) Wait(mu);
  }
  // Until `ready()` is true or `timeout` has passed; returns ready().
  template <typename Predicate>
  bool WaitFor(Mutex* mu, std::chrono::steady_clock::duration timeout, Predicate ready) REQUIRES(mu) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!ready()) {
      std::unique_lock<std::mutex> lock(mu->mu_, std::adopt_lock);
      const std::cv_status waited = cv_.wait_until(lock, deadline);
      lock.release();
      if (waited == std::cv_status::timeout) return ready();
    }
    return true;
  }
  void Signal() { cv_.notify_one(); }
  void SignalAll() { cv_.notify_all(); }

 private:
  std::condition_variable cv_;
};

class CAPABILITY("shared mutex") SharedMutex {
 public:
  SharedMutex() = default;
  SharedMutex(const SharedMutex&) = delete;
  SharedMutex& operator=(const SharedMutex&) = delete;

  void Lock() ACQUIRE() { mu_.lock(); }
  void Unlock() RELEASE() { mu_.unlock(); }
  void LockShared() ACQUIRE_SHARED() { mu_.lock_shared(); }
  void UnlockShared() RELEASE_SHARED() { mu_.unlock_shared(); }

 private:
  std::shared_mutex mu_;
};

class SCOPED_CAPABILITY WriterLock {
 public:
  explicit WriterLock(SharedMutex* mu) ACQUIRE(mu) : mu_(mu) { mu_->Lock(); }
  ~WriterLock() RELEASE() { mu_->Unlock(); }
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;

 private:
  SharedMutex* const mu_;
};

class SCOPED_CAPABILITY ReaderLock {
 public:
  explicit ReaderLock(SharedMutex* mu) ACQUIRE_SHARED(mu) : mu_(mu) { mu_->LockShared(); }
  ~ReaderLock() RELEASE() { mu_->UnlockShared(); }
  ReaderLock(const ReaderLock&) = delete;
  ReaderLock& operator=(const ReaderLock&) = delete;

 private:
  SharedMutex* const mu_;
};

}  // namespace hevcal

#endif  // HEVCAL_CORE_MUTEX_H_
