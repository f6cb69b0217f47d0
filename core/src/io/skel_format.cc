#include "skeletonlab/io/skel_format.h"

#include <algorithm>
#include <vector>

#include "io/assembler.h"
#include "io/export_util.h"
#include "io/text_scan.h"

namespace skeletonlab {
namespace {

using io_internal::SkeletonAssembler;

constexpr std::string_view kHeader = "ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST";
constexpr std::string_view kArticulations = "ARTICULATIONS";
constexpr std::string_view kNextId = "NEXT_ID";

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

// `ARTICULATIONS k ids..` or `NEXT_ID n`; false when the line is neither.
StatusOr<bool> ReadExtension(std::string_view text, std::int64_t line, SkeletonAssembler* out) {
  using namespace io_internal;
  Tokens t(text);
  std::string_view key;
  t.Next(&key);
  if (key == kArticulations) {
    std::uint64_t k;
    SKL_RETURN_IF_ERROR(ReadCount(t, line, "the number of articulations", &k));
    std::uint64_t listed = 0;
    std::string_view tok;
    while (t.Next(&tok)) {
      std::int64_t id;
      if (ParseInt64(tok, &id) != NumberResult::kOk || id < 0)
        return ExpectedError(line, "an articulation node id", tok);
      out->RequestArticulation(static_cast<std::uint64_t>(id), line);
      ++listed;
    }
    if (listed != k)
      return LineError(line, kCountMismatch,
                       "ARTICULATIONS declares " + std::to_string(k) + " nodes but lists " +
                           std::to_string(listed));
    return true;
  }
  if (key == kNextId) {
    std::uint64_t next;
    SKL_RETURN_IF_ERROR(ReadCount(t, line, "the next id", &next));
    if (!t.AtEnd()) return LineError(line, kParseError, "unexpected values after NEXT_ID");
    out->RequestNextId(next, line);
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
    if (first == kArticulations || first == kNextId) {
      return LineError(lines.line_number(), kCountMismatch,
                       "found " + std::string(first) + " after " + std::to_string(read) +
                           " of the " + std::to_string(count) + " node records announced on line " +
                           std::to_string(count_line));
    }
    SKL_RETURN_IF_ERROR(ReadRecord(text, lines.line_number(), &assembler, &scratch));
    ++read;
  }
  while (lines.NextNonBlank(&text)) {
    SKL_ASSIGN_OR_RETURN(bool extension, ReadExtension(text, lines.line_number(), &assembler));
    if (!extension) {
      return LineError(lines.line_number(), kCountMismatch,
                       "more node records than the " + std::to_string(count) +
                           " announced on line " + std::to_string(count_line));
    }
  }

  SkeletonAssembler::Options options;
  options.listed_from_both_ends = true;
  return assembler.Finish(SkeletonFormat::kSkel, options);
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
  std::vector<NodeId> articulations;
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
  }
  if (!articulations.empty()) {
    out += kArticulations;
    out += ' ';
    AppendUint(&out, articulations.size());
    for (NodeId id : articulations) {
      out += ' ';
      AppendUint(&out, Value(id));
    }
    out += '\n';
  }
  std::uint64_t implied_next = ids.empty() ? 0 : Value(ids.back()) + 1;
  if (Value(skeleton.next_id()) > implied_next) {
    out += kNextId;
    out += ' ';
    AppendUint(&out, Value(skeleton.next_id()));
    out += '\n';
  }
  if (report != nullptr)
    io_internal::BeginReport(skeleton, SkeletonFormat::kSkel, skeleton.LinkCount(), report);
  return out;
}

}  // namespace skeletonlab
