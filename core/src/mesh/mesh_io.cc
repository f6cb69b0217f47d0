#include "skeletonlab/mesh/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "mesh/mesh_readers.h"

namespace skeletonlab {
namespace mesh_internal {

bool LineReader::Next(std::string_view* line) {
  if (pos_ >= data_.size()) return false;
  std::size_t end = pos_;
  while (end < data_.size() && data_[end] != '\n' && data_[end] != '\r') ++end;
  *line = data_.substr(pos_, end - pos_);
  if (end < data_.size() && data_[end] == '\r') {
    ++end;
    if (end < data_.size() && data_[end] == '\n') ++end;
  } else if (end < data_.size()) {
    ++end;  // '\n'
  }
  pos_ = end;
  ++line_;
  return true;
}

std::vector<std::string_view> Tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    std::size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string_view StripComment(std::string_view line) {
  std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

bool ParseDouble(std::string_view token, double* out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, *out);
  if (ec == std::errc::result_out_of_range && ptr == end) {
    // Overflow or underflow: from_chars leaves the value unset.
    *out = std::strtod(std::string(token).c_str(), nullptr);
    return true;
  }
  return ec == std::errc() && ptr == end;
}

bool ParseInt(std::string_view token, std::int64_t* out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, *out);
  return ec == std::errc() && ptr == end;
}

Status Malformed(std::int64_t line, std::string what) {
  return Status::InvalidArgument("line " + std::to_string(line) + ": " + what)
      .WithReason("MALFORMED")
      .WithLine(line);
}

Status Truncated(std::int64_t line, std::string what) {
  return Status::InvalidArgument("line " + std::to_string(line) + ": file ends early: " + what)
      .WithReason("TRUNCATED")
      .WithLine(line);
}

Status NonFinite(std::int64_t line) {
  return Status::InvalidArgument("line " + std::to_string(line) + ": coordinate is not finite")
      .WithReason("NON_FINITE")
      .WithLine(line);
}

Status BadIndex(std::int64_t line, std::int64_t index, std::size_t vertex_count) {
  return Status::InvalidArgument("line " + std::to_string(line) + ": vertex index " +
                                 std::to_string(index) + " out of range (" +
                                 std::to_string(vertex_count) + " vertices)")
      .WithReason("BAD_INDEX")
      .WithLine(line);
}

void MeshAssembler::Reserve(std::size_t vertices, std::size_t faces) {
  mesh_.vertices.reserve(vertices);
  mesh_.faces.reserve(faces);
}

void MeshAssembler::AddPolygon(std::span<const std::uint32_t> corners) {
  if (corners.size() > 3) {
    ++report_.polygons_triangulated;
    scratch_.clear();
    TriangulatePolygon(mesh_.vertices, corners, &scratch_);
    bool dropped = scratch_.empty();
    for (const Face& f : scratch_) {
      if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) {
        dropped = true;
        continue;
      }
      mesh_.faces.push_back(f);
    }
    if (dropped) ++report_.faces_dropped;
    return;
  }
  if (corners.size() < 3 || corners[0] == corners[1] || corners[1] == corners[2] ||
      corners[0] == corners[2]) {
    ++report_.faces_dropped;
    return;
  }
  mesh_.faces.push_back({corners[0], corners[1], corners[2]});
}

StatusOr<MeshImport> MeshAssembler::Finish() {
  if (mesh_.faces.empty())
    return Status::InvalidArgument(
               std::string("the ") + std::string(MeshFormatName(report_.format)) +
               " data has no faces (" + std::to_string(mesh_.vertices.size()) + " vertices)")
        .WithReason("EMPTY");
  if (report_.polygons_triangulated > 0)
    report_.notes.push_back("triangulated " + std::to_string(report_.polygons_triangulated) +
                            " polygons with more than three corners");
  if (report_.faces_dropped > 0)
    report_.notes.push_back("dropped " + std::to_string(report_.faces_dropped) +
                            " faces with fewer than three distinct corners");
  MeshImport out;
  out.mesh = std::move(mesh_);
  out.report = std::move(report_);
  SKL_RETURN_IF_ERROR(ValidateMesh(out.mesh));
  return out;
}

}  // namespace mesh_internal

