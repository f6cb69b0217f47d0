// DocumentService: documents, import and export, and the change feed.
#include <deque>

#include "convert/convert.h"
#include "convert/formats.h"
#include "convert/text.h"
#include "services/file_upload.h"
#include "services/forwarded_stream.h"
#include "services/services.h"

namespace skeletonlab::server {
namespace {

using grpc::CallbackServerContext;
using grpc::ServerUnaryReactor;

class DocumentServiceImpl final : public v1::DocumentService::CallbackService {
 public:
  explicit DocumentServiceImpl(ServiceEnv* env) : env_(env) {}

  ServerUnaryReactor* CreateDocument(CallbackServerContext* ctx,
                                     const v1::CreateDocumentRequest* req,
                                     v1::Document* resp) override {
    return RunUnary(ctx, *env_, "CreateDocument", "", [=, this](const std::string& user) {
      if (Status text = CheckText(req->name(), "the document name"); !text.ok())
        return ToGrpc(text);
      StatusOr<Skeleton> s = FromProto(req->skeleton());
      if (!s.ok()) return ToGrpc(s.status());
      // Ids near 2^64 would wrap on the document's next new nodes.
      if (Status room = CheckIdRoom(*s); !room.ok()) return ToGrpc(room);
      auto doc = env_->registry->Create(req->name(), user, std::move(s).value(), "create");
      if (!doc.ok()) return ToGrpc(doc.status());
      *resp = (*doc)->Describe(user);
      return grpc::Status::OK;
    });
  }

  ServerUnaryReactor* GetDocument(CallbackServerContext* ctx, const v1::GetDocumentRequest* req,
                                  v1::GetDocumentResponse* resp) override {
    return RunUnary(ctx, *env_, "GetDocument", req->id(), [=, this](const std::string& user) {
      auto doc = env_->registry->Get(req->id(), user, Access::kRead);
      if (!doc.ok()) return ToGrpc(doc.status());
      auto r = (*doc)->Get(RequestedRevision(*req), req->view() == v1::FULL, user);
      if (!r.ok()) return ToGrpc(r.status());
      *resp = std::move(r).value();
      return grpc::Status::OK;
    }, {req, resp});
  }

  ServerUnaryReactor* ListDocuments(CallbackServerContext* ctx,
                                    const v1::ListDocumentsRequest* req,
                                    v1::ListDocumentsResponse* resp) override {
    return RunUnary(ctx, *env_, "ListDocuments", "", [=, this](const std::string& user) {
      auto docs = env_->registry->List(user);
      if (!docs.ok()) return ToGrpc(docs.status());
      std::size_t size = req->page_size() == 0 ? 100 : std::min<std::size_t>(req->page_size(), 1000);
      std::size_t count = 0;
      for (const v1::Document& d : *docs) {
        if (!req->page_token().empty() && d.id() <= req->page_token()) continue;
        if (count == size) {
          resp->set_next_page_token(resp->documents(resp->documents_size() - 1).id());
          break;
        }
        *resp->add_documents() = d;
        ++count;
      }
      return grpc::Status::OK;
    });
  }

  ServerUnaryReactor* RenameDocument(CallbackServerContext* ctx,
                                     const v1::RenameDocumentRequest* req,
                                     v1::Document* resp) override {
    return RunOnDocument(
        ctx, *env_, "RenameDocument", req->id(), Access::kEdit, /*quick=*/true,
        [=](const std::string& user, const std::shared_ptr<DocumentState>& doc,
            const LongCall&) -> grpc::Status {
          if (req->name().empty() || req->name().size() > 256)
            return ToGrpc(
                Status::InvalidArgument("a name has 1 to 256 characters").WithReason("BAD_NAME"));
          if (Status text = CheckText(req->name(), "the document name"); !text.ok())
            return ToGrpc(text);
          Status st = doc->Rename(req->name());
          if (!st.ok()) return ToGrpc(st);
          *resp = doc->Describe(user);
          return grpc::Status::OK;
        }, {req, resp});
  }

