#include "registry.h"

#include <random>

#include "convert/convert.h"
#include "mesh_commands.h"
#include "skeletonlab/mesh/mesh_io.h"

namespace skeletonlab::server {

Registry::Registry(ServerShared shared, bool enforce_access)
    : shared_(std::move(shared)), enforce_access_(enforce_access) {
  shared_.load_mesh = [this](const std::string& id) { return LoadMesh(id); };
}

std::string Registry::NewId() {
  static const char kAlphabet[] = "abcdefghijkmnpqrstuvwxyz23456789";
  thread_local std::mt19937_64 rng(std::random_device{}());
  std::string id;
  for (int i = 0; i < 8; ++i) id.push_back(kAlphabet[rng() % (sizeof kAlphabet - 1)]);
  return id;
}

StatusOr<std::shared_ptr<DocumentState>> Registry::Get(const std::string& id,
                                                       const std::string& user, Access access) {
  if (id.empty())
    return Status::InvalidArgument("no document id given").WithReason("NO_DOCUMENT");
  std::shared_ptr<DocumentState> doc;
  std::shared_ptr<std::mutex> loader;
  {
    std::lock_guard lock(mu_);
    auto it = loaded_.find(id);
    if (it != loaded_.end()) {
      doc = it->second;
    } else {
      auto& l = loading_[id];
      if (!l) l = std::make_shared<std::mutex>();
      loader = l;
    }
  }
  if (!doc) {
    std::lock_guard load_lock(*loader);
    {
      std::lock_guard lock(mu_);
      auto it = loaded_.find(id);
      if (it != loaded_.end()) doc = it->second;
    }
    if (!doc) {
      StatusOr<std::shared_ptr<DocumentState>> loaded = DocumentState::Load(&shared_, id);
      if (!loaded.ok()) {
        if (loaded.status().code() == StatusCode::kNotFound)
          return Status::NotFound("no document " + id).WithReason("UNKNOWN_DOCUMENT");
        return loaded.status();
      }
      doc = *loaded;
      std::lock_guard lock(mu_);
      loaded_[id] = doc;
      loading_.erase(id);
    }
  }
  if (!enforce_access_) return doc;
  std::string role = doc->RoleOf(user);
  if (role.empty()) return Status::NotFound("no document " + id).WithReason("UNKNOWN_DOCUMENT");
  bool ok = false;
  switch (access) {
    case Access::kRead:
    case Access::kComment: ok = true; break;
    case Access::kEdit: ok = role == "owner" || role == "editor"; break;
    case Access::kOwn: ok = role == "owner"; break;
  }
  if (!ok)
    return Status::PermissionDenied(user + " is a " + role + " of document " + id + " and cannot " +
                                    (access == Access::kOwn ? "manage it" : "edit it"))
        .WithReason("ROLE");
  return doc;
}

StatusOr<std::shared_ptr<DocumentState>> Registry::Create(const std::string& name,
                                                          const std::string& owner,
                                                          Skeleton skeleton,
                                                          const std::string& kind,
                                                          const std::string& mesh_id) {
  std::string id = NewId();
  SKL_ASSIGN_OR_RETURN(auto doc, DocumentState::Create(&shared_, id, name.empty() ? id : name,
                                                       owner, std::move(skeleton), kind, mesh_id));
  std::lock_guard lock(mu_);
  loaded_[id] = doc;
  return doc;
}

Status Registry::Delete(const std::string& id, const std::string& user) {
  SKL_ASSIGN_OR_RETURN(auto doc, Get(id, user, Access::kOwn));
  SKL_RETURN_IF_ERROR(shared_.store->DeleteDocument(id));
  std::lock_guard lock(mu_);
  loaded_.erase(id);
  return Status::Ok();
}

StatusOr<std::vector<v1::Document>> Registry::List(const std::string& user) {
  SKL_ASSIGN_OR_RETURN(std::vector<DocumentRow> rows, shared_.store->ListDocuments());
  std::vector<v1::Document> out;
  for (const DocumentRow& row : rows) {
    std::shared_ptr<DocumentState> doc;
    {
      std::lock_guard lock(mu_);
      auto it = loaded_.find(row.id);
      if (it != loaded_.end()) doc = it->second;
    }
    if (doc) {
      if (enforce_access_ && doc->RoleOf(user).empty()) continue;
      v1::Document d;
      d.set_id(row.id);
      v1::Document full = doc->Describe(user);
      // Listing stays cheap: counts come from the stored row, not a topology pass.
      d.set_name(full.name());
      d.set_revision(full.revision());
      d.set_nodes(full.nodes());
      d.set_links(full.links());
      d.set_mesh(full.mesh());
      d.set_owner(full.owner());
      d.set_role(full.role());
      d.set_create_time_ms(full.create_time_ms());
      d.set_update_time_ms(full.update_time_ms());
      out.push_back(std::move(d));
      continue;
    }
    if (enforce_access_ && row.owner != user) {
      // Shared documents are listed once loaded; load those the user might see.
      auto loaded = Get(row.id, user, Access::kRead);
      if (!loaded.ok()) continue;
      out.push_back((*loaded)->Describe(user));
      continue;
    }
    v1::Document d;
    d.set_id(row.id);
    d.set_name(row.name);
    d.set_revision(row.revision);
    d.set_nodes(row.nodes);
    d.set_mesh(row.mesh);
    d.set_owner(row.owner);
    d.set_role(row.owner == user ? "owner" : "editor");
    d.set_create_time_ms(row.create_time_ms);
    d.set_update_time_ms(row.update_time_ms);
    out.push_back(std::move(d));
  }
  return out;
}

std::vector<std::shared_ptr<DocumentState>> Registry::Loaded() {
  std::lock_guard lock(mu_);
  std::vector<std::shared_ptr<DocumentState>> out;
  for (auto& [id, d] : loaded_) out.push_back(d);
  return out;
}

StatusOr<std::shared_ptr<const LiveMesh>> Registry::LoadMesh(const std::string& mesh_id) {
  {
    std::lock_guard lock(mesh_mu_);
    auto it = meshes_.find(mesh_id);
    if (it != meshes_.end()) return it->second;
  }
  StatusOr<MeshRow> row = shared_.store->GetMesh(mesh_id, /*with_data=*/true);
  if (!row.ok()) {
    if (row.status().code() == StatusCode::kNotFound)
      return Status::NotFound("no mesh " + mesh_id).WithReason("UNKNOWN_MESH");
    return row.status();
  }
  auto live = std::make_shared<LiveMesh>();
  live->id = mesh_id;
  live->info.ParseFromString(row->info);
  SKL_ASSIGN_OR_RETURN(MeshImport parsed, ParseMesh(row->data));
  SKL_ASSIGN_OR_RETURN(live->surface, BuildSurface(parsed.mesh));
  live->mesh = std::make_shared<const TriangleMesh>(std::move(parsed.mesh));
  std::lock_guard lock(mesh_mu_);
  auto [it, inserted] = meshes_.emplace(mesh_id, live);
  return it->second;
}

}  // namespace skeletonlab::server
