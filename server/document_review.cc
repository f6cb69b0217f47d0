// DocumentState's review marks: marking, clearing, the status and the next
// unreviewed branch (document_reviews.h holds the rules).
#include <algorithm>

#include "convert/convert.h"
#include "document_state.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/ops/common.h"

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
      SKL_RETURN_IF_ERROR(shared_->store->PutReviews(id_, user, DocumentReviews::Blob(after)));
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

v1::ReviewStatus DocumentState::ReviewStatusNow() const {
  std::shared_lock lock(state_mu_);
  v1::ReviewStatus out;
  out.set_document(id_);
  out.set_revision(doc_.revision());
  ToProto(reviews_.Summary(doc_.skeleton()), &out);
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
    std::vector<NodeId> open = reviews_.Uncovered(nodes, who);
    // A looping branch or ring lists its first node twice.
    std::vector<NodeId> seen;
    open.erase(std::remove_if(open.begin(), open.end(),
                              [&](NodeId n) {
                                if (std::find(seen.begin(), seen.end(), n) != seen.end())
                                  return true;
                                seen.push_back(n);
                                return false;
                              }),
               open.end());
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

}  // namespace skeletonlab::server
