#include "output.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>

#include "args.h"
#include "skeletonlab/v1/catalog.h"

namespace skeletonlab::cli {

std::string FormatTime(std::int64_t ms) {
  std::time_t secs = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>(((ms % 1000) + 1000) % 1000));
  return buf;
}

namespace {

Json IdsJson(const std::vector<std::uint64_t>& ids) {
  Json a = Json::array();
  for (std::uint64_t id : ids) a.push_back(id);
  return a;
}

template <typename R>
Json IdsJson(const R& ids) {
  Json a = Json::array();
  for (std::uint64_t id : ids) a.push_back(id);
  return a;
}

template <typename R>
Json LinksJson(const R& links) {
  Json a = Json::array();
  for (const v1::Link& l : links) a.push_back(LinkJson(l));
  return a;
}

template <typename R>
Json StringsJson(const R& strings) {
  Json a = Json::array();
  for (const std::string& t : strings) a.push_back(t);
  return a;
}

Json Vec3Json(const v1::Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

}  // namespace

std::string Plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

const std::vector<std::string>& FormatNames() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> v;
    for (v1::SkeletonFormat f : v1::Formats()) v.push_back(v1::FormatName(f));
    return v;
  }();
  return kNames;
}

v1::SkeletonFormat ParseFormat(const std::string& name) {
  return v1::Formats()[ParseChoice(name, FormatNames(), "--format")];
}

Json LinkJson(const v1::Link& l) { return Json::array({l.a(), l.b()}); }

Json NodeJson(const v1::Node& n) {
  return Json{{"id", n.id()},
              {"x", n.position().x()},
              {"y", n.position().y()},
              {"z", n.position().z()},
              {"radius", n.radius()},
              {"articulation", n.articulation()},
              {"type", n.type()},
              {"tags", StringsJson(n.tags())},
              {"locked", n.locked()}};
}

void AddDeltaJson(const v1::Delta& d, Json* out) {
  Json added = Json::array(), removed = Json::array(), changed = Json::array();
  for (const v1::Node& n : d.added_nodes()) added.push_back(n.id());
  for (const v1::Node& n : d.removed_nodes()) removed.push_back(n.id());
  for (const v1::NodeChange& c : d.changed_nodes()) changed.push_back(c.after().id());
  (*out)["added"] = std::move(added);
  (*out)["removed"] = std::move(removed);
  (*out)["changed"] = std::move(changed);
  (*out)["added_links"] = LinksJson(d.added_links());
  (*out)["removed_links"] = LinksJson(d.removed_links());
}

Json ReportJson(const v1::OpReport& r) {
  Json values = Json::object();
  for (const v1::NamedValue& v : r.values()) values[v.name()] = v.value();
  return Json{{"op", r.op()},
              {"summary", r.summary()},
              {"nodes", IdsJson(r.nodes())},
              {"branches", LinksJson(r.branches())},
              {"values", std::move(values)},
              {"kept", IdsJson(r.kept())}};
}

Json KindsJson(const v1::KindCounts& k) {
  return Json{{"leaf", k.leaf()},
              {"joint", k.joint()},
              {"branching", k.branching()},
              {"articulation", k.articulation()},
              {"isolated", k.isolated()}};
}

Json DocumentJson(const v1::Document& d) {
  Json j{{"id", d.id()},
         {"name", d.name()},
         {"revision", d.revision()},
         {"nodes", d.nodes()},
         {"links", d.links()},
         {"components", d.components()},
         {"branches", d.branches()},
         {"loops", d.loops()},
         {"kinds", KindsJson(d.kinds())}};
  j["mesh"] = d.mesh().empty() ? Json(nullptr) : Json(d.mesh());
  j["owner"] = d.owner();
  j["role"] = d.role();
  Json shares = Json::array();
  for (const v1::DocumentShare& sh : d.shares())
    shares.push_back(Json{{"user", sh.user()}, {"role", sh.role()}});
  j["shares"] = std::move(shares);
  j["created"] = d.create_time_ms() ? Json(FormatTime(d.create_time_ms())) : Json(nullptr);
  j["updated"] = d.update_time_ms() ? Json(FormatTime(d.update_time_ms())) : Json(nullptr);
  // Nodes per type (keys the type numbers as strings, in numeric order) and
  // per tag (in name order), only those present; locked nodes.
  Json types = Json::object();
  for (const auto& [type, n] : SortedTypeCounts(d)) types[std::to_string(type)] = n;
  j["types"] = std::move(types);
  Json tags = Json::object();
  for (const auto& [tag, n] : SortedTagCounts(d)) tags[tag] = n;
  j["tags"] = std::move(tags);
  j["locked"] = d.locked();
  return j;
}

