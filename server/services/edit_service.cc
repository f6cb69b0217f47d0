// EditService: batches of commands, undo and redo, the quality check, and
// extraction.
#include "commands.h"
#include "convert/convert.h"
#include "mesh_commands.h"
#include "services/forwarded_stream.h"
#include "services/services.h"
#include "services/streaming_job.h"

namespace skeletonlab::server {
namespace {

using grpc::CallbackServerContext;
using grpc::ServerUnaryReactor;

// A batch that may run on the caller's thread when its document is idle: a
// few commands, none of whose cost grows with the document.
bool QuickBatch(const v1::ApplyCommandsRequest& r) {
  if (r.commands_size() > 16) return false;
  for (const v1::Command& c : r.commands())
    if (IsLongRunning(c)) return false;
  return true;
}

// Copying reads the document (it changes the caller's clipboard only), so a
// viewer may copy: a batch of copies needs read access, like a dry run.
Access NeededAccess(const v1::ApplyCommandsRequest& r) {
  if (r.validate_only()) return Access::kRead;
  if (r.commands_size() == 0) return Access::kEdit;
  for (const v1::Command& c : r.commands())
    if (c.op_case() != v1::Command::kCopy) return Access::kEdit;
  return Access::kRead;
}

grpc::Status StatusWithConflicts(const Status& st, const std::vector<v1::NodeConflict>& c) {
  return ToGrpc(st, c);
}

class EditServiceImpl final : public v1::EditService::CallbackService {
 public:
  explicit EditServiceImpl(ServiceEnv* env) : env_(env) {}

  ServerUnaryReactor* ApplyCommands(CallbackServerContext* ctx,
                                    const v1::ApplyCommandsRequest* req,
                                    v1::ApplyCommandsResponse* resp) override {
    return RunOnDocument(
        ctx, *env_, "ApplyCommands", req->document(),
        NeededAccess(*req), QuickBatch(*req),
        [=](const std::string& user, const std::shared_ptr<DocumentState>& doc,
            const LongCall& call) -> grpc::Status {
      auto r = doc->ApplyCommands(user, *req, &call);
      if (!r.ok()) return ToGrpc(r.status());
      *resp = std::move(r).value();
      return grpc::Status::OK;
    }, {req, resp});
  }

  grpc::ServerWriteReactor<v1::ApplyCommandsEvent>* ApplyCommandsWithProgress(
      CallbackServerContext* ctx, const v1::ApplyCommandsRequest* req) override {
    if (auto* f = ForwardedStream<v1::ApplyCommandsEvent>::IfNotHeld(
            ctx, env_, "ApplyCommandsWithProgress", req->document(), *req))
      return f;
    StatusOr<std::string> u = env_->identity->UserOf(*ctx);
    std::string user = u.ok() ? *u : std::string();
    v1::ApplyCommandsRequest request = *req;
    ServiceEnv* env = env_;
    Status identity = u.status();
    auto deadline = ctx->deadline();
    return new StreamingJob<v1::ApplyCommandsEvent>(
        ctx, *env_->identity, "ApplyCommandsWithProgress", user, req->document(),
        [env, user, request, identity, deadline](const auto& emit,
                                                 const std::atomic<bool>& cancelled) {
          if (!identity.ok()) return ToGrpc(identity);
          auto slot = LongCallSlot::Acquire(user, env->limits.max_long_calls_per_user);
          if (!slot.ok()) return ToGrpc(slot.status());
          auto doc = env->registry->Get(request.document(), user,
                                        NeededAccess(request));
          if (!doc.ok()) return ToGrpc(doc.status());
          // On the document's sequence, like every other change to it; this
          // job's own thread waits.
          auto r = RunOnSequenceAndWait(**doc, [&] {
            LongCall call;
            call.check = CallCheck(&cancelled, deadline, *env);
            call.progress = [&emit](const v1::Progress& p) {
              v1::ApplyCommandsEvent e;
              *e.mutable_progress() = p;
              emit(std::move(e));
            };
            return (*doc)->ApplyCommands(user, request, &call);
          });
          if (!r.ok()) return ToGrpc(r.status());
          v1::ApplyCommandsEvent e;
          *e.mutable_result() = std::move(r).value();
          emit(std::move(e));
          return grpc::Status::OK;
        });
  }

  ServerUnaryReactor* Undo(CallbackServerContext* ctx, const v1::UndoRequest* req,
                           v1::UndoResponse* resp) override {
    return UndoRedo(ctx, req, resp, true);
  }
  ServerUnaryReactor* Redo(CallbackServerContext* ctx, const v1::UndoRequest* req,
                           v1::UndoResponse* resp) override {
    return UndoRedo(ctx, req, resp, false);
  }

