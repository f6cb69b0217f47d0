// DocumentState, the side its users see live: selections and presence (who
// is watching, with what selected), and the watch streams (the first snapshot,
// resuming from the recent changes, heartbeats). Commits publish their changes
// from document_state.cc.
#include <functional>
#include <map>
#include <string>

#include "convert/convert.h"
#include "document_state.h"
#include "store/record_codec.h"

namespace skeletonlab::server {
namespace {

// A stable colour per user name.
std::string ColorOf(const std::string& user) {
  static const char* kPalette[] = {"#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4",
                                   "#42d4f4", "#f032e6", "#bfef45", "#469990", "#9a6324"};
  std::size_t h = std::hash<std::string>{}(user);
  return kPalette[h % (sizeof kPalette / sizeof *kPalette)];
}

// The core's request for an API one: INVALID_ARGUMENT for several targets
// (SEVERAL_TARGETS), a malformed branch, or an unknown kind (BAD_KIND).
StatusOr<SelectionRequest> SelectionRequestOf(const v1::SetSelectionRequest& r) {
  SelectionRequest req;
  switch (r.mode()) {
    case v1::SetSelectionRequest::ADD: req.mode = SelectMode::kAdd; break;
    case v1::SetSelectionRequest::REMOVE: req.mode = SelectMode::kRemove; break;
    case v1::SetSelectionRequest::TOGGLE: req.mode = SelectMode::kToggle; break;
    default: req.mode = SelectMode::kReplace; break;
  }
  int targets = (r.nodes_size() > 0) + (r.branches_size() > 0) +
                (r.kind() != v1::NODE_KIND_UNSPECIFIED) + r.all() + r.all_branches() + r.none() +
                r.has_type() + !r.tag().empty();
  if (targets > 1)
    return Status::InvalidArgument(
               "a selection request names one target: nodes, branches, a kind, a type, a tag, "
               "all, all branches or none")
        .WithReason("SEVERAL_TARGETS");
  if (r.none() || targets == 0) {
    req.target = SelectTarget::kNone;
  } else if (r.nodes_size() > 0) {
    req.target = SelectTarget::kNodes;
    for (auto n : r.nodes()) req.nodes.push_back(NodeId{n});
  } else if (r.branches_size() > 0) {
    req.target = r.branch_nodes() ? SelectTarget::kBranchNodes : SelectTarget::kBranches;
    for (const auto& l : r.branches()) {
      SKL_ASSIGN_OR_RETURN(Link link, FromProto(l));
      req.branches.push_back(link);
    }
  } else if (r.kind() != v1::NODE_KIND_UNSPECIFIED) {
    req.target = SelectTarget::kKind;
    switch (r.kind()) {
      case v1::NODE_KIND_LEAF: req.kind = SelectKind::kLeaf; break;
      case v1::NODE_KIND_JOINT: req.kind = SelectKind::kJoint; break;
      case v1::NODE_KIND_BRANCHING: req.kind = SelectKind::kBranching; break;
      case v1::NODE_KIND_ARTICULATION: req.kind = SelectKind::kArticulation; break;
      case v1::NODE_KIND_ISOLATED: req.kind = SelectKind::kIsolated; break;
      default: return Status::InvalidArgument("unknown node kind").WithReason("BAD_KIND");
    }
  } else if (r.has_type()) {
    req.target = SelectTarget::kType;
    req.type = r.type();
  } else if (!r.tag().empty()) {
    req.target = SelectTarget::kTag;
    req.tag = r.tag();
  } else if (r.all()) {
    req.target = SelectTarget::kAllNodes;
  } else {
    req.target = SelectTarget::kAllBranches;
  }
  return req;
}

}  // namespace

v1::Selection DocumentState::SelectionOf(const std::string& user) const {
  v1::Selection s;
  s.set_document(id_);
  s.set_user(user);
  if (const Selection* sel = doc_.FindSelection(user)) {
    for (NodeId n : sel->SortedNodes()) s.add_nodes(Value(n));
    for (const Link& l : sel->SortedBranches()) ToProto(l, s.add_branches());
  }
  return s;
}

StatusOr<v1::Selection> DocumentState::SetSelection(const std::string& user,
                                                    const v1::SetSelectionRequest& r) {
  SKL_ASSIGN_OR_RETURN(SelectionRequest req, SelectionRequestOf(r));
  v1::Selection out;
  std::string blob;
  {
    std::lock_guard seq(command_mu_);
    {
      std::unique_lock lock(state_mu_);
      SKL_RETURN_IF_ERROR(doc_.Select(user, req).status());
      out = SelectionOf(user);
      blob = SelectionBlob(doc_.FindSelection(user)->ToData());
    }
    SKL_RETURN_IF_ERROR(shared_->store->PutSelection(id_, user, blob, lease_epoch_));
  }
  PublishPresence();
  return out;
}

StatusOr<v1::Selection> DocumentState::SelectionHistory(const std::string& user, int direction) {
  v1::Selection out;
  if (direction == 0) {
    std::shared_lock lock(state_mu_);
    return SelectionOf(user);
  }
  std::string blob;
  {
    std::lock_guard seq(command_mu_);
    {
      std::unique_lock lock(state_mu_);
      SKL_RETURN_IF_ERROR(
          (direction < 0 ? doc_.UndoSelection(user) : doc_.RedoSelection(user)).status());
      out = SelectionOf(user);
      blob = SelectionBlob(doc_.FindSelection(user)->ToData());
    }
    SKL_RETURN_IF_ERROR(shared_->store->PutSelection(id_, user, blob, lease_epoch_));
  }
  PublishPresence();
  return out;
}

v1::PresenceUpdate DocumentState::Presence() const {
  v1::PresenceUpdate p;
  std::map<std::string, std::uint32_t> sessions;
  for (const std::string& u : hub_.Users()) ++sessions[u];
  std::shared_lock lock(state_mu_);
  for (const auto& [user, n] : sessions) {
    v1::Presence* pr = p.add_presence();
    pr->set_user(user);
    pr->set_color(ColorOf(user));
    pr->set_sessions(n);
    if (const Selection* sel = doc_.FindSelection(user)) {
      for (NodeId id : sel->SortedNodes()) pr->add_selected_nodes(Value(id));
      for (const Link& l : sel->SortedBranches()) ToProto(l, pr->add_selected_branches());
    }
  }
  return p;
}

void DocumentState::PublishPresence() {
  auto e = std::make_shared<v1::WatchEvent>();
  *e->mutable_presence() = Presence();
  hub_.Publish(e);
}

void DocumentState::PublishComment(v1::CommentEvent::Kind kind, const v1::Comment& c,
                                   const std::string& user) {
  auto e = std::make_shared<v1::WatchEvent>();
  e->mutable_comment()->set_kind(kind);
  *e->mutable_comment()->mutable_comment() = c;
  e->mutable_comment()->set_user(user);
  hub_.Publish(e);
}

EventPtr DocumentState::SnapshotEvent(v1::Snapshot::Reason reason, bool include_skeleton) const {
  auto e = std::make_shared<v1::WatchEvent>();
  v1::Snapshot* s = e->mutable_snapshot();
  s->set_reason(reason);
  {
    std::shared_lock lock(state_mu_);
    DescribeLocked("", s->mutable_document());
    s->set_revision(doc_.revision());
    if (include_skeleton) ToProto(doc_.skeleton(), s->mutable_skeleton());
    for (const auto& [id, c] : comments_.all()) *s->add_comments() = c;
  }
  *s->mutable_presence() = Presence().presence();
  return e;
}

std::shared_ptr<Watcher> DocumentState::Watch(const std::string& user,
                                              std::uint64_t from_revision,
                                              bool include_skeleton, std::function<void()> wake,
                                              std::vector<EventPtr>* first) {
  std::shared_ptr<Watcher> w = hub_.Add(user, shared_->watch_queue, std::move(wake));
  bool resumed = false;
  if (from_revision > 0) {
    std::shared_lock lock(state_mu_);
    std::uint64_t current = doc_.revision();
    if (from_revision == current) {
      resumed = true;
    } else if (from_revision < current && !recent_.empty() &&
               recent_.front()->change().revision() <= from_revision + 1) {
      for (const EventPtr& e : recent_)
        if (e->change().revision() > from_revision) first->push_back(e);
      resumed = true;
    }
  }
  if (!resumed) first->push_back(SnapshotEvent(v1::Snapshot::INITIAL, include_skeleton));
  PublishPresence();
  return w;
}

void DocumentState::Unwatch(const std::shared_ptr<Watcher>& w) {
  hub_.Remove(w);
  PublishPresence();
}

void DocumentState::Heartbeat() {
  if (hub_.size() == 0) return;
  auto e = std::make_shared<v1::WatchEvent>();
  e->mutable_heartbeat()->set_revision(revision());
  e->mutable_heartbeat()->set_time_ms(NowMs());
  hub_.Publish(e);
}

}  // namespace skeletonlab::server
