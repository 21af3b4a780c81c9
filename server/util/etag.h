// Entity-tag lists of conditional requests (RFC 9110 section 13.1): whether an If-Match or
// If-None-Match header value lists a tag. Used by the HTTP routes (If-Match on a release)
// and the service layer's export cache (If-None-Match on downloads).
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_UTIL_ETAG_H_
#define HEVCAL_SERVER_UTIL_ETAG_H_

#include <string_view>

namespace hevcal::util {

// RFC 9110 section 8.8.3.2: If-None-Match compares weakly (W/"x" matches "x"), If-Match
// strongly (a weak tag never matches).
enum class EtagComparison { kWeak, kStrong };

// Whether `header` ("\"a\", W/\"b\"" or "*") lists `etag` (a quoted strong tag).
bool EtagListMatches(std::string_view header, std::string_view etag, EtagComparison comparison);

}  // namespace hevcal::util

#endif  // HEVCAL_SERVER_UTIL_ETAG_H_
