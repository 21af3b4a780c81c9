// RFC 9457 problem details (application/problem+json) of a Status, and the one table from
// Status codes to HTTP status codes. It lives below both the HTTP layer (which answers
// with it) and the job queue (which stores a failed job's error with it), so that neither
// depends on the other. A field error becomes
//   {"type":"urn:hevcal:problem:invalid-argument","title":"Invalid argument","status":400,
//    "detail":"/fuel_gps/3/7: not finite",
//    "errors":[{"pointer":"/fuel_gps/3/7","detail":"not finite"}, ...]}
// with one entry in "errors" per field issue of the Status (Status::issues()).
//
// Free functions; thread-safe.
#ifndef HEVCAL_SERVER_CODEC_PROBLEM_JSON_H_
#define HEVCAL_SERVER_CODEC_PROBLEM_JSON_H_

#include <string_view>

#include <nlohmann/json.hpp>

#include "core/status.h"

namespace hevcal::codec {

// kInvalidArgument 400, kUnauthenticated 401, kPermissionDenied 403, kNotFound 404,
// kAlreadyExists / kFailedPrecondition / kCancelled 409, kResourceExhausted 413 (a request
// over a limit), kUnavailable 503, kDeadlineExceeded 504, kDataLoss / kInternal 500; kOk 200.
int HttpStatusCodeFor(StatusCode code);

// The problem+json body of a non-OK Status, "status" from HttpStatusCodeFor().
nlohmann::json ProblemJson(const Status& status);
// The same with an explicit HTTP status (405, 412, 429, 431: answers the table cannot tell
// apart) and optionally its own problem type ("method-not-allowed" gives
// urn:hevcal:problem:method-not-allowed; empty: the Status code's).
nlohmann::json ProblemJson(const Status& status, int http_status, std::string_view type = {});

}  // namespace hevcal::codec

#endif  // HEVCAL_SERVER_CODEC_PROBLEM_JSON_H_
