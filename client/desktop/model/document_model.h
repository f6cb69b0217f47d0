// DocumentModel: the open document as the interface sees it, without widgets.
//
// It runs a client::Replica (the change feed, on its own thread) and carries
// its events onto the interface thread: the replica's callback only posts one
// wake-up (coalesced), and the interface thread drains the replica's queue in
// order, applying each change to the DocumentMirror and emitting typed
// signals. A snapshot (initial, resync, or a queue that overflowed) is read
// from the replica whole; changes it already contains are skipped by revision.
//
// Besides the skeleton it keeps: the caller's own selection (set from the
// server's answers and from presence), the other users' presence and
// selections, the comments, the review marks (review(), read from the server
// by a ReviewTracker, model/review_marks.h), and the attached mesh's arrays
// once downloaded (with per-vertex normals and the edge list, computed off
// the interface thread).
//
// Errors: a replica that stops for good (document deleted, access refused)
// emits failed() with a readable message; a lost connection emits
// connectionChanged(false, why) and the replica reconnects by itself.
//
// Thread-safety: interface thread only.
#pragma once

#include <QColor>
#include <QObject>
#include <QString>
#include <atomic>
#include <memory>
#include <unordered_set>
#include <vector>

#include "client/cpp/replica.h"
#include "client/desktop/model/document_mirror.h"
#include "client/desktop/model/session.h"

namespace skeletonlab::desktop {

class ReviewTracker;

// A downloaded mesh, ready to draw.
struct MeshGeometry {
  std::string id;
  std::string name;
  bool closed = false;
  std::vector<float> positions;      // x y z per vertex
  std::vector<float> normals;        // x y z per vertex (area-weighted, unit)
  std::vector<std::uint32_t> faces;  // three vertex indices per triangle
  std::vector<std::uint32_t> edges;  // two vertex indices per unique edge
  std::array<double, 3> lo{}, hi{};
  std::size_t face_count() const { return faces.size() / 3; }
};
// Builds normals, edges and bounds from downloaded arrays. O(V + F log F).
std::shared_ptr<MeshGeometry> BuildMeshGeometry(client::MeshData data);

// One user's selection.
struct SelectionSet {
  std::unordered_set<std::uint64_t> nodes;
  std::vector<LinkPair> branches;
  bool empty() const { return nodes.empty() && branches.empty(); }
};

// What one applied change did, for panels and the status bar.
struct ChangeInfo {
  std::uint64_t revision = 0;
  QString author;
  QString op;
  std::int64_t time_ms = 0;
  std::size_t added = 0, removed = 0, changed = 0;
  std::vector<std::uint64_t> changed_ids;  // added and changed nodes
};

class DocumentModel : public QObject {
  Q_OBJECT
 public:
  DocumentModel(Session* session, QObject* parent = nullptr);
  ~DocumentModel() override;

  // Starts following `document` (stops following the previous one).
  void Open(const QString& document);
  void Close();

  const QString& document() const { return document_; }
  bool synced() const { return mirror_.has_snapshot(); }
  bool connected() const { return connected_; }
  std::uint64_t revision() const { return mirror_.revision(); }
  const DocumentMirror& mirror() const { return mirror_; }
  // For the renderer's TakeDirty().
  DocumentMirror& mutable_mirror() { return mirror_; }

  // The caller's selection.
  const SelectionSet& selection() const { return selection_; }
  // Replaces it with the server's answer to a selection call.
  void SetOwnSelection(const v1::Selection& selection);
  // Selection calls on their way: presence for the caller is ignored while
  // some are, so that an older presence event does not undo a newer answer.
  void BeginSelectionRequest() { ++pending_selection_; }
  void EndSelectionRequest() { --pending_selection_; }

  // Other users (the caller excluded) with their colour and selection.
  const std::vector<client::PresenceInfo>& others() const { return others_; }
  // Everyone watching, the caller included.
  const std::vector<client::PresenceInfo>& presence() const { return presence_; }
  const std::map<std::string, client::CommentInfo>& comments() const { return comments_; }
  // The review marks (read from the server while active).
  ReviewTracker* review() const { return review_; }
  // The colour the server gives `user` in presence ("#rrggbb" as a QColor):
  // the user's presence colour, or the one last seen for them, or the
  // server's palette's (server/document_watch.cc) for a user never seen.
  QColor UserColor(const std::string& user) const;

  const std::shared_ptr<MeshGeometry>& mesh() const { return mesh_; }
  // Downloads the attached mesh again (after attaching one).
  void ReloadMesh(const std::string& mesh_id);

  // Milliseconds from the commit of the last applied change (its time) to its
  // arrival here, as measured with this machine's clock.
  std::int64_t last_latency_ms() const { return last_latency_ms_; }

 signals:
  void reset();                          // a snapshot replaced everything
  void changed(const ChangeInfo& info);  // one revision applied
  void selectionChanged();               // the caller's selection
  void presenceChanged();
  void commentsChanged();
  void reviewsChanged();                 // someone marked or cleared review marks
  void meshChanged();
  void connectionChanged(bool connected, const QString& message);
  void failed(const QString& message);

 private:
  void Drain();
  void ApplySnapshot();
  void ApplyPresence(const std::vector<client::PresenceInfo>& presence);
  bool PruneSelection(const std::vector<std::uint64_t>& removed_nodes,
                      const std::vector<LinkPair>& removed_links);

  Session* session_;
  QString document_;
  std::unique_ptr<client::Replica> replica_;
  std::shared_ptr<std::atomic<bool>> wake_pending_;
  DocumentMirror mirror_;
  bool connected_ = false;
  SelectionSet selection_;
  int pending_selection_ = 0;
  std::vector<client::PresenceInfo> presence_;
  std::vector<client::PresenceInfo> others_;
  std::map<std::string, client::CommentInfo> comments_;
  ReviewTracker* review_ = nullptr;
  // Presence colours seen, by user (users who left keep theirs).
  std::map<std::string, QColor> colors_;
  std::shared_ptr<MeshGeometry> mesh_;
  std::string mesh_loading_;
  std::int64_t last_latency_ms_ = 0;
};

}  // namespace skeletonlab::desktop