std::vector<std::pair<std::uint32_t, std::uint64_t>> SortedTypeCounts(const v1::Document& d) {
  std::vector<std::pair<std::uint32_t, std::uint64_t>> out;
  for (const auto& [type, n] : d.types())
    if (n > 0) out.emplace_back(type, n);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::pair<std::string, std::uint64_t>> SortedTagCounts(const v1::Document& d) {
  std::vector<std::pair<std::string, std::uint64_t>> out;
  for (const auto& [tag, n] : d.tags())
    if (n > 0) out.emplace_back(tag, n);
  std::sort(out.begin(), out.end());
  return out;
}

Json ImportJson(const v1::ImportDocumentResponse& r) {
  const v1::Document& d = r.document();
  Json repairs = Json::array();
  for (const v1::ImportRepair& rep : r.report().repairs()) {
    Json lines = Json::array();
    for (std::int64_t l : rep.lines()) lines.push_back(l);
    repairs.push_back(Json{{"kind", rep.kind()},
                           {"count", rep.count()},
                           {"message", rep.message()},
                           {"lines", std::move(lines)}});
  }
  Json report{{"format", r.report().format() == v1::SKELETON_FORMAT_UNSPECIFIED
                             ? Json(nullptr)
                             : Json(FormatName(r.report().format()))},
              {"nodes", r.report().nodes()},
              {"links", r.report().links()},
              {"components", r.report().components()},
              {"repairs", std::move(repairs)}};
  Json j{{"document", d.id()},
         {"name", d.name()},
         {"revision", d.revision()},
         {"nodes", d.nodes()},
         {"links", d.links()},
         {"components", d.components()},
         {"report", std::move(report)}};
  j["mesh"] = d.mesh().empty() ? Json(nullptr) : Json(d.mesh());
  return j;
}

Json CheckJson(const v1::CheckReport& r) {
  Json j{{"revision", r.revision()},
         {"nodes", r.nodes()},
         {"links", r.links()},
         {"kinds", KindsJson(r.kinds())},
         {"branches",
          Json{{"leaf_ending", r.leaf_ending_branches()},
               {"internal", r.internal_branches()},
               {"looping", r.looping_branches()},
               {"ring", r.ring_branches()}}},
         {"leaf_ending_branches", r.leaf_ending_branches()},
         {"internal_branches", r.internal_branches()},
         {"looping_branches", r.looping_branches()},
         {"ring_branches", r.ring_branches()},
         {"components", r.components()},
         {"loops", r.loops()},
         {"has_mesh", r.has_mesh()}};
  // Without a mesh the server cannot tell which nodes are outside.
  j["nodes_outside"] = r.has_mesh() ? Json(r.nodes_outside()) : Json(nullptr);
  j["outside_nodes"] = IdsJson(r.outside_nodes());
  j["spurious_candidates"] = r.spurious_candidates();
  j["spurious_branches"] = LinksJson(r.spurious_branches());
  j["intersecting_leaf_balls"] = r.intersecting_leaf_balls();
  j["intersecting_leaves"] = IdsJson(r.intersecting_leaves());
  j["zero_radii"] = r.zero_radii();
  j["non_finite_radii"] = r.non_finite_radii();
  j["duplicate_positions"] = r.duplicate_positions();
  j["total_length"] = r.total_length();
  // Centeredness is measured wherever a plane section closes, on an open mesh
  // too; null when no node's section closed (or there is no mesh).
  j["centeredness"] = r.centeredness() >= 0 ? Json(r.centeredness()) : Json(nullptr);
  j["max_centeredness"] = r.max_centeredness() >= 0 ? Json(r.max_centeredness()) : Json(nullptr);
  j["centeredness_nodes"] = r.centeredness_nodes();
  // Any mesh, closed or open; nodes_outside is null for an open one, where
  // inside and outside are not defined.
  j["mesh_attached"] = r.mesh_attached();
  j["mesh_closed"] = r.mesh_closed();
  j["surface_distance"] =
      r.surface_distance_max() >= 0
          ? Json{{"mean", r.surface_distance_mean()},
                 {"max", r.surface_distance_max()},
                 {"farthest_node", r.farthest_from_surface()}}
          : Json(nullptr);
  // Somas (each named by its node of largest radius) and, for a typed
  // skeleton, the components without one or with several (each named by its
  // smallest node id).
  j["typed"] = r.typed();
  j["somas"] = IdsJson(r.somas());
  j["components_without_soma"] = IdsJson(r.components_without_soma());
  j["components_with_several_somas"] = IdsJson(r.components_with_several_somas());
  return j;
}

Json MeshJson(const v1::Mesh& m) {
  return Json{{"mesh", m.id()},
              {"name", m.name()},
              {"vertices", m.vertices()},
              {"faces", m.faces()},
              {"closed", m.closed()},
              {"manifold", m.manifold()},
              {"components", m.components()},
              {"bounds_min", Vec3Json(m.bounds_min())},
              {"bounds_max", Vec3Json(m.bounds_max())}};
}

Json CommentJson(const v1::Comment& c) {
  Json j{{"id", c.id()}, {"author", c.author()}, {"text", c.text()}, {"resolved", c.resolved()}};
  j["node"] = c.has_node() ? Json(c.node()) : Json(nullptr);
  bool branch = c.has_branch() && (c.branch().a() != 0 || c.branch().b() != 0);
  j["branch"] = branch ? LinkJson(c.branch()) : Json(nullptr);
  j["position"] = Vec3Json(c.position());
  j["revision"] = c.revision();
  j["created"] = FormatTime(c.create_time_ms());
  j["updated"] = FormatTime(c.update_time_ms());
  // Who resolved it and when (null while open).
  j["resolved_by"] = c.resolved_by().empty() ? Json(nullptr) : Json(c.resolved_by());
  j["resolved_at"] = c.resolved_time_ms() ? Json(FormatTime(c.resolved_time_ms())) : Json(nullptr);
  j["orphaned"] = c.orphaned();
  return j;
}

Json PresenceJson(const v1::Presence& p) {
  return Json{{"user", p.user()},
              {"selected_nodes", IdsJson(p.selected_nodes())},
              {"selected_branches", LinksJson(p.selected_branches())},
              {"color", p.color()},
              {"sessions", p.sessions()}};
}

Json SelectionJson(const v1::Selection& s) {
  return Json{{"document", s.document()},
              {"user", s.user()},
              {"nodes", IdsJson(s.nodes())},
              {"branches", LinksJson(s.branches())}};
}

Json RevisionJson(const v1::Revision& r) {
  Json j{{"revision", r.revision()},
         {"author", r.author()},
         {"time", FormatTime(r.time_ms())},
         {"time_ms", r.time_ms()},
         {"op", r.op()},
         {"kind", r.kind()},
         {"summary", r.summary()},
         {"of_revision", r.has_of_revision() ? Json(r.of_revision()) : Json(nullptr)}};
  // Annotations listed beside the revisions say what they are about.
  if (r.kind() == "comment") j["comment"] = r.comment();
  if (r.kind() == "review") j["nodes"] = r.nodes();
  return j;
}

namespace {
std::string CommentKind(v1::CommentEvent::Kind k) {
  return k == v1::CommentEvent::KIND_UNSPECIFIED ? "UNSPECIFIED" : v1::CommentEvent::Kind_Name(k);
}
}  // namespace

Json WatchEventJson(const v1::WatchEvent& e) {
  switch (e.event_case()) {
    case v1::WatchEvent::kSnapshot: {
      const v1::Snapshot& s = e.snapshot();
      Json j{{"event", "snapshot"},
             {"reason", s.reason() == v1::Snapshot::RESYNC ? "RESYNC" : "INITIAL"},
             {"document", s.document().id()},
             {"revision", s.revision()},
             {"nodes", s.document().nodes()},
             {"links", s.document().links()},
             {"comments", s.comments_size()}};
      Json presence = Json::array();
      for (const v1::Presence& p : s.presence()) presence.push_back(PresenceJson(p));
      j["presence"] = std::move(presence);
      if (s.has_skeleton() && (s.skeleton().nodes_size() > 0 || s.skeleton().next_id() > 0)) {
        Json nodes = Json::array();
        for (const v1::Node& n : s.skeleton().nodes()) nodes.push_back(NodeJson(n));
        j["skeleton"] = Json{{"nodes", std::move(nodes)},
                             {"links", LinksJson(s.skeleton().links())},
                             {"next_id", s.skeleton().next_id()}};
      }
      return j;
    }
    case v1::WatchEvent::kChange: {
      const v1::Change& c = e.change();
      Json j{{"event", "change"},
             {"revision", c.revision()},
             {"author", c.author()},
             {"time", FormatTime(c.time_ms())},
             {"op", c.op()}};
      AddDeltaJson(c.delta(), &j);
      return j;
    }
    case v1::WatchEvent::kPresence: {
      Json presence = Json::array();
      for (const v1::Presence& p : e.presence().presence()) presence.push_back(PresenceJson(p));
      return Json{{"event", "presence"}, {"presence", std::move(presence)}};
    }
    case v1::WatchEvent::kComment:
      return Json{{"event", "comment"},
                  {"kind", CommentKind(e.comment().kind())},
                  {"user", e.comment().user()},
                  {"comment", CommentJson(e.comment().comment())}};
    case v1::WatchEvent::kReview:
      return Json{{"event", "review"},
                  {"kind", e.review().kind() == v1::ReviewEvent::CLEARED ? "cleared" : "marked"},
                  {"user", e.review().user()},
                  {"nodes", IdsJson(e.review().nodes())},
                  {"revision", e.review().revision()},
                  {"time", FormatTime(e.review().time_ms())}};
    case v1::WatchEvent::kHeartbeat:
      return Json{{"event", "heartbeat"},
                  {"revision", e.heartbeat().revision()},
                  {"time", FormatTime(e.heartbeat().time_ms())}};
    default:
      return Json{{"event", "unknown"}};
  }
}

Json ErrorJson(const client::Error& e) {
  Json conflicts = Json::array();
  for (const client::NodeConflictInfo& c : e.conflicts)
    conflicts.push_back(Json{{"node", c.node}, {"user", c.user}, {"revision", c.revision}});
  Json err{{"code", e.CodeName()},
           {"message", e.message},
           {"reason", e.reason.empty() ? Json(nullptr) : Json(e.reason)},
           {"nodes", IdsJson(e.nodes)},
           {"line", e.line > 0 ? Json(e.line) : Json(nullptr)},
           {"conflicts", std::move(conflicts)}};
  return Json{{"error", std::move(err)}};
}

std::string IdList(const std::vector<std::uint64_t>& ids, std::size_t max) {
  std::string out;
  for (std::size_t i = 0; i < ids.size() && i < max; ++i) {
    if (i) out += ", ";
    out += std::to_string(ids[i]);
  }
  if (ids.size() > max) out += ", ... (" + std::to_string(ids.size() - max) + " more)";
  return out;
}

bool DeltaEmpty(const v1::Delta& d) {
  return d.added_nodes_size() == 0 && d.removed_nodes_size() == 0 && d.changed_nodes_size() == 0 &&
         d.added_links_size() == 0 && d.removed_links_size() == 0;
}

std::string DeltaSummary(const v1::Delta& d) {
  std::vector<std::uint64_t> added, removed, changed;
  for (const v1::Node& n : d.added_nodes()) added.push_back(n.id());
  for (const v1::Node& n : d.removed_nodes()) removed.push_back(n.id());
  for (const v1::NodeChange& c : d.changed_nodes()) changed.push_back(c.after().id());
  std::vector<std::string> parts;
  if (!added.empty()) parts.push_back("added " + Plural(added.size(), "node", "nodes") + " (" + IdList(added) + ")");
  if (!removed.empty())
    parts.push_back("removed " + Plural(removed.size(), "node", "nodes") + " (" + IdList(removed) + ")");
  if (!changed.empty())
    parts.push_back("changed " + Plural(changed.size(), "node", "nodes") + " (" + IdList(changed) + ")");
  if (d.added_links_size() || d.removed_links_size())
    parts.push_back("links +" + std::to_string(d.added_links_size()) + " -" +
                    std::to_string(d.removed_links_size()));
  if (parts.empty()) return "no change";
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : "; ") + p;
  return out;
}