std::string_view MeshFormatName(MeshFormat format) {
  switch (format) {
    case MeshFormat::kOff:
      return "off";
    case MeshFormat::kObj:
      return "obj";
    case MeshFormat::kPly:
      return "ply";
    case MeshFormat::kStl:
      return "stl";
    case MeshFormat::kAuto:
      break;
  }
  return "auto";
}

MeshFormat MeshFormatFromPath(std::string_view path) {
  std::size_t dot = path.rfind('.');
  std::size_t slash = path.find_last_of("/\\");
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash))
    return MeshFormat::kAuto;
  std::string ext(path.substr(dot + 1));
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == "off") return MeshFormat::kOff;
  if (ext == "obj") return MeshFormat::kObj;
  if (ext == "ply") return MeshFormat::kPly;
  if (ext == "stl") return MeshFormat::kStl;
  return MeshFormat::kAuto;
}

MeshFormat SniffMeshFormat(std::string_view data) {
  auto starts = [&](std::string_view prefix) {
    return data.size() >= prefix.size() && data.substr(0, prefix.size()) == prefix;
  };
  if (starts("ply\n") || starts("ply\r")) return MeshFormat::kPly;
  // STL: a binary file whose size matches its triangle count, or ASCII "solid".
  if (data.size() >= 84) {
    std::uint32_t n = static_cast<unsigned char>(data[80]) |
                      static_cast<unsigned char>(data[81]) << 8 |
                      static_cast<unsigned char>(data[82]) << 16 |
                      static_cast<std::uint32_t>(static_cast<unsigned char>(data[83])) << 24;
    if (84 + 50ull * n == data.size()) return MeshFormat::kStl;
  }
  if (starts("solid") && data.find("facet") != std::string_view::npos) return MeshFormat::kStl;
  // OFF: the first non-comment token ends in "OFF".
  mesh_internal::LineReader lines(data);
  std::string_view line;
  int looked = 0;
  bool obj_like = false;
  while (lines.Next(&line) && looked < 64) {
    std::vector<std::string_view> t = mesh_internal::Tokens(mesh_internal::StripComment(line));
    if (t.empty()) continue;
    ++looked;
    if (looked == 1 && t[0].size() >= 3 && t[0].substr(t[0].size() - 3) == "OFF")
      return MeshFormat::kOff;
    static constexpr std::string_view kObjKeywords[] = {
        "v", "f", "vn", "vt", "vp", "o", "g", "s", "l", "p", "fo", "mtllib", "usemtl"};
    if (std::find(std::begin(kObjKeywords), std::end(kObjKeywords), t[0]) !=
        std::end(kObjKeywords)) {
      obj_like = true;
    } else if (!std::all_of(t[0].begin(), t[0].end(),
                            [](unsigned char c) { return std::isalpha(c) || c == '_'; })) {
      return MeshFormat::kAuto;  // OBJ lines start with a keyword
    }
  }
  return obj_like ? MeshFormat::kObj : MeshFormat::kAuto;
}

StatusOr<MeshImport> ParseMesh(std::string_view data, MeshFormat format) {
  if (format == MeshFormat::kAuto) format = SniffMeshFormat(data);
  switch (format) {
    case MeshFormat::kOff:
      return mesh_internal::ParseOff(data);
    case MeshFormat::kObj:
      return mesh_internal::ParseObj(data);
    case MeshFormat::kPly:
      return mesh_internal::ParsePly(data);
    case MeshFormat::kStl:
      return mesh_internal::ParseStl(data);
    case MeshFormat::kAuto:
      break;
  }
  if (data.empty()) return Status::InvalidArgument("the mesh file is empty").WithReason("EMPTY");
  return Status::InvalidArgument("not a mesh file of a known format (OFF, OBJ, PLY, STL)")
      .WithReason("UNKNOWN_FORMAT");
}

StatusOr<MeshImport> ReadMeshFile(const std::string& path, MeshFormat format) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::NotFound("cannot open mesh file " + path).WithReason("NO_FILE");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return Status::NotFound("cannot read mesh file " + path).WithReason("NO_FILE");
  std::string data = std::move(buffer).str();
  if (format == MeshFormat::kAuto) format = MeshFormatFromPath(path);
  if (format == MeshFormat::kAuto) format = SniffMeshFormat(data);
  return ParseMesh(data, format);
}

}  // namespace skeletonlab
