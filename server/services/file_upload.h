// A client-streaming call that uploads one file: an optional header message
// (with the file's announced `size` and its `file_name`) and chunks. Identity
// (and its revocation mid-file: CredentialsRevoked), the size limit, a client
// that goes away mid-file, a shutdown and a file cut short are handled here, the same for every such call; the job gets the
// whole file once it has arrived in full and does the call's own work.
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "call_context.h"
#include "convert/convert.h"
#include "convert/text.h"
#include "services/services.h"

namespace skeletonlab::server {

template <typename Request>
class FileUpload final : public grpc::ServerReadReactor<Request> {
 public:
  using Header = std::decay_t<decltype(std::declval<Request>().header())>;
  // job(user, header, data, &document) runs inside Guarded; `document` names
  // the document it touched, for the call's log line.
  using Job = std::function<grpc::Status(const std::string& user, const Header& header,
                                         std::string data, std::string* document)>;

  // `what` names the file in refusals ("the file"); `nothing` says what a
  // refused upload left ("nothing was imported").
  FileUpload(grpc::CallbackServerContext* ctx, ServiceEnv* env, const char* method,
             const char* what, const char* nothing, Job job)
      : ctx_(ctx), env_(env), method_(method), what_(what), nothing_(nothing),
        job_(std::move(job)), start_(std::chrono::steady_clock::now()) {
    StatusOr<std::string> u = env_->identity->UserOf(*ctx);
    if (!u.ok()) {
      Refuse(ToGrpc(u.status()));
      return;
    }
    user_ = *u;
    auto c = StreamCredentials::Watch(*env_->identity, *ctx, user_);
    if (!c.ok()) {
      Refuse(ToGrpc(c.status()));
      return;
    }
    credentials_ = std::move(c).value();
    ReadNext();
  }

  void OnReadDone(bool ok) override {
    if (credentials_->revoked()) {
      Refuse(ToGrpc(CredentialsRevoked()));
      return;
    }
    if (!ok) {
      // The end of the stream: a client that went away mid-file leaves nothing.
      if (cancelled_ || ctx_->IsCancelled()) {
        Refuse(grpc::Status(grpc::StatusCode::CANCELLED,
                            std::string("the client went away; ") + nothing_));
        return;
      }
      // Or a message that did not parse (a header whose name is not UTF-8),
      // which gRPC reports as the end of the stream too: the parser left what
      // it read in req_, emptied before every read (ReadNext), so a message
      // that holds anything was one, and it names the field.
      if (req_.ByteSizeLong() != 0) {
        Refuse(ToGrpc(UnreadableMessage(req_, nothing_)));
        return;
      }
      this->Finish(Process());
      return;
    }
    if (req_.has_header()) header_ = req_.header();
    Status size = CheckStreamedFileSize(what_, header_.size(), data_.size() + req_.chunk().size(),
                                        env_->limits.max_import_bytes);
    if (!size.ok()) {
      Refuse(ToGrpc(size));
      return;
    }
    // The declared size (within the limit, checked above) is allocated once,
    // not grown chunk by chunk (a 43 MB file copied a dozen times).
    if (header_.size() > data_.capacity()) data_.reserve(header_.size());
    data_.append(req_.chunk());
    ReadNext();
  }
  void OnDone() override { delete this; }
  void OnCancel() override { cancelled_ = true; }

 private:
  void ReadNext() {
    req_.Clear();  // see OnReadDone: what a failed read leaves must be told apart
    this->StartRead(&req_);
  }

  // Finishes before the job runs, with its log line.
  void Refuse(const grpc::Status& st) {
    LogCall(method_, user_, "", st, start_);
    this->Finish(st);
  }

  grpc::Status Process() {
    std::string document;
    return Guarded(method_, user_, document, [&]() -> grpc::Status {
      if (env_->shutting_down && env_->shutting_down->load())
        return grpc::Status(grpc::StatusCode::UNAVAILABLE, "the server is shutting down");
      if (header_.size() != 0 && data_.size() != header_.size())
        return ToGrpc(Status::InvalidArgument("the header announced " +
                                              std::to_string(header_.size()) + " bytes but " +
                                              std::to_string(data_.size()) + " arrived; " +
                                              nothing_)
                          .WithReason("TRUNCATED"));
      return job_(user_, header_, std::move(data_), &document);
    });
  }

  grpc::CallbackServerContext* ctx_;
  ServiceEnv* env_;
  const char* method_;
  const char* what_;
  const char* nothing_;
  Job job_;
  std::chrono::steady_clock::time_point start_;
  std::string user_;
  std::unique_ptr<StreamCredentials> credentials_;
  Request req_;
  Header header_;
  std::string data_;
  std::atomic<bool> cancelled_{false};
};

}  // namespace skeletonlab::server