  ServerUnaryReactor* DeleteDocument(CallbackServerContext* ctx,
                                     const v1::DeleteDocumentRequest* req,
                                     v1::DeleteDocumentResponse* resp) override {
    return RunUnary(ctx, *env_, "DeleteDocument", req->id(), [=, this](const std::string& user) {
      return ToGrpc(env_->registry->Delete(req->id(), user));
    }, {req, resp});
  }

  ServerUnaryReactor* ShareDocument(CallbackServerContext* ctx, const v1::ShareDocumentRequest* req,
                                    v1::ShareDocumentResponse* resp) override {
    return RunOnDocument(
        ctx, *env_, "ShareDocument", req->id(), Access::kOwn, /*quick=*/true,
        [=, this](const std::string& user, const std::shared_ptr<DocumentState>& doc,
                  const LongCall&) -> grpc::Status {
      const std::string& role = req->role();
      if (!role.empty() && role != "editor" && role != "viewer")
        return ToGrpc(Status::InvalidArgument("a role is \"editor\", \"viewer\", or \"\" to revoke")
                          .WithReason("BAD_ROLE"));
      if (!ValidUserName(req->user()))
        return ToGrpc(Status::InvalidArgument("a user name has 1-64 of A-Z a-z 0-9 . _ @ -")
                          .WithReason("BAD_USER_NAME"));
      if (req->user() == doc->owner())
        return ToGrpc(Status::InvalidArgument(req->user() + " owns document " + req->id() +
                                              "; the owner's role cannot change")
                          .WithReason("BAD_ROLE"));
      if (!role.empty() && !env_->identity->KnowsUser(req->user()))
        return ToGrpc(Status::NotFound("no user " + req->user() + " on this server")
                          .WithReason("UNKNOWN_USER"));
      Status st = doc->Share(req->user(), role);
      if (!st.ok()) return ToGrpc(st);
      for (const auto& [u, r] : doc->Shares()) {
        v1::DocumentShare* share = resp->add_shares();
        share->set_user(u);
        share->set_role(r);
      }
      return grpc::Status::OK;
    }, {req, resp});
  }

  grpc::ServerReadReactor<v1::ImportDocumentRequest>* ImportDocument(
      CallbackServerContext* ctx, v1::ImportDocumentResponse* resp) override {
    return new FileUpload<v1::ImportDocumentRequest>(
        ctx, env_, "ImportDocument", "the file", "nothing was imported",
        [this, resp](const std::string& user, const v1::ImportHeader& header, std::string data,
                     std::string* document) -> grpc::Status {
          ImportOptions options;
          if (header.format() != v1::SKELETON_FORMAT_UNSPECIFIED) {
            StatusOr<SkeletonFormat> f = FormatFromProto(header.format());
            if (!f.ok()) return ToGrpc(f.status());
            options.format = *f;
          }
          if (header.has_weld_tolerance()) options.weld_tolerance = header.weld_tolerance();
          StatusOr<ImportResult> result = ReadSkeleton(data, options, header.file_name());
          if (!result.ok()) return ToGrpc(result.status());
          std::string name = header.name();
          if (name.empty()) name = result->extras.name;
          if (name.empty()) name = BaseName(header.file_name());
          // The name a reply will carry: UTF-8 (the reader checked the file's own).
          if (Status text = CheckText(name, "the document name"); !text.ok()) return ToGrpc(text);
          auto doc = env_->registry->Create(name, user, std::move(result->skeleton), "import");
          if (!doc.ok()) return ToGrpc(doc.status());
          *document = (*doc)->id();
          // Comments and review marks as they were; what cannot be anchored
          // is said in the report.
          if (Status st = (*doc)->ImportAnnotations(user, result->extras, &result->report);
              !st.ok())
            return ToGrpc(st);
          *resp->mutable_document() = (*doc)->Describe(user);
          ToProto(result->report, resp->mutable_report());
          // The file and the parser's tables are freed with this call.
          if (data.size() > (1u << 20)) ReleaseMemorySoon(env_->pool);
          return grpc::Status::OK;
        });
  }

