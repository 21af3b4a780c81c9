#include "core/status.h"

#include <charconv>
#include <system_error>

namespace hevcal {

std::string_view StatusCodeName(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return "OK";
    case StatusCode::kInvalidArgument: return "INVALID_ARGUMENT";
    case StatusCode::kNotFound: return "NOT_FOUND";
    case StatusCode::kAlreadyExists: return "ALREADY_EXISTS";
    case StatusCode::kFailedPrecondition: return "FAILED_PRECONDITION";
    case StatusCode::kUnauthenticated: return "UNAUTHENTICATED";
    case StatusCode::kPermissionDenied: return "PERMISSION_DENIED";
    case StatusCode::kResourceExhausted: return "RESOURCE_EXHAUSTED";
    case StatusCode::kCancelled: return "CANCELLED";
    case StatusCode::kDeadlineExceeded: return "DEADLINE_EXCEEDED";
    case StatusCode::kUnavailable: return "UNAVAILABLE";
    case StatusCode::kDataLoss: return "DATA_LOSS";
    case StatusCode::kInternal: return "INTERNAL";
  }
  return "UNKNOWN";
}

Status Status::FieldError(std::string_view pointer, std::string_view reason) {
  std::string m(pointer);
  m += ": ";
  m += reason;
  return Status(StatusCode::kInvalidArgument, std::move(m));
}

Status Status::Prefixed(std::string_view pointer_prefix) const {
  if (ok()) return *this;
  std::string m(pointer_prefix);
  if (!message_.empty() && message_[0] == '/') {
    m += message_;
  } else {
    m += ": ";
    m += message_;
  }
  return Status(code_, std::move(m));
}

Status Status::WithContext(std::string_view context) const {
  if (ok()) return *this;
  std::string m(context);
  m += ": ";
  m += message_;
  return Status(code_, std::move(m));
}

std::string Status::ToString() const {
  std::string s(StatusCodeName(code_));
  if (!message_.empty()) {
    s += ": ";
    s += message_;
  }
  return s;
}

std::string Status::Pointer() const {
  if (message_.empty() || message_[0] != '/') return {};
  const auto colon = message_.find(": ");
  return colon == std::string::npos ? message_ : message_.substr(0, colon);
}

std::string Status::Reason() const {
  if (message_.empty() || message_[0] != '/') return message_;
  const auto colon = message_.find(": ");
  return colon == std::string::npos ? std::string() : message_.substr(colon + 2);
}

std::string FormatNumber(double value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 6);
  return ec == std::errc() ? std::string(buffer, end) : std::string("?");
}

}  // namespace hevcal
