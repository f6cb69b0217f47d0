// DocumentComments: the comments on one document and their rules. A comment is
// anchored to a node (it follows the node, and keeps the node's last position
// when the node goes), to a branch, or to nothing; its author edits its text;
// anyone who may comment resolves and reopens it; its author or the document's
// owner deletes it. The store keeps each comment as its serialized v1::Comment.
//
// Thread-safety: none. DocumentState guards it (changes under its command
// sequence and its exclusive state lock, reads under the shared lock), and
// writes the store and publishes the events.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "skeletonlab/edit/edit.h"
#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/status.h"
#include "skeletonlab/v1/collaboration.pb.h"

namespace skeletonlab::server {

class DocumentComments {
 public:
  // Takes one stored comment (Store::LoadDocument's comments). DATA_LOSS
  // when unreadable.
  Status Load(const std::string& id, const std::string& blob);

  // The checks a new comment's request passes before anything is locked:
  // INVALID_ARGUMENT for an empty text (EMPTY_TEXT) or one over 10000
  // characters (TOO_LONG).
  static Status CheckNew(const ::skeletonlab::v1::AddCommentRequest& r);
  // Adds `user`'s comment on `s` at `revision` (the request passed CheckNew).
  // NOT_FOUND for an unknown node (UNKNOWN_NODE) or branch (UNKNOWN_BRANCH).
  StatusOr<::skeletonlab::v1::Comment> Add(const std::string& user,
                                           const ::skeletonlab::v1::AddCommentRequest& r,
                                           const Skeleton& s, std::uint64_t revision,
                                           std::int64_t now_ms);
  // Sets the text (`user` must be the author) and/or resolves or reopens the
  // comment, at `revision`; *kind receives the event's kind (EDITED, RESOLVED,
  // REOPENED). NOT_FOUND (UNKNOWN_COMMENT); PERMISSION_DENIED; INVALID_ARGUMENT
  // (EMPTY_TEXT). Nothing changes on error.
  StatusOr<::skeletonlab::v1::Comment> Update(const std::string& user, const std::string& id,
                                              const std::optional<std::string>& text,
                                              std::optional<bool> resolved, std::uint64_t revision,
                                              std::int64_t now_ms,
                                              ::skeletonlab::v1::CommentEvent::Kind* kind);
  // Deletes the comment (`user` must be its author or `owner`) and returns it.
  // NOT_FOUND (UNKNOWN_COMMENT); PERMISSION_DENIED.
  StatusOr<::skeletonlab::v1::Comment> Delete(const std::string& user, const std::string& id,
                                              const std::string& owner);

  // Where a comment anchored to a node goes: the node's position, and whether
  // the node is gone (the comment is then orphaned, and keeps the node's last
  // position; an undo that brings the node back anchors it again).
  struct Anchoring {
    std::string id;
    Vec3 position;
    bool orphaned = false;
  };
  // The comments anchored to a node that `edit` moves, removes or brings
  // back: O(comments + size of the edit); nothing when there are no comments.
  std::vector<Anchoring> Moved(const Edit& edit) const;
  // Applies them (comments deleted since are skipped); returns the rows to
  // store (id, blob).
  std::vector<std::pair<std::string, std::string>> Move(const std::vector<Anchoring>& moved);

  // A branch comment follows its branch, not one link: when an edit removes
  // the link that names it (resample, midpoint, partial removals), the
  // branch is found again by its ends, else through any link left between
  // its surviving nodes, and takes that branch's name; when nothing of it is
  // left the comment is orphaned (keeping its name and position), and an
  // edit that brings its link back anchors it again. Two steps around a
  // commit: BranchesTouched against the skeleton before (O(comments + edit)
  // plus the touched branches), Follow against the skeleton after.
  struct BranchFollow {
    std::string id;
    std::vector<NodeId> old_nodes;  // the branch before the edit, in order
  };
  std::vector<BranchFollow> BranchesTouched(const Edit& edit, const Skeleton& before) const;
  std::vector<std::pair<std::string, std::string>> Follow(const std::vector<BranchFollow>& touched,
                                                          const Skeleton& after);

  // By creation time, then id; resolved ones only with `include_resolved`.
  std::vector<::skeletonlab::v1::Comment> List(bool include_resolved) const;
  // Every comment, by id.
  const std::map<std::string, ::skeletonlab::v1::Comment>& all() const { return comments_; }

  // What the store keeps of a comment.
  static std::string Blob(const ::skeletonlab::v1::Comment& c) { return c.SerializeAsString(); }

 private:
  std::map<std::string, ::skeletonlab::v1::Comment> comments_;
  std::uint64_t next_ = 1;  // the number of the next comment's id ("c<next>")
};

}  // namespace skeletonlab::server
