#include "skeletonlab/io/obj_format.h"

#include <vector>

#include "io/assembler.h"
#include "io/export_util.h"
#include "io/text_scan.h"
#include "io/weld.h"
#include "skeletonlab/graph/topology.h"

namespace skeletonlab {
namespace {

// The vertex part of an `l` element ("7", "-2", "7/3").
std::string_view VertexPart(std::string_view token) {
  std::size_t slash = token.find('/');
  return slash == std::string_view::npos ? token : token.substr(0, slash);
}

}  // namespace

StatusOr<ImportResult> ReadObj(std::string_view content, std::optional<double> weld_tolerance) {
  using namespace io_internal;
  SKL_RETURN_IF_ERROR(CheckWeldTolerance(weld_tolerance));
  SKL_RETURN_IF_ERROR(CheckNotEmpty(content, "OBJ"));
  content = StripUtf8Bom(content);
  RepairLog log;
  WeldedInput input;
  input.points.reserve(content.size() / 32);
  input.point_lines.reserve(content.size() / 32);
  LineReader lines(content);
  std::string_view text;
  std::vector<std::uint32_t> chain;
  while (lines.Next(&text)) {
    const std::int64_t line = lines.line_number();
    Tokens t(text);
    std::string_view key;
    if (!t.Next(&key) || key[0] == '#') continue;
    if (key == "v") {
      Vec3 p;
      SKL_RETURN_IF_ERROR(ReadFinite(t, line, "the x coordinate", &p.x()));
      SKL_RETURN_IF_ERROR(ReadFinite(t, line, "the y coordinate", &p.y()));
      SKL_RETURN_IF_ERROR(ReadFinite(t, line, "the z coordinate", &p.z()));
      if (!t.AtEnd())
        log.Add(repair_kind::kExtraValues, "values after z on v lines (w, colours), ignored", line,
                NodeId{input.points.size()});
      if (input.points.size() >= 0xfffffffeull)
        return LineError(line, kParseError, "too many vertices");
      input.points.push_back(p);
      input.point_lines.push_back(line);
    } else if (key == "l") {
      chain.clear();
      std::string_view tok;
      std::size_t elements = 0;
      bool previous_valid = false;
      std::uint32_t previous = 0;
      while (t.Next(&tok)) {
        ++elements;
        std::int64_t index;
        if (ParseInt64(VertexPart(tok), &index) != NumberResult::kOk)
          return ExpectedError(line, "a vertex index", tok);
        const auto count = static_cast<std::int64_t>(input.points.size());
        std::int64_t resolved = index > 0 ? index - 1 : count + index;  // 0-based
        bool valid = index != 0 && resolved >= 0 && resolved < count;
        if (!valid) {
          log.Add(repair_kind::kMissingNodeLinks,
                  "l elements naming a vertex that does not exist; their segments dropped", line);
        } else if (previous_valid) {
          input.segments.push_back({previous, static_cast<std::uint32_t>(resolved), line});
        }
        previous_valid = valid;
        previous = static_cast<std::uint32_t>(resolved);
      }
      if (elements < 2)
        return LineError(line, kParseError, "an l line needs at least two vertex indices");
    } else {
      log.Add(repair_kind::kIgnoredRecords,
              "lines other than v and l (faces, normals, groups, materials), ignored", line);
    }
  }
  return AssembleWelded(input, weld_tolerance, SkeletonFormat::kObj, &log);
}

std::string WriteObj(const Skeleton& skeleton, ExportReport* report) {
  using namespace io_internal;
  std::string out;
  out.reserve(skeleton.NodeCount() * 104 + skeleton.LinkCount() * 16 + 64);
  out += "# OBJ polyline written by SkeletonLab: ";
  AppendUint(&out, skeleton.NodeCount());
  out += " vertices, ";
  AppendUint(&out, skeleton.LinkCount());
  out += " segments\n";
  const VertexIndex index(skeleton, 1);  // 1-based OBJ index
  std::vector<Vec3> positions;
  positions.reserve(index.ids().size());
  for (NodeId id : index.ids()) {
    const Vec3& p = skeleton.Get(id).position;
    out += 'v';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      AppendDouble(&out, p[k]);
    }
    out += '\n';
    positions.push_back(p);
  }
  std::size_t links = 0;
  for (const Branch& b : Branches(skeleton)) {
    out += 'l';
    for (NodeId id : b.nodes) {
      out += ' ';
      AppendUint(&out, index[id]);
    }
    out += '\n';
    links += b.LinkCount();
  }
  if (report != nullptr) {
    BeginReport(skeleton, SkeletonFormat::kObj, links, report);
    AddLostRadii(skeleton, report);
    AddLostIndexed(skeleton, index, report);
    AddLostWelds(positions, report);
  }
  return out;
}

}  // namespace skeletonlab
