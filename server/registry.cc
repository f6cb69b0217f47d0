#include "registry.h"

#include <algorithm>
#include <random>

#include "convert/convert.h"
#include "convert/text.h"
#include "document_counts.h"
#include "log.h"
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

namespace {

// Ids are short and plain (NewId); anything else names no document, and is
// neither looked up nor quoted back.
Status CheckId(const std::string& id) {
  if (id.empty())
    return Status::InvalidArgument("no document id given").WithReason("NO_DOCUMENT");
  if (id.size() > 64 || !std::all_of(id.begin(), id.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '-' || c == '_';
      }))
    return Status::NotFound("no such document").WithReason("UNKNOWN_DOCUMENT");
  return Status::Ok();
}

}  // namespace

bool Registry::IsLoaded(const std::string& id) {
  std::lock_guard lock(mu_);
  if (loaded_.count(id) == 0) return false;
  if (!shares_store()) return true;
  auto h = held_.find(id);
  return h != held_.end() && std::chrono::steady_clock::now() < h->second.until;
}

std::chrono::milliseconds Registry::TrustedLease() const {
  return std::chrono::milliseconds(shared_.store->lease_ms() * 7 / 10);
}

StatusOr<Placement> Registry::Place(const std::string& id, bool load) {
  SKL_RETURN_IF_ERROR(CheckId(id));
  if (shares_store()) {
    const auto now = std::chrono::steady_clock::now();
    bool known = false;
    {
      std::lock_guard lock(mu_);
      auto h = held_.find(id);
      if (h != held_.end() && now < h->second.until) {
        known = true;
      } else if (auto e = elsewhere_.find(id); e != elsewhere_.end() && now < e->second.until) {
        return Placement{false, e->second.address};
      }
    }
    if (!known) {
      StatusOr<Lease> lease = shared_.store->AcquireLease(id);
      if (!lease.ok()) {
        if (lease.status().code() == StatusCode::kNotFound)
          return Status::NotFound("no document " + id).WithReason("UNKNOWN_DOCUMENT");
        return lease.status();
      }
      const auto trusted = std::min<std::chrono::milliseconds>(
          TrustedLease(), std::chrono::milliseconds(std::max<std::int64_t>(lease->remaining_ms, 0)));
      bool stale = false, taken = false;
      {
        std::lock_guard lock(mu_);
        auto h = held_.find(id);
        taken = lease->mine && elsewhere_.count(id) > 0;
        // In memory, but someone else held it in between (or holds it now):
        // what memory has is not the document any more.
        stale = loaded_.count(id) > 0 &&
                (!lease->mine || h == held_.end() || h->second.epoch != lease->epoch);
        if (lease->mine) {
          held_[id] = {lease->epoch, now + trusted};
          elsewhere_.erase(id);
        } else {
          held_.erase(id);
          elsewhere_[id] = {lease->address, now + trusted};
        }
      }
      if (stale) HandOver(id, "another server instance held it meanwhile", lease->mine);
      if (taken && on_taken_) on_taken_(id);
      if (!lease->mine) return Placement{false, lease->address};
    }
  }
  if (load) SKL_RETURN_IF_ERROR(Find(id).status());
  return Placement{};
}

bool Registry::LeaseLost(const std::string& id) {
  if (!shares_store() || shared_.store->Holds(id)) return false;
  HandOver(id, "a write found its lease taken over", false);
  return true;
}

void Registry::HandOver(const std::string& id, const char* why, bool keep_lease) {
  std::shared_ptr<DocumentState> doc;
  {
    std::lock_guard lock(mu_);
    auto it = loaded_.find(id);
    if (it != loaded_.end()) {
      doc = it->second;
      loaded_.erase(it);
      RebalanceHistoryLocked();
    }
    if (!keep_lease) held_.erase(id);
  }
  if (!doc) return;
  doc->HandOver();
  Log(LogLevel::kWarning, "document handed over", {{"document", id}, {"why", why}});
}

