// Status and Result<T>: the error currency of every hevcal API.
//
// A Status is a code plus a human-readable message. A validation error also carries its
// location as data: a list of field issues {pointer, reason} (JSON pointers into the
// input), the first one the primary; its message is the primary issue's
// "pointer: reason" ("/fuel_gps/3/7: not finite"). Layers that wrap a component add
// their own segment in front of every issue's pointer with Prefixed("/engine"), or
// free-form context in front of the message with WithContext("step 812"). A reader that
// checks several fields reports them all at once: Status::FieldErrors(issues), or
// Update() to add a later error's issues after the first. Nobody parses a message back
// into a location: Pointer(), Reason() and issues() read the data.
// Result<T> holds either a T or a non-OK Status (shaped like std::expected).
//
// Value types; thread-compatible.
#ifndef HEVCAL_CORE_STATUS_H_
#define HEVCAL_CORE_STATUS_H_

#include <cassert>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace hevcal {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     // bad input: a field, a value, a shape
  kNotFound,            // no such resource
  kAlreadyExists,       // unique constraint (e.g. a name taken)
  kFailedPrecondition,  // valid input in the wrong state (release a released version)
  kUnauthenticated,     // no or unknown credentials
  kPermissionDenied,    // known caller, not allowed
  kResourceExhausted,   // a queue or a limit is full
  kCancelled,           // the caller or a cancel flag stopped the work
  kDeadlineExceeded,    // a timeout
  kUnavailable,         // try again later (database busy, shutting down)
  kDataLoss,            // stored data is corrupt
  kInternal,            // a bug or an unexpected environment failure
};

std::string_view StatusCodeName(StatusCode code);

// Where an input is wrong and why: {"/fuel_gps/3/7", "not finite"}.
struct FieldIssue {
  std::string pointer;  // a JSON pointer into the input ("/" for the document itself)
  std::string reason;
  friend bool operator==(const FieldIssue&, const FieldIssue&) = default;
};

class [[nodiscard]] Status {
 public:
  Status() = default;  // OK
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return Status(); }
  static Status InvalidArgument(std::string m) { return {StatusCode::kInvalidArgument, std::move(m)}; }
  static Status NotFound(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
  static Status AlreadyExists(std::string m) { return {StatusCode::kAlreadyExists, std::move(m)}; }
  static Status FailedPrecondition(std::string m) { return {StatusCode::kFailedPrecondition, std::move(m)}; }
  static Status Unauthenticated(std::string m) { return {StatusCode::kUnauthenticated, std::move(m)}; }
  static Status PermissionDenied(std::string m) { return {StatusCode::kPermissionDenied, std::move(m)}; }
  static Status ResourceExhausted(std::string m) { return {StatusCode::kResourceExhausted, std::move(m)}; }
  static Status Cancelled(std::string m) { return {StatusCode::kCancelled, std::move(m)}; }
  static Status DeadlineExceeded(std::string m) { return {StatusCode::kDeadlineExceeded, std::move(m)}; }
  static Status Unavailable(std::string m) { return {StatusCode::kUnavailable, std::move(m)}; }
  static Status DataLoss(std::string m) { return {StatusCode::kDataLoss, std::move(m)}; }
  static Status Internal(std::string m) { return {StatusCode::kInternal, std::move(m)}; }

  // A validation error at a JSON-pointer location: FieldError("/mass_kg", "must be > 0")
  // has the one issue {"/mass_kg", "must be > 0"} and the message "/mass_kg: must be > 0".
  static Status FieldError(std::string_view pointer, std::string_view reason);
  // Several field issues at once; the first is the primary one (it makes the message).
  // At most kMaxIssues are kept. `issues` must not be empty.
  static Status FieldErrors(std::vector<FieldIssue> issues, StatusCode code = StatusCode::kInvalidArgument);
  static constexpr std::size_t kMaxIssues = 100;

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // The field issues, primary first; empty for errors that name no field.
  const std::vector<FieldIssue>& issues() const;

  // Every issue's pointer gets `pointer_prefix` in front: "/engine" + "/fuel_gps/3/7: not
  // finite" -> "/engine/fuel_gps/3/7: not finite". An error without issues becomes one at
  // the prefix, its message the reason ("/fuel_gps" + "line 3: not a number" ->
  // "/fuel_gps: line 3: not a number").
  Status Prefixed(std::string_view pointer_prefix) const;
  // "step 812" + "battery power not available" -> "step 812: battery power not available".
  // The issues stay as they are.
  Status WithContext(std::string_view context) const;
  // Collects errors: an OK status becomes `other`; otherwise `other`'s issues are added
  // after this one's (the code and message of the first error stay).
  void Update(const Status& other);

  // "INVALID_ARGUMENT: /mass_kg: must be > 0"
  std::string ToString() const;

  // The primary issue's pointer ("/fuel_gps/3/7"), or empty when the status has no issues.
  std::string Pointer() const;
  // The primary issue's reason ("not finite"), or the message when it has no issues.
  std::string Reason() const;

 private:
  using Issues = std::vector<FieldIssue>;
  Status(StatusCode code, std::string message, std::shared_ptr<const Issues> issues)
      : code_(code), message_(std::move(message)), issues_(std::move(issues)) {}

  StatusCode code_ = StatusCode::kOk;
  std::string message_;
  std::shared_ptr<const Issues> issues_;  // null when none; shared, never changed
};

template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(Status status) : v_(std::move(status)) {  // NOLINT(google-explicit-constructor)
    assert(!std::get<Status>(v_).ok() && "Result constructed from an OK Status");
  }

  bool ok() const { return std::holds_alternative<T>(v_); }
  const Status& status() const {
    static const Status kOk;
    return ok() ? kOk : std::get<Status>(v_);
  }
  T& value() & { return std::get<T>(v_); }
  const T& value() const& { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T&& operator*() && { return std::move(*this).value(); }

 private:
  std::variant<T, Status> v_;
};

// `value` for a message: at most 6 significant digits, no trailing zeros ("20", "35.17",
// "1e-07"), locale-independent. Messages use it instead of std::to_string(double).
std::string FormatNumber(double value);

}  // namespace hevcal

// Evaluates an expression returning Status; returns it from the caller when not OK.
#define HEVCAL_RETURN_IF_ERROR(expr)             \
  do {                                           \
    ::hevcal::Status hevcal_status_ = (expr);    \
    if (!hevcal_status_.ok()) return hevcal_status_; \
  } while (0)

#define HEVCAL_CONCAT_INNER_(a, b) a##b
#define HEVCAL_CONCAT_(a, b) HEVCAL_CONCAT_INNER_(a, b)
// HEVCAL_ASSIGN_OR_RETURN(auto x, MakeX()); returns the Status from the caller on error.
#define HEVCAL_ASSIGN_OR_RETURN(lhs, expr) \
  HEVCAL_ASSIGN_OR_RETURN_IMPL_(HEVCAL_CONCAT_(hevcal_result_, __LINE__), lhs, expr)
#define HEVCAL_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                                  \
  if (!tmp.ok()) return tmp.status();                 \
  lhs = std::move(tmp).value()

#endif  // HEVCAL_CORE_STATUS_H_
