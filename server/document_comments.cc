#include "document_comments.h"

#include <algorithm>
#include <cstdlib>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "convert/convert.h"
#include "convert/text.h"
#include "skeletonlab/graph/topology.h"

namespace skeletonlab::server {

Status DocumentComments::Load(const std::string& id, const std::string& blob) {
  v1::Comment c;
  if (!ParseStored(blob, &c))
    return Status(StatusCode::kDataLoss, "a stored comment is unreadable");
  if (id.size() > 1)
    next_ = std::max<std::uint64_t>(next_, std::strtoull(id.c_str() + 1, nullptr, 10) + 1);
  comments_[id] = std::move(c);
  return Status::Ok();
}

namespace {

// The rules of a comment's text, for a new comment and an edited one.
Status CheckText(const std::string& text) {
  if (text.empty())
    return Status::InvalidArgument("a comment needs text").WithReason("EMPTY_TEXT");
  if (text.size() > 10000)
    return Status::InvalidArgument("a comment holds at most 10000 characters")
        .WithReason("TOO_LONG");
  return Status::Ok();
}

}  // namespace

Status DocumentComments::CheckNew(const v1::AddCommentRequest& r) { return CheckText(r.text()); }

StatusOr<v1::Comment> DocumentComments::Add(const std::string& user, const v1::AddCommentRequest& r,
                                            const Skeleton& s, std::uint64_t revision,
                                            std::int64_t now_ms) {
  v1::Comment c;
  if (!r.reply_to().empty()) {
    // A reply joins its thread (the first comment of the one it answers) and
    // takes the thread's anchor.
    auto parent = comments_.find(r.reply_to());
    if (parent == comments_.end())
      return Status::NotFound("no comment " + r.reply_to() + " to reply to")
          .WithReason("UNKNOWN_COMMENT");
    if (r.has_node() || r.has_branch())
      return Status::InvalidArgument("a reply takes the anchor of its thread: give no node or "
                                     "branch with reply_to")
          .WithReason("ANCHORED_REPLY");
    const std::string root =
        parent->second.reply_to().empty() ? parent->first : parent->second.reply_to();
    const v1::Comment& thread = comments_.at(root);
    if (thread.has_node()) c.set_node(thread.node());
    if (thread.has_branch()) *c.mutable_branch() = thread.branch();
    *c.mutable_position() = thread.position();
    c.set_orphaned(thread.orphaned());
    c.set_reply_to(root);
  } else if (r.has_node()) {
    const Node* n = s.Find(NodeId{r.node()});
    if (n == nullptr)
      return Status::NotFound("unknown node " + std::to_string(r.node()))
          .WithReason("UNKNOWN_NODE")
          .WithNodes({NodeId{r.node()}});
    c.set_node(r.node());
    ToProto(n->position, c.mutable_position());
  } else if (r.has_branch()) {
    // Any link of the branch or its two ends; the comment keeps the branch's
    // canonical name (its reference link).
    NodeId a{r.branch().a()}, b{r.branch().b()};
    if (a == b || !s.Contains(a) || !s.Contains(b))
      return Status::NotFound("no branch " + std::to_string(r.branch().a()) + "-" +
                              std::to_string(r.branch().b()))
          .WithReason("UNKNOWN_BRANCH")
          .WithNodes({a, b});
    SKL_ASSIGN_OR_RETURN(Branch branch, BranchByName(s, MakeLink(a, b)));
    const Link ref = branch.Reference();
    ToProto(ref, c.mutable_branch());
    ToProto(0.5 * (s.Get(ref.a).position + s.Get(ref.b).position), c.mutable_position());
  }
  c.set_id("c" + std::to_string(next_++));
  c.set_author(user);
  c.set_text(r.text());
  c.set_create_time_ms(now_ms);
  c.set_update_time_ms(now_ms);
  c.set_revision(revision);
  comments_[c.id()] = c;
  return c;
}

StatusOr<v1::Comment> DocumentComments::Update(const std::string& user, const std::string& id,
                                               const std::optional<std::string>& text,
                                               std::optional<bool> resolved, std::uint64_t revision,
                                               std::int64_t now_ms, v1::CommentEvent::Kind* kind) {
  auto it = comments_.find(id);
  if (it == comments_.end())
    return Status::NotFound("no comment " + id).WithReason("UNKNOWN_COMMENT");
  if (text) {
    if (it->second.author() != user)
      return Status::PermissionDenied("only " + it->second.author() +
                                      ", its author, can edit the text of comment " + id)
          .WithReason("NOT_AUTHOR");
    SKL_RETURN_IF_ERROR(CheckText(*text));
    it->second.set_text(*text);
  }
  *kind = v1::CommentEvent::EDITED;
  if (resolved) {
    it->second.set_resolved(*resolved);
    *kind = *resolved ? v1::CommentEvent::RESOLVED : v1::CommentEvent::REOPENED;
    // Who resolved it and when; reopening clears both.
    it->second.set_resolved_by(*resolved ? user : std::string());
    it->second.set_resolved_time_ms(*resolved ? now_ms : 0);
  }
  it->second.set_update_time_ms(now_ms);
  it->second.set_revision(revision);
  return it->second;
}

StatusOr<v1::Comment> DocumentComments::Delete(const std::string& user, const std::string& id,
                                               const std::string& owner) {
  auto it = comments_.find(id);
  if (it == comments_.end())
    return Status::NotFound("no comment " + id).WithReason("UNKNOWN_COMMENT");
  if (it->second.author() != user && user != owner)
    return Status::PermissionDenied("only " + it->second.author() +
                                    ", its author, or the document's owner can delete comment " +
                                    id)
        .WithReason("NOT_AUTHOR");
  for (const auto& [other, c] : comments_)
    if (c.reply_to() == id)
      return Status::FailedPrecondition("comment " + id + " has replies (" + other +
                                        "): delete them first")
          .WithReason("HAS_REPLIES");
  v1::Comment c = std::move(it->second);
  comments_.erase(it);
  return c;
}

std::vector<DocumentComments::Anchoring> DocumentComments::Moved(const Edit& edit) const {
  std::vector<Anchoring> out;
  if (comments_.empty()) return out;
  std::unordered_map<NodeId, std::pair<Vec3, bool>> moved;  // position, gone
  for (const Node& n : edit.removed_nodes) moved[n.id] = {n.position, true};
  for (const Node& n : edit.added_nodes) moved[n.id] = {n.position, false};
  for (const NodeChange& c : edit.changed_nodes) moved[c.after.id] = {c.after.position, false};
  for (const auto& [cid, c] : comments_) {
    if (!c.has_node()) continue;
    auto it = moved.find(NodeId{c.node()});
    if (it != moved.end()) out.push_back({cid, it->second.first, it->second.second});
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> DocumentComments::Move(
    const std::vector<Anchoring>& moved) {
  std::vector<std::pair<std::string, std::string>> rows;
  for (const Anchoring& m : moved) {
    auto it = comments_.find(m.id);
    if (it == comments_.end()) continue;
    ToProto(m.position, it->second.mutable_position());
    it->second.set_orphaned(m.orphaned);
    rows.emplace_back(m.id, Blob(it->second));
  }
  return rows;
}

std::vector<DocumentComments::BranchFollow> DocumentComments::BranchesTouched(
    const Edit& edit, const Skeleton& before) const {
  std::vector<BranchFollow> out;
  if (comments_.empty() || (edit.removed_links.empty() && edit.added_links.empty())) return out;
  std::unordered_set<Link, LinkHash> removed(edit.removed_links.begin(), edit.removed_links.end());
  std::unordered_set<Link, LinkHash> added(edit.added_links.begin(), edit.added_links.end());
  for (const auto& [cid, c] : comments_) {
    if (!c.has_branch() || (c.branch().a() == 0 && c.branch().b() == 0)) continue;
    const Link ref = MakeLink(NodeId{c.branch().a()}, NodeId{c.branch().b()});
    if (c.orphaned()) {
      if (added.count(ref)) out.push_back({cid, {}});  // its link is back
      continue;
    }
    if (!removed.count(ref) || !before.HasLink(ref.a, ref.b)) continue;
    StatusOr<Branch> b = BranchOf(before, ref);
    if (b.ok()) out.push_back({cid, b->nodes});
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> DocumentComments::Follow(
    const std::vector<BranchFollow>& touched, const Skeleton& after) {
  std::vector<std::pair<std::string, std::string>> rows;
  for (const BranchFollow& f : touched) {
    auto it = comments_.find(f.id);
    if (it == comments_.end()) continue;
    v1::Comment& c = it->second;
    const Link ref = MakeLink(NodeId{c.branch().a()}, NodeId{c.branch().b()});
    std::optional<Branch> found;
    if (f.old_nodes.empty()) {
      // An orphan whose link came back.
      if (StatusOr<Branch> b = BranchOf(after, ref); b.ok()) found = std::move(b).value();
    } else {
      const NodeId front = f.old_nodes.front(), back = f.old_nodes.back();
      if (after.Contains(front) && after.Contains(back) && front != back) {
        StatusOr<Branch> b = BranchByName(after, MakeLink(front, back));
        if (b.ok()) found = std::move(b).value();
      }
      // An end is gone (or the ends are no longer one branch): any link left
      // between consecutive nodes of the old branch.
      for (std::size_t i = 0; !found && i + 1 < f.old_nodes.size(); ++i)
        if (StatusOr<Branch> b = BranchOf(after, f.old_nodes[i], f.old_nodes[i + 1]); b.ok())
          found = std::move(b).value();
    }
    if (found) {
      const Link now = found->Reference();
      ToProto(now, c.mutable_branch());
      ToProto(0.5 * (after.Get(now.a).position + after.Get(now.b).position), c.mutable_position());
      c.set_orphaned(false);
    } else {
      c.set_orphaned(true);
    }
    // Replies carry their thread's anchor.
    for (auto& [rid, r] : comments_)
      if (r.reply_to() == f.id) {
        *r.mutable_branch() = c.branch();
        *r.mutable_position() = c.position();
        r.set_orphaned(c.orphaned());
        rows.emplace_back(rid, Blob(r));
      }
    rows.emplace_back(f.id, Blob(c));
  }
  return rows;
}

std::vector<v1::Comment> DocumentComments::List(bool include_resolved) const {
  std::vector<v1::Comment> out;
  for (const auto& [id, c] : comments_)
    if (include_resolved || !c.resolved()) out.push_back(c);
  std::sort(out.begin(), out.end(), [](const v1::Comment& a, const v1::Comment& b) {
    return a.create_time_ms() < b.create_time_ms() ||
           (a.create_time_ms() == b.create_time_ms() && a.id() < b.id());
  });
  return out;
}

}  // namespace skeletonlab::server
