// Wavefront OBJ: "v x y z [w | r g b]" and "f a b c ..." with corners "i",
// "i/t", "i//n" or "i/t/n" (1-based; negative indices count back from the
// last vertex read). Lines ending in '\' continue on the next line. Texture
// coordinates, normals, groups, materials and smoothing groups are ignored;
// polylines ("l") and points ("p") are skipped and reported.
#include <cmath>
#include <string>

#include "mesh/mesh_readers.h"

namespace skeletonlab::mesh_internal {

StatusOr<MeshImport> ParseObj(std::string_view data) {
  LineReader lines(data);
  MeshAssembler out(MeshFormat::kObj);

  // Faces are resolved at the end (a positive index may name a later vertex).
  struct PendingFace {
    std::size_t begin, end;  // range in `indices`
    std::int64_t line;
  };
  std::vector<std::int64_t> indices;
  std::vector<PendingFace> faces;
  std::size_t skipped_lines = 0, skipped_points = 0;

  std::string joined;
  std::string_view raw;
  while (lines.Next(&raw)) {
    std::string_view line = raw;
    std::int64_t line_number = lines.line();
    if (!line.empty() && line.back() == '\\') {
      joined.assign(line.substr(0, line.size() - 1));
      while (!joined.empty() && lines.Next(&raw)) {
        joined.push_back(' ');
        if (!raw.empty() && raw.back() == '\\') {
          joined.append(raw.substr(0, raw.size() - 1));
        } else {
          joined.append(raw);
          break;
        }
      }
      line = joined;
    }
    std::vector<std::string_view> t = Tokens(StripComment(line));
    if (t.empty()) continue;
    if (t[0] == "v") {
      if (t.size() < 4) return Malformed(line_number, "a vertex needs three coordinates");
      double c[3];
      for (int k = 0; k < 3; ++k)
        if (!ParseDouble(t[static_cast<std::size_t>(k) + 1], &c[k]))
          return Malformed(line_number, "a vertex coordinate is not a number");
      if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
        return NonFinite(line_number);
      out.AddVertex(Vec3(c[0], c[1], c[2]));
    } else if (t[0] == "f" || t[0] == "fo") {
      PendingFace face{indices.size(), 0, line_number};
      for (std::size_t k = 1; k < t.size(); ++k) {
        std::string_view corner = t[k].substr(0, t[k].find('/'));
        std::int64_t index = 0;
        if (!ParseInt(corner, &index))
          return Malformed(line_number, "face corner '" + std::string(t[k]) +
                                            "' does not start with a vertex index");
        if (index == 0) return BadIndex(line_number, 0, out.vertex_count());
        if (index < 0) {
          index += static_cast<std::int64_t>(out.vertex_count());
          if (index < 0)
            return BadIndex(line_number, index - static_cast<std::int64_t>(out.vertex_count()),
                            out.vertex_count());
        } else {
          index -= 1;
        }
        indices.push_back(index);
      }
      face.end = indices.size();
      faces.push_back(face);
    } else if (t[0] == "l") {
      ++skipped_lines;
    } else if (t[0] == "p") {
      ++skipped_points;
    }
  }

  std::vector<std::uint32_t> corners;
  for (const PendingFace& face : faces) {
    corners.clear();
    for (std::size_t i = face.begin; i < face.end; ++i) {
      if (indices[i] >= static_cast<std::int64_t>(out.vertex_count()))
        return BadIndex(face.line, indices[i] + 1, out.vertex_count());
      corners.push_back(static_cast<std::uint32_t>(indices[i]));
    }
    out.AddPolygon(corners);
  }
  if (skipped_lines > 0)
    out.AddNote("skipped " + std::to_string(skipped_lines) + " polyline ('l') records");
  if (skipped_points > 0)
    out.AddNote("skipped " + std::to_string(skipped_points) + " point ('p') records");
  return out.Finish();
}

}  // namespace skeletonlab::mesh_internal
