// Status and StatusOr<T>: the error channel of the core library.
//
// Codes are numerically identical to gRPC's canonical codes, so the server maps
// them one-to-one (server/convert/ is the only place that does). Besides the code
// and a human-readable message, a Status carries machine-readable details: the
// offending node ids, a short reason token, and the line of an input file.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "skeletonlab/graph/ids.h"

namespace skeletonlab {

// Same numbers as grpc::StatusCode / google.rpc.Code.
enum class StatusCode : int {
  kOk = 0,
  kCancelled = 1,
  kUnknown = 2,
  kInvalidArgument = 3,
  kDeadlineExceeded = 4,
  kNotFound = 5,
  kAlreadyExists = 6,
  kPermissionDenied = 7,
  kResourceExhausted = 8,
  kFailedPrecondition = 9,
  kAborted = 10,
  kOutOfRange = 11,
  kUnimplemented = 12,
  kInternal = 13,
  kUnavailable = 14,
  kDataLoss = 15,
  kUnauthenticated = 16,
};

// The canonical upper-case name ("FAILED_PRECONDITION").
std::string_view StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;  // OK
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return Status(); }
  static Status Cancelled(std::string m) { return {StatusCode::kCancelled, std::move(m)}; }
  static Status InvalidArgument(std::string m) {
    return {StatusCode::kInvalidArgument, std::move(m)};
  }
  static Status NotFound(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
  static Status AlreadyExists(std::string m) { return {StatusCode::kAlreadyExists, std::move(m)}; }
  static Status PermissionDenied(std::string m) {
    return {StatusCode::kPermissionDenied, std::move(m)};
  }
  static Status ResourceExhausted(std::string m) {
    return {StatusCode::kResourceExhausted, std::move(m)};
  }
  static Status FailedPrecondition(std::string m) {
    return {StatusCode::kFailedPrecondition, std::move(m)};
  }
  static Status Aborted(std::string m) { return {StatusCode::kAborted, std::move(m)}; }
  static Status Unimplemented(std::string m) { return {StatusCode::kUnimplemented, std::move(m)}; }
  static Status Internal(std::string m) { return {StatusCode::kInternal, std::move(m)}; }
  static Status Unavailable(std::string m) { return {StatusCode::kUnavailable, std::move(m)}; }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

  // Machine-readable details. `reason` is a short upper-case token such as
  // "WOULD_SPLIT" or "NOT_A_JOINT"; `nodes` are the offending node ids; `line`
  // is the 1-based line of an input file (0 when not about a file).
  const std::string& reason() const { return reason_; }
  const std::vector<NodeId>& nodes() const { return nodes_; }
  int64_t line() const { return line_; }

  Status& WithReason(std::string reason) & {
    reason_ = std::move(reason);
    return *this;
  }
  Status&& WithReason(std::string reason) && {
    reason_ = std::move(reason);
    return std::move(*this);
  }
  Status& WithNodes(std::vector<NodeId> nodes) & {
    nodes_ = std::move(nodes);
    return *this;
  }
  Status&& WithNodes(std::vector<NodeId> nodes) && {
    nodes_ = std::move(nodes);
    return std::move(*this);
  }
  Status&& WithLine(int64_t line) && {
    line_ = line;
    return std::move(*this);
  }

  // "FAILED_PRECONDITION: message".
  std::string ToString() const;

  friend bool operator==(const Status& a, const Status& b) {
    return a.code_ == b.code_ && a.message_ == b.message_;
  }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
  std::string reason_;
  std::vector<NodeId> nodes_;
  int64_t line_ = 0;
};

// Either a value or a non-OK Status.
template <typename T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(const T& value) : value_(value) {}                  // NOLINT(runtime/explicit)
  StatusOr(T&& value) : value_(std::move(value)) {}            // NOLINT(runtime/explicit)
  StatusOr(Status status) : status_(std::move(status)) {       // NOLINT(runtime/explicit)
    if (status_.ok()) status_ = Status::Internal("StatusOr constructed from an OK Status");
  }

  bool ok() const { return status_.ok(); }
  const Status& status() const& { return status_; }
  Status status() && { return std::move(status_); }

  // REQUIRES: ok().
  const T& value() const& { return *value_; }
  T& value() & { return *value_; }
  T&& value() && { return std::move(*value_); }
  const T& operator*() const& { return *value_; }
  T& operator*() & { return *value_; }
  const T* operator->() const { return &*value_; }
  T* operator->() { return &*value_; }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace skeletonlab

#define SKL_CONCAT_INNER(a, b) a##b
#define SKL_CONCAT(a, b) SKL_CONCAT_INNER(a, b)

// Returns from the enclosing function when `expr` (a Status) is not OK.
#define SKL_RETURN_IF_ERROR(expr)                 \
  do {                                            \
    ::skeletonlab::Status skl_status_ = (expr);   \
    if (!skl_status_.ok()) return skl_status_;    \
  } while (false)

// `lhs = value of expr` (a StatusOr), or returns its Status.
#define SKL_ASSIGN_OR_RETURN(lhs, expr) \
  SKL_ASSIGN_OR_RETURN_IMPL(SKL_CONCAT(skl_statusor_, __LINE__), lhs, expr)
#define SKL_ASSIGN_OR_RETURN_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                              \
  if (!tmp.ok()) return std::move(tmp).status();  \
  lhs = std::move(tmp).value()

// A broken internal invariant (a bug, never bad input): aborts with file:line.
#define SKL_CHECK(cond)                                                    \
  do {                                                                     \
    if (!(cond)) ::skeletonlab::internal::CheckFailed(#cond, __FILE__, __LINE__); \
  } while (false)

namespace skeletonlab::internal {
[[noreturn]] void CheckFailed(const char* cond, const char* file, int line);
}  // namespace skeletonlab::internal
