// Internal to the mesh library: the per-format parsers behind ParseMesh, and
// the pieces they share (text lines, numbers, the assembler that triangulates
// polygons and writes the report).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "skeletonlab/mesh/mesh_io.h"

namespace skeletonlab::mesh_internal {

StatusOr<MeshImport> ParseOff(std::string_view data);
StatusOr<MeshImport> ParseObj(std::string_view data);
StatusOr<MeshImport> ParsePly(std::string_view data);
StatusOr<MeshImport> ParseStl(std::string_view data);

// Lines of a text file with their 1-based numbers ("\n", "\r\n" or "\r").
class LineReader {
 public:
  explicit LineReader(std::string_view data) : data_(data) {}
  // The next line without its terminator; false at the end.
  bool Next(std::string_view* line);
  std::int64_t line() const { return line_; }  // number of the line last returned
  std::size_t remaining() const { return data_.size() - pos_; }
  std::size_t position() const { return pos_; }  // byte offset of the next line

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
  std::int64_t line_ = 0;
};

// Whitespace-separated tokens of one line.
std::vector<std::string_view> Tokens(std::string_view line);
// The line with a '#' comment removed.
std::string_view StripComment(std::string_view line);

// Number parsing: false when the token is not entirely a number. ParseDouble
// accepts "nan" and "inf" so that the caller can say NON_FINITE.
bool ParseDouble(std::string_view token, double* out);
bool ParseInt(std::string_view token, std::int64_t* out);

Status Malformed(std::int64_t line, std::string what);
Status Truncated(std::int64_t line, std::string what);
Status NonFinite(std::int64_t line);
Status BadIndex(std::int64_t line, std::int64_t index, std::size_t vertex_count);

// Collects vertices and polygons, triangulates, and produces the import.
class MeshAssembler {
 public:
  explicit MeshAssembler(MeshFormat format) { report_.format = format; }
  void Reserve(std::size_t vertices, std::size_t faces);
  void AddVertex(const Vec3& p) { mesh_.vertices.push_back(p); }
  std::size_t vertex_count() const { return mesh_.vertices.size(); }
  // REQUIRES: every corner < vertex_count() (callers report BAD_INDEX first).
  void AddPolygon(std::span<const std::uint32_t> corners);
  void AddNote(std::string note) { report_.notes.push_back(std::move(note)); }
  MeshImportReport& report() { return report_; }
  // EMPTY when no face was kept.
  StatusOr<MeshImport> Finish();

 private:
  TriangleMesh mesh_;
  MeshImportReport report_;
  std::vector<Face> scratch_;
};

}  // namespace skeletonlab::mesh_internal