std::string WatchEventLine(const v1::WatchEvent& e) {
  switch (e.event_case()) {
    case v1::WatchEvent::kSnapshot: {
      const v1::Snapshot& s = e.snapshot();
      return std::string(s.reason() == v1::Snapshot::RESYNC ? "resync" : "snapshot") +
             "  revision " + std::to_string(s.revision()) + ": " +
             Plural(s.document().nodes(), "node", "nodes") + ", " +
             Plural(s.document().links(), "link", "links") + ", " +
             Plural(s.comments_size(), "comment", "comments");
    }
    case v1::WatchEvent::kChange: {
      const v1::Change& c = e.change();
      return "change    revision " + std::to_string(c.revision()) + " by " + c.author() + " (" +
             c.op() + "): " + DeltaSummary(c.delta());
    }
    case v1::WatchEvent::kPresence: {
      std::string users;
      for (const v1::Presence& p : e.presence().presence()) {
        users += (users.empty() ? "" : ", ") + p.user();
        if (p.selected_nodes_size() || p.selected_branches_size())
          users += " (" + Plural(p.selected_nodes_size(), "node", "nodes") + ", " +
                   Plural(p.selected_branches_size(), "branch", "branches") + " selected)";
      }
      return "presence  " + (users.empty() ? std::string("nobody") : users);
    }
    case v1::WatchEvent::kComment:
      return std::string("comment   ") + CommentKind(e.comment().kind()) + " by " +
             e.comment().user() + ": " + e.comment().comment().id() + " \"" +
             e.comment().comment().text() + "\"";
    case v1::WatchEvent::kReview: {
      std::vector<std::uint64_t> nodes(e.review().nodes().begin(), e.review().nodes().end());
      return std::string("review    ") + e.review().user() +
             (e.review().kind() == v1::ReviewEvent::CLEARED ? " cleared " : " marked ") +
             Plural(nodes.size(), "node", "nodes") + " (" + IdList(nodes, 20) + ")";
    }
    case v1::WatchEvent::kHeartbeat:
      return "heartbeat revision " + std::to_string(e.heartbeat().revision());
    default:
      return "unknown event";
  }
}

