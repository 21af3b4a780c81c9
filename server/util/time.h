// The system clock as RFC 3339 text, for log lines. Stored timestamps go through a Clock
// (server/util/clock.h) instead, so that tests can fix them.
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_UTIL_TIME_H_
#define HEVCAL_SERVER_UTIL_TIME_H_

#include <string>

namespace hevcal::util {

// The current UTC time as RFC 3339 with milliseconds: "2026-01-02T03:04:05.678Z".
std::string NowRfc3339();

}  // namespace hevcal::util

#endif  // HEVCAL_SERVER_UTIL_TIME_H_
