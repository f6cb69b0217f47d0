#include "convert/convert.h"

#include <algorithm>

#include "skeletonlab/graph/validate.h"
#include "skeletonlab/io/report.h"
#include "skeletonlab/text/utf8.h"

namespace skeletonlab::server {

Vec3 FromProto(const v1::Vec3& v) { return Vec3(v.x(), v.y(), v.z()); }

void ToProto(const Vec3& v, v1::Vec3* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

Node FromProto(const v1::Node& n) {
  Node out;
  out.id = NodeId{n.id()};
  out.position = FromProto(n.position());
  out.radius = n.radius();
  out.articulation = n.articulation();
  out.type = n.type();
  out.locked = n.locked();
  if (n.tags_size() > 0) out.tags = TagSet(std::vector<std::string>(n.tags().begin(), n.tags().end()));
  return out;
}

void ToProto(const Node& n, v1::Node* out) {
  out->set_id(Value(n.id));
  ToProto(n.position, out->mutable_position());
  out->set_radius(n.radius);
  out->set_articulation(n.articulation);
  if (n.type != kUndefinedType) out->set_type(n.type);
  for (const std::string& t : n.tags.items()) out->add_tags(t);
  if (n.locked) out->set_locked(true);
}

StatusOr<Protection> ProtectionFromProto(bool has, const v1::TypeSet& types) {
  if (!has) return Protection{};
  Protection p = Protection::LocksOnly();
  p.types.assign(types.types().begin(), types.types().end());
  std::sort(p.types.begin(), p.types.end());
  p.types.erase(std::unique(p.types.begin(), p.types.end()), p.types.end());
  if (p.types.size() > kMaxProtectedTypes)
    return Status::InvalidArgument("protect_types names " + std::to_string(p.types.size()) +
                                   " types; at most " + std::to_string(kMaxProtectedTypes) +
                                   " can be protected")
        .WithReason("TOO_MANY_TYPES");
  return p;
}

void ToProto(const Link& l, v1::Link* out) {
  out->set_a(Value(l.a));
  out->set_b(Value(l.b));
}

StatusOr<Link> FromProto(const v1::Link& l) {
  if (l.a() == l.b())
    return Status::InvalidArgument("link " + std::to_string(l.a()) + "-" + std::to_string(l.b()) +
                                   " joins a node to itself")
        .WithReason("SELF_LINK")
        .WithNodes({NodeId{l.a()}});
  return MakeLink(NodeId{l.a()}, NodeId{l.b()});
}

void ToProto(const Edit& e, v1::Delta* out) {
  out->mutable_added_nodes()->Reserve(static_cast<int>(e.added_nodes.size()));
  for (const Node& n : e.added_nodes) ToProto(n, out->add_added_nodes());
  for (const Node& n : e.removed_nodes) ToProto(n, out->add_removed_nodes());
  for (const NodeChange& c : e.changed_nodes) {
    v1::NodeChange* pc = out->add_changed_nodes();
    ToProto(c.before, pc->mutable_before());
    ToProto(c.after, pc->mutable_after());
  }
  for (const Link& l : e.added_links) ToProto(l, out->add_added_links());
  for (const Link& l : e.removed_links) ToProto(l, out->add_removed_links());
  out->set_next_id(Value(e.next_id));
}

StatusOr<Edit> FromProto(const v1::Delta& d) {
  Edit e;
  for (const v1::Node& n : d.added_nodes()) e.added_nodes.push_back(FromProto(n));
  for (const v1::Node& n : d.removed_nodes()) e.removed_nodes.push_back(FromProto(n));
  for (const v1::NodeChange& c : d.changed_nodes())
    e.changed_nodes.push_back({FromProto(c.before()), FromProto(c.after())});
  for (const v1::Link& l : d.added_links()) {
    SKL_ASSIGN_OR_RETURN(Link link, FromProto(l));
    e.added_links.push_back(link);
  }
  for (const v1::Link& l : d.removed_links()) {
    SKL_ASSIGN_OR_RETURN(Link link, FromProto(l));
    e.removed_links.push_back(link);
  }
  e.next_id = NodeId{d.next_id()};
  return e;
}

void ToProto(const Skeleton& s, v1::Skeleton* out) {
  out->mutable_nodes()->Reserve(static_cast<int>(s.NodeCount()));
  out->mutable_links()->Reserve(static_cast<int>(s.LinkCount()));
  s.ForEachNode([&](const Node& n) { ToProto(n, out->add_nodes()); });
  s.ForEachLink([&](Link l) { ToProto(l, out->add_links()); });
  out->set_next_id(Value(s.next_id()));
  if (!s.header().empty()) out->set_header(s.header());
}

StatusOr<Skeleton> FromProto(const v1::Skeleton& in) {
  if (in.header().size() > kMaxHeaderBytes)
    return Status::InvalidArgument("the skeleton's header is " + std::to_string(in.header().size()) +
                                   " bytes long, more than the " +
                                   std::to_string(kMaxHeaderBytes) + " a document keeps")
        .WithReason("HEADER_TOO_LONG");
  Skeleton s;
  s.Reserve(static_cast<std::size_t>(in.nodes_size()));
  for (const v1::Node& n : in.nodes()) {
    Node node = FromProto(n);
    node.articulation = false;  // checked below, once links are known
    Status st = s.AddNode(node);
    if (!st.ok()) return Status::InvalidArgument(st.message()).WithNodes(st.nodes());
  }
  for (const v1::Link& l : in.links()) {
    Status st = s.AddLink(NodeId{l.a()}, NodeId{l.b()});
    if (!st.ok()) return Status::InvalidArgument(st.message()).WithNodes(st.nodes());
  }
  for (const v1::Node& n : in.nodes()) {
    if (!n.articulation()) continue;
    NodeId id{n.id()};
    if (s.Degree(id) != 2)
      return Status::InvalidArgument("node " + ToString(id) +
                                     " is flagged as an articulation but is not a joint")
          .WithReason("NOT_A_JOINT")
          .WithNodes({id});
    Node node = s.Get(id);
    node.articulation = true;
    s.SetNode(node);
  }
  s.ReserveIdsBelow(NodeId{in.next_id()});
  s.set_header(in.header());
  return s;
}

void ToProto(const OpReport& r, std::string_view op, v1::OpReport* out) {
  out->set_op(std::string(op));
  out->set_summary(r.summary);
  for (NodeId n : r.nodes) out->add_nodes(Value(n));
  for (const Link& l : r.branches) ToProto(l, out->add_branches());
  for (NodeId n : r.kept) out->add_kept(Value(n));
  for (const auto& [name, value] : r.values) {
    v1::NamedValue* nv = out->add_values();
    nv->set_name(name);
    nv->set_value(value);
  }
}

grpc::Status ToGrpc(const Status& s) { return ToGrpc(s, {}); }

namespace {
// A refusal travels in HTTP/2 trailers, which clients cap (8 KiB by default):
// past that the client sees RESOURCE_EXHAUSTED instead of the refusal. So the
// message (which may quote the caller's input) and the detail lists are
// bounded; the first nodes and conflicts are the ones named.
constexpr std::size_t kMaxMessageBytes = 1024;
constexpr std::size_t kMaxDetailNodes = 256;

std::string BoundedMessage(const std::string& m) {
  if (m.size() <= kMaxMessageBytes) return m;
  std::size_t cut = kMaxMessageBytes;
  while (cut > 0 && (static_cast<unsigned char>(m[cut]) & 0xC0) == 0x80) --cut;  // UTF-8
  return m.substr(0, cut) + "...";
}
}  // namespace

grpc::Status ToGrpc(const Status& s, const std::vector<v1::NodeConflict>& conflicts) {
  if (s.ok()) return grpc::Status::OK;
  auto code = static_cast<grpc::StatusCode>(static_cast<int>(s.code()));
  // The message travels in a proto string too (RpcStatus.message): bytes of
  // the caller's input that are not UTF-8 would make the details unreadable.
  const std::string message = BoundedMessage(EscapeInvalidUtf8(s.message()));
  const std::size_t named = std::min(s.nodes().size(), kMaxDetailNodes);
  v1::RpcStatus rpc;
  rpc.set_code(static_cast<int>(s.code()));
  rpc.set_message(message);
  v1::ErrorInfo info;
  info.set_reason(s.reason().empty() ? std::string(StatusCodeName(s.code())) : s.reason());
  info.set_domain("skeletonlab.v1");
  if (!s.nodes().empty()) {
    std::string ids;
    for (std::size_t i = 0; i < named; ++i) {
      if (!ids.empty()) ids += ",";
      ids += ToString(s.nodes()[i]);
    }
    (*info.mutable_metadata())["nodes"] = ids;
    if (named < s.nodes().size())
      (*info.mutable_metadata())["nodes_total"] = std::to_string(s.nodes().size());
  }
  if (s.line() > 0) (*info.mutable_metadata())["line"] = std::to_string(s.line());
  rpc.add_details()->PackFrom(info, "type.googleapis.com");
  // PackFrom names the type by its full name; ErrorInfo must read as google.rpc's.
  rpc.mutable_details(0)->set_type_url("type.googleapis.com/google.rpc.ErrorInfo");
  v1::SkeletonErrorDetail detail;
  detail.set_reason(info.reason());
  for (std::size_t i = 0; i < named; ++i) detail.add_nodes(Value(s.nodes()[i]));
  detail.set_line(s.line());
  for (std::size_t i = 0; i < std::min(conflicts.size(), kMaxDetailNodes); ++i)
    *detail.add_conflicts() = conflicts[i];
  rpc.add_details()->PackFrom(detail);
  return grpc::Status(code, message, rpc.SerializeAsString());
}

}  // namespace skeletonlab::server
