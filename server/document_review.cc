// DocumentState's review marks: marking, clearing, the status and the next
// unreviewed branch (document_reviews.h holds the rules).
#include <algorithm>
#include <cstdlib>
#include <map>

#include "convert/convert.h"
#include "convert/formats.h"
#include "document_state.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/ops/common.h"
#include "skeletonlab/text/counted.h"

namespace skeletonlab::server {
namespace {

void ToProto(const ReviewSummary& s, v1::ReviewStatus* out) {
  out->set_nodes(s.nodes);
  for (const ReviewCoverage& c : s.users) {
    v1::ReviewCoverage* p = out->add_users();
    p->set_user(c.user);
    p->set_fresh(c.fresh);
    p->set_stale(c.stale);
    p->set_coverage(c.coverage);
  }
  out->set_any_fresh(s.any_fresh);
  out->set_any(s.any);
  for (const StaleGroup& g : s.stale) {
    v1::StaleReviews* p = out->add_stale();
    p->set_user(g.user);
    for (NodeId n : g.nodes) p->add_nodes(Value(n));
    p->set_changed_by(g.changed_by);
    p->set_revision(g.revision);
  }
}

}  // namespace

namespace {

// The nodes a review request names. Marking needs existing nodes; clearing
// also takes the ids of nodes that are gone (their marks are stale).
StatusOr<std::vector<NodeId>> ReviewTarget(const Skeleton& s, const v1::ReviewRequest& r,
                                           bool clear) {
  const int targets = (r.nodes_size() > 0) + r.has_branch() + r.all();
  if (targets == 0)
    return Status::InvalidArgument("name what to " + std::string(clear ? "clear" : "mark") +
                                   ": nodes, a branch, or all")
        .WithReason("NO_TARGET");
  if (targets > 1)
    return Status::InvalidArgument("name one target: nodes, a branch, or all, not several")
        .WithReason("SEVERAL_TARGETS");
  std::vector<NodeId> nodes;
  if (r.all()) {
    nodes = s.SortedIds();
  } else if (r.has_branch()) {
    SKL_ASSIGN_OR_RETURN(Link name, FromProto(r.branch()));
    SKL_ASSIGN_OR_RETURN(Branch b, ops::RequireBranch(s, name));
    nodes = b.nodes;
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  } else {
    for (std::uint64_t id : r.nodes()) nodes.push_back(NodeId{id});
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    if (!clear) {
      std::vector<NodeId> missing;
      for (NodeId n : nodes)
        if (!s.Contains(n)) missing.push_back(n);
      if (!missing.empty())
        return Status::NotFound(std::string(missing.size() == 1 ? "no node " : "no nodes ") +
                                ops::JoinIds(missing))
            .WithReason("UNKNOWN_NODE")
            .WithNodes(missing);
    }
  }
  return nodes;
}

}  // namespace

StatusOr<v1::ReviewStatus> DocumentState::Review(const std::string& user,
                                                 const v1::ReviewRequest& r, bool clear) {
  std::vector<NodeId> changed;
  std::uint64_t revision = 0;
  std::int64_t now = NowMs();
  {
    std::lock_guard seq(command_mu_);  // reviews_ changes only under it
    UserMarks after;
    {
      std::shared_lock lock(state_mu_);
      SKL_ASSIGN_OR_RETURN(std::vector<NodeId> nodes, ReviewTarget(doc_.skeleton(), r, clear));
      revision = doc_.revision();
      changed = clear ? reviews_.Clear(user, nodes, r.all(), &after)
                      : reviews_.Mark(user, nodes, revision, now, &after);
    }
    if (!changed.empty()) {
      // Stored first: memory follows only what is durable.
      std::string what = Counted(changed.size(), "node", "nodes");
      if (r.has_branch())
        what += " of branch " + std::to_string(r.branch().a()) + "-" + std::to_string(r.branch().b());
      else if (r.all())
        what += clear ? " (every mark)" : " (every node)";
      SKL_RETURN_IF_ERROR(shared_->store->PutAnnotations(
          id_, {{.kind = AnnotationRow::Kind::kReview,
                 .key = user,
                 .state = DocumentReviews::Blob(after),
                 .revision = revision,
                 .time_ms = now,
                 .user = user,
                 .op = clear ? "clear-review" : "review",
                 .summary = std::move(what),
                 .nodes = changed.size()}}, lease_epoch_));
      std::map<std::string, UserMarks> adopt;
      adopt.emplace(user, std::move(after));
      std::unique_lock lock(state_mu_);
      reviews_.Adopt(std::move(adopt));
    }
  }
  if (!changed.empty()) {
    auto e = std::make_shared<v1::WatchEvent>();
    v1::ReviewEvent* ev = e->mutable_review();
    ev->set_kind(clear ? v1::ReviewEvent::CLEARED : v1::ReviewEvent::MARKED);
    ev->set_user(user);
    for (NodeId n : changed) ev->add_nodes(Value(n));
    ev->set_revision(revision);
    ev->set_time_ms(now);
    hub_.Publish(e);
  }
  v1::ReviewStatus out = ReviewStatusNow();
  for (NodeId n : changed) out.add_changed(Value(n));
  return out;
}

v1::ReviewStatus DocumentState::ReviewStatusNow() const { return ReviewStatusNow(false); }

namespace {

// Every user's fresh marks on nodes of `s`.
void AddMarks(const DocumentReviews& reviews, const Skeleton& s, v1::ReviewStatus* out) {
  for (const auto& [user, marks] : reviews.all()) {
    v1::UserReviewMarks* m = nullptr;
    for (const auto& [node, mark] : marks) {
      if (!mark.fresh() || !s.Contains(node)) continue;
      if (m == nullptr) {
        m = out->add_marks();
        m->set_user(user);
      }
      m->add_nodes(Value(node));
    }
  }
}

}  // namespace

v1::ReviewStatus DocumentState::ReviewStatusNow(bool include_marks) const {
  // One lock: the counts and the marks are of the same state.
  std::shared_lock lock(state_mu_);
  v1::ReviewStatus out;
  out.set_document(id_);
  out.set_revision(doc_.revision());
  ToProto(reviews_.Summary(doc_.skeleton()), &out);
  if (include_marks) AddMarks(reviews_, doc_.skeleton(), &out);
  return out;
}

StatusOr<DocumentReviews> DocumentState::ReviewsAt(std::uint64_t revision) const {
  SKL_ASSIGN_OR_RETURN(auto rows,
                       shared_->store->AnnotationsAt(id_, AnnotationRow::Kind::kReview, revision));
  DocumentReviews then;
  for (const AnnotationRow& a : rows) SKL_RETURN_IF_ERROR(then.Load(a.key, a.state));
  return then;
}

StatusOr<v1::ReviewStatus> DocumentState::ReviewStatusAt(std::optional<std::uint64_t> revision,
                                                         bool include_marks) const {
  SKL_ASSIGN_OR_RETURN(std::optional<std::uint64_t> past, PastRevision(revision));
  if (!past) return ReviewStatusNow(include_marks);
  SKL_ASSIGN_OR_RETURN(Skeleton s, SkeletonAt(*past));
  SKL_ASSIGN_OR_RETURN(DocumentReviews then, ReviewsAt(*past));
  v1::ReviewStatus out;
  out.set_document(id_);
  out.set_revision(*past);
  ToProto(then.Summary(s), &out);
  if (include_marks) AddMarks(then, s, &out);
  return out;
}

v1::NextUnreviewedResponse DocumentState::NextUnreviewed(const std::string& user,
                                                         bool team) const {
  std::shared_lock lock(state_mu_);
  const Skeleton& s = doc_.skeleton();
  // Every branch by its canonical reference, then the isolated nodes by id:
  // a stable order that does not depend on how the skeleton was built.
  std::vector<Branch> branches = Branches(s);
  std::sort(branches.begin(), branches.end(),
            [](const Branch& a, const Branch& b) { return a.Reference() < b.Reference(); });
  const std::optional<std::string> who = team ? std::nullopt : std::optional<std::string>(user);
  v1::NextUnreviewedResponse out;
  auto consider = [&](std::span<const NodeId> nodes, const Branch* b) {
    // A looping branch or a ring lists its first node again at its end.
    if (nodes.size() > 1 && nodes.front() == nodes.back()) nodes = nodes.first(nodes.size() - 1);
    std::vector<NodeId> open = reviews_.Uncovered(nodes, who);
    if (open.empty()) return;
    out.set_remaining(out.remaining() + 1);
    if (out.found()) return;
    out.set_found(true);
    if (b != nullptr) ToProto(b->Reference(), out.mutable_branch());
    for (NodeId n : open) out.add_nodes(Value(n));
  };
  for (const Branch& b : branches) consider(b.nodes, &b);
  for (NodeId n : s.SortedIds())
    if (s.Degree(n) == 0) consider(std::span<const NodeId>(&n, 1), nullptr);
  return out;
}

StatusOr<std::vector<DocumentReview>> DocumentState::ReviewMarks(
    std::optional<std::uint64_t> revision) const {
  SKL_ASSIGN_OR_RETURN(std::optional<std::uint64_t> past, PastRevision(revision));
  std::optional<DocumentReviews> then;
  if (past) {
    SKL_ASSIGN_OR_RETURN(then, ReviewsAt(*past));
  }
  std::shared_lock lock(state_mu_);
  std::vector<DocumentReview> out;
  for (const auto& [user, marks] : (then ? *then : reviews_).all())
    for (const auto& [node, m] : marks)
      out.push_back({user, node, m.revision, m.time_ms, m.stale_revision, m.stale_by});
  return out;
}

namespace {

void AddRepair(ImportReport* report, std::string kind, std::size_t count, std::string message,
               std::vector<NodeId> nodes = {}) {
  if (count == 0 || report == nullptr) return;
  Repair r;
  r.kind = std::move(kind);
  r.count = count;
  r.message = std::move(message);
  if (nodes.size() > Repair::kMaxExamples) nodes.resize(Repair::kMaxExamples);
  r.nodes = std::move(nodes);
  report->repairs.push_back(std::move(r));
}

}  // namespace

Status DocumentState::ImportAnnotations(const std::string& user, const DocumentExtras& extras,
                                        ImportReport* report) {
  std::lock_guard seq(command_mu_);
  const Skeleton& s = doc_.skeleton();  // only this sequence changes it
  // Comments keep their ids, so that threads stay threads.
  std::map<std::uint64_t, v1::Comment> comments;
  std::size_t dropped = 0, orphaned = 0, unthreaded = 0;
  std::uint64_t next_free = 1;
  for (const DocumentComment& d : extras.comments) next_free = std::max(next_free, d.id + 1);
  for (const DocumentComment& d : extras.comments) {
    if (d.text.empty() || d.text.size() > 10000) {
      ++dropped;
      continue;
    }
    DocumentComment k = d;
    if (k.id == 0 || comments.count(k.id)) k.id = next_free++;
    v1::Comment c = CommentFromCore(k);
    if (c.author().empty()) c.set_author(user);
    c.set_revision(0);  // the new document's history starts here
    const bool was_orphaned = c.orphaned();
    if (k.anchor == DocumentComment::Anchor::kNode) {
      const Node* n = s.Find(k.node);
      c.set_orphaned(n == nullptr);
      if (n != nullptr) ToProto(n->position, c.mutable_position());
    } else if (k.anchor == DocumentComment::Anchor::kBranch) {
      StatusOr<Branch> b = s.Contains(k.branch.a) && s.Contains(k.branch.b)
                               ? BranchByName(s, k.branch)
                               : StatusOr<Branch>(Status::NotFound("gone"));
      c.set_orphaned(!b.ok());
      if (b.ok()) ToProto(b->Reference(), c.mutable_branch());
    }
    if (c.orphaned() && !was_orphaned) ++orphaned;
    comments.emplace(k.id, std::move(c));
  }
  // Replies whose thread is not in the file become threads of their own.
  for (auto& [id, c] : comments) {
    if (c.reply_to().empty()) continue;
    std::uint64_t root = std::strtoull(c.reply_to().c_str() + 1, nullptr, 10);
    auto it = comments.find(root);
    if (it == comments.end() || !it->second.reply_to().empty()) {
      c.clear_reply_to();
      ++unthreaded;
    }
  }
  // Review marks: a fresh mark is fresh at the new document's first
  // revision (fresh marks of nodes that are not here are reported); a stale
  // one keeps who changed the node and that revision's number in the source.
  std::map<std::string, UserMarks> marks;
  std::vector<NodeId> missing;
  std::size_t marks_dropped = 0;
  for (const DocumentReview& r : extras.reviews) {
    // A stale mark may name a node the source removed (its removal is what
    // made it stale): it stays, as it was. A fresh one must find its node.
    if (r.stale_revision == 0 && !s.Contains(r.node)) {
      missing.push_back(r.node);
      ++marks_dropped;
      continue;
    }
    ReviewMark m;
    m.revision = 0;
    m.time_ms = r.time_ms;
    m.stale_revision = r.stale_revision;
    m.stale_by = r.stale_revision ? r.stale_by : std::string();
    marks[r.user][r.node] = m;
  }
  // Journaled at the import's revision, unlisted: the import is the event.
  std::vector<AnnotationRow> rows;
  const std::int64_t now = NowMs();
  for (const auto& [id, c] : comments)
    rows.push_back({.kind = AnnotationRow::Kind::kComment,
                    .key = c.id(),
                    .state = DocumentComments::Blob(c),
                    .revision = doc_.revision(),
                    .time_ms = now,
                    .user = user});
  for (const auto& [u, m] : marks)
    rows.push_back({.kind = AnnotationRow::Kind::kReview,
                    .key = u,
                    .state = DocumentReviews::Blob(m),
                    .revision = doc_.revision(),
                    .time_ms = now,
                    .user = user});
  SKL_RETURN_IF_ERROR(shared_->store->PutAnnotations(id_, rows, lease_epoch_));
  {
    std::unique_lock lock(state_mu_);
    for (const auto& [id, c] : comments)
      SKL_RETURN_IF_ERROR(comments_.Load(c.id(), DocumentComments::Blob(c)));
    reviews_.Adopt(std::move(marks));
  }
  AddRepair(report, "COMMENTS_DROPPED", dropped,
            "comments without text or over 10000 characters, not imported");
  AddRepair(report, "COMMENTS_ORPHANED", orphaned,
            "comments whose node or branch is not in the file, kept as orphaned");
  AddRepair(report, "REPLIES_UNTHREADED", unthreaded,
            "replies whose thread is not in the file, kept as threads of their own");
  std::sort(missing.begin(), missing.end());
  missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
  AddRepair(report, "REVIEWS_DROPPED", marks_dropped,
            "fresh review marks of nodes that are not in the file, not imported", missing);
  return Status::Ok();
}

}  // namespace skeletonlab::server
