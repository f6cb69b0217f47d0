// DocumentReviews: every user's review marks on one document
// (docs/architecture.md, "Reviewing as a team").
//
// A mark says "this user reviewed this node at revision R, at time T". It goes
// stale when a later revision changes the node: its position, radius, type or
// tags, its links, or removes it. A stale mark keeps the first revision that
// changed the node and that revision's author, so the status can say who
// changed what since the review. Changes of flags only (lock, articulation)
// leave marks fresh: they do not change what was reviewed. Marking again
// replaces a user's mark with a fresh one; clearing removes it.
//
// Marks are annotations: marking makes no revision (a reviewer never breaks
// an editor's expected_revision). Each user's marks are stored as one blob
// (StoredReviews, records.proto), written when the user marks or clears, and
// in the same transaction as a commit that makes some of them stale.
//
// Coverage of a user: the fraction of the current nodes that carry a fresh
// mark of theirs. The team's ("any"): the fraction with a fresh mark of
// anyone. Both 0 for a document without nodes.
//
// Thread-safety: none. DocumentState guards it as it guards DocumentComments.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "skeletonlab/edit/edit.h"
#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/status.h"

namespace skeletonlab::server {

struct ReviewMark {
  std::uint64_t revision = 0;  // the revision the node was reviewed at
  std::int64_t time_ms = 0;
  // The first later revision that changed the node, and its author; 0 while
  // the mark is fresh.
  std::uint64_t stale_revision = 0;
  std::string stale_by;
  bool fresh() const { return stale_revision == 0; }
  friend bool operator==(const ReviewMark&, const ReviewMark&) = default;
};

using UserMarks = std::map<NodeId, ReviewMark>;

struct ReviewCoverage {
  std::string user;
  std::uint64_t fresh = 0;
  std::uint64_t stale = 0;
  double coverage = 0;
};

// Stale marks of one user, changed by one author at one revision.
struct StaleGroup {
  std::string user;
  std::vector<NodeId> nodes;  // increasing
  std::string changed_by;
  std::uint64_t revision = 0;
};

struct ReviewSummary {
  std::uint64_t nodes = 0;
  std::vector<ReviewCoverage> users;  // by name
  std::uint64_t any_fresh = 0;
  double any = 0;
  std::vector<StaleGroup> stale;  // by user, revision, author
};

class DocumentReviews {
 public:
  // Takes one user's stored marks (Store::LoadDocument's reviews). DATA_LOSS
  // when unreadable.
  Status Load(const std::string& user, const std::string& blob);

  // `user`'s marks with `nodes` (they exist) marked reviewed at `revision`,
  // into *after (nothing changes here: store them, then Adopt). Returns the
  // nodes whose mark changes (new, stale before, or of an older revision).
  std::vector<NodeId> Mark(const std::string& user, std::span<const NodeId> nodes,
                           std::uint64_t revision, std::int64_t now_ms, UserMarks* after) const;
  // `user`'s marks without those on `nodes` (every mark when `all`), into
  // *after. Returns the nodes that had a mark.
  std::vector<NodeId> Clear(const std::string& user, std::span<const NodeId> nodes, bool all,
                            UserMarks* after) const;

  // The marks a commit of `edit` at `revision` by `author` makes stale: the
  // affected users' marks as they will be (apply with Adopt once the commit
  // is durable). Empty when it makes none stale; O(edit) when nobody has marks
  // on the nodes it changes.
  std::map<std::string, UserMarks> Staled(const Edit& edit, std::uint64_t revision,
                                          const std::string& author) const;
  // Takes users' marks as computed by Mark, Clear or Staled (an empty map
  // removes the user).
  void Adopt(std::map<std::string, UserMarks> marks);

  // Coverage and stale marks against the skeleton `s`.
  ReviewSummary Summary(const Skeleton& s) const;
  // The nodes of `candidates` without a fresh mark of `user`, or, when `user`
  // is nullopt, without a fresh mark of anyone. In the order given.
  std::vector<NodeId> Uncovered(std::span<const NodeId> candidates,
                                const std::optional<std::string>& user) const;

  const std::map<std::string, UserMarks>& all() const { return marks_; }
  bool empty() const { return marks_.empty(); }

  // What the store keeps of one user's marks (empty: the user has none).
  static std::string Blob(const UserMarks& marks);
  std::string BlobOf(const std::string& user) const;

 private:
  std::map<std::string, UserMarks> marks_;  // users without marks are absent
};

}  // namespace skeletonlab::server