void Registry::RenewLeases() {
  if (!shares_store()) return;
  const auto start = std::chrono::steady_clock::now();
  StatusOr<std::vector<std::string>> lost = shared_.store->RenewLeases();
  if (!lost.ok()) {
    // Not renewed: the leases stop being trusted when they run out, and
    // calls then ask the store again.
    Log(LogLevel::kWarning, "leases not renewed", {{"error", lost.status().ToString()}});
    return;
  }
  for (const std::string& id : *lost)
    HandOver(id, "its lease passed to another server instance", false);
  {
    std::lock_guard lock(mu_);
    for (auto& [id, h] : held_) h.until = std::max(h.until, start + TrustedLease());
  }
  // Other instances list documents from their rows: the rows of documents
  // held here follow (their counts once the document is idle a moment).
  const std::int64_t idle_ms = std::max<std::int64_t>(shared_.store->lease_ms() / 5, 50);
  for (const std::shared_ptr<DocumentState>& doc : Loaded()) {
    Status st = doc->FlushRowIfIdle(idle_ms);
    if (!st.ok())
      Log(LogLevel::kWarning, "document row not written",
          {{"document", doc->id()}, {"error", st.ToString()}});
  }
}

void Registry::ReleaseLeases() {
  if (!shares_store()) return;
  std::vector<std::string> ids;
  {
    std::lock_guard lock(mu_);
    for (const auto& [id, h] : held_) ids.push_back(id);
    held_.clear();
  }
  for (const std::string& id : ids) {
    Status st = shared_.store->ReleaseLease(id);
    if (!st.ok())
      Log(LogLevel::kWarning, "lease not released", {{"document", id}, {"error", st.ToString()}});
  }
}

StatusOr<std::shared_ptr<DocumentState>> Registry::Get(const std::string& id,
                                                       const std::string& user, Access access) {
  SKL_ASSIGN_OR_RETURN(Placement where, Place(id));
  if (!where.local)
    return Status::Unavailable("document " + id + " is served by the server instance at " +
                               where.address + "; try again")
        .WithReason("HELD_ELSEWHERE");
  SKL_ASSIGN_OR_RETURN(std::shared_ptr<DocumentState> doc, Find(id));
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
    return Status::PermissionDenied(
               user + " is " + (role == "editor" ? "an editor" : "a " + role) + " of document " +
               id + (access == Access::kOwn ? "; only its owner can share or delete it"
                                            : " and cannot edit it"))
        .WithReason("ROLE");
  return doc;
}

StatusOr<std::shared_ptr<DocumentState>> Registry::Find(const std::string& id) {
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
      if (shares_store()) {
        // Its writes carry the lease it was loaded under (Store).
        auto h = held_.find(id);
        if (h == held_.end()) {
          loading_.erase(id);
          return Status::Unavailable("document " + id + " moved to another server instance")
              .WithReason("LEASE_LOST");
        }
        doc->set_lease_epoch(h->second.epoch);
      }
      loaded_[id] = doc;
      loading_.erase(id);
      RebalanceHistoryLocked();
    }
  }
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
  // Its creator holds its lease from the start (epoch 1: Store::CreateDocument).
  if (shares_store()) {
    held_[id] = {1, std::chrono::steady_clock::now() + TrustedLease()};
    doc->set_lease_epoch(1);
  }
  RebalanceHistoryLocked();
  return doc;
}

void Registry::RebalanceHistoryLocked() {
  std::size_t share = std::min(shared_.max_history_bytes,
                               shared_.max_server_history_bytes / std::max<std::size_t>(1, loaded_.size()));
  if (share == shared_.history_share->exchange(share)) return;
  // Each document applies its new share on its own sequence (never while it
  // computes); documents created from now on start with it.
  for (auto& [id, doc] : loaded_) {
    std::shared_ptr<DocumentState> d = doc;
    if (shared_.pool) {
      d->sequence().Post([d, share] { d->SetHistoryBudget(share); });
    } else {
      d->SetHistoryBudget(share);
    }
  }
}

Status Registry::Delete(const std::string& id, const std::string& user) {
  SKL_ASSIGN_OR_RETURN(auto doc, Get(id, user, Access::kOwn));
  SKL_RETURN_IF_ERROR(shared_.store->DeleteDocument(id, doc->lease_epoch()));
  {
    std::lock_guard lock(mu_);
    loaded_.erase(id);
    held_.erase(id);
    RebalanceHistoryLocked();  // the others share what it held
  }
  doc->CloseWatchers();
  return Status::Ok();
}

