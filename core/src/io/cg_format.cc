#include "skeletonlab/io/cg_format.h"

#include <charconv>
#include <optional>
#include <vector>

#include "io/assembler.h"
#include "io/export_util.h"
#include "io/text_scan.h"

namespace skeletonlab {
namespace {

using io_internal::RepairLog;

// The integer after `key` ("NV:") in a header line, nullopt when absent.
std::optional<std::int64_t> HeaderValue(std::string_view text, std::string_view key) {
  std::size_t pos = text.find(key);
  if (pos == std::string_view::npos) return std::nullopt;
  pos += key.size();
  while (pos < text.size() && io_internal::IsSpace(text[pos])) ++pos;
  std::int64_t v;
  auto r = std::from_chars(text.data() + pos, text.data() + text.size(), v);
  if (r.ec != std::errc()) return std::nullopt;
  return v;
}

struct RawEdge {
  std::int64_t a, b;
  std::int64_t line;
};

StatusOr<ImportResult> ReadCgImpl(std::string_view content, bool cgr) {
  using namespace io_internal;
  SKL_RETURN_IF_ERROR(CheckNotEmpty(content, cgr ? ".cgr" : ".cg"));
  content = StripUtf8Bom(content);
  RepairLog log;
  SkeletonAssembler assembler(&log);
  LineReader lines(content);
  std::string_view text;

  std::optional<std::int64_t> dim, nv, ne;
  std::int64_t header_line = 0;
  std::vector<Vec3> positions;
  std::vector<double> radii;
  std::vector<std::int64_t> vertex_lines;
  std::vector<RawEdge> edges;
  std::optional<bool> has_radius;  // decided by the first v line
  bool radius_column = cgr;

  while (lines.Next(&text)) {
    const std::int64_t line = lines.line_number();
    std::string_view trimmed = Trim(text);
    if (trimmed.empty()) continue;
    if (trimmed[0] == '#') {
      if (header_line == 0 && trimmed.find("NV:") != std::string_view::npos) {
        if (!positions.empty() || !edges.empty())
          return LineError(line, kParseError, "the # D NV NE header comes after records");
        header_line = line;
        dim = HeaderValue(trimmed, "D:");
        nv = HeaderValue(trimmed, "NV:");
        ne = HeaderValue(trimmed, "NE:");
        if (!nv || *nv < 0 || (ne && *ne < 0) || (dim && *dim < 0))
          return LineError(line, kParseError, "cannot read the header " + Quote(trimmed));
        if (dim && *dim == 4) radius_column = true;
      }
      continue;  // other # lines are comments
    }
    Tokens t(text);
    std::string_view key;
    t.Next(&key);
    if (key == "v") {
      if (nv && static_cast<std::int64_t>(positions.size()) == *nv)
        return LineError(line, kCountMismatch,
                         "more v lines than the NV:" + std::to_string(*nv) + " of the header");
      Vec3 p;
      SKL_RETURN_IF_ERROR(ReadFinite(t, line, "the x coordinate", &p.x()));
      SKL_RETURN_IF_ERROR(ReadFinite(t, line, "the y coordinate", &p.y()));
      SKL_RETURN_IF_ERROR(ReadFinite(t, line, "the z coordinate", &p.z()));
      double r = 0;
      if (radius_column) {
        bool here = !t.AtEnd();
        if (!has_radius) has_radius = here;
        if (here != *has_radius)
          return LineError(line, kParseError,
                           here ? "this v line has a radius, the earlier ones have none"
                                : "this v line has no radius, the earlier ones have one");
        if (here) SKL_RETURN_IF_ERROR(ReadRadius(t, line, &r));
      }
      if (!t.AtEnd())
        log.Add(repair_kind::kExtraValues,
                radius_column ? "values after the radius on v lines, ignored"
                              : "values after z on v lines, ignored",
                line, NodeId{positions.size()});
      positions.push_back(p);
      radii.push_back(r);
      vertex_lines.push_back(line);
    } else if (key == "e") {
      if (ne && static_cast<std::int64_t>(edges.size()) == *ne)
        return LineError(line, kCountMismatch,
                         "more e lines than the NE:" + std::to_string(*ne) + " of the header");
      RawEdge e{0, 0, line};
      SKL_RETURN_IF_ERROR(ReadInt(t, line, "a vertex index", &e.a));
      SKL_RETURN_IF_ERROR(ReadInt(t, line, "a vertex index", &e.b));
      if (!t.AtEnd())
        log.Add(repair_kind::kExtraValues, "values after the two indices of e lines, ignored",
                line);
      edges.push_back(e);
    } else {
      return LineError(line, kParseError, "expected a v, e or # line, found " + Quote(trimmed));
    }
  }

  const std::int64_t last = lines.LastLineNumber();
  const auto vcount = static_cast<std::int64_t>(positions.size());
  const auto ecount = static_cast<std::int64_t>(edges.size());
  if (nv && vcount < *nv) {
    if (edges.empty())
      return LineError(last, kTruncated,
                       "the file ends after " + std::to_string(vcount) +
                           " of the NV:" + std::to_string(*nv) + " vertices of the header");
    return LineError(header_line, kCountMismatch,
                     "the header announces NV:" + std::to_string(*nv) + " but the file has " +
                         std::to_string(vcount) + " v lines");
  }
  if (ne && ecount < *ne)
    return LineError(last, kTruncated,
                     "the file ends after " + std::to_string(ecount) +
                         " of the NE:" + std::to_string(*ne) + " edges of the header");
  if (header_line == 0) {
    if (positions.empty() && edges.empty())
      return LineError(last, kEmptyFile, "the .cg file has neither a header nor records");
    log.Add(repair_kind::kHeaderRepaired,
            "no # D:3 NV:n NE:m header; read without it (counts not checked)", 1);
  }
  if (dim && *dim != 3) {
    std::string m = "the header says D:" + std::to_string(*dim);
    if (*dim == 4)
      m += has_radius.value_or(false) ? "; the fourth value of v lines is read as the radius"
                                      : ", but v lines have 3 values; read as 3D points";
    else
      m += "; read as 3D points";
    log.Add(repair_kind::kHeaderDimension, m, header_line);
  }

  // Index base.
  bool zero = false, top = false;
  std::int64_t zero_line = 0, top_line = 0;
  for (const RawEdge& e : edges) {
    for (std::int64_t i : {e.a, e.b}) {
      if (i == 0 && !zero) zero = true, zero_line = e.line;
      if (i == vcount && !top) top = true, top_line = e.line;
    }
  }
  int base = 1;
  std::string why;
  std::int64_t why_line = 0;
  if (zero && !top) {
    base = 0;
    why = "0-based: an edge uses index 0";
    why_line = zero_line;
  } else if (top && !zero) {
    why = "1-based: an edge uses index NV";
    why_line = top_line;
  } else if (zero && top) {
    std::size_t bad0 = 0, bad1 = 0;
    for (const RawEdge& e : edges)
      for (std::int64_t i : {e.a, e.b}) {
        bad0 += i < 0 || i >= vcount;
        bad1 += i < 1 || i > vcount;
      }
    base = bad0 < bad1 ? 0 : 1;
    why = std::string(base == 0 ? "0-based" : "1-based") +
          ": edges use both index 0 and index NV; this base leaves fewer dangling";
    why_line = base == 0 ? zero_line : top_line;
  } else if (!edges.empty()) {
    why = "1-based (the format's definition): no edge uses index 0 or NV";
  }
  if (!why.empty()) log.Add(repair_kind::kIndexBase, "indices read as " + why, why_line);

  assembler.Reserve(positions.size(), edges.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    Node node;
    node.id = NodeId{i};
    node.position = positions[i];
    node.radius = radii[i];
    SKL_RETURN_IF_ERROR(assembler.AddNode(node, vertex_lines[i]));
  }
  for (const RawEdge& e : edges) {
    std::int64_t a = e.a - base, b = e.b - base;
    if (a < 0 || b < 0) {
      log.Add(repair_kind::kMissingNodeLinks, "links to nodes that do not exist, dropped", e.line);
      continue;
    }
    assembler.RequestLink(static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(b), e.line);
  }
  const bool with_radii = has_radius.value_or(false);
  if (!with_radii && !positions.empty())
    log.Add(repair_kind::kNoRadii, "the file has no radii; every radius is 0", 0, std::nullopt,
            positions.size());
  SkeletonAssembler::Options options;
  options.has_radii = with_radii;
  return assembler.Finish(cgr ? SkeletonFormat::kCgr : SkeletonFormat::kCg, options);
}

std::string WriteCgImpl(const Skeleton& skeleton, bool cgr, ExportReport* report) {
  using namespace io_internal;
  std::string out;
  out.reserve(skeleton.NodeCount() * 104 + skeleton.LinkCount() * 28 + 32);
  out += cgr ? "# D:4 NV:" : "# D:3 NV:";
  AppendUint(&out, skeleton.NodeCount());
  out += " NE:";
  AppendUint(&out, skeleton.LinkCount());
  out += '\n';
  const VertexIndex index(skeleton, 1);
  for (NodeId id : index.ids()) {
    const Node& n = skeleton.Get(id);
    out += 'v';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      AppendDouble(&out, n.position[k]);
    }
    if (cgr) {
      out += ' ';
      AppendDouble(&out, n.radius);
    }
    out += '\n';
  }
  for (Link l : skeleton.SortedLinks()) {
    out += "e ";
    index.AppendLink(l, &out);
    out += '\n';
  }
  if (report != nullptr) {
    BeginReport(skeleton, cgr ? SkeletonFormat::kCgr : SkeletonFormat::kCg, skeleton.LinkCount(),
                report);
    if (!cgr) AddLostRadii(skeleton, report);
    AddLostIndexed(skeleton, index, report);
  }
  return out;
}

}  // namespace

StatusOr<ImportResult> ReadCg(std::string_view content) { return ReadCgImpl(content, false); }
StatusOr<ImportResult> ReadCgr(std::string_view content) { return ReadCgImpl(content, true); }

std::string WriteCg(const Skeleton& skeleton, ExportReport* report) {
  return WriteCgImpl(skeleton, false, report);
}
std::string WriteCgr(const Skeleton& skeleton, ExportReport* report) {
  return WriteCgImpl(skeleton, true, report);
}

}  // namespace skeletonlab
