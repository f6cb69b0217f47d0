#include <cstdlib>
#include <string_view>

#include "client/cpp/result.h"
#include "skeletonlab/v1/errors.pb.h"

namespace skeletonlab::client {

const char* CodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK: return "OK";
    case grpc::StatusCode::CANCELLED: return "CANCELLED";
    case grpc::StatusCode::UNKNOWN: return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT: return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED: return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND: return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS: return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED: return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED: return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION: return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED: return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE: return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED: return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL: return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE: return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS: return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED: return "UNAUTHENTICATED";
    default: return "UNKNOWN_CODE";
  }
}

std::string Error::CodeName() const { return client::CodeName(code); }

std::string Error::ToString() const {
  std::string out = CodeName() + ": " + message;
  std::string extra;
  if (!reason.empty() && reason != CodeName()) extra += "reason " + reason;
  if (!nodes.empty()) {
    if (!extra.empty()) extra += "; ";
    extra += nodes.size() == 1 ? "node " : "nodes ";
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (i) extra += ", ";
      extra += std::to_string(nodes[i]);
    }
  }
  if (line > 0) {
    if (!extra.empty()) extra += "; ";
    extra += "line " + std::to_string(line);
  }
  if (!extra.empty()) out += " [" + extra + "]";
  return out;
}

Error Error::Make(grpc::StatusCode code, std::string message) {
  Error e;
  e.code = code;
  e.message = std::move(message);
  return e;
}

namespace {

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// "3,5,8" -> {3, 5, 8}; entries that are not numbers are skipped.
std::vector<std::uint64_t> ParseIdList(const std::string& s) {
  std::vector<std::uint64_t> out;
  std::size_t i = 0;
  while (i < s.size()) {
    std::size_t j = s.find(',', i);
    if (j == std::string::npos) j = s.size();
    std::string item = s.substr(i, j - i);
    char* end = nullptr;
    unsigned long long v = std::strtoull(item.c_str(), &end, 10);
    if (!item.empty() && end && *end == '\0') out.push_back(v);
    i = j + 1;
  }
  return out;
}

}  // namespace

Error Error::FromStatus(const grpc::Status& status) {
  Error e;
  e.code = status.error_code();
  e.message = status.error_message();
  if (status.error_details().empty()) return e;
  v1::RpcStatus rpc;
  if (!rpc.ParseFromString(status.error_details())) return e;
  bool have_detail = false;
  for (const google::protobuf::Any& any : rpc.details()) {
    if (EndsWith(any.type_url(), "/skeletonlab.v1.SkeletonErrorDetail")) {
      v1::SkeletonErrorDetail d;
      if (!d.ParseFromString(any.value())) continue;
      have_detail = true;
      e.reason = d.reason();
      e.nodes.assign(d.nodes().begin(), d.nodes().end());
      e.line = d.line();
      for (const v1::NodeConflict& c : d.conflicts())
        e.conflicts.push_back({c.node(), c.user(), c.revision()});
    } else if (EndsWith(any.type_url(), "/google.rpc.ErrorInfo")) {
      v1::ErrorInfo info;
      if (!info.ParseFromString(any.value())) continue;
      for (const auto& [k, v] : info.metadata()) e.metadata[k] = v;
      if (e.reason.empty()) e.reason = info.reason();
    }
  }
  // Without our own detail, ErrorInfo's metadata still names nodes and lines.
  if (!have_detail) {
    auto it = e.metadata.find("nodes");
    if (it != e.metadata.end()) e.nodes = ParseIdList(it->second);
    it = e.metadata.find("line");
    if (it != e.metadata.end()) e.line = std::strtoll(it->second.c_str(), nullptr, 10);
  }
  return e;
}

}  // namespace skeletonlab::client