  grpc::ServerWriteReactor<v1::ExportDocumentResponse>* ExportDocument(
      CallbackServerContext* ctx, const v1::ExportDocumentRequest* req) override {
    if (auto* f = ForwardedStream<v1::ExportDocumentResponse>::IfNotHeld(
            ctx, env_, "ExportDocument", req->id(), *req))
      return f;
    return new ExportReactor(ctx, env_, req);
  }

  grpc::ServerWriteReactor<v1::WatchEvent>* Watch(CallbackServerContext* ctx,
                                                  const v1::WatchRequest* req) override {
    if (auto* f = ForwardedStream<v1::WatchEvent>::IfNotHeld(ctx, env_, "Watch", req->id(), *req))
      return f;
    return new WatchReactor(ctx, env_, req);
  }

 private:
  class ExportReactor final : public grpc::ServerWriteReactor<v1::ExportDocumentResponse> {
   public:
    ExportReactor(CallbackServerContext* ctx, ServiceEnv* env, const v1::ExportDocumentRequest* req)
        : env_(env) {
      // The conversion of a large document takes long: on the pool, never on
      // gRPC's thread. The request lives until the call is done.
      env_->pool->Post([this, ctx, req] { Start(ctx, req); });
    }

    void Start(CallbackServerContext* ctx, const v1::ExportDocumentRequest* req) {
      std::string user;
      grpc::Status st = Guarded("ExportDocument", user, req->id(), [&]() -> grpc::Status {
        StatusOr<std::string> u = env_->identity->UserOf(*ctx);
        if (!u.ok()) return ToGrpc(u.status());
        user = *u;
        auto doc = env_->registry->Get(req->id(), user, Access::kRead);
        if (!doc.ok()) return ToGrpc(doc.status());
        StatusOr<SkeletonFormat> format = FormatFromProto(
            req->format() == v1::SKELETON_FORMAT_UNSPECIFIED ? v1::JSON : req->format());
        if (!format.ok()) return ToGrpc(format.status());
        StatusOr<Skeleton> s = (*doc)->SkeletonAt(RequestedRevision(*req));
        if (!s.ok()) return ToGrpc(s.status());
        DocumentExtras extras;
        extras.name = (*doc)->Describe(user).name();
        // The comments and marks as they were at the exported revision.
        auto comments = (*doc)->CommentsAt(RequestedRevision(*req), true);
        if (!comments.ok()) return ToGrpc(comments.status());
        for (const v1::Comment& c : *comments) extras.comments.push_back(CommentToCore(c));
        auto marks = (*doc)->ReviewMarks(RequestedRevision(*req));
        if (!marks.ok()) return ToGrpc(marks.status());
        extras.reviews = std::move(marks).value();
        ExportReport report;
        data_ = WriteSkeleton(*s, *format, &report, &extras);
        v1::ExportReport* r = first_.mutable_report();
        ToProto(report, r);
        r->set_revision(req->has_revision() ? req->revision() : (*doc)->revision());
        r->set_size(data_.size());
        // The chunks go out over a while: they stop once the caller's
        // credentials are revoked.
        auto c = StreamCredentials::Watch(*env_->identity, *ctx, user);
        if (!c.ok()) return ToGrpc(c.status());
        credentials_ = std::move(c).value();
        return grpc::Status::OK;
      });
      if (!st.ok()) {
        Finish(st);
        return;
      }
      WriteNext();
    }
    void OnWriteDone(bool ok) override {
      if (!ok) {
        Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the client went away"));
        return;
      }
      if (credentials_->revoked()) {
        Finish(ToGrpc(CredentialsRevoked()));
        return;
      }
      WriteNext();
    }
    void OnDone() override { delete this; }

