// HistoryService: the list of revisions and restoring an old one.
#include "convert/convert.h"
#include "services/services.h"

namespace skeletonlab::server {
namespace {

using grpc::CallbackServerContext;
using grpc::ServerUnaryReactor;

class HistoryServiceImpl final : public v1::HistoryService::CallbackService {
 public:
  explicit HistoryServiceImpl(ServiceEnv* env) : env_(env) {}

  ServerUnaryReactor* ListRevisions(CallbackServerContext* ctx,
                                    const v1::ListRevisionsRequest* req,
                                    v1::ListRevisionsResponse* resp) override {
    return RunUnary(ctx, *env_, "ListRevisions", req->document(), [=, this](const std::string& user) {
      auto doc = env_->registry->Get(req->document(), user, Access::kRead);
      if (!doc.ok()) return ToGrpc(doc.status());
      auto r = (*doc)->ListRevisions(*req);
      if (!r.ok()) return ToGrpc(r.status());
      *resp = std::move(r).value();
      return grpc::Status::OK;
    }, {req, resp});
  }

  ServerUnaryReactor* RestoreRevision(CallbackServerContext* ctx,
                                      const v1::RestoreRevisionRequest* req,
                                      v1::RestoreRevisionResponse* resp) override {
    return RunOnDocument(ctx, *env_, "RestoreRevision", req->document(), Access::kEdit, false,
      [=](const std::string& user, const std::shared_ptr<DocumentState>& doc,
                 const LongCall& call) -> grpc::Status {
      auto r = doc->Restore(user, req->revision(), &call);
      if (!r.ok()) return ToGrpc(r.status());
      *resp = std::move(r).value();
      return grpc::Status::OK;
    }, {req, resp});
  }

 private:
  ServiceEnv* env_;
};

}  // namespace

std::unique_ptr<grpc::Service> MakeHistoryService(ServiceEnv* env) {
  return std::make_unique<HistoryServiceImpl>(env);
}

}  // namespace skeletonlab::server