StatusOr<std::vector<v1::Document>> Registry::List(const std::string& user) {
  SKL_ASSIGN_OR_RETURN(std::vector<DocumentRow> rows, shared_.store->ListDocuments());
  std::map<std::string, std::string> shared_with_user;
  if (enforce_access_) {
    SKL_ASSIGN_OR_RETURN(auto shares, shared_.store->SharesOf(user));
    shared_with_user.insert(shares.begin(), shares.end());
  }
  std::vector<v1::Document> out;
  for (const DocumentRow& row : rows) {
    std::string role;
    if (row.owner == user) {
      role = "owner";
    } else if (auto it = shared_with_user.find(row.id); it != shared_with_user.end()) {
      role = it->second;
    } else if (enforce_access_) {
      continue;
    } else {
      role = "editor";  // single-user mode: everyone may do everything
    }
    std::shared_ptr<DocumentState> doc;
    {
      std::lock_guard lock(mu_);
      auto it = loaded_.find(row.id);
      if (it != loaded_.end()) doc = it->second;
    }
    v1::Document d;
    d.set_id(row.id);
    if (doc) {
      // The live document is authoritative (a share may have just changed).
      if (enforce_access_ && doc->RoleOf(user).empty()) continue;
      v1::Document full = doc->Describe(user);
      // Its counts are cached per revision (DocumentState::CountsLocked).
      d.set_name(full.name());
      d.set_revision(full.revision());
      d.set_nodes(full.nodes());
      CountsToProto(CountsFromProto(full), &d);
      *d.mutable_types() = full.types();
      *d.mutable_tags() = full.tags();
      d.set_locked(full.locked());
      d.set_distinct_tags(full.distinct_tags());
      d.set_mesh(full.mesh());
      d.set_owner(full.owner());
      d.set_create_time_ms(full.create_time_ms());
      d.set_update_time_ms(full.update_time_ms());
    } else {
      d.set_name(ShownText(row.name));
      d.set_revision(row.revision);
      d.set_nodes(row.nodes);
      if (row.counts) CountsToProto(*row.counts, &d);
      d.set_mesh(row.mesh);
      d.set_owner(row.owner);
      d.set_create_time_ms(row.create_time_ms);
      d.set_update_time_ms(row.update_time_ms);
    }
    d.set_role(role);
    out.push_back(std::move(d));
  }
  return out;
}

Status Registry::RepairListings() {
  // A shared store's rows are written by every commit; their counts by the
  // holder (RenewLeases), never by an instance that does not hold them.
  if (shares_store()) return Status::Ok();
  SKL_ASSIGN_OR_RETURN(std::vector<std::string> behind,
                       shared_.store->DocumentsBehindTheirRevisions());
  for (const std::string& id : behind) {
    SKL_ASSIGN_OR_RETURN(std::shared_ptr<DocumentState> doc, DocumentState::Load(&shared_, id));
    SKL_RETURN_IF_ERROR(doc->FlushRow());
  }
  if (!behind.empty())
    Log(LogLevel::kInfo, "listings repaired", {{"documents", std::to_string(behind.size())}});
  return Status::Ok();
}

void Registry::FlushRows() {
  for (const std::shared_ptr<DocumentState>& doc : Loaded()) {
    Status st = doc->FlushRow();
    if (!st.ok())
      Log(LogLevel::kError, "document row not written",
          {{"document", doc->id()}, {"error", st.ToString()}});
  }
}

std::vector<std::shared_ptr<DocumentState>> Registry::Loaded() {
  std::lock_guard lock(mu_);
  std::vector<std::shared_ptr<DocumentState>> out;
  for (auto& [id, d] : loaded_) out.push_back(d);
  return out;
}

Status Registry::AddMeshUser(const std::string& mesh_id, const std::string& user) {
  return shared_.store->AddMeshUser(mesh_id, user);
}

StatusOr<std::shared_ptr<const LiveMesh>> Registry::MeshFor(const std::string& mesh_id,
                                                            const std::string& user) {
  if (mesh_id.empty()) return Status::InvalidArgument("no mesh id given").WithReason("NO_MESH");
  if (enforce_access_) {
    SKL_ASSIGN_OR_RETURN(bool allowed, shared_.store->IsMeshUser(mesh_id, user));
    if (!allowed) return Status::NotFound("no mesh " + mesh_id).WithReason("UNKNOWN_MESH");
  }
  return LoadMesh(mesh_id);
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