   private:
    void WriteNext() {
      if (sent_first_ && offset_ >= data_.size()) {
        Finish(grpc::Status::OK);
        return;
      }
      std::size_t n = std::min(env_->limits.chunk_bytes, data_.size() - offset_);
      if (!sent_first_) {
        msg_ = first_;
        sent_first_ = true;
      } else {
        msg_.Clear();
      }
      msg_.set_chunk(data_.substr(offset_, n));
      offset_ += n;
      StartWrite(&msg_);
    }
    ServiceEnv* env_;
    std::unique_ptr<StreamCredentials> credentials_;
    std::string data_;
    std::size_t offset_ = 0;
    bool sent_first_ = false;
    v1::ExportDocumentResponse first_, msg_;
  };

  // The change feed of one client (see DocumentState::Watch).
  class WatchReactor final : public grpc::ServerWriteReactor<v1::WatchEvent> {
   public:
    WatchReactor(CallbackServerContext* ctx, ServiceEnv* env, const v1::WatchRequest* req)
        : env_(env), start_(std::chrono::steady_clock::now()), doc_id_(req->id()) {
      target_ = std::make_shared<Target>();
      // Opening the feed may load the document and builds its first snapshot
      // (O(nodes)): on the pool, never on gRPC's thread. The request lives
      // until the call is done, and nothing finishes the call before Start.
      env_->pool->Post([this, ctx, req] { Start(ctx, req); });
    }

