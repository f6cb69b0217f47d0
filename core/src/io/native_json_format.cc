#include "skeletonlab/io/native_json_format.h"

#include <limits>
#include <vector>

#include "io/assembler.h"
#include "io/export_util.h"
#include "io/header_text.h"
#include "io/json.h"
#include "io/text_scan.h"

namespace skeletonlab {
namespace {

using io_internal::JsonReader;
using io_internal::RepairLog;
using io_internal::SkeletonAssembler;

constexpr std::string_view kFormatTag = "skeletonlab";
constexpr std::uint64_t kVersion = 1;

// Reports the member whose value comes next as unknown (the value is skipped by
// the caller).
void Ignored(RepairLog* log, JsonReader& json) {
  json.Peek();
  log->Add(repair_kind::kIgnoredFields, "unknown members, skipped", json.line());
}

// A node's "tags": an array of strings, each a valid tag (BAD_TAG with its
// line otherwise), at most kMaxTagsPerNode once repeats are merged.
Status ReadTags(JsonReader& json, TagSet* tags) {
  json.Peek();
  const std::int64_t line = json.line();
  SKL_RETURN_IF_ERROR(json.BeginArray());
  std::vector<std::string> items;
  bool more;
  while (true) {
    SKL_RETURN_IF_ERROR(json.NextElement(&more));
    if (!more) break;
    json.Peek();
    const std::int64_t at = json.line();
    std::string tag;
    SKL_RETURN_IF_ERROR(json.ReadString(&tag));
    if (Status st = ValidateTag(tag); !st.ok())
      return io_internal::LineError(at, io_internal::kBadTag, st.message());
    items.push_back(std::move(tag));
  }
  TagSet set(std::move(items));
  if (set.size() > kMaxTagsPerNode)
    return io_internal::LineError(line, io_internal::kBadTag,
                                  "a node with " + std::to_string(set.size()) +
                                      " tags, more than " + std::to_string(kMaxTagsPerNode));
  *tags = std::move(set);
  return Status::Ok();
}

Status ReadNode(JsonReader& json, SkeletonAssembler* out, RepairLog* log) {
  json.Peek();  // to the node's first character
  const std::int64_t line = json.line();
  Node node;
  {
    std::uint64_t id;
    double v[4];
    bool flag;
    if (json.TryCanonicalNode(&id, v, &flag, &node.type, &node.locked)) {
      node.id = NodeId{id};
      node.position = Vec3(v[0], v[1], v[2]);
      node.radius = v[3];
      SKL_RETURN_IF_ERROR(out->AddNode(node, line));
      if (flag) out->RequestArticulation(id, line);
      return Status::Ok();
    }
  }
  SKL_RETURN_IF_ERROR(json.BeginObject());
  bool articulation = false;
  unsigned seen = 0;  // bits: id x y z r
  bool more;
  std::string_view key;
  while (true) {
    SKL_RETURN_IF_ERROR(json.NextMember(&more, &key));
    if (!more) break;
    if (key == "id") {
      std::uint64_t id;
      SKL_RETURN_IF_ERROR(json.ReadUint(&id));
      node.id = NodeId{id};
      seen |= 1;
    } else if (key == "x") {
      SKL_RETURN_IF_ERROR(json.ReadDouble(&node.position.x()));
      seen |= 2;
    } else if (key == "y") {
      SKL_RETURN_IF_ERROR(json.ReadDouble(&node.position.y()));
      seen |= 4;
    } else if (key == "z") {
      SKL_RETURN_IF_ERROR(json.ReadDouble(&node.position.z()));
      seen |= 8;
    } else if (key == "r") {
      SKL_RETURN_IF_ERROR(json.ReadDouble(&node.radius));
      seen |= 16;
    } else if (key == "articulation") {
      SKL_RETURN_IF_ERROR(json.ReadBool(&articulation));
    } else if (key == "type") {
      json.Peek();
      const std::int64_t at = json.line();
      std::uint64_t type;
      SKL_RETURN_IF_ERROR(json.ReadUint(&type));
      if (type > std::numeric_limits<std::uint32_t>::max())
        return io_internal::LineError(
            at, io_internal::kParseError,
            "the node type " + std::to_string(type) + " is above 4294967295");
      node.type = static_cast<std::uint32_t>(type);
    } else if (key == "tags") {
      SKL_RETURN_IF_ERROR(ReadTags(json, &node.tags));
    } else if (key == "locked") {
      SKL_RETURN_IF_ERROR(json.ReadBool(&node.locked));
    } else {
      Ignored(log, json);
      SKL_RETURN_IF_ERROR(json.SkipValue());
    }
  }
  if (seen != 31) {
    static constexpr const char* kNames[] = {"id", "x", "y", "z", "r"};
    std::string missing;
    for (int i = 0; i < 5; ++i)
      if (!(seen & (1u << i))) missing += std::string(missing.empty() ? "" : ", ") + kNames[i];
    return io_internal::LineError(line, io_internal::kParseError, "a node without " + missing);
  }
  SKL_RETURN_IF_ERROR(out->AddNode(node, line));
  if (articulation) out->RequestArticulation(Value(node.id), line);
  return Status::Ok();
}

Status ReadIdPair(JsonReader& json, std::uint64_t* a, std::uint64_t* b) {
  SKL_RETURN_IF_ERROR(json.BeginArray());
  bool more;
  SKL_RETURN_IF_ERROR(json.NextElement(&more));
  if (!more) return json.Error("a link needs two node ids");
  SKL_RETURN_IF_ERROR(json.ReadUint(a));
  SKL_RETURN_IF_ERROR(json.NextElement(&more));
  if (!more) return json.Error("a link needs two node ids");
  SKL_RETURN_IF_ERROR(json.ReadUint(b));
  SKL_RETURN_IF_ERROR(json.NextElement(&more));
  if (more) return json.Error("a link has more than two node ids");
  return Status::Ok();
}

Status ReadComment(JsonReader& json, DocumentComment* c, RepairLog* log) {
  SKL_RETURN_IF_ERROR(json.BeginObject());
  bool more;
  std::string_view key;
  while (true) {
    SKL_RETURN_IF_ERROR(json.NextMember(&more, &key));
    if (!more) return Status::Ok();
    if (key == "id") {
      SKL_RETURN_IF_ERROR(json.ReadUint(&c->id));
    } else if (key == "author") {
      json.Peek();
      const std::int64_t line = json.line();
      SKL_RETURN_IF_ERROR(json.ReadString(&c->author));
      SKL_RETURN_IF_ERROR(io_internal::CheckUtf8(c->author, line, "the author of a comment"));
    } else if (key == "text") {
      json.Peek();
      const std::int64_t line = json.line();
      SKL_RETURN_IF_ERROR(json.ReadString(&c->text));
      SKL_RETURN_IF_ERROR(io_internal::CheckUtf8(c->text, line, "the text of a comment"));
    } else if (key == "resolved") {
      SKL_RETURN_IF_ERROR(json.ReadBool(&c->resolved));
    } else if (key == "time_ms") {
      SKL_RETURN_IF_ERROR(json.ReadInt(&c->time_ms));
    } else if (key == "updated_ms") {
      SKL_RETURN_IF_ERROR(json.ReadInt(&c->update_time_ms));
    } else if (key == "revision") {
      SKL_RETURN_IF_ERROR(json.ReadUint(&c->revision));
    } else if (key == "resolved_by") {
      json.Peek();
      const std::int64_t line = json.line();
      SKL_RETURN_IF_ERROR(json.ReadString(&c->resolved_by));
      SKL_RETURN_IF_ERROR(
          io_internal::CheckUtf8(c->resolved_by, line, "the resolver of a comment"));
    } else if (key == "resolved_ms") {
      SKL_RETURN_IF_ERROR(json.ReadInt(&c->resolved_time_ms));
    } else if (key == "reply_to") {
      SKL_RETURN_IF_ERROR(json.ReadUint(&c->reply_to));
    } else if (key == "orphaned") {
      SKL_RETURN_IF_ERROR(json.ReadBool(&c->orphaned));
    } else if (key == "position") {
      if (json.ReadNullIfPresent()) {
        c->position.reset();
        continue;
      }
      Vec3 p;
      SKL_RETURN_IF_ERROR(json.BeginArray());
      for (int k = 0; k < 3; ++k) {
        SKL_RETURN_IF_ERROR(json.NextElement(&more));
        if (!more) return json.Error("a position needs three coordinates");
        SKL_RETURN_IF_ERROR(json.ReadDouble(&p[k]));
      }
      SKL_RETURN_IF_ERROR(json.NextElement(&more));
      if (more) return json.Error("a position has more than three coordinates");
      c->position = p;
    } else if (key == "anchor") {
      SKL_RETURN_IF_ERROR(json.BeginObject());
      std::string kind;
      bool has_node = false, has_link = false;
      std::uint64_t node = 0, la = 0, lb = 0;
      while (true) {
        SKL_RETURN_IF_ERROR(json.NextMember(&more, &key));
        if (!more) break;
        if (key == "kind") {
          SKL_RETURN_IF_ERROR(json.ReadString(&kind));
        } else if (key == "node") {
          SKL_RETURN_IF_ERROR(json.ReadUint(&node));
          has_node = true;
        } else if (key == "link") {
          SKL_RETURN_IF_ERROR(ReadIdPair(json, &la, &lb));
          has_link = true;
        } else {
          Ignored(log, json);
          SKL_RETURN_IF_ERROR(json.SkipValue());
        }
      }
      if (kind == "document") {
        c->anchor = DocumentComment::Anchor::kDocument;
      } else if (kind == "node" && has_node) {
        c->anchor = DocumentComment::Anchor::kNode;
        c->node = NodeId{node};
      } else if (kind == "branch" && has_link && la != lb) {
        c->anchor = DocumentComment::Anchor::kBranch;
        c->branch = MakeLink(NodeId{la}, NodeId{lb});
      } else {
        return json.Error(
            "a comment anchor must be {\"kind\":\"document\"}, "
            "{\"kind\":\"node\",\"node\":id} or "
            "{\"kind\":\"branch\",\"link\":[a,b]}");
      }
    } else {
      Ignored(log, json);
      SKL_RETURN_IF_ERROR(json.SkipValue());
    }
  }
}

Status ReadReview(JsonReader& json, DocumentReview* r, RepairLog* log) {
  SKL_RETURN_IF_ERROR(json.BeginObject());
  bool more;
  std::string_view key;
  bool has_user = false, has_node = false;
  while (true) {
    SKL_RETURN_IF_ERROR(json.NextMember(&more, &key));
    if (!more) break;
    if (key == "user") {
      json.Peek();
      const std::int64_t line = json.line();
      SKL_RETURN_IF_ERROR(json.ReadString(&r->user));
      SKL_RETURN_IF_ERROR(io_internal::CheckUtf8(r->user, line, "the user of a review mark"));
      has_user = !r->user.empty();
    } else if (key == "node") {
      std::uint64_t id = 0;
      SKL_RETURN_IF_ERROR(json.ReadUint(&id));
      r->node = NodeId{id};
      has_node = true;
    } else if (key == "revision") {
      SKL_RETURN_IF_ERROR(json.ReadUint(&r->revision));
    } else if (key == "time_ms") {
      SKL_RETURN_IF_ERROR(json.ReadInt(&r->time_ms));
    } else if (key == "stale_revision") {
      SKL_RETURN_IF_ERROR(json.ReadUint(&r->stale_revision));
    } else if (key == "stale_by") {
      json.Peek();
      const std::int64_t line = json.line();
      SKL_RETURN_IF_ERROR(json.ReadString(&r->stale_by));
      SKL_RETURN_IF_ERROR(io_internal::CheckUtf8(r->stale_by, line, "the author of a change"));
    } else {
      Ignored(log, json);
      SKL_RETURN_IF_ERROR(json.SkipValue());
    }
  }
  if (!has_user || !has_node)
    return json.Error("a review mark needs a \"user\" and a \"node\"");
  return Status::Ok();
}

}  // namespace

StatusOr<ImportResult> ReadNativeJson(std::string_view content) {
  using namespace io_internal;
  SKL_RETURN_IF_ERROR(CheckNotEmpty(content, "native JSON"));
  content = StripUtf8Bom(content);
  RepairLog log;
  SkeletonAssembler assembler(&log);
  // Every node has an "id" member: their count bounds the nodes (comments have
  // ids too); skeletons have about as many links as nodes.
  std::size_t ids = 0;
  for (std::size_t at = content.find("\"id\""); at != std::string_view::npos;
       at = content.find("\"id\"", at + 4))
    ++ids;
  assembler.Reserve(ids, ids);
  JsonReader json(content);
  DocumentExtras extras;
  std::string header;
  bool has_format = false, has_nodes = false;
  SKL_RETURN_IF_ERROR(json.BeginObject());
  bool more;
  std::string_view key;
  while (true) {
    SKL_RETURN_IF_ERROR(json.NextMember(&more, &key));
    if (!more) break;
    if (key == "format") {
      std::string f;
      json.Peek();
      const std::int64_t line = json.line();
      SKL_RETURN_IF_ERROR(json.ReadString(&f));
      if (f != kFormatTag)
        return LineError(line, kParseError,
                         "\"format\" is " + Quote(f) +
                             ", not \"skeletonlab\": not a SkeletonLab "
                             "document");
      has_format = true;
    } else if (key == "version") {
      json.Peek();
      const std::int64_t line = json.line();
      std::uint64_t v;
      SKL_RETURN_IF_ERROR(json.ReadUint(&v));
      if (v != kVersion)
        return LineError(line, "UNSUPPORTED_VERSION",
                         "document version " + std::to_string(v) + " is not supported (only 1)");
    } else if (key == "name") {
      // Text the document keeps must be UTF-8: every reply carries it.
      json.Peek();
      const std::int64_t line = json.line();
      SKL_RETURN_IF_ERROR(json.ReadString(&extras.name));
      SKL_RETURN_IF_ERROR(CheckUtf8(extras.name, line, "the document name"));
    } else if (key == "header") {
      json.Peek();
      const std::int64_t line = json.line();
      SKL_RETURN_IF_ERROR(json.ReadString(&header));
      SKL_RETURN_IF_ERROR(CheckUtf8(header, line, "the header"));
      CapHeader(&header, line, &log);
    } else if (key == "next_id") {
      json.Peek();
      const std::int64_t line = json.line();
      std::uint64_t next;
      SKL_RETURN_IF_ERROR(json.ReadUint(&next));
      assembler.RequestNextId(next, line);
    } else if (key == "nodes") {
      has_nodes = true;
      SKL_RETURN_IF_ERROR(json.BeginArray());
      while (true) {
        SKL_RETURN_IF_ERROR(json.NextElement(&more));
        if (!more) break;
        SKL_RETURN_IF_ERROR(ReadNode(json, &assembler, &log));
      }
    } else if (key == "links") {
      SKL_RETURN_IF_ERROR(json.BeginArray());
      while (true) {
        SKL_RETURN_IF_ERROR(json.NextElement(&more));
        if (!more) break;
        json.Peek();
        const std::int64_t line = json.line();
        std::uint64_t a, b;
        if (!json.TryCanonicalPair(&a, &b)) SKL_RETURN_IF_ERROR(ReadIdPair(json, &a, &b));
        assembler.RequestLink(a, b, line);
      }
    } else if (key == "comments") {
      SKL_RETURN_IF_ERROR(json.BeginArray());
      while (true) {
        SKL_RETURN_IF_ERROR(json.NextElement(&more));
        if (!more) break;
        DocumentComment c;
        SKL_RETURN_IF_ERROR(ReadComment(json, &c, &log));
        extras.comments.push_back(std::move(c));
      }
    } else if (key == "reviews") {
      SKL_RETURN_IF_ERROR(json.BeginArray());
      while (true) {
        SKL_RETURN_IF_ERROR(json.NextElement(&more));
        if (!more) break;
        DocumentReview r;
        SKL_RETURN_IF_ERROR(ReadReview(json, &r, &log));
        extras.reviews.push_back(std::move(r));
      }
    } else {
      Ignored(&log, json);
      SKL_RETURN_IF_ERROR(json.SkipValue());
    }
  }
  SKL_RETURN_IF_ERROR(json.ExpectEnd());
  if (!has_format)
    return LineError(1, kParseError,
                     "no \"format\":\"skeletonlab\" member: not a SkeletonLab document");
  if (!has_nodes) return LineError(1, kParseError, "the document has no \"nodes\" member");
  SKL_ASSIGN_OR_RETURN(ImportResult result,
                       assembler.Finish(SkeletonFormat::kNativeJson, SkeletonAssembler::Options{}));
  result.extras = std::move(extras);
  result.skeleton.set_header(std::move(header));
  return result;
}

std::string WriteNativeJson(const Skeleton& skeleton, const DocumentExtras* extras,
                            ExportReport* report) {
  using namespace io_internal;
  std::string out;
  out.reserve(skeleton.NodeCount() * 176 + skeleton.LinkCount() * 28 + skeleton.header().size() +
              256);
  out += "{\"format\":\"skeletonlab\",\"version\":1,\"name\":";
  AppendJsonString(&out, extras ? std::string_view(extras->name) : std::string_view());
  out += ",\"next_id\":";
  AppendUint(&out, Value(skeleton.next_id()));
  if (!skeleton.header().empty()) {
    out += ",\n\"header\":";
    AppendJsonString(&out, skeleton.header());
  }
  out += ",\n\"nodes\":[";
  bool first = true;
  for (NodeId id : skeleton.SortedIds()) {
    const Node& n = skeleton.Get(id);
    out += first ? "\n{\"id\":" : ",\n{\"id\":";
    first = false;
    AppendUint(&out, Value(id));
    out += ",\"x\":";
    AppendDouble(&out, n.position.x());
    out += ",\"y\":";
    AppendDouble(&out, n.position.y());
    out += ",\"z\":";
    AppendDouble(&out, n.position.z());
    out += ",\"r\":";
    AppendDouble(&out, n.radius);
    out += n.articulation ? ",\"articulation\":true" : ",\"articulation\":false";
    if (n.type != kUndefinedType) {
      out += ",\"type\":";
      AppendUint(&out, n.type);
    }
    if (n.locked) out += ",\"locked\":true";
    if (!n.tags.empty()) {
      out += ",\"tags\":[";
      bool first_tag = true;
      for (const std::string& t : n.tags.items()) {
        if (!first_tag) out += ',';
        first_tag = false;
        AppendJsonString(&out, t);
      }
      out += ']';
    }
    out += '}';
  }
  out += "],\n\"links\":[";
  first = true;
  for (Link l : skeleton.SortedLinks()) {
    out += first ? "\n[" : ",\n[";
    first = false;
    AppendUint(&out, Value(l.a));
    out += ',';
    AppendUint(&out, Value(l.b));
    out += ']';
  }
  out += "],\n\"comments\":[";
  if (extras != nullptr) {
    first = true;
    for (const DocumentComment& c : extras->comments) {
      out += first ? "\n{\"id\":" : ",\n{\"id\":";
      first = false;
      AppendUint(&out, c.id);
      out += ",\"author\":";
      AppendJsonString(&out, c.author);
      out += ",\"text\":";
      AppendJsonString(&out, c.text);
      out += c.resolved ? ",\"resolved\":true" : ",\"resolved\":false";
      out += ",\"anchor\":";
      switch (c.anchor) {
        case DocumentComment::Anchor::kDocument:
          out += "{\"kind\":\"document\"}";
          break;
        case DocumentComment::Anchor::kNode:
          out += "{\"kind\":\"node\",\"node\":";
          AppendUint(&out, Value(c.node));
          out += '}';
          break;
        case DocumentComment::Anchor::kBranch:
          out += "{\"kind\":\"branch\",\"link\":[";
          AppendUint(&out, Value(c.branch.a));
          out += ',';
          AppendUint(&out, Value(c.branch.b));
          out += "]}";
          break;
      }
      out += ",\"position\":";
      if (c.position && c.position->allFinite()) {
        out += '[';
        for (int k = 0; k < 3; ++k) {
          if (k > 0) out += ',';
          AppendDouble(&out, (*c.position)[k]);
        }
        out += ']';
      } else {
        out += "null";
      }
      out += ",\"time_ms\":";
      AppendInt(&out, c.time_ms);
      if (c.update_time_ms != 0) {
        out += ",\"updated_ms\":";
        AppendInt(&out, c.update_time_ms);
      }
      if (c.revision != 0) {
        out += ",\"revision\":";
        AppendUint(&out, c.revision);
      }
      if (!c.resolved_by.empty()) {
        out += ",\"resolved_by\":";
        AppendJsonString(&out, c.resolved_by);
        out += ",\"resolved_ms\":";
        AppendInt(&out, c.resolved_time_ms);
      }
      if (c.reply_to != 0) {
        out += ",\"reply_to\":";
        AppendUint(&out, c.reply_to);
      }
      if (c.orphaned) out += ",\"orphaned\":true";
      out += '}';
    }
  }
  out += "]";
  // Review marks: written only when there are some, so that a document
  // without them reads as before.
  if (extras != nullptr && !extras->reviews.empty()) {
    out += ",\n\"reviews\":[";
    first = true;
    for (const DocumentReview& r : extras->reviews) {
      out += first ? "\n{\"user\":" : ",\n{\"user\":";
      first = false;
      AppendJsonString(&out, r.user);
      out += ",\"node\":";
      AppendUint(&out, Value(r.node));
      out += ",\"revision\":";
      AppendUint(&out, r.revision);
      out += ",\"time_ms\":";
      AppendInt(&out, r.time_ms);
      if (r.stale_revision != 0) {
        out += ",\"stale_revision\":";
        AppendUint(&out, r.stale_revision);
        out += ",\"stale_by\":";
        AppendJsonString(&out, r.stale_by);
      }
      out += '}';
    }
    out += "]";
  }
  out += "}\n";
  if (report != nullptr)
    io_internal::BeginReport(skeleton, SkeletonFormat::kNativeJson, skeleton.LinkCount(), report);
  return out;
}

}  // namespace skeletonlab
