#include "skeletonlab/io/polylines_format.h"

#include <unordered_map>
#include <vector>

#include "io/assembler.h"
#include "io/export_util.h"
#include "io/text_scan.h"
#include "io/weld.h"
#include "skeletonlab/graph/topology.h"

namespace skeletonlab {

StatusOr<ImportResult> ReadPolylines(std::string_view content,
                                     std::optional<double> weld_tolerance) {
  using namespace io_internal;
  SKL_RETURN_IF_ERROR(CheckWeldTolerance(weld_tolerance));
  SKL_RETURN_IF_ERROR(CheckNotEmpty(content, "polylines"));
  content = StripUtf8Bom(content);
  RepairLog log;
  WeldedInput input;
  input.points.reserve(content.size() / 24);
  input.point_lines.reserve(content.size() / 24);
  input.segments.reserve(content.size() / 24);
  LineReader lines(content);
  std::string_view text;
  while (lines.NextNonBlank(&text)) {
    const std::int64_t line = lines.line_number();
    Tokens t(text);
    std::uint64_t n;
    SKL_RETURN_IF_ERROR(ReadCount(t, line, "the number of points of a polyline", &n));
    if (n == 0) {
      if (!t.AtEnd())
        return LineError(line, kCountMismatch, "a polyline of 0 points is followed by values");
      log.Add(repair_kind::kIgnoredRecords, "polylines with 0 points, ignored", line);
      continue;
    }
    const std::size_t values = Tokens::Count(t.Rest());
    if (values % 3 != 0 || values / 3 != n)
      return LineError(line, kCountMismatch,
                       "a polyline of " + std::to_string(n) + " points needs " +
                           std::to_string(3 * n) + " coordinates, found " + std::to_string(values));
    if (input.points.size() + n >= 0xffffffffull)
      return LineError(line, kParseError, "too many points");
    for (std::uint64_t k = 0; k < n; ++k) {
      Vec3 p;
      SKL_RETURN_IF_ERROR(ReadFinite(t, line, "a coordinate", &p.x()));
      SKL_RETURN_IF_ERROR(ReadFinite(t, line, "a coordinate", &p.y()));
      SKL_RETURN_IF_ERROR(ReadFinite(t, line, "a coordinate", &p.z()));
      if (k > 0) {
        auto index = static_cast<std::uint32_t>(input.points.size());
        input.segments.push_back({index - 1, index, line});
      }
      input.points.push_back(p);
      input.point_lines.push_back(line);
    }
  }
  return AssembleWelded(input, weld_tolerance, SkeletonFormat::kPolylines, &log);
}

std::string WritePolylines(const Skeleton& skeleton, ExportReport* report) {
  using namespace io_internal;
  std::string out;
  out.reserve(skeleton.NodeCount() * 80 + skeleton.LinkCount() * 80 + 16);
  std::vector<NodeId> order;  // nodes in order of first appearance
  order.reserve(skeleton.NodeCount());
  std::unordered_map<NodeId, bool> written;
  written.reserve(skeleton.NodeCount());
  auto append_point = [&](NodeId id) {
    const Vec3& p = skeleton.Get(id).position;
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      AppendDouble(&out, p[k]);
    }
    if (written.emplace(id, true).second) order.push_back(id);
  };
  std::size_t links = 0;
  for (const Branch& b : Branches(skeleton)) {
    AppendUint(&out, b.nodes.size());
    for (NodeId id : b.nodes) append_point(id);
    out += '\n';
    links += b.LinkCount();
  }
  for (NodeId id : skeleton.SortedIds()) {
    if (skeleton.Degree(id) != 0) continue;
    out += '1';
    append_point(id);
    out += '\n';
  }
  if (report != nullptr) {
    BeginReport(skeleton, SkeletonFormat::kPolylines, links, report);
    AddLostRadii(skeleton, report);
    AddLostArticulations(skeleton, report);
    AddLostAnnotations(skeleton, report);
    AddLostHeader(skeleton, report);
    AddLostIds(order, report);
    std::vector<NodeId> sorted = skeleton.SortedIds();
    AddLostNextId(skeleton, sorted, report);
    std::vector<Vec3> positions;
    positions.reserve(order.size());
    for (NodeId id : order) positions.push_back(skeleton.Get(id).position);
    AddLostWelds(positions, report);
    if (skeleton.empty())
      report->lost.push_back({"empty skeleton", 0,
                              "an empty skeleton gives an empty polylines file, which readers "
                              "refuse as empty"});
  }
  return out;
}

}  // namespace skeletonlab