    void Start(CallbackServerContext* ctx, const v1::WatchRequest* req) {
      std::vector<EventPtr> first;
      grpc::Status st = [&]() -> grpc::Status {
        StatusOr<std::string> u = env_->identity->UserOf(*ctx);
        if (!u.ok()) return ToGrpc(u.status());
        user_ = *u;
        auto doc = env_->registry->Get(req->id(), user_, Access::kRead);
        if (!doc.ok()) return ToGrpc(doc.status());
        doc_ = *doc;
        if (doc_->watchers() >= env_->limits.max_watchers_per_document)
          return ToGrpc(Status::ResourceExhausted(
                            "document " + doc_id_ + " already has " +
                            std::to_string(doc_->watchers()) + " watchers; the limit is " +
                            std::to_string(env_->limits.max_watchers_per_document))
                            .WithReason("TOO_MANY_WATCHERS"));
        include_skeleton_ = !req->has_include_skeleton() || req->include_skeleton();
        std::shared_ptr<Target> target = target_;
        watcher_ = doc_->Watch(user_, req->from_revision(), include_skeleton_, [target] {
          std::lock_guard lock(target->mu);
          if (target->reactor) target->reactor->TryWrite();
        }, &first);
        // Access may have been revoked between the check and the registration,
        // and concurrent watches may have passed the limit check together.
        auto again = env_->registry->Get(req->id(), user_, Access::kRead);
        if (!again.ok() || doc_->watchers() > env_->limits.max_watchers_per_document) {
          doc_->Unwatch(watcher_);
          watcher_.reset();
          if (!again.ok()) return ToGrpc(again.status());
          return ToGrpc(Status::ResourceExhausted(
                            "document " + doc_id_ + " is at its limit of " +
                            std::to_string(env_->limits.max_watchers_per_document) + " watchers")
                            .WithReason("TOO_MANY_WATCHERS"));
        }
        // The feed outlives the token check above: it ends once the caller's
        // credentials are revoked (removed from the auth file, or a new
        // token). Closing the watcher wakes the stream, which then sees
        // credentials_->revoked().
        std::shared_ptr<Watcher> watcher = watcher_;
        auto c = StreamCredentials::Watch(*env_->identity, *ctx, user_,
                                          [watcher] { watcher->Close(); });
        if (!c.ok()) {
          doc_->Unwatch(watcher_);
          watcher_.reset();
          return ToGrpc(c.status());
        }
        credentials_ = std::move(c).value();
        return grpc::Status::OK;
      }();
      if (!st.ok()) {
        std::lock_guard lock(mu_);
        started_ = true;
        Stop(st);
        return;
      }
      {
        std::lock_guard lock(mu_);
        pending_.assign(first.begin(), first.end());
      }
      {
        std::lock_guard lock(target_->mu);
        target_->reactor = this;
      }
      {
        std::lock_guard lock(mu_);
        started_ = true;
        if (cancel_pending_) {
          Stop(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled"));
          return;
        }
      }
      TryWrite();
    }

    void OnWriteDone(bool ok) override {
      {
        std::lock_guard lock(mu_);
        writing_ = false;
        if (!ok) {
          Stop(grpc::Status(grpc::StatusCode::CANCELLED, "the watcher went away"));
          return;
        }
        const v1::WatchEvent& e = *current_;
        if (e.has_change()) last_revision_ = e.change().revision();
        if (e.has_snapshot()) last_revision_ = e.snapshot().revision();
        current_.reset();
      }
      TryWrite();
    }

    void OnCancel() override {
      std::lock_guard lock(mu_);
      // Before Start has run, the call must not finish (Start still uses it).
      if (!started_) {
        cancel_pending_ = true;
        return;
      }
      Stop(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled"));
    }

    void OnDone() override {
      {
        std::lock_guard lock(target_->mu);
        target_->reactor = nullptr;
      }
      if (doc_ && watcher_) doc_->Unwatch(watcher_);
      delete this;
    }

    // Starts the next write when none is in flight.
    void TryWrite() {
      std::lock_guard lock(mu_);
      if (writing_ || finished_) return;
      if (env_->shutting_down && env_->shutting_down->load()) {
        Stop(grpc::Status(grpc::StatusCode::UNAVAILABLE, "the server is shutting down"));
        return;
      }
      if (credentials_->revoked()) {
        Stop(ToGrpc(CredentialsRevoked()));
        return;
      }
      if (watcher_->closed() && doc_->handed_over()) {
        // Another server instance serves the document now: reconnecting
        // resumes the feed through it.
        Stop(ToGrpc(Status::Unavailable("document " + doc_id_ +
                                        " moved to another server instance; watch it again "
                                        "to resume")
                        .WithReason("LEASE_LOST")));
        return;
      }
      if (watcher_->closed()) {
        // Access revoked or the document deleted: the same answer as for a
        // document the caller cannot see.
        Stop(ToGrpc(Status::NotFound("no document " + doc_id_).WithReason("UNKNOWN_DOCUMENT")));
        return;
      }
      for (;;) {
        EventPtr next;
        if (!pending_.empty()) {
          next = pending_.front();
          pending_.pop_front();
        } else {
          bool resync = false;
          next = watcher_->Pop(&resync);
          if (resync) next = doc_->SnapshotEvent(v1::Snapshot::RESYNC, include_skeleton_);
        }
        if (!next) return;
        // A change already contained in what was sent is skipped.
        if (next->has_change() && next->change().revision() <= last_revision_) continue;
        current_ = next;
        writing_ = true;
        StartWrite(current_.get());
        return;
      }
    }

   private:
    struct Target {
      std::mutex mu;
      WatchReactor* reactor = nullptr;
    };
    // REQUIRES: mu_ held.
    void Stop(const grpc::Status& st) {
      if (finished_) return;
      finished_ = true;
      LogCall("Watch", user_, doc_id_, st, start_);
      Finish(st);
    }

    ServiceEnv* env_;
    std::chrono::steady_clock::time_point start_;
    std::string doc_id_, user_;
    std::shared_ptr<DocumentState> doc_;
    std::shared_ptr<Watcher> watcher_;
    std::unique_ptr<StreamCredentials> credentials_;
    std::shared_ptr<Target> target_;
    bool include_skeleton_ = true;
    std::mutex mu_;
    std::deque<EventPtr> pending_;
    EventPtr current_;
    bool writing_ = false;
    bool finished_ = false;
    bool started_ = false;         // Start has run (guarded by mu_)
    bool cancel_pending_ = false;  // cancelled before that
    std::uint64_t last_revision_ = 0;
  };

  ServiceEnv* env_;
};

}  // namespace

std::unique_ptr<grpc::Service> MakeDocumentService(ServiceEnv* env) {
  return std::make_unique<DocumentServiceImpl>(env);
}

}  // namespace skeletonlab::server
