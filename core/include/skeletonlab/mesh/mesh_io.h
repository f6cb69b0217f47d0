// Mesh files: OFF, OBJ, PLY (ASCII, binary little- and big-endian) and STL
// (ASCII and binary), read into a TriangleMesh.
//
// Polygons are triangulated on load (ear clipping, so quad and n-gon meshes work
// with every plane-based operation), STL triangle soups are welded by exact
// coordinates so that connectivity (closed, manifold) has meaning, and every
// import returns a report of what was repaired or dropped. Open and
// non-manifold meshes are accepted (for display); operations that need a closed
// mesh refuse it themselves.
//
// Errors (never a crash, never a partial mesh): INVALID_ARGUMENT with the
// 1-based line (text formats; `Status::line()`) or the byte offset (binary, in
// the message) and a reason token:
//   MALFORMED    a token that is not what the format requires here
//   TRUNCATED    the data ends before the counts the header announced
//   NON_FINITE   a coordinate that is NaN or infinite
//   BAD_INDEX    a face index out of range
//   UNSUPPORTED  a variant this reader does not read (binary OFF, 4D OFF, ...)
//   EMPTY        no faces at all (an empty or comment-only file, a point cloud)
//   UNKNOWN_FORMAT  kAuto could not tell the format from the name or content
// ReadMeshFile adds NOT_FOUND for a file that cannot be opened.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "skeletonlab/mesh/triangle_mesh.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

enum class MeshFormat { kAuto, kOff, kObj, kPly, kStl };

std::string_view MeshFormatName(MeshFormat format);  // "off", "obj", "ply", "stl", "auto"
// From the extension of `path`, case-insensitive; kAuto when not a mesh extension.
MeshFormat MeshFormatFromPath(std::string_view path);
// From the first bytes of a file's content; kAuto when it cannot tell.
MeshFormat SniffMeshFormat(std::string_view data);

struct MeshImportReport {
  MeshFormat format = MeshFormat::kAuto;  // the format actually read
  std::size_t polygons_triangulated = 0;  // faces with more than three corners
  std::size_t faces_dropped = 0;          // faces with fewer than three distinct corners
  std::size_t vertices_welded = 0;        // STL: corners merged with an equal vertex
  // One line per kind of repair or skipped content, for people.
  std::vector<std::string> notes;
};

struct MeshImport {
  TriangleMesh mesh;
  MeshImportReport report;
};

// Parses a whole file's content. kAuto sniffs the content.
StatusOr<MeshImport> ParseMesh(std::string_view data, MeshFormat format = MeshFormat::kAuto);

// Reads and parses a file. kAuto uses the extension, then the content.
StatusOr<MeshImport> ReadMeshFile(const std::string& path, MeshFormat format = MeshFormat::kAuto);

}  // namespace skeletonlab
