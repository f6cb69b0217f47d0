// The document registry: every document by id, loaded lazily from the store on
// first use and kept in memory; access decisions; the mesh cache.
//
// Thread-safety: all methods are thread-safe. mu_ guards only the maps; no
// document work happens under it.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "document_state.h"

namespace skeletonlab::server {

enum class Access { kRead, kComment, kEdit, kOwn };

// Where a document's calls are served: here, or by the server instance at
// `address` that holds its lease (a store shared by several instances,
// docs/instances.md).
struct Placement {
  bool local = true;
  std::string address;
};

class Registry {
 public:
  // `enforce_access` false: single-user mode, everyone may do everything.
  Registry(ServerShared shared, bool enforce_access);

  ServerShared* shared() { return &shared_; }

  // The document, loaded if needed, when `user` may do `access` on it.
  // NOT_FOUND when it does not exist or the user may not see it (strangers
  // cannot learn that it exists); PERMISSION_DENIED when they may see it but
  // not do this.
  StatusOr<std::shared_ptr<DocumentState>> Get(const std::string& id, const std::string& user,
                                               Access access);
  // Whether the document is in memory and, on a shared store, its lease is
  // held and known valid (Get then costs no store read).
  bool IsLoaded(const std::string& id);

  // Whether the store is shared with other server instances (documents are
  // leased; their calls may have to be forwarded).
  bool shares_store() const { return shared_.store->shared(); }
  // Where the document's calls go: here (its lease taken or renewed; loaded
  // too when `load`), or the holder's address. NOT_FOUND (UNKNOWN_DOCUMENT)
  // when it does not exist. No access check: the instance that serves the
  // call checks it.
  StatusOr<Placement> Place(const std::string& id, bool load = false);
  // After a call on the document failed: whether its lease was lost meanwhile
  // (a write was fenced). The document is then handed over (see Renew).
  bool LeaseLost(const std::string& id);
  // Renews the leases of the documents held here (shared stores; called
  // periodically), hands over the ones lost: out of memory, their watchers
  // ended with UNAVAILABLE (LEASE_LOST) so that they resume through the new
  // holder. Writes the listing rows of documents idle since the last renewal.
  void RenewLeases();
  // Gives every lease up (at shutdown, after FlushRows): other instances take
  // the documents over at once.
  void ReleaseLeases();
  // Runs when this instance takes a document's lease that another instance
  // held (streams forwarded there end and resume here).
  void OnTaken(std::function<void(const std::string& id)> taken) { on_taken_ = std::move(taken); }
  // Creates a document owned by `owner` with a fresh id.
  StatusOr<std::shared_ptr<DocumentState>> Create(const std::string& name,
                                                  const std::string& owner, Skeleton skeleton,
                                                  const std::string& kind,
                                                  const std::string& mesh_id = {});
  Status Delete(const std::string& id, const std::string& user);
  // The documents `user` can see, ordered by id.
  StatusOr<std::vector<v1::Document>> List(const std::string& user);
  // Every loaded document (heartbeats, shutdown).
  std::vector<std::shared_ptr<DocumentState>> Loaded();
  // After a crash, the stored rows of documents edited since their last
  // snapshot lag their revisions: loads each such document once and writes
  // its row, so that listings are right before anyone opens it.
  Status RepairListings();
  // Writes every loaded document's row (at shutdown).
  void FlushRows();

  // A stored mesh with its spatial index, built once and cached. No access
  // check: for meshes reached through a document the caller may see.
  StatusOr<std::shared_ptr<const LiveMesh>> LoadMesh(const std::string& mesh_id);
  // A mesh named by its id, when `user` may use it: with access enforced, only
  // the users who uploaded it may (NOT_FOUND UNKNOWN_MESH for anyone else,
  // whether or not it exists). INVALID_ARGUMENT for an empty id.
  StatusOr<std::shared_ptr<const LiveMesh>> MeshFor(const std::string& mesh_id,
                                                    const std::string& user);
  // Records that `user` uploaded the mesh (and may use it by id).
  Status AddMeshUser(const std::string& mesh_id, const std::string& user);
  bool enforce_access() const { return enforce_access_; }

 private:
  std::string NewId();
  // Drops a document whose lease passed to another instance (see RenewLeases).
  // `keep_lease`: it is held here again, with a new epoch (reloaded on next use).
  void HandOver(const std::string& id, const char* why, bool keep_lease);
  // The document in memory, loaded from the store when needed (no lease or
  // access check).
  StatusOr<std::shared_ptr<DocumentState>> Find(const std::string& id);
  // How long a renewed lease is trusted here without asking the store again:
  // less than its length, for the time a renewal takes and clocks that drift.
  std::chrono::milliseconds TrustedLease() const;
  // After a document joined the loaded ones: every loaded document's share of
  // the server's history budget. REQUIRES: mu_ held.
  void RebalanceHistoryLocked();

  ServerShared shared_;
  const bool enforce_access_;
  std::mutex mu_;
  std::map<std::string, std::shared_ptr<DocumentState>> loaded_;
  std::map<std::string, std::shared_ptr<std::mutex>> loading_;  // one loader per id
  // Shared stores: the leases held here (epoch, trusted until) and the
  // holders of documents held elsewhere, as last read (address, until).
  struct Held {
    std::uint64_t epoch = 0;
    std::chrono::steady_clock::time_point until;
  };
  struct Elsewhere {
    std::string address;
    std::chrono::steady_clock::time_point until;
  };
  std::map<std::string, Held> held_;
  std::function<void(const std::string&)> on_taken_;
  std::map<std::string, Elsewhere> elsewhere_;
  std::mutex mesh_mu_;
  std::map<std::string, std::shared_ptr<const LiveMesh>> meshes_;
};

}  // namespace skeletonlab::server
