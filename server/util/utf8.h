// UTF-8 validation (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF),
// for text from outside (URL paths and queries, form fields, CSV headers) before it can
// reach a JSON document, whose serializer refuses invalid UTF-8.
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_UTIL_UTF8_H_
#define HEVCAL_SERVER_UTIL_UTF8_H_

#include <string_view>

namespace hevcal::util {

bool IsValidUtf8(std::string_view text);

}  // namespace hevcal::util

#endif  // HEVCAL_SERVER_UTIL_UTF8_H_
