// A multipart/form-data (RFC 7578) body split into its parts.
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_HTTP_MULTIPART_H_
#define HEVCAL_SERVER_HTTP_MULTIPART_H_

#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "server/codec/form_part.h"

namespace hevcal::http {

using FormPart = codec::FormPart;

// `content_type` is the request's whole Content-Type header (with its boundary).
Result<std::vector<FormPart>> ParseMultipart(std::string_view content_type, std::string_view body);

}  // namespace hevcal::http

#endif  // HEVCAL_SERVER_HTTP_MULTIPART_H_
