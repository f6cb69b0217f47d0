#include "skeletonlab/io/skel_format.h"

#include <algorithm>
#include <limits>
#include <map>
#include <vector>

#include "io/assembler.h"
#include "io/export_util.h"
#include "io/header_text.h"
#include "io/text_scan.h"

namespace skeletonlab {
namespace {

using io_internal::SkeletonAssembler;

constexpr std::string_view kHeader = "ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST";
constexpr std::string_view kArticulations = "ARTICULATIONS";
constexpr std::string_view kType = "TYPE";
constexpr std::string_view kTag = "TAG";
constexpr std::string_view kLocked = "LOCKED";
constexpr std::string_view kNextId = "NEXT_ID";
constexpr std::string_view kHeaderLine = "HEADER";

bool IsExtensionKey(std::string_view key) {
  return key == kArticulations || key == kType || key == kTag || key == kLocked || key == kNextId ||
         key == kHeaderLine;
}

// A tag as one token: '%', spaces, control bytes and DEL as %XX; other bytes,
// UTF-8 included, as they are.
void AppendPercentEncoded(std::string* out, std::string_view tag) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  for (char c : tag) {
    const auto b = static_cast<unsigned char>(c);
    if (b <= 0x20 || b == 0x7f || c == '%') {
      *out += '%';
      *out += kHex[b >> 4];
      *out += kHex[b & 15];
    } else {
      *out += c;
    }
  }
}

// The inverse; false for a '%' not followed by two hex digits.
bool PercentDecode(std::string_view token, std::string* out) {
  auto hex = [](char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  out->clear();
  for (std::size_t i = 0; i < token.size(); ++i) {
    if (token[i] != '%') {
      *out += token[i];
      continue;
    }
    if (i + 2 >= token.size()) return false;
    const int hi = hex(token[i + 1]), lo = hex(token[i + 2]);
    if (hi < 0 || lo < 0) return false;
    *out += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  return true;
}

// Same tokens, whatever the spacing.
bool SameTokens(std::string_view a, std::string_view b) {
  io_internal::Tokens ta(a), tb(b);
  std::string_view x, y;
  while (true) {
    bool more_a = ta.Next(&x), more_b = tb.Next(&y);
    if (more_a != more_b) return false;
    if (!more_a) return true;
    if (x != y) return false;
  }
}

bool IsSingleInteger(std::string_view line) {
  io_internal::Tokens t(line);
  std::string_view tok;
  std::int64_t v;
  return t.Next(&tok) && io_internal::ParseInt64(tok, &v) == io_internal::NumberResult::kOk &&
         t.AtEnd();
}

bool StartsWithNumber(std::string_view line) {
  io_internal::Tokens t(line);
  std::string_view tok;
  double v;
  return t.Next(&tok) &&
         io_internal::ParseDouble(tok, &v) != io_internal::NumberResult::kNotANumber;
}

// One node record. Neighbours go to the assembler as link requests.
Status ReadRecord(std::string_view text, std::int64_t line, SkeletonAssembler* out,
                  std::vector<std::uint64_t>* scratch) {
  using namespace io_internal;
  Tokens t(text);
  std::int64_t id;
  SKL_RETURN_IF_ERROR(ReadInt(t, line, "a node id", &id));
  if (id < 0) return LineError(line, kParseError, "negative node id " + std::to_string(id));
  Node node;
  node.id = NodeId{static_cast<std::uint64_t>(id)};
  SKL_RETURN_IF_ERROR(ReadFinite(t, line, "the x coordinate", &node.position.x()));
  SKL_RETURN_IF_ERROR(ReadFinite(t, line, "the y coordinate", &node.position.y()));
  SKL_RETURN_IF_ERROR(ReadFinite(t, line, "the z coordinate", &node.position.z()));
  SKL_RETURN_IF_ERROR(ReadRadius(t, line, &node.radius));
  std::uint64_t valence;
  SKL_RETURN_IF_ERROR(ReadCount(t, line, "the number of neighbours", &valence));
  scratch->clear();
  std::string_view tok;
  while (t.Next(&tok)) {
    std::int64_t n;
    if (ParseInt64(tok, &n) != NumberResult::kOk || n < 0)
      return ExpectedError(line, "a neighbour id", tok);
    scratch->push_back(static_cast<std::uint64_t>(n));
  }
  if (scratch->size() != valence)
    return LineError(line, kCountMismatch,
                     "node " + std::to_string(id) + " declares " + std::to_string(valence) +
                         " neighbours but lists " + std::to_string(scratch->size()));
  SKL_RETURN_IF_ERROR(out->AddNode(node, line));
  for (std::uint64_t n : *scratch)
    out->RequestLink(static_cast<std::uint64_t>(id), n, line, SkeletonAssembler::Lister::kFirst);
  return Status::Ok();
}

// The `k id1 .. idk` rest of an extension line; calls f(id) for each id.
template <typename F>
Status ReadIdList(io_internal::Tokens& t, std::int64_t line, std::string_view key, F&& f) {
  using namespace io_internal;
  std::uint64_t k;
  SKL_RETURN_IF_ERROR(ReadCount(t, line, "the number of nodes", &k));
  std::uint64_t listed = 0;
  std::string_view tok;
  while (t.Next(&tok)) {
    std::int64_t id;
    if (ParseInt64(tok, &id) != NumberResult::kOk || id < 0)
      return ExpectedError(line, "a node id", tok);
    f(static_cast<std::uint64_t>(id));
    ++listed;
  }
  if (listed != k)
    return LineError(line, kCountMismatch,
                     std::string(key) + " declares " + std::to_string(k) + " nodes but lists " +
                         std::to_string(listed));
  return Status::Ok();
}

// An extension line (see the header); false when the line is none.
StatusOr<bool> ReadExtension(std::string_view text, std::int64_t line, SkeletonAssembler* out,
                             io_internal::HeaderBuilder* header) {
  using namespace io_internal;
  Tokens t(text);
  std::string_view key;
  t.Next(&key);
  if (key == kArticulations) {
    SKL_RETURN_IF_ERROR(
        ReadIdList(t, line, key, [&](std::uint64_t id) { out->RequestArticulation(id, line); }));
    return true;
  }
  if (key == kType) {
    std::uint64_t type;
    SKL_RETURN_IF_ERROR(ReadCount(t, line, "a node type", &type));
    if (type > std::numeric_limits<std::uint32_t>::max())
      return LineError(line, kParseError,
                       "the node type " + std::to_string(type) + " is above 4294967295");
    SKL_RETURN_IF_ERROR(ReadIdList(t, line, key, [&](std::uint64_t id) {
      out->RequestType(id, static_cast<std::uint32_t>(type), line);
    }));
    return true;
  }
  if (key == kTag) {
    std::string_view encoded;
    std::string tag;
    if (!t.Next(&encoded) || !PercentDecode(encoded, &tag))
      return ExpectedError(line, "a tag (percent-encoded)", encoded, encoded.empty());
    if (Status st = ValidateTag(tag); !st.ok()) return LineError(line, kBadTag, st.message());
    SKL_RETURN_IF_ERROR(
        ReadIdList(t, line, key, [&](std::uint64_t id) { out->RequestTag(id, tag, line); }));
    return true;
  }
  if (key == kLocked) {
    SKL_RETURN_IF_ERROR(
        ReadIdList(t, line, key, [&](std::uint64_t id) { out->RequestLock(id, line); }));
    return true;
  }
  if (key == kNextId) {
    std::uint64_t next;
    SKL_RETURN_IF_ERROR(ReadCount(t, line, "the next id", &next));
    if (!t.AtEnd()) return LineError(line, kParseError, "unexpected values after NEXT_ID");
    out->RequestNextId(next, line);
    return true;
  }
  if (key == kHeaderLine) {
    // The rest of the line after one space, exactly.
    std::string_view rest =
        text.substr(static_cast<std::size_t>(key.data() - text.data()) + key.size());
    if (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.remove_prefix(1);
    header->AddLine(WithoutCarriageReturn(rest), line);
    return true;
  }
  return false;
}

}  // namespace

StatusOr<ImportResult> ReadSkel(std::string_view content) {
  using namespace io_internal;
  SKL_RETURN_IF_ERROR(CheckNotEmpty(content, ".skel"));
  content = StripUtf8Bom(content);
  RepairLog log;
  SkeletonAssembler assembler(&log);
  LineReader lines(content);
  std::string_view text;

  // Header (line 1): any non-numeric line is accepted.
  lines.Next(&text);
  std::string_view count_text;
  std::int64_t count_line;
  if (SameTokens(text, kHeader)) {
    if (!lines.Next(&count_text))
      return LineError(lines.LastLineNumber(), kTruncated,
                       "the file ends after the header; expected the node count");
    count_line = lines.line_number();
  } else if (IsSingleInteger(text)) {
    log.Add(repair_kind::kHeaderRepaired, "the header line is missing; read without it", 1);
    count_text = text;
    count_line = 1;
  } else if (StartsWithNumber(text)) {
    return LineError(1, kParseError,
                     "expected the header line or the node count, found " + Quote(Trim(text)));
  } else {
    log.Add(repair_kind::kHeaderRepaired,
            "the header line is not the standard one; accepted as the header: " + Quote(Trim(text)),
            1);
    if (!lines.Next(&count_text))
      return LineError(lines.LastLineNumber(), kTruncated,
                       "the file ends after the header; expected the node count");
    count_line = lines.line_number();
  }

  std::uint64_t count;
  {
    Tokens t(count_text);
    SKL_RETURN_IF_ERROR(ReadCount(t, count_line, "the node count", &count));
    if (!t.AtEnd())
      return LineError(count_line, kParseError,
                       "expected only the node count, found " + Quote(Trim(count_text)));
  }
  // A node record has at least 12 bytes ("0 0 0 0 0 0\n"); links are listed twice.
  std::size_t capped = CappedReserve(count, content.size(), 12);
  assembler.Reserve(capped, 2 * capped);

  std::vector<std::uint64_t> scratch;
  std::uint64_t read = 0;
  while (read < count) {
    if (!lines.NextNonBlank(&text)) {
      return LineError(lines.LastLineNumber(), kTruncated,
                       "the file ends after " + std::to_string(read) + " of the " +
                           std::to_string(count) + " node records announced on line " +
                           std::to_string(count_line));
    }
    Tokens probe(text);
    std::string_view first;
    probe.Next(&first);
    if (IsExtensionKey(first)) {
      return LineError(lines.line_number(), kCountMismatch,
                       "found " + std::string(first) + " after " + std::to_string(read) +
                           " of the " + std::to_string(count) + " node records announced on line " +
                           std::to_string(count_line));
    }
    SKL_RETURN_IF_ERROR(ReadRecord(text, lines.line_number(), &assembler, &scratch));
    ++read;
  }
  HeaderBuilder header(&log);
  while (lines.NextNonBlank(&text)) {
    SKL_ASSIGN_OR_RETURN(bool extension,
                         ReadExtension(text, lines.line_number(), &assembler, &header));
    if (!extension) {
      return LineError(lines.line_number(), kCountMismatch,
                       "more node records than the " + std::to_string(count) +
                           " announced on line " + std::to_string(count_line));
    }
  }

  SkeletonAssembler::Options options;
  options.listed_from_both_ends = true;
  SKL_ASSIGN_OR_RETURN(ImportResult result, assembler.Finish(SkeletonFormat::kSkel, options));
  result.skeleton.set_header(header.Take());
  return result;
}

std::string WriteSkel(const Skeleton& skeleton, ExportReport* report) {
  using io_internal::AppendDouble;
  using io_internal::AppendUint;
  std::string out;
  out.reserve(64 + skeleton.NodeCount() * 128 + skeleton.LinkCount() * 24);
  out += kHeader;
  out += '\n';
  AppendUint(&out, skeleton.NodeCount());
  out += '\n';
  std::vector<NodeId> ids = skeleton.SortedIds();
  std::vector<NodeId> articulations, locked;
  std::map<std::uint32_t, std::vector<NodeId>> types;
  std::map<std::string, std::vector<NodeId>, std::less<>> tags;
  std::vector<NodeId> neighbors;
  for (NodeId id : ids) {
    const Node& n = skeleton.Get(id);
    AppendUint(&out, Value(id));
    for (double v : {n.position.x(), n.position.y(), n.position.z(), n.radius}) {
      out += ' ';
      AppendDouble(&out, v);
    }
    std::span<const NodeId> nb = skeleton.Neighbors(id);
    neighbors.assign(nb.begin(), nb.end());
    std::sort(neighbors.begin(), neighbors.end());
    out += ' ';
    AppendUint(&out, neighbors.size());
    for (NodeId m : neighbors) {
      out += ' ';
      AppendUint(&out, Value(m));
    }
    out += '\n';
    if (n.articulation) articulations.push_back(id);
    if (n.type != kUndefinedType) types[n.type].push_back(id);
    for (const std::string& tag : n.tags.items()) {
      auto it = tags.find(tag);
      if (it == tags.end()) it = tags.emplace(tag, std::vector<NodeId>()).first;
      it->second.push_back(id);
    }
    if (n.locked) locked.push_back(id);
  }
  // `<count> <ids>` and the end of the line.
  auto append_ids = [&](const std::vector<NodeId>& list) {
    out += ' ';
    AppendUint(&out, list.size());
    for (NodeId id : list) {
      out += ' ';
      AppendUint(&out, Value(id));
    }
    out += '\n';
  };
  if (!articulations.empty()) {
    out += kArticulations;
    append_ids(articulations);
  }
  for (const auto& [type, list] : types) {
    out += kType;
    out += ' ';
    AppendUint(&out, type);
    append_ids(list);
  }
  for (const auto& [tag, list] : tags) {
    out += kTag;
    out += ' ';
    AppendPercentEncoded(&out, tag);
    append_ids(list);
  }
  if (!locked.empty()) {
    out += kLocked;
    append_ids(locked);
  }
  std::uint64_t implied_next = ids.empty() ? 0 : Value(ids.back()) + 1;
  if (Value(skeleton.next_id()) > implied_next) {
    out += kNextId;
    out += ' ';
    AppendUint(&out, Value(skeleton.next_id()));
    out += '\n';
  }
  io_internal::ForEachHeaderLine(skeleton.header(), [&](std::string_view line) {
    out += kHeaderLine;
    if (!line.empty()) {
      out += ' ';
      out += line;
    }
    out += '\n';
  });
  if (report != nullptr)
    io_internal::BeginReport(skeleton, SkeletonFormat::kSkel, skeleton.LinkCount(), report);
  return out;
}

}  // namespace skeletonlab
