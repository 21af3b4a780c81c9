// Problem+json responses (RFC 9457). The body and the one table from Status codes to HTTP
// status codes are server/codec/problem_json.h (the job queue stores a job's error with
// the same body); this file turns them into HTTP responses.
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_HTTP_PROBLEM_H_
#define HEVCAL_SERVER_HTTP_PROBLEM_H_

#include "core/status.h"
#include "server/http/message.h"

namespace hevcal::http {

// codec::HttpStatusCodeFor() as a Beast status.
HttpStatus HttpStatusFor(StatusCode code);

// The problem+json body of a non-OK Status.
nlohmann::json ProblemJson(const Status& status);
// A problem+json response with the status from HttpStatusFor() (401 adds
// WWW-Authenticate: Bearer).
Response ProblemResponse(const Status& status);
// The same with an explicit HTTP status, for the few answers the table cannot tell apart
// (405 Method Not Allowed, 412 Precondition Failed, 429, 431 Request Header Fields Too
// Large), and optionally its own problem type ("method-not-allowed" gives
// urn:hevcal:problem:method-not-allowed; empty: the Status code's). Bytes of the message
// that are not UTF-8 are replaced (U+FFFD).
Response ProblemResponse(const Status& status, HttpStatus http_status, std::string_view type = {});

}  // namespace hevcal::http

#endif  // HEVCAL_SERVER_HTTP_PROBLEM_H_
