// CollaborationService: selections, presence and review comments.
#include "convert/convert.h"
#include "convert/text.h"
#include "services/services.h"

namespace skeletonlab::server {
namespace {

using grpc::CallbackServerContext;
using grpc::ServerUnaryReactor;

class CollaborationServiceImpl final : public v1::CollaborationService::CallbackService {
 public:
  explicit CollaborationServiceImpl(ServiceEnv* env) : env_(env) {}

  ServerUnaryReactor* SetSelection(CallbackServerContext* ctx, const v1::SetSelectionRequest* req,
                                   v1::Selection* resp) override {
    return RunOnDocument(ctx, *env_, "SetSelection", req->document(), Access::kRead, true,
      [=, this](const std::string& user, const std::shared_ptr<DocumentState>& doc,
                 const LongCall& call) -> grpc::Status {
      (void)call;
      auto r = doc->SetSelection(user, *req);
      if (!r.ok()) return ToGrpc(r.status());
      *resp = std::move(r).value();
      return grpc::Status::OK;
    }, {req, resp});
  }
  ServerUnaryReactor* UndoSelection(CallbackServerContext* ctx,
                                    const v1::SelectionHistoryRequest* req,
                                    v1::Selection* resp) override {
    return History(ctx, req, resp, -1, "UndoSelection");
  }
  ServerUnaryReactor* RedoSelection(CallbackServerContext* ctx,
                                    const v1::SelectionHistoryRequest* req,
                                    v1::Selection* resp) override {
    return History(ctx, req, resp, +1, "RedoSelection");
  }
  ServerUnaryReactor* GetSelection(CallbackServerContext* ctx,
                                   const v1::SelectionHistoryRequest* req,
                                   v1::Selection* resp) override {
    return History(ctx, req, resp, 0, "GetSelection");
  }

  ServerUnaryReactor* ListPresence(CallbackServerContext* ctx, const v1::ListPresenceRequest* req,
                                   v1::PresenceUpdate* resp) override {
    return RunUnary(ctx, *env_, "ListPresence", req->document(), [=, this](const std::string& user) {
      auto doc = env_->registry->Get(req->document(), user, Access::kRead);
      if (!doc.ok()) return ToGrpc(doc.status());
      *resp = (*doc)->Presence();
      return grpc::Status::OK;
    }, {req, resp});
  }

  ServerUnaryReactor* AddComment(CallbackServerContext* ctx, const v1::AddCommentRequest* req,
                                 v1::Comment* resp) override {
    return RunOnDocument(ctx, *env_, "AddComment", req->document(), Access::kComment, true,
      [=, this](const std::string& user, const std::shared_ptr<DocumentState>& doc,
                 const LongCall& call) -> grpc::Status {
      (void)call;
      if (Status text = CheckText(req->text(), "the comment text"); !text.ok())
        return ToGrpc(text);
      auto r = doc->AddComment(user, *req);
      if (!r.ok()) return ToGrpc(r.status());
      *resp = std::move(r).value();
      return grpc::Status::OK;
    }, {req, resp});
  }
  ServerUnaryReactor* EditComment(CallbackServerContext* ctx, const v1::EditCommentRequest* req,
                                  v1::Comment* resp) override {
    return RunOnDocument(ctx, *env_, "EditComment", req->document(), Access::kComment, true,
      [=, this](const std::string& user, const std::shared_ptr<DocumentState>& doc,
                 const LongCall& call) -> grpc::Status {
      (void)call;
      if (Status text = CheckText(req->text(), "the comment text"); !text.ok())
        return ToGrpc(text);
      auto r = doc->EditComment(user, req->comment(), req->text(), std::nullopt);
      if (!r.ok()) return ToGrpc(r.status());
      *resp = std::move(r).value();
      return grpc::Status::OK;
    }, {req, resp});
  }
  ServerUnaryReactor* ResolveComment(CallbackServerContext* ctx,
                                     const v1::ResolveCommentRequest* req,
                                     v1::Comment* resp) override {
    return RunOnDocument(ctx, *env_, "ResolveComment", req->document(), Access::kComment, true,
      [=, this](const std::string& user, const std::shared_ptr<DocumentState>& doc,
                 const LongCall& call) -> grpc::Status {
      (void)call;
      auto r = doc->EditComment(user, req->comment(), std::nullopt, req->resolved());
      if (!r.ok()) return ToGrpc(r.status());
      *resp = std::move(r).value();
      return grpc::Status::OK;
    }, {req, resp});
  }
  ServerUnaryReactor* DeleteComment(CallbackServerContext* ctx,
                                    const v1::DeleteCommentRequest* req,
                                    v1::DeleteCommentResponse* resp) override {
    return RunOnDocument(ctx, *env_, "DeleteComment", req->document(), Access::kComment, true,
      [=, this](const std::string& user, const std::shared_ptr<DocumentState>& doc,
                 const LongCall& call) -> grpc::Status {
      (void)call;
      return ToGrpc(doc->DeleteComment(user, req->comment()));
    }, {req, resp});
  }
  ServerUnaryReactor* ListComments(CallbackServerContext* ctx, const v1::ListCommentsRequest* req,
                                   v1::ListCommentsResponse* resp) override {
    return RunUnary(ctx, *env_, "ListComments", req->document(), [=, this](const std::string& user) {
      auto doc = env_->registry->Get(req->document(), user, Access::kRead);
      if (!doc.ok()) return ToGrpc(doc.status());
      auto comments = (*doc)->CommentsAt(
          req->has_revision() ? std::optional<std::uint64_t>(req->revision()) : std::nullopt,
          req->include_resolved());
      if (!comments.ok()) return ToGrpc(comments.status());
      for (v1::Comment& c : *comments)
        if (req->author().empty() || c.author() == req->author()) *resp->add_comments() = std::move(c);
      return grpc::Status::OK;
    }, {req, resp});
  }

