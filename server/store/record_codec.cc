#include "store/record_codec.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/wire_format_lite.h>

#include <cstdint>
#include <map>

#include "convert/convert.h"
#include "store/records.pb.h"

namespace skeletonlab::server {
namespace {

namespace store_pb = ::skeletonlab::store;

Status Unreadable(std::string_view what) {
  return Status(StatusCode::kDataLoss, std::string(what) + " is unreadable");
}

void ToProto(const SelectionStep& s, store_pb::StoredSelectionStep* out) {
  for (NodeId n : s.added_nodes) out->add_added_nodes(Value(n));
  for (NodeId n : s.removed_nodes) out->add_removed_nodes(Value(n));
  for (const Link& l : s.added_branches) server::ToProto(l, out->add_added_branches());
  for (const Link& l : s.removed_branches) server::ToProto(l, out->add_removed_branches());
}

SelectionStep FromProto(const store_pb::StoredSelectionStep& p) {
  SelectionStep s;
  for (auto n : p.added_nodes()) s.added_nodes.push_back(NodeId{n});
  for (auto n : p.removed_nodes()) s.removed_nodes.push_back(NodeId{n});
  for (const auto& l : p.added_branches())
    s.added_branches.push_back(MakeLink(NodeId{l.a()}, NodeId{l.b()}));
  for (const auto& l : p.removed_branches())
    s.removed_branches.push_back(MakeLink(NodeId{l.a()}, NodeId{l.b()}));
  return s;
}

}  // namespace

std::string DeltaBlob(const Edit& edit) {
  v1::Delta d;
  ToProto(edit, &d);
  return d.SerializeAsString();
}

StatusOr<Edit> ParseDelta(const std::string& blob) {
  v1::Delta d;
  if (!d.ParseFromString(blob)) return Unreadable("a stored delta");
  return FromProto(d);
}

std::string StepBlob(const HistoryStep& meta, const Edit& edit) {
  store_pb::StoredStep p;
  ToProto(edit, p.mutable_edit());
  p.set_revision(meta.revision);
  p.set_op(meta.op);
  p.set_merge_key(meta.merge_key);
  return p.SerializeAsString();
}

std::string StepBlob(const HistoryStep& meta, std::string_view delta_blob) {
  // A message serializes its fields in field-number order, and a submessage
  // as a tag, its length and its own bytes: so field 1 (the edit) written by
  // hand ahead of the other fields gives the bytes of the StepBlob above.
  static_assert(store_pb::StoredStep::kEditFieldNumber == 1);
  store_pb::StoredStep rest;
  rest.set_revision(meta.revision);
  rest.set_op(meta.op);
  rest.set_merge_key(meta.merge_key);
  std::string out;
  out.reserve(delta_blob.size() + 16 + rest.ByteSizeLong());
  {
    google::protobuf::io::StringOutputStream stream(&out);
    google::protobuf::io::CodedOutputStream coded(&stream);
    constexpr std::uint32_t kLengthDelimited = 2;  // the wire type of a submessage
    coded.WriteTag((store_pb::StoredStep::kEditFieldNumber << 3) | kLengthDelimited);
    coded.WriteVarint64(delta_blob.size());
    coded.WriteRaw(delta_blob.data(), static_cast<int>(delta_blob.size()));
  }
  rest.AppendToString(&out);
  return out;
}

StatusOr<HistoryStep> ParseStep(const std::string& blob) {
  store_pb::StoredStep p;
  if (!p.ParseFromString(blob)) return Unreadable("a stored undo step");
  HistoryStep s;
  SKL_ASSIGN_OR_RETURN(s.edit, FromProto(p.edit()));
  s.revision = p.revision();
  s.op = p.op();
  s.merge_key = p.merge_key();
  return s;
}

std::string SelectionBlob(const SelectionData& d) {
  store_pb::StoredSelection p;
  for (NodeId n : d.nodes) p.add_nodes(Value(n));
  for (const Link& l : d.branches) ToProto(l, p.add_branches());
  for (const SelectionStep& s : d.undo) ToProto(s, p.add_undo());
  for (const SelectionStep& s : d.redo) ToProto(s, p.add_redo());
  return p.SerializeAsString();
}

StatusOr<SelectionData> ParseSelection(const std::string& blob) {
  store_pb::StoredSelection p;
  if (!p.ParseFromString(blob)) return Unreadable("a stored selection");
  SelectionData d;
  for (auto n : p.nodes()) d.nodes.push_back(NodeId{n});
  for (const auto& l : p.branches()) d.branches.push_back(MakeLink(NodeId{l.a()}, NodeId{l.b()}));
  for (const auto& s : p.undo()) d.undo.push_back(FromProto(s));
  for (const auto& s : p.redo()) d.redo.push_back(FromProto(s));
  return d;
}

std::string SnapshotBlob(const Skeleton& skeleton, const HistoryData& records) {
  // The skeleton is written node by node and link by link through one reused
  // message each (a 1 000 000-node snapshot built as one message made three
  // million of them first), into a buffer of the exact size (a first pass
  // adds the sizes up). The bytes are a StoredSnapshot all the same: a
  // message's fields may come in any order and in several runs, and a parser
  // merges them.
  using google::protobuf::io::CodedOutputStream;
  using google::protobuf::internal::WireFormatLite;
  v1::Node node;
  v1::Link link;
  v1::Skeleton rest;  // the skeleton but its nodes and links
  rest.set_next_id(Value(skeleton.next_id()));
  if (!skeleton.header().empty()) rest.set_header(skeleton.header());
  store_pb::StoredSnapshot snap;  // the snapshot but its skeleton
  std::map<std::string, std::uint32_t> user_index;
  auto index_of = [&](const std::string& u) {
    auto [it, inserted] = user_index.emplace(u, static_cast<std::uint32_t>(user_index.size()));
    if (inserted) snap.add_users(u);
    return it->second;
  };
  snap.mutable_node_changes()->Reserve(static_cast<int>(records.node_changes.size()));
  for (const auto& [n, lc] : records.node_changes) {
    auto* r = snap.add_node_changes();
    r->set_node(Value(n));
    r->set_user(index_of(lc.user));
    r->set_revision(lc.revision);
  }
  for (const auto& [l, lc] : records.link_changes) {
    auto* r = snap.add_link_changes();
    ToProto(l, r->mutable_link());
    r->set_user(index_of(lc.user));
    r->set_revision(lc.revision);
  }
  auto field_size = [](std::size_t n) {
    return 1 + CodedOutputStream::VarintSize64(n) + n;  // fields 1 and 2: one-byte tags
  };
  std::size_t skeleton_size = rest.ByteSizeLong();
  skeleton.ForEachNode([&](const Node& n) {
    node.Clear();
    ToProto(n, &node);
    skeleton_size += field_size(node.ByteSizeLong());
  });
  skeleton.ForEachLink([&](Link l) {
    ToProto(l, &link);
    skeleton_size += field_size(link.ByteSizeLong());
  });
  const std::size_t total = field_size(skeleton_size) + snap.ByteSizeLong();
  std::string out(total, '\0');
  {
    google::protobuf::io::ArrayOutputStream stream(out.data(), static_cast<int>(out.size()));
    CodedOutputStream coded(&stream);
    auto write = [&](int field, const google::protobuf::MessageLite& m) {
      coded.WriteTag(WireFormatLite::MakeTag(field, WireFormatLite::WIRETYPE_LENGTH_DELIMITED));
      coded.WriteVarint64(m.ByteSizeLong());
      m.SerializeWithCachedSizes(&coded);
    };
    coded.WriteTag(WireFormatLite::MakeTag(store_pb::StoredSnapshot::kSkeletonFieldNumber,
                                           WireFormatLite::WIRETYPE_LENGTH_DELIMITED));
    coded.WriteVarint64(skeleton_size);
    skeleton.ForEachNode([&](const Node& n) {
      node.Clear();
      ToProto(n, &node);
      write(v1::Skeleton::kNodesFieldNumber, node);
    });
    skeleton.ForEachLink([&](Link l) {
      ToProto(l, &link);
      write(v1::Skeleton::kLinksFieldNumber, link);
    });
    rest.SerializeWithCachedSizes(&coded);
    snap.SerializeWithCachedSizes(&coded);
    SKL_CHECK(!coded.HadError() && static_cast<std::size_t>(coded.ByteCount()) == total);
  }
  return out;
}

StatusOr<SnapshotRecord> ParseSnapshot(const std::string& blob, std::string_view what) {
  store_pb::StoredSnapshot snap;
  if (!snap.ParseFromString(blob)) return Unreadable(what);
  SnapshotRecord out;
  SKL_ASSIGN_OR_RETURN(out.skeleton, FromProto(snap.skeleton()));
  const auto& users = snap.users();
  for (const auto& r : snap.node_changes())
    if (r.user() < static_cast<std::uint32_t>(users.size()))
      out.node_changes.emplace_back(NodeId{r.node()}, LastChange{users[r.user()], r.revision()});
  for (const auto& r : snap.link_changes())
    if (r.user() < static_cast<std::uint32_t>(users.size()))
      out.link_changes.emplace_back(MakeLink(NodeId{r.link().a()}, NodeId{r.link().b()}),
                                    LastChange{users[r.user()], r.revision()});
  return out;
}

StatusOr<Skeleton> ParseSnapshotSkeleton(const std::string& blob, std::string_view what) {
  store_pb::StoredSnapshot snap;
  if (!snap.ParseFromString(blob)) return Unreadable(what);
  return FromProto(snap.skeleton());
}

}  // namespace skeletonlab::server