void PrintTable(std::ostream& out, const std::vector<std::string>& headers,
                const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width(headers.size());
  for (std::size_t i = 0; i < headers.size(); ++i) width[i] = headers[i].size();
  for (const auto& r : rows)
    for (std::size_t i = 0; i < r.size() && i < width.size(); ++i)
      width[i] = std::max(width[i], r[i].size());
  auto line = [&](const std::vector<std::string>& cells) {
    std::string s;
    for (std::size_t i = 0; i < cells.size() && i < width.size(); ++i) {
      s += cells[i];
      if (i + 1 < cells.size()) s += std::string(width[i] + 2 - cells[i].size(), ' ');
    }
    out << s << "\n";
  };
  line(headers);
  for (const auto& r : rows) line(r);
}

std::string FormatNumber(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string ErrorText(const client::Error& e, const std::string& address) {
  std::ostringstream out;
  out << "error: " << e.CodeName() << ": " << e.message << "\n";
  if (!e.reason.empty() && e.reason != e.CodeName()) out << "  reason: " << e.reason << "\n";
  if (!e.nodes.empty())
    out << "  " << (e.nodes.size() == 1 ? "node: " : "nodes: ") << IdList(e.nodes, 50) << "\n";
  if (e.line > 0) out << "  line: " << e.line << "\n";
  // The conflicts, unless the message names them already (the server's does).
  for (const client::NodeConflictInfo& c : e.conflicts)
    if (e.message.find(" was changed by ") == std::string::npos)
    out << "  node " << c.node << " was changed by " << c.user << " at revision " << c.revision
        << "\n";
  std::string hint;
  const std::string& r = e.reason;
  switch (e.code) {
    case grpc::StatusCode::UNAVAILABLE:
      // A reason means the server answered (it could not store, or is
      // stopping): the question of whether it runs is for no answer at all.
      if (r == "NOT_STORED")
        hint = "the server could not write its store (a full or failing disk?); nothing changed: "
               "retry later";
      else if (r.empty())
        hint = "is skeletonlab-server running at " + address +
               "? Start it, or point --server (or $SKELETONLAB_SERVER) at it";
      break;
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      hint = "the server did not answer in time: raise --timeout SECONDS";
      break;
    case grpc::StatusCode::UNAUTHENTICATED:
      hint = "pass a valid --token (or set $SKELETONLAB_TOKEN)";
      break;
    case grpc::StatusCode::PERMISSION_DENIED:
      // Only a role can be changed by asking; a comment is its author's.
      if (e.message.find("only its owner") != std::string::npos)
        hint = "only the document's owner can share or delete it";
      else if (r == "NOT_AUTHOR")
        hint = "only a comment's author can edit it (and its author or the document's owner "
               "delete it); reply or resolve instead";
      else
        hint = "ask the document's owner to share it with you (as editor to edit)";
      break;
    case grpc::StatusCode::ABORTED:
      hint = "the document moved on: read it again (skeletonlab info DOC) and retry with the new "
             "--expect-revision";
      break;
    case grpc::StatusCode::UNIMPLEMENTED:
      hint = "this server does not offer that yet; update skeletonlab-server";
      break;
    default:
      break;
  }
  if (r == "UNKNOWN_NODE" || (e.code == grpc::StatusCode::NOT_FOUND && !e.nodes.empty()))
    hint = "check the node ids: `skeletonlab export DOC - --format json` lists the nodes";
  else if (r == "UNKNOWN_DOCUMENT" || r == "NO_DOCUMENT")
    hint = "`skeletonlab list` shows the documents you can see";
  else if (r == "UNKNOWN_BRANCH" || r == "NO_BRANCH")
    hint = "a branch is named by two linked node ids A-B of it";
  else if (r == "NOT_LINKED")
    hint = "those two nodes have no link between them: name two linked nodes";
  else if (r == "WOULD_SPLIT" && e.message.find("branching node") != std::string::npos)
    // The message says what would split; this says how to write the way out.
    hint = "skeletonlab apply DOC remove --nodes ID --policy transfer --to NEIGHBOUR gives the "
           "node's links to a neighbour";
  else if (r == "NO_MESH")
    hint = "attach a mesh first: skeletonlab mesh attach DOC MESHFILE";
  else if (r == "MESH_NOT_CLOSED" || r == "MESH_NOT_MANIFOLD")
    hint = "this needs a closed, manifold mesh: repair it, then skeletonlab mesh attach DOC FILE "
           "(or extract FILE)";
  else if (r == "NOTHING_TO_UNDO" && e.message.find("selection") != std::string::npos)
    hint = "there is no earlier selection of yours to go back to";
  else if (r == "NOTHING_TO_UNDO")
    hint = "you have no step left to undo on this document (undo is per user)";
  else if (r == "NOTHING_TO_REDO")
    hint = "there is nothing to redo: a new edit clears your redo steps";
  else if (r == "UNDO_CONFLICT" || r == "REDO_CONFLICT")
    hint = "someone changed those nodes since; restore an older revision (skeletonlab log, "
           "skeletonlab restore) or edit them directly";
  else if (r == "NOT_A_JOINT")
    hint = "this needs joints (nodes with exactly two links)";
  else if (r == "BAD_TAG")
    hint = "a tag is 1 to 64 bytes of UTF-8 without control characters or a leading or "
           "trailing space";
  else if (r == "TOO_MANY_TAGS")
    hint = "a node holds at most 32 tags: untag some first";
  else if (r == "NODE_LOCKED")
    hint = "those nodes are locked: `skeletonlab apply DOC unlock --nodes IDS` unlocks them";
  else if (r == "CLIPBOARD_EMPTY")
    hint = "copy something first: skeletonlab apply DOC copy --nodes IDS --source ID";
  if (!hint.empty()) out << "hint: " << hint << "\n";
  return out.str();
}

}  // namespace skeletonlab::cli