  // Review marks: anyone who may comment may review (a viewer too).
  ServerUnaryReactor* MarkReviewed(CallbackServerContext* ctx, const v1::ReviewRequest* req,
                                   v1::ReviewStatus* resp) override {
    return Review(ctx, req, resp, /*clear=*/false, "MarkReviewed");
  }
  ServerUnaryReactor* ClearReview(CallbackServerContext* ctx, const v1::ReviewRequest* req,
                                  v1::ReviewStatus* resp) override {
    return Review(ctx, req, resp, /*clear=*/true, "ClearReview");
  }
  ServerUnaryReactor* GetReviewStatus(CallbackServerContext* ctx,
                                      const v1::ReviewStatusRequest* req,
                                      v1::ReviewStatus* resp) override {
    return RunUnary(ctx, *env_, "GetReviewStatus", req->document(),
                    [=, this](const std::string& user) {
      auto doc = env_->registry->Get(req->document(), user, Access::kRead);
      if (!doc.ok()) return ToGrpc(doc.status());
      auto status = (*doc)->ReviewStatusAt(
          req->has_revision() ? std::optional<std::uint64_t>(req->revision()) : std::nullopt,
          req->include_marks());
      if (!status.ok()) return ToGrpc(status.status());
      *resp = std::move(status).value();
      return grpc::Status::OK;
    }, {req, resp});
  }
  ServerUnaryReactor* NextUnreviewed(CallbackServerContext* ctx,
                                     const v1::NextUnreviewedRequest* req,
                                     v1::NextUnreviewedResponse* resp) override {
    return RunUnary(ctx, *env_, "NextUnreviewed", req->document(),
                    [=, this](const std::string& user) {
      auto doc = env_->registry->Get(req->document(), user, Access::kRead);
      if (!doc.ok()) return ToGrpc(doc.status());
      *resp = (*doc)->NextUnreviewed(user, req->team());
      return grpc::Status::OK;
    }, {req, resp});
  }

 private:
  ServerUnaryReactor* Review(CallbackServerContext* ctx, const v1::ReviewRequest* req,
                             v1::ReviewStatus* resp, bool clear, const char* method) {
    return RunOnDocument(ctx, *env_, method, req->document(), Access::kComment, true,
      [=, this](const std::string& user, const std::shared_ptr<DocumentState>& doc,
                 const LongCall& call) -> grpc::Status {
      (void)call;
      auto r = doc->Review(user, *req, clear);
      if (!r.ok()) return ToGrpc(r.status());
      *resp = std::move(r).value();
      return grpc::Status::OK;
    }, {req, resp});
  }

  ServerUnaryReactor* History(CallbackServerContext* ctx, const v1::SelectionHistoryRequest* req,
                              v1::Selection* resp, int direction, const char* method) {
    return RunOnDocument(ctx, *env_, method, req->document(), Access::kRead, true,
      [=, this](const std::string& user, const std::shared_ptr<DocumentState>& doc,
                 const LongCall& call) -> grpc::Status {
      (void)call;
      auto r = doc->SelectionHistory(user, direction);
      if (!r.ok()) return ToGrpc(r.status());
      *resp = std::move(r).value();
      return grpc::Status::OK;
    }, {req, resp});
  }

  ServiceEnv* env_;
};

}  // namespace

std::unique_ptr<grpc::Service> MakeCollaborationService(ServiceEnv* env) {
  return std::make_unique<CollaborationServiceImpl>(env);
}

}  // namespace skeletonlab::server
