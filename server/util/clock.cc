#include "server/util/clock.h"

#include <charconv>
#include <cstdio>
#include <ctime>

namespace hevcal::util {
namespace {

class RealClock final : public Clock {
 public:
  std::chrono::system_clock::time_point Now() const override { return std::chrono::system_clock::now(); }
  std::chrono::steady_clock::time_point SteadyNow() const override { return std::chrono::steady_clock::now(); }
};

}  // namespace

std::string Clock::NowRfc3339() const { return FormatRfc3339(Now()); }

const Clock& SystemClock() {
  static const RealClock clock;
  return clock;
}

FakeClock::FakeClock(std::chrono::system_clock::time_point start) : now_(start), steady_() {}

std::chrono::system_clock::time_point FakeClock::DefaultStart() {
  return std::chrono::system_clock::time_point(std::chrono::seconds(1767225600));  // 2026-01-01T00:00:00Z
}

std::chrono::system_clock::time_point FakeClock::Now() const {
  MutexLock lock(&mu_);
  return now_;
}

std::chrono::steady_clock::time_point FakeClock::SteadyNow() const {
  MutexLock lock(&mu_);
  return steady_;
}

void FakeClock::Advance(std::chrono::milliseconds by) {
  MutexLock lock(&mu_);
  now_ += by;
  steady_ += by;
}

std::string FormatRfc3339(std::chrono::system_clock::time_point t) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(t);
  auto millis = std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count() % 1000;
  if (millis < 0) millis += 1000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900,
                utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec, static_cast<int>(millis));
  return buffer;
}

std::int64_t ParseRfc3339Millis(std::string_view t) {
  if (t.size() < 24) return -1;
  auto number = [&](std::size_t at, std::size_t length) {
    int value = 0;
    const auto [end, ec] = std::from_chars(t.data() + at, t.data() + at + length, value);
    return ec == std::errc() && end == t.data() + at + length ? value : -1;
  };
  int y = number(0, 4);
  const int m = number(5, 2), d = number(8, 2), hh = number(11, 2), mm = number(14, 2), ss = number(17, 2),
            ms = number(20, 3);
  if (y < 0 || m < 1 || d < 1 || hh < 0 || mm < 0 || ss < 0 || ms < 0) return -1;
  // Days from the civil date (proleptic Gregorian calendar).
  y -= m <= 2;
  const int era = y / 400;
  const int yoe = y - era * 400;
  const int doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const int doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  const std::int64_t days = static_cast<std::int64_t>(era) * 146097 + doe - 719468;
  return ((days * 24 + hh) * 60 + mm) * 60'000 + ss * 1000 + ms;
}

}  // namespace hevcal::util
