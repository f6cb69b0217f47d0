// Results of client calls: either a value or the server's refusal, with the
// machine-readable details the server sent.
//
// Every refusal carries a canonical gRPC code (see proto/skeletonlab/v1/errors.proto
// for what each code means here) and, when the server sent them in the standard
// `grpc-status-details-bin` trailer, the reason token, the offending node ids, the
// line of a bad file and, for undo and redo conflicts, who changed each node last.
// Failures that happen on the client (an unreadable file, a cancelled call) use the
// same type with the matching code (INVALID_ARGUMENT, CANCELLED).
#pragma once

#include <grpcpp/support/status.h>

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace skeletonlab::client {

// One node an undo or redo conflicts on: who changed it last, at which revision.
struct NodeConflictInfo {
  std::uint64_t node = 0;
  std::string user;
  std::uint64_t revision = 0;
};

// A failed call.
struct Error {
  grpc::StatusCode code = grpc::StatusCode::UNKNOWN;
  std::string message;
  // Upper-case token from the details (WOULD_SPLIT, UNKNOWN_NODE, ...); empty
  // when the server sent no details.
  std::string reason;
  // The offending node ids.
  std::vector<std::uint64_t> nodes;
  // 1-based line of an input file; 0 when not about a file.
  std::int64_t line = 0;
  std::vector<NodeConflictInfo> conflicts;
  // ErrorInfo metadata ("nodes", "line", ...).
  std::map<std::string, std::string> metadata;

  // "FAILED_PRECONDITION".
  std::string CodeName() const;
  // "FAILED_PRECONDITION: <message> [reason WOULD_SPLIT; nodes 3, 5]".
  std::string ToString() const;

  // Decodes a gRPC status and its details trailer. Undecodable details are
  // ignored (the code and message are always kept).
  static Error FromStatus(const grpc::Status& status);
  static Error Make(grpc::StatusCode code, std::string message);
};

// The canonical name of a code ("NOT_FOUND"); "CODE_<n>" for unknown values.
const char* CodeName(grpc::StatusCode code);

// A value of type T or an Error.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}  // NOLINT: implicit by design
  Result(Error error) : v_(std::move(error)) {}  // NOLINT

  bool ok() const { return v_.index() == 0; }
  // REQUIRES: !ok().
  const Error& error() const { return std::get<1>(v_); }
  // REQUIRES: ok().
  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

 private:
  std::variant<T, Error> v_;
};

// The result of a call that returns nothing.
template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT
  bool ok() const { return ok_; }
  // REQUIRES: !ok().
  const Error& error() const { return error_; }

 private:
  Error error_;
  bool ok_ = true;
};

}  // namespace skeletonlab::client
