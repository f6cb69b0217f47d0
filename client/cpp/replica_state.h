// The data of a document replica in plain C++ types, and ReplicaState, the
// single-threaded logic that feeds it from watch events: snapshots replace it,
// changes are applied in revision order, and a change that does not follow the
// last revision (a gap) is reported instead of applied. Replica (replica.h)
// runs it on a thread over the live stream; tests drive it directly.
//
// Deltas are applied as the protocol says: remove links, remove nodes, add
// nodes, change nodes, add links. A delta that does not fit the replica (a
// node added twice, a link to a missing node) leaves it marked inconsistent:
// the caller must resubscribe from revision 0 for a fresh snapshot.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "skeletonlab/v1/documents.pb.h"

namespace skeletonlab::client {

// A link or a branch reference, with first < second.
using LinkPair = std::pair<std::uint64_t, std::uint64_t>;

struct ReplicaNode {
  double x = 0, y = 0, z = 0;
  double radius = 0;
  bool articulation = false;
  // The SWC structure type (v1::Node.type: 0 undefined, 1 soma, ...; names in
  // v1::NodeType), the tags (sorted and unique, as the server keeps them) and
  // the lock (explicit edits refuse to move, resize or remove the node).
  std::uint32_t type = 0;
  std::vector<std::string> tags;
  bool locked = false;
  bool operator==(const ReplicaNode&) const = default;
};

struct PresenceInfo {
  std::string user;
  std::vector<std::uint64_t> selected_nodes;
  std::vector<LinkPair> selected_branches;
  std::string color;  // "#rrggbb"
  std::uint32_t sessions = 0;
};

struct CommentInfo {
  std::string id;
  std::string author;
  std::string text;
  bool resolved = false;
  std::optional<std::uint64_t> node;   // anchored to a node
  std::optional<LinkPair> branch;      // or to a branch; neither: the document
  double x = 0, y = 0, z = 0;          // the anchor's position
  std::int64_t create_time_ms = 0;
  std::int64_t update_time_ms = 0;
  std::uint64_t revision = 0;
};

// The replicated document.
struct ReplicaData {
  std::string id;
  std::string name;
  std::string mesh;  // attached mesh id, empty when none
  std::uint64_t revision = 0;
  std::uint64_t next_id = 0;
  // The skeleton's header (v1::Skeleton.header: the imported file's comment
  // lines), as of the last snapshot.
  std::string header;
  bool has_snapshot = false;  // false until the first snapshot arrived
  std::unordered_map<std::uint64_t, ReplicaNode> nodes;
  // Neighbours of every node (an entry for each node, possibly empty).
  std::unordered_map<std::uint64_t, std::vector<std::uint64_t>> adjacency;
  std::size_t link_count = 0;
  std::map<std::string, CommentInfo> comments;  // by id
  std::vector<PresenceInfo> presence;

  // The links, sorted.
  std::vector<LinkPair> SortedLinks() const;
};

// What happened to the replica, for callbacks and the polled queue.
struct ReplicaEvent {
  enum class Kind {
    kSnapshot,    // the whole document was replaced (initial or resync)
    kChange,      // one committed revision was applied
    kPresence,    // who is watching and their selections
    kComment,     // a comment was added, edited, resolved, reopened or deleted
    kReview,      // a user marked nodes reviewed or cleared marks (no revision)
    kConnection,  // the feed connected or was lost (see connected, message)
  };
  Kind kind = Kind::kChange;
  std::uint64_t revision = 0;
  // kSnapshot: true when the server resent the document (the watcher fell
  // behind, or the replica resubscribed after a gap it could not resume).
  bool resync = false;
  // kChange.
  std::string author;
  std::string op;
  std::int64_t time_ms = 0;
  std::vector<std::pair<std::uint64_t, ReplicaNode>> added_nodes;
  std::vector<std::uint64_t> removed_nodes;
  std::vector<std::pair<std::uint64_t, ReplicaNode>> changed_nodes;  // values after
  std::vector<LinkPair> added_links;
  std::vector<LinkPair> removed_links;
  // kPresence.
  std::vector<PresenceInfo> presence;
  // kComment: "ADDED", "EDITED", "RESOLVED", "REOPENED" or "DELETED", by `user`.
  std::string comment_kind;
  CommentInfo comment;
  // kComment and kReview: who.
  std::string user;
  // kReview: "MARKED" or "CLEARED", and the nodes whose mark changed.
  std::string review_kind;
  std::vector<std::uint64_t> review_nodes;
  // kConnection.
  bool connected = false;
  std::string message;
};

class ReplicaState {
 public:
  enum class Outcome {
    kApplied,       // the state changed (or the event was informative only)
    kIgnored,       // a change already contained in the state
    kGap,           // a change that does not follow the last revision; not applied
    kInconsistent,  // the delta did not fit; resubscribe from revision 0
  };

  // Applies one event; appends what changed to *events.
  Outcome Feed(const v1::WatchEvent& event, std::vector<ReplicaEvent>* events);

  const ReplicaData& data() const { return data_; }
  // Forgets the snapshot so that the next subscription asks for a new one.
  void Invalidate() { data_.has_snapshot = false; }
  // The revision to resume from: the last one applied, or 0 without a snapshot.
  std::uint64_t ResumeRevision() const { return data_.has_snapshot ? data_.revision : 0; }

 private:
  Outcome ApplyChange(const v1::Change& change, std::vector<ReplicaEvent>* events);
  bool AddLink(std::uint64_t a, std::uint64_t b);
  bool RemoveLink(std::uint64_t a, std::uint64_t b);

  ReplicaData data_;
  // Heartbeats that said the document is ahead of the replica, in a row. One
  // can race a change that is on its way; two in a row mean a change was lost.
  int heartbeats_ahead_ = 0;
};

// Conversions of the proto's messages to the plain types.
ReplicaNode ToReplicaNode(const v1::Node& node);
PresenceInfo ToPresenceInfo(const v1::Presence& presence);
CommentInfo ToCommentInfo(const v1::Comment& comment);

}  // namespace skeletonlab::client
