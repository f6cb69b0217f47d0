// MeshService: upload, describe, attach and download meshes.
#include "convert/convert.h"
#include "convert/text.h"
#include "mesh_commands.h"
#include "services/file_upload.h"
#include "services/services.h"

namespace skeletonlab::server {
namespace {

using grpc::CallbackServerContext;
using grpc::ServerUnaryReactor;

class MeshServiceImpl final : public v1::MeshService::CallbackService {
 public:
  explicit MeshServiceImpl(ServiceEnv* env) : env_(env) {}

  grpc::ServerReadReactor<v1::UploadMeshRequest>* UploadMesh(CallbackServerContext* ctx,
                                                             v1::Mesh* resp) override {
    return new FileUpload<v1::UploadMeshRequest>(
        ctx, env_, "UploadMesh", "the mesh file", "nothing was stored",
        [this, resp](const std::string& user, const v1::MeshHeader& header, std::string data,
                     std::string*) -> grpc::Status {
          // The file name becomes the mesh's name, which replies carry.
          if (Status text = CheckText(header.file_name(), "the mesh file name"); !text.ok())
            return ToGrpc(text);
          auto parsed = ParseUpload(data, header.file_name(), env_->limits.max_mesh_faces);
          if (!parsed.ok()) return ToGrpc(parsed.status());
          const v1::Mesh& info = parsed->second;
          if (header.describe_only()) {  // `mesh info FILE`: read, describe, keep nothing
            *resp = info;
            return grpc::Status::OK;
          }
          MeshRow row;
          row.id = info.id();
          row.name = info.name();
          row.info = info.SerializeAsString();
          row.data = std::move(data);
          Status st = env_->registry->shared()->store->PutMesh(row);
          if (!st.ok()) return ToGrpc(st);
          st = env_->registry->AddMeshUser(row.id, user);
          if (!st.ok()) return ToGrpc(st);
          *resp = info;
          return grpc::Status::OK;
        });
  }

  ServerUnaryReactor* GetMesh(CallbackServerContext* ctx, const v1::GetMeshRequest* req,
                              v1::Mesh* resp) override {
    return RunUnary(ctx, *env_, "GetMesh", req->document(), [=, this](const std::string& user) {
      auto mesh = Resolve(*req, user);
      if (!mesh.ok()) return ToGrpc(mesh.status());
      *resp = (*mesh)->info;
      return grpc::Status::OK;
    }, {req, resp});
  }

  ServerUnaryReactor* AttachMesh(CallbackServerContext* ctx, const v1::AttachMeshRequest* req,
                                 v1::Mesh* resp) override {
    // Not quick: the mesh's spatial index may have to be built.
    return RunOnDocument(
        ctx, *env_, "AttachMesh", req->document(), Access::kEdit, /*quick=*/false,
        [=, this](const std::string& user, const std::shared_ptr<DocumentState>& doc,
                  const LongCall&) -> grpc::Status {
      if (!req->mesh().empty()) {
        // Only a mesh the caller may use by id: attaching would give every
        // reader of the document access to it.
        auto mesh = env_->registry->MeshFor(req->mesh(), user);
        if (!mesh.ok()) return ToGrpc(mesh.status());
      }
      auto r = doc->AttachMesh(req->mesh());
      if (!r.ok()) return ToGrpc(r.status());
      *resp = std::move(r).value();
      return grpc::Status::OK;
    }, {req, resp});
  }

  grpc::ServerWriteReactor<v1::MeshChunk>* DownloadMesh(CallbackServerContext* ctx,
                                                       const v1::GetMeshRequest* req) override {
    return new DownloadReactor(ctx, this, req);
  }

 private:
  StatusOr<std::shared_ptr<const LiveMesh>> Resolve(const v1::GetMeshRequest& req,
                                                    const std::string& user) {
    if (!req.document().empty()) {
      SKL_ASSIGN_OR_RETURN(auto doc, env_->registry->Get(req.document(), user, Access::kRead));
      std::shared_ptr<const LiveMesh> mesh = doc->mesh();
      if (!mesh)
        return Status::FailedPrecondition("document " + req.document() + " has no mesh attached")
            .WithReason("NO_MESH");
      return mesh;
    }
    if (req.mesh().empty())
      return Status::InvalidArgument("name a mesh or a document").WithReason("NO_MESH");
    return env_->registry->MeshFor(req.mesh(), user);
  }

  class DownloadReactor final : public grpc::ServerWriteReactor<v1::MeshChunk> {
   public:
    DownloadReactor(CallbackServerContext* ctx, MeshServiceImpl* service,
                    const v1::GetMeshRequest* req) {
      std::string user;
      grpc::Status st = Guarded("DownloadMesh", user, req->document(), [&]() -> grpc::Status {
        StatusOr<std::string> u = service->env_->identity->UserOf(*ctx);
        if (!u.ok()) return ToGrpc(u.status());
        user = *u;
        auto mesh = service->Resolve(*req, user);
        if (!mesh.ok()) return ToGrpc(mesh.status());
        mesh_ = *mesh;
        // The chunks stop once the caller's credentials are revoked.
        auto c = StreamCredentials::Watch(*service->env_->identity, *ctx, user);
        if (!c.ok()) return ToGrpc(c.status());
        credentials_ = std::move(c).value();
        return grpc::Status::OK;
      });
      if (!st.ok()) {
        Finish(st);
        return;
      }
      Next();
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
      Next();
    }
    void OnDone() override { delete this; }

   private:
    // About 1 MiB per chunk: vertices first, then faces.
    static constexpr std::size_t kPerChunk = 1u << 16;
    void Next() {
      const TriangleMesh& m = *mesh_->mesh;
      if (done_) {
        Finish(grpc::Status::OK);
        return;
      }
      msg_.Clear();
      if (first_) {
        *msg_.mutable_mesh() = mesh_->info;
        first_ = false;
      }
      std::size_t budget = kPerChunk;
      while (budget > 0 && v_ < m.vertices.size()) {
        const Vec3& p = m.vertices[v_++];
        msg_.add_vertices(static_cast<float>(p.x()));
        msg_.add_vertices(static_cast<float>(p.y()));
        msg_.add_vertices(static_cast<float>(p.z()));
        --budget;
      }
      while (budget > 0 && f_ < m.faces.size()) {
        const Face& f = m.faces[f_++];
        msg_.add_faces(f[0]);
        msg_.add_faces(f[1]);
        msg_.add_faces(f[2]);
        --budget;
      }
      if (v_ >= m.vertices.size() && f_ >= m.faces.size()) done_ = true;
      StartWrite(&msg_);
    }
    std::shared_ptr<const LiveMesh> mesh_;
    std::unique_ptr<StreamCredentials> credentials_;
    v1::MeshChunk msg_;
    std::size_t v_ = 0, f_ = 0;
    bool first_ = true, done_ = false;
  };

  ServiceEnv* env_;
};

}  // namespace

std::unique_ptr<grpc::Service> MakeMeshService(ServiceEnv* env) {
  return std::make_unique<MeshServiceImpl>(env);
}

}  // namespace skeletonlab::server
