// The clock seam: storage stamps rows (created_at, started_at, ...) and the job queue
// measures waits through a Clock, never the system clock directly, so that tests can put a
// FakeClock in (set, advanced by hand) and see exact timestamps.
//
// SystemClock() is the real one. Clock implementations are thread-safe.
#ifndef HEVCAL_SERVER_UTIL_CLOCK_H_
#define HEVCAL_SERVER_UTIL_CLOCK_H_

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/mutex.h"

namespace hevcal::util {

class Clock {
 public:
  virtual ~Clock() = default;
  // Wall-clock time for stored timestamps.
  virtual std::chrono::system_clock::time_point Now() const = 0;
  // Monotonic time for durations (queue waits).
  virtual std::chrono::steady_clock::time_point SteadyNow() const = 0;
  // Now() as RFC 3339 UTC with milliseconds: "2026-01-02T03:04:05.678Z".
  std::string NowRfc3339() const;
};

// The system's clocks; one instance for the process.
const Clock& SystemClock();

// A clock that moves only when told. Starts at `start` (default 2026-01-01T00:00:00Z).
class FakeClock final : public Clock {
 public:
  explicit FakeClock(std::chrono::system_clock::time_point start = DefaultStart());
  std::chrono::system_clock::time_point Now() const override;
  std::chrono::steady_clock::time_point SteadyNow() const override;
  void Advance(std::chrono::milliseconds by);
  static std::chrono::system_clock::time_point DefaultStart();

 private:
  mutable Mutex mu_;
  std::chrono::system_clock::time_point now_ GUARDED_BY(mu_);
  std::chrono::steady_clock::time_point steady_ GUARDED_BY(mu_);
};

// RFC 3339 UTC with milliseconds.
std::string FormatRfc3339(std::chrono::system_clock::time_point t);
// "2026-01-02T03:04:05.678Z" -> milliseconds since 1970; -1 when malformed.
std::int64_t ParseRfc3339Millis(std::string_view text);

}  // namespace hevcal::util

#endif  // HEVCAL_SERVER_UTIL_CLOCK_H_
