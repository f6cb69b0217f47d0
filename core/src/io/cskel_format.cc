#include "skeletonlab/io/cskel_format.h"

#include <cmath>
#include <vector>

#include "io/assembler.h"
#include "io/export_util.h"
#include "io/text_scan.h"

namespace skeletonlab {
namespace {

// Whitespace-separated values across lines, each with its line.
class TokenStream {
 public:
  explicit TokenStream(std::string_view text) : lines_(text), tokens_({}) {}

  bool Next(std::string_view* token) {
    while (!tokens_.Next(token)) {
      std::string_view line;
      if (!lines_.Next(&line)) return false;
      tokens_ = io_internal::Tokens(line);
    }
    return true;
  }
  std::int64_t line() const { return lines_.line_number(); }
  std::int64_t last_line() const { return lines_.LastLineNumber(); }

 private:
  io_internal::LineReader lines_;
  io_internal::Tokens tokens_;
};

// Where the reader is, for the message of a truncated file; formatted only then.
struct Where {
  const char* block;  // "vertex", "edge record", "count"
  std::int64_t index, total;
};

Status Truncated(const TokenStream& s, const Where& w) {
  std::string what = w.total < 0 ? std::string("the vertex and edge counts")
                                 : std::string("the end of ") + w.block + " " +
                                       std::to_string(w.index) + " of " + std::to_string(w.total);
  return io_internal::LineError(s.last_line(), io_internal::kTruncated,
                                "the file ends before " + what);
}

Status NextDouble(TokenStream& s, const char* what, const Where& where, double* out) {
  using namespace io_internal;
  std::string_view tok;
  if (!s.Next(&tok)) return Truncated(s, where);
  switch (ParseDouble(tok, out)) {
    case NumberResult::kOk:
      if (std::isfinite(*out)) return Status::Ok();
      [[fallthrough]];
    case NumberResult::kOutOfRange:
      return LineError(s.line(), kNonFinite,
                       std::string(what) + " " + Quote(tok) + " is not a finite number");
    case NumberResult::kNotANumber:
      break;
  }
  return ExpectedError(s.line(), what, tok);
}

Status NextInt(TokenStream& s, const char* what, const Where& where, std::int64_t* out) {
  using namespace io_internal;
  std::string_view tok;
  if (!s.Next(&tok)) return Truncated(s, where);
  if (ParseInt64(tok, out) != NumberResult::kOk) return ExpectedError(s.line(), what, tok);
  return Status::Ok();
}

}  // namespace

StatusOr<ImportResult> ReadCskel(std::string_view content) {
  using namespace io_internal;
  SKL_RETURN_IF_ERROR(CheckNotEmpty(content, ".cskel"));
  content = StripUtf8Bom(content);
  RepairLog log;
  SkeletonAssembler assembler(&log);
  TokenStream s(content);
  std::int64_t nv, ne;
  const Where counts{"count", 0, -1};
  SKL_RETURN_IF_ERROR(NextInt(s, "the vertex count", counts, &nv));
  const std::int64_t count_line = s.line();
  SKL_RETURN_IF_ERROR(NextInt(s, "the edge count", counts, &ne));
  if (nv < 0 || ne < 0) return LineError(count_line, kParseError, "negative vertex or edge count");
  // A vertex takes at least 6 bytes ("0 0 0\n"), an edge record at least 12.
  assembler.Reserve(CappedReserve(static_cast<std::uint64_t>(nv), content.size(), 6),
                    CappedReserve(static_cast<std::uint64_t>(ne), content.size(), 12));
  for (std::int64_t i = 0; i < nv; ++i) {
    const Where where{"vertex", i, nv};
    Node node;
    node.id = NodeId{static_cast<std::uint64_t>(i)};
    SKL_RETURN_IF_ERROR(NextDouble(s, "the x coordinate", where, &node.position.x()));
    const std::int64_t line = s.line();
    SKL_RETURN_IF_ERROR(NextDouble(s, "the y coordinate", where, &node.position.y()));
    SKL_RETURN_IF_ERROR(NextDouble(s, "the z coordinate", where, &node.position.z()));
    SKL_RETURN_IF_ERROR(assembler.AddNode(node, line));
  }
  for (std::int64_t i = 0; i < ne; ++i) {
    const Where where{"edge record", i, ne};
    std::int64_t a, b, k;
    SKL_RETURN_IF_ERROR(NextInt(s, "a vertex index", where, &a));
    const std::int64_t line = s.line();
    SKL_RETURN_IF_ERROR(NextInt(s, "a vertex index", where, &b));
    double f;
    for (int j = 0; j < 3; ++j)
      SKL_RETURN_IF_ERROR(NextDouble(s, "a float of an edge record", where, &f));
    SKL_RETURN_IF_ERROR(NextInt(s, "the length of an edge record's list", where, &k));
    if (k < 0) return LineError(s.line(), kParseError, "negative list length " + std::to_string(k));
    for (std::int64_t j = 0; j < k; ++j) {
      std::int64_t ignored;
      SKL_RETURN_IF_ERROR(NextInt(s, "an integer of an edge record's list", where, &ignored));
    }
    if (a < 0 || b < 0) {
      log.Add(repair_kind::kMissingNodeLinks, "links to nodes that do not exist, dropped", line);
      continue;
    }
    assembler.RequestLink(static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(b), line);
  }
  std::string_view extra;
  if (s.Next(&extra))
    return LineError(s.line(), kCountMismatch,
                     "values after the " + std::to_string(nv) + " vertices and " +
                         std::to_string(ne) + " edge records announced on line " +
                         std::to_string(count_line) + ": " + Quote(extra));
  if (ne > 0)
    log.Add(repair_kind::kIgnoredFields,
            "the three floats and the index list of each edge record are not kept", 0, std::nullopt,
            static_cast<std::size_t>(ne));
  if (nv > 0)
    log.Add(repair_kind::kNoRadii, "the format has no radii; every radius is 0", 0, std::nullopt,
            static_cast<std::size_t>(nv));
  SkeletonAssembler::Options options;
  options.has_radii = false;
  return assembler.Finish(SkeletonFormat::kCskel, options);
}

std::string WriteCskel(const Skeleton& skeleton, ExportReport* report) {
  using namespace io_internal;
  std::string out;
  out.reserve(skeleton.NodeCount() * 80 + skeleton.LinkCount() * 36 + 32);
  AppendUint(&out, skeleton.NodeCount());
  out += ' ';
  AppendUint(&out, skeleton.LinkCount());
  out += '\n';
  const VertexIndex index(skeleton, 0);
  for (NodeId id : index.ids()) {
    const Vec3& p = skeleton.Get(id).position;
    for (int k = 0; k < 3; ++k) {
      if (k > 0) out += ' ';
      AppendDouble(&out, p[k]);
    }
    out += '\n';
  }
  for (Link l : skeleton.SortedLinks()) {
    index.AppendLink(l, &out);
    out += " 0 0 0 0\n";
  }
  if (report != nullptr) {
    BeginReport(skeleton, SkeletonFormat::kCskel, skeleton.LinkCount(), report);
    AddLostRadii(skeleton, report);
    AddLostIndexed(skeleton, index, report);
  }
  return out;
}

}  // namespace skeletonlab
