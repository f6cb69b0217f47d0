#include "client/cpp/replica_state.h"

#include <algorithm>

namespace skeletonlab::client {

ReplicaNode ToReplicaNode(const v1::Node& n) {
  ReplicaNode r;
  r.x = n.position().x();
  r.y = n.position().y();
  r.z = n.position().z();
  r.radius = n.radius();
  r.articulation = n.articulation();
  r.type = n.type();
  r.tags.assign(n.tags().begin(), n.tags().end());
  r.locked = n.locked();
  return r;
}

namespace {

LinkPair ToPair(const v1::Link& l) {
  return l.a() < l.b() ? LinkPair{l.a(), l.b()} : LinkPair{l.b(), l.a()};
}

std::string CommentKindName(v1::CommentEvent::Kind k) {
  return k == v1::CommentEvent::KIND_UNSPECIFIED ? "UNSPECIFIED" : v1::CommentEvent::Kind_Name(k);
}

}  // namespace

PresenceInfo ToPresenceInfo(const v1::Presence& p) {
  PresenceInfo r;
  r.user = p.user();
  r.selected_nodes.assign(p.selected_nodes().begin(), p.selected_nodes().end());
  for (const v1::Link& l : p.selected_branches()) r.selected_branches.push_back(ToPair(l));
  r.color = p.color();
  r.sessions = p.sessions();
  return r;
}

CommentInfo ToCommentInfo(const v1::Comment& c) {
  CommentInfo r;
  r.id = c.id();
  r.author = c.author();
  r.text = c.text();
  r.resolved = c.resolved();
  if (c.has_node()) r.node = c.node();
  if (c.has_branch() && (c.branch().a() != 0 || c.branch().b() != 0)) r.branch = ToPair(c.branch());
  r.x = c.position().x();
  r.y = c.position().y();
  r.z = c.position().z();
  r.create_time_ms = c.create_time_ms();
  r.update_time_ms = c.update_time_ms();
  r.revision = c.revision();
  return r;
}

std::vector<LinkPair> ReplicaData::SortedLinks() const {
  std::vector<LinkPair> out;
  out.reserve(link_count);
  for (const auto& [a, ns] : adjacency)
    for (std::uint64_t b : ns)
      if (a < b) out.emplace_back(a, b);
  std::sort(out.begin(), out.end());
  return out;
}

bool ReplicaState::AddLink(std::uint64_t a, std::uint64_t b) {
  if (a == b) return false;
  auto ia = data_.adjacency.find(a);
  auto ib = data_.adjacency.find(b);
  if (ia == data_.adjacency.end() || ib == data_.adjacency.end()) return false;
  if (std::find(ia->second.begin(), ia->second.end(), b) != ia->second.end()) return false;
  ia->second.push_back(b);
  ib->second.push_back(a);
  ++data_.link_count;
  return true;
}

bool ReplicaState::RemoveLink(std::uint64_t a, std::uint64_t b) {
  auto ia = data_.adjacency.find(a);
  auto ib = data_.adjacency.find(b);
  if (ia == data_.adjacency.end() || ib == data_.adjacency.end()) return false;
  auto ea = std::find(ia->second.begin(), ia->second.end(), b);
  auto eb = std::find(ib->second.begin(), ib->second.end(), a);
  if (ea == ia->second.end() || eb == ib->second.end()) return false;
  ia->second.erase(ea);
  ib->second.erase(eb);
  --data_.link_count;
  return true;
}

ReplicaState::Outcome ReplicaState::Feed(const v1::WatchEvent& event,
                                         std::vector<ReplicaEvent>* events) {
  switch (event.event_case()) {
    case v1::WatchEvent::kSnapshot: {
      const v1::Snapshot& s = event.snapshot();
      ReplicaData d;
      d.id = s.document().id();
      d.name = s.document().name();
      d.mesh = s.document().mesh();
      d.revision = s.revision();
      d.next_id = s.skeleton().next_id();
      d.header = s.skeleton().header();
      d.has_snapshot = true;
      d.nodes.reserve(s.skeleton().nodes_size());
      d.adjacency.reserve(s.skeleton().nodes_size());
      for (const v1::Node& n : s.skeleton().nodes()) {
        d.nodes[n.id()] = ToReplicaNode(n);
        d.adjacency[n.id()];
      }
      data_ = std::move(d);
      bool ok = true;
      for (const v1::Link& l : s.skeleton().links()) ok = AddLink(l.a(), l.b()) && ok;
      for (const v1::Comment& c : s.comments()) data_.comments[c.id()] = ToCommentInfo(c);
      for (const v1::Presence& p : s.presence()) data_.presence.push_back(ToPresenceInfo(p));
      heartbeats_ahead_ = 0;
      if (!ok) {
        data_.has_snapshot = false;
        return Outcome::kInconsistent;
      }
      ReplicaEvent e;
      e.kind = ReplicaEvent::Kind::kSnapshot;
      e.revision = data_.revision;
      e.resync = s.reason() == v1::Snapshot::RESYNC;
      e.presence = data_.presence;
      events->push_back(std::move(e));
      return Outcome::kApplied;
    }
    case v1::WatchEvent::kChange: {
      const v1::Change& c = event.change();
      if (!data_.has_snapshot) return Outcome::kInconsistent;
      if (c.revision() <= data_.revision) return Outcome::kIgnored;
      if (c.revision() != data_.revision + 1) return Outcome::kGap;
      return ApplyChange(c, events);
    }
    case v1::WatchEvent::kPresence: {
      data_.presence.clear();
      for (const v1::Presence& p : event.presence().presence())
        data_.presence.push_back(ToPresenceInfo(p));
      ReplicaEvent e;
      e.kind = ReplicaEvent::Kind::kPresence;
      e.revision = data_.revision;
      e.presence = data_.presence;
      events->push_back(std::move(e));
      return Outcome::kApplied;
    }
    case v1::WatchEvent::kComment: {
      const v1::CommentEvent& ce = event.comment();
      CommentInfo info = ToCommentInfo(ce.comment());
      if (ce.kind() == v1::CommentEvent::DELETED)
        data_.comments.erase(info.id);
      else
        data_.comments[info.id] = info;
      ReplicaEvent e;
      e.kind = ReplicaEvent::Kind::kComment;
      e.revision = data_.revision;
      e.comment_kind = CommentKindName(ce.kind());
      e.comment = std::move(info);
      e.user = ce.user();
      events->push_back(std::move(e));
      return Outcome::kApplied;
    }
    case v1::WatchEvent::kReview: {
      const v1::ReviewEvent& re = event.review();
      ReplicaEvent e;
      e.kind = ReplicaEvent::Kind::kReview;
      e.revision = data_.revision;
      e.user = re.user();
      e.review_kind = re.kind() == v1::ReviewEvent::CLEARED ? "CLEARED" : "MARKED";
      e.review_nodes.assign(re.nodes().begin(), re.nodes().end());
      events->push_back(std::move(e));
      return Outcome::kApplied;
    }
    case v1::WatchEvent::kHeartbeat: {
      if (data_.has_snapshot && event.heartbeat().revision() > data_.revision) {
        if (++heartbeats_ahead_ >= 2) {
          heartbeats_ahead_ = 0;
          return Outcome::kGap;
        }
      } else {
        heartbeats_ahead_ = 0;
      }
      return Outcome::kIgnored;
    }
    default:
      return Outcome::kIgnored;
  }
}

ReplicaState::Outcome ReplicaState::ApplyChange(const v1::Change& c,
                                                std::vector<ReplicaEvent>* events) {
  const v1::Delta& d = c.delta();
  ReplicaEvent e;
  e.kind = ReplicaEvent::Kind::kChange;
  e.revision = c.revision();
  e.author = c.author();
  e.op = c.op();
  e.time_ms = c.time_ms();
  bool ok = true;
  for (const v1::Link& l : d.removed_links()) {
    ok = RemoveLink(l.a(), l.b()) && ok;
    e.removed_links.push_back(ToPair(l));
  }
  for (const v1::Node& n : d.removed_nodes()) {
    auto it = data_.adjacency.find(n.id());
    if (it == data_.adjacency.end() || !it->second.empty()) ok = false;
    if (it != data_.adjacency.end()) {
      for (std::uint64_t other : std::vector<std::uint64_t>(it->second)) RemoveLink(n.id(), other);
      data_.adjacency.erase(n.id());
    }
    if (data_.nodes.erase(n.id()) == 0) ok = false;
    e.removed_nodes.push_back(n.id());
  }
  for (const v1::Node& n : d.added_nodes()) {
    ReplicaNode r = ToReplicaNode(n);
    if (!data_.nodes.emplace(n.id(), r).second) ok = false;
    data_.adjacency[n.id()];
    e.added_nodes.emplace_back(n.id(), r);
  }
  for (const v1::NodeChange& ch : d.changed_nodes()) {
    auto it = data_.nodes.find(ch.after().id());
    ReplicaNode r = ToReplicaNode(ch.after());
    if (it == data_.nodes.end())
      ok = false;
    else
      it->second = r;
    e.changed_nodes.emplace_back(ch.after().id(), r);
  }
  for (const v1::Link& l : d.added_links()) {
    ok = AddLink(l.a(), l.b()) && ok;
    e.added_links.push_back(ToPair(l));
  }
  if (d.next_id() != 0) data_.next_id = d.next_id();
  data_.revision = c.revision();
  heartbeats_ahead_ = 0;
  if (!ok) {
    data_.has_snapshot = false;
    return Outcome::kInconsistent;
  }
  events->push_back(std::move(e));
  return Outcome::kApplied;
}

}  // namespace skeletonlab::client