  ServerUnaryReactor* CheckDocument(CallbackServerContext* ctx,
                                    const v1::CheckDocumentRequest* req,
                                    v1::CheckReport* resp) override {
    return RunUnary(ctx, *env_, "CheckDocument", req->document(), [=, this](const std::string& user) {
      auto doc = env_->registry->Get(req->document(), user, Access::kRead);
      if (!doc.ok()) return ToGrpc(doc.status());
      StatusOr<Skeleton> s = (*doc)->SkeletonAt(RequestedRevision(*req));
      if (!s.ok()) return ToGrpc(s.status());
      std::shared_ptr<const LiveMesh> mesh = (*doc)->mesh();
      StatusOr<v1::CheckReport> r = RunCheck(*s, mesh ? mesh->surface.get() : nullptr);
      if (!r.ok()) return ToGrpc(r.status());
      *resp = std::move(r).value();
      resp->set_revision(req->has_revision() ? req->revision() : (*doc)->revision());
      return grpc::Status::OK;
    }, {req, resp});
  }

  grpc::ServerWriteReactor<v1::ExtractSkeletonEvent>* ExtractSkeleton(
      CallbackServerContext* ctx, const v1::ExtractSkeletonRequest* req) override {
    StatusOr<std::string> u = env_->identity->UserOf(*ctx);
    std::string user = u.ok() ? *u : std::string();
    Status identity = u.status();
    v1::ExtractSkeletonRequest request = *req;
    ServiceEnv* env = env_;
    auto deadline = ctx->deadline();
    return new StreamingJob<v1::ExtractSkeletonEvent>(
        ctx, *env_->identity, "ExtractSkeleton", user, "",
        [env, user, request, identity, deadline](const auto& emit,
                                                 const std::atomic<bool>& cancelled) {
          if (!identity.ok()) return ToGrpc(identity);
          auto slot = LongCallSlot::Acquire(user, env->limits.max_long_calls_per_user);
          if (!slot.ok()) return ToGrpc(slot.status());
          auto mesh = env->registry->MeshFor(request.mesh(), user);
          if (!mesh.ok()) return ToGrpc(mesh.status());
          auto progress = [&emit](const v1::Progress& p) {
            v1::ExtractSkeletonEvent e;
            *e.mutable_progress() = p;
            emit(std::move(e));
          };
          std::function<Status()> check = CallCheck(&cancelled, deadline, *env);
          Status stopped = Status::Ok();
          StatusOr<Skeleton> s = RunExtract(**mesh, request.params(), progress, [&] {
            if (stopped.ok()) stopped = check();
            return !stopped.ok();
          });
          if (!stopped.ok())
            return ToGrpc(Status(stopped.code(), stopped.message() + "; nothing was created")
                              .WithReason(stopped.reason()));
          if (!s.ok()) return ToGrpc(s.status());
          std::string name = request.name().empty() ? (*mesh)->info.name() : request.name();
          std::size_t nodes = s->NodeCount(), links = s->LinkCount();
          auto doc = env->registry->Create(name, user, std::move(s).value(), "extract",
                                           request.mesh());
          if (!doc.ok()) return ToGrpc(doc.status());
          v1::ExtractSkeletonEvent e;
          v1::ImportDocumentResponse* r = e.mutable_result();
          *r->mutable_document() = (*doc)->Describe(user);
          r->mutable_report()->set_nodes(nodes);
          r->mutable_report()->set_links(links);
          r->mutable_report()->set_components(r->document().components());
          emit(std::move(e));
          return grpc::Status::OK;
        });
  }

 private:
  ServerUnaryReactor* UndoRedo(CallbackServerContext* ctx, const v1::UndoRequest* req,
                               v1::UndoResponse* resp, bool undo) {
    return RunOnDocument(ctx, *env_, undo ? "Undo" : "Redo", req->document(), Access::kEdit, true,
                      [=](const std::string& user, const std::shared_ptr<DocumentState>& doc,
                          const LongCall& call) -> grpc::Status {
                      std::optional<std::uint64_t> expected;
                      if (req->has_expected_revision()) expected = req->expected_revision();
                      std::vector<v1::NodeConflict> conflicts;
                      auto r = doc->UndoRedo(user, undo, expected, &conflicts, &call);
                      if (!r.ok()) return StatusWithConflicts(r.status(), conflicts);
                      *resp = std::move(r).value();
                      return grpc::Status::OK;
                    }, {req, resp});
  }

  ServiceEnv* env_;
};

}  // namespace

std::unique_ptr<grpc::Service> MakeEditService(ServiceEnv* env) {
  return std::make_unique<EditServiceImpl>(env);
}

}  // namespace skeletonlab::server
