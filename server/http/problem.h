// RFC 9457 problem details (application/problem+json) and the one table from Status codes
// to HTTP status codes. A field error Status ("/fuel_gps/3/7: not finite") becomes
//   {"type":"urn:hevcal:problem:invalid-argument","title":"Invalid argument","status":400,
//    "detail":"/fuel_gps/3/7: not finite",
//    "errors":[{"pointer":"/fuel_gps/3/7","detail":"not finite"}]}
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_HTTP_PROBLEM_H_
#define HEVCAL_SERVER_HTTP_PROBLEM_H_

#include "core/status.h"
#include "server/http/message.h"

namespace hevcal::http {

// kInvalidArgument 400, kUnauthenticated 401, kPermissionDenied 403, kNotFound 404,
// kAlreadyExists / kFailedPrecondition / kCancelled 409, kResourceExhausted 413 (a request
// over a limit), kUnavailable 503, kDeadlineExceeded 504, kDataLoss / kInternal 500.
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
