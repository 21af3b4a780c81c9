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

namespace {

std::string IssueMessage(const FieldIssue& issue) {
  std::string m = issue.pointer;
  m += ": ";
  m += issue.reason;
  return m;
}

}  // namespace

Status Status::FieldError(std::string_view pointer, std::string_view reason) {
  return FieldErrors({FieldIssue{std::string(pointer), std::string(reason)}});
}

Status Status::FieldErrors(std::vector<FieldIssue> issues, StatusCode code) {
  assert(!issues.empty() && code != StatusCode::kOk);
  if (issues.size() > kMaxIssues) issues.resize(kMaxIssues);
  std::string message = IssueMessage(issues.front());
  return Status(code, std::move(message), std::make_shared<const Issues>(std::move(issues)));
}

const std::vector<FieldIssue>& Status::issues() const {
  static const Issues kNone;
  return issues_ ? *issues_ : kNone;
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
  Issues issues;
  if (issues_) {
    issues.reserve(issues_->size());
    for (const FieldIssue& issue : *issues_) {
      issues.push_back({std::string(pointer_prefix) + issue.pointer, issue.reason});
    }
  } else {
    issues.push_back({std::string(pointer_prefix), message_});
  }
  return Status(code_, std::move(m), std::make_shared<const Issues>(std::move(issues)));
}

Status Status::WithContext(std::string_view context) const {
  if (ok()) return *this;
  std::string m(context);
  m += ": ";
  m += message_;
  return Status(code_, std::move(m), issues_);
}

void Status::Update(const Status& other) {
  if (other.ok()) return;
  if (ok()) {
    *this = other;
    return;
  }
  // An error that names no field stays alone: its message says what went wrong.
  if (!issues_ || !other.issues_ || other.issues_->empty()) return;
  Issues merged = *issues_;
  for (const FieldIssue& issue : *other.issues_) {
    if (merged.size() >= kMaxIssues) break;
    merged.push_back(issue);
  }
  issues_ = std::make_shared<const Issues>(std::move(merged));
}

std::string Status::ToString() const {
  std::string s(StatusCodeName(code_));
  if (!message_.empty()) {
    s += ": ";
    s += message_;
  }
  return s;
}

std::string Status::Pointer() const { return issues_ && !issues_->empty() ? issues_->front().pointer : std::string(); }

std::string Status::Reason() const {
  return issues_ && !issues_->empty() ? issues_->front().reason : message_;
}

std::string FormatNumber(double value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 6);
  return ec == std::errc() ? std::string(buffer, end) : std::string("?");
}

}  // namespace hevcal
