// gzip (RFC 1952) through zlib, for Content-Encoding: gzip.
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_UTIL_GZIP_H_
#define HEVCAL_SERVER_UTIL_GZIP_H_

#include <string>
#include <string_view>

#include "core/status.h"

namespace hevcal::util {

// `data` as one gzip member at zlib's best compression (level 9): for bytes compressed
// once and served many times.
Result<std::string> GzipCompress(std::string_view data);

// The bytes of gzip data (one or more members); an error for anything else, or when the
// output would exceed `max_bytes`.
Result<std::string> GzipDecompress(std::string_view gzip, std::size_t max_bytes = 256u << 20);

}  // namespace hevcal::util

#endif  // HEVCAL_SERVER_UTIL_GZIP_H_
