#include "convert/formats.h"

#include "convert/convert.h"
#include "skeletonlab/io/format.h"
#include "skeletonlab/v1/catalog.h"

namespace skeletonlab::server {

// The two enums meet by name: the proto's (format) option and the core's
// FormatName are the same words ("polylines"); the conversion test checks
// every value.
StatusOr<SkeletonFormat> FormatFromProto(v1::SkeletonFormat f) {
  if (f != v1::SKELETON_FORMAT_UNSPECIFIED)
    if (std::optional<SkeletonFormat> core = FormatFromName(v1::FormatName(f))) return *core;
  return Status::InvalidArgument("unknown skeleton format " + std::to_string(f))
      .WithReason("UNKNOWN_FORMAT");
}

v1::SkeletonFormat FormatToProto(SkeletonFormat f) {
  return v1::FormatByName(std::string(FormatName(f)));
}

void ToProto(const ImportReport& r, v1::ImportReport* out) {
  out->set_format(FormatToProto(r.format));
  out->set_nodes(r.nodes);
  out->set_links(r.links);
  out->set_components(r.components);
  for (const Repair& rep : r.repairs) {
    v1::ImportRepair* p = out->add_repairs();
    p->set_kind(rep.kind);
    p->set_count(rep.count);
    p->set_message(rep.message);
    for (auto line : rep.lines) p->add_lines(line);
  }
}

void ToProto(const ExportReport& r, v1::ExportReport* out) {
  out->set_format(FormatToProto(r.format));
  out->set_nodes(r.nodes);
  out->set_links(r.links);
  for (const ExportReport::Loss& l : r.lost) out->add_lost(l.what);
}

DocumentComment CommentToCore(const v1::Comment& c) {
  DocumentComment d;
  if (c.id().size() > 1) d.id = std::strtoull(c.id().c_str() + 1, nullptr, 10);
  d.author = c.author();
  d.text = c.text();
  d.resolved = c.resolved();
  if (c.has_node()) {
    d.anchor = DocumentComment::Anchor::kNode;
    d.node = NodeId{c.node()};
  } else if (c.has_branch()) {
    d.anchor = DocumentComment::Anchor::kBranch;
    d.branch = MakeLink(NodeId{c.branch().a()}, NodeId{c.branch().b()});
  }
  if (c.has_position()) d.position = FromProto(c.position());
  d.time_ms = c.create_time_ms();
  d.update_time_ms = c.update_time_ms();
  d.revision = c.revision();
  d.resolved_by = c.resolved_by();
  d.resolved_time_ms = c.resolved_time_ms();
  if (c.reply_to().size() > 1) d.reply_to = std::strtoull(c.reply_to().c_str() + 1, nullptr, 10);
  d.orphaned = c.orphaned();
  return d;
}

v1::Comment CommentFromCore(const DocumentComment& d) {
  v1::Comment c;
  c.set_id("c" + std::to_string(d.id));
  c.set_author(d.author);
  c.set_text(d.text);
  c.set_resolved(d.resolved);
  if (d.anchor == DocumentComment::Anchor::kNode) c.set_node(Value(d.node));
  if (d.anchor == DocumentComment::Anchor::kBranch) ToProto(d.branch, c.mutable_branch());
  if (d.position) ToProto(*d.position, c.mutable_position());
  c.set_create_time_ms(d.time_ms);
  c.set_update_time_ms(d.update_time_ms ? d.update_time_ms : d.time_ms);
  c.set_revision(d.revision);
  if (d.resolved) {
    c.set_resolved_by(d.resolved_by);
    c.set_resolved_time_ms(d.resolved_time_ms);
  }
  if (d.reply_to != 0) c.set_reply_to("c" + std::to_string(d.reply_to));
  c.set_orphaned(d.orphaned);
  return c;
}

std::string BaseName(const std::string& path) {
  std::size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  std::size_t dot = name.find_last_of('.');
  if (dot != std::string::npos && dot > 0) name = name.substr(0, dot);
  return name;
}

}  // namespace skeletonlab::server
