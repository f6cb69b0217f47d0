// PLY (Stanford): a header of elements and their properties, then the data in
// ASCII or binary (little- or big-endian). The "vertex" element gives x, y, z
// (any numeric type; other properties are skipped); the "face" element gives
// the list property "vertex_indices" (or "vertex_index", else its first list).
// Every other element (edges, materials, ...) is read past and reported.
#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include "mesh/mesh_readers.h"

namespace skeletonlab::mesh_internal {
namespace {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool ParseType(std::string_view name, PlyType* type) {
  struct Entry {
    std::string_view a, b;
    PlyType t;
  };
  static constexpr Entry kTypes[] = {
      {"char", "int8", PlyType::kInt8},        {"uchar", "uint8", PlyType::kUint8},
      {"short", "int16", PlyType::kInt16},     {"ushort", "uint16", PlyType::kUint16},
      {"int", "int32", PlyType::kInt32},       {"uint", "uint32", PlyType::kUint32},
      {"float", "float32", PlyType::kFloat32}, {"double", "float64", PlyType::kFloat64},
  };
  for (const Entry& e : kTypes)
    if (name == e.a || name == e.b) {
      *type = e.t;
      return true;
    }
  return false;
}

std::size_t SizeOf(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 1;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;
};

struct PlyElement {
  std::string name;
  std::int64_t count = 0;
  std::vector<PlyProperty> properties;
  std::int64_t line = 0;
};

enum class Encoding { kAscii, kLittle, kBig };

// Reads one value at a time from the body, ASCII or binary.
class BodyReader {
 public:
  BodyReader(std::string_view body, Encoding encoding, std::int64_t first_line,
             std::size_t body_offset)
      : body_(body),
        encoding_(encoding),
        lines_(body),
        line_base_(first_line),
        body_offset_(body_offset) {}

  // The next value as a double; an error Status on failure.
  Status Read(PlyType type, double* value) {
    if (encoding_ == Encoding::kAscii) return ReadAscii(value);
    std::size_t size = SizeOf(type);
    if (pos_ + size > body_.size())
      return Status::InvalidArgument("byte " + std::to_string(body_offset_ + pos_) +
                                     ": file ends early: binary PLY data is truncated")
          .WithReason("TRUNCATED");
    unsigned char bytes[8];
    std::memcpy(bytes, body_.data() + pos_, size);
    pos_ += size;
    bool swap = (encoding_ == Encoding::kBig) != (std::endian::native == std::endian::big);
    if (swap)
      for (std::size_t i = 0; i < size / 2; ++i) std::swap(bytes[i], bytes[size - 1 - i]);
    switch (type) {
      case PlyType::kInt8: {
        std::int8_t v;
        std::memcpy(&v, bytes, 1);
        *value = v;
        break;
      }
      case PlyType::kUint8:
        *value = bytes[0];
        break;
      case PlyType::kInt16: {
        std::int16_t v;
        std::memcpy(&v, bytes, 2);
        *value = v;
        break;
      }
      case PlyType::kUint16: {
        std::uint16_t v;
        std::memcpy(&v, bytes, 2);
        *value = v;
        break;
      }
      case PlyType::kInt32: {
        std::int32_t v;
        std::memcpy(&v, bytes, 4);
        *value = v;
        break;
      }
      case PlyType::kUint32: {
        std::uint32_t v;
        std::memcpy(&v, bytes, 4);
        *value = v;
        break;
      }
      case PlyType::kFloat32: {
        float v;
        std::memcpy(&v, bytes, 4);
        *value = v;
        break;
      }
      case PlyType::kFloat64: {
        double v;
        std::memcpy(&v, bytes, 8);
        *value = v;
        break;
      }
    }
    return Status::Ok();
  }

  // Where the last value came from, for messages and Status::line().
  std::int64_t line() const {
    return encoding_ == Encoding::kAscii ? line_base_ + lines_.line() : 0;
  }
  std::string Where() const {
    if (encoding_ == Encoding::kAscii) return "line " + std::to_string(line());
    return "byte " + std::to_string(body_offset_ + pos_);
  }
  std::size_t remaining() const {
    return encoding_ == Encoding::kAscii ? lines_.remaining() + 1 : body_.size() - pos_;
  }
  bool binary() const { return encoding_ != Encoding::kAscii; }

 private:
  Status ReadAscii(double* value) {
    while (token_ >= tokens_.size()) {
      std::string_view line;
      if (!lines_.Next(&line))
        return Truncated(line_base_ + lines_.line(), "ASCII PLY data is truncated");
      tokens_ = Tokens(line);
      token_ = 0;
    }
    std::string_view t = tokens_[token_++];
    if (!ParseDouble(t, value))
      return Malformed(line(), "'" + std::string(t) + "' is not a number");
    return Status::Ok();
  }

  std::string_view body_;
  Encoding encoding_;
  std::size_t pos_ = 0;
  LineReader lines_;
  std::vector<std::string_view> tokens_;
  std::size_t token_ = 0;
  std::int64_t line_base_;
  std::size_t body_offset_;
};

Status ErrorAt(const BodyReader& r, std::string reason, std::string what) {
  Status s = Status::InvalidArgument(r.Where() + ": " + what).WithReason(std::move(reason));
  return std::move(s).WithLine(r.line());
}

}  // namespace

StatusOr<MeshImport> ParsePly(std::string_view data) {
  LineReader lines(data);
  std::string_view line;
  if (!lines.Next(&line) || Tokens(line).size() != 1 || Tokens(line)[0] != "ply")
    return Malformed(1, "a PLY file starts with the line 'ply'");

  Encoding encoding = Encoding::kAscii;
  bool have_format = false, have_end = false;
  std::vector<PlyElement> elements;
  while (lines.Next(&line)) {
    std::vector<std::string_view> t = Tokens(line);
    if (t.empty()) continue;
    if (t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "end_header") {
      have_end = true;
      break;
    }
    if (t[0] == "format") {
      if (t.size() < 2) return Malformed(lines.line(), "format without an encoding");
      if (t[1] == "ascii") {
        encoding = Encoding::kAscii;
      } else if (t[1] == "binary_little_endian") {
        encoding = Encoding::kLittle;
      } else if (t[1] == "binary_big_endian") {
        encoding = Encoding::kBig;
      } else {
        return Malformed(lines.line(), "unknown PLY format '" + std::string(t[1]) + "'");
      }
      have_format = true;
    } else if (t[0] == "element") {
      PlyElement e;
      if (t.size() != 3 || !ParseInt(t[2], &e.count) || e.count < 0)
        return Malformed(lines.line(), "expected 'element NAME COUNT'");
      e.name = std::string(t[1]);
      e.line = lines.line();
      elements.push_back(std::move(e));
    } else if (t[0] == "property") {
      if (elements.empty()) return Malformed(lines.line(), "property before any element");
      PlyProperty p;
      if (t.size() == 5 && t[1] == "list") {
        p.is_list = true;
        if (!ParseType(t[2], &p.count_type) || !ParseType(t[3], &p.type))
          return Malformed(lines.line(), "unknown type in list property");
        p.name = std::string(t[4]);
      } else if (t.size() == 3) {
        if (!ParseType(t[1], &p.type))
          return Malformed(lines.line(), "unknown property type '" + std::string(t[1]) + "'");
        p.name = std::string(t[2]);
      } else {
        return Malformed(lines.line(), "expected 'property TYPE NAME' or 'property list ...'");
      }
      elements.back().properties.push_back(std::move(p));
    } else {
      return Malformed(lines.line(), "unknown header keyword '" + std::string(t[0]) + "'");
    }
  }
  if (!have_end) return Truncated(lines.line(), "the PLY header has no end_header");
  if (!have_format) return Malformed(lines.line(), "the PLY header has no format line");

  std::size_t body_offset = lines.position();
  BodyReader body(data.substr(body_offset), encoding, lines.line(), body_offset);
  MeshAssembler out(MeshFormat::kPly);

  struct PendingFace {
    std::size_t begin, end;
    std::int64_t line;
    std::string where;
  };
  std::vector<std::int64_t> indices;
  std::vector<PendingFace> faces;
  bool have_vertices = false;
  std::size_t skipped_elements = 0;

  for (const PlyElement& e : elements) {
    bool is_vertex = e.name == "vertex";
    bool is_face = e.name == "face";
    int xyz[3] = {-1, -1, -1};
    int index_list = -1;
    std::size_t min_size = 0;
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const PlyProperty& p = e.properties[i];
      min_size += p.is_list ? SizeOf(p.count_type) : SizeOf(p.type);
      if (is_vertex && !p.is_list) {
        if (p.name == "x") xyz[0] = static_cast<int>(i);
        if (p.name == "y") xyz[1] = static_cast<int>(i);
        if (p.name == "z") xyz[2] = static_cast<int>(i);
      }
      if (is_face && p.is_list) {
        if (p.name == "vertex_indices" || p.name == "vertex_index") {
          index_list = static_cast<int>(i);
        } else if (index_list < 0) {
          index_list = static_cast<int>(i);
        }
      }
    }
    if (is_vertex && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0))
      return Malformed(e.line, "the vertex element lacks an x, y or z property");
    if (is_face && index_list < 0)
      return Malformed(e.line, "the face element has no list of vertex indices");
    if (e.properties.empty()) continue;
    // Guard against counts that cannot fit in the data.
    std::size_t per = body.binary() ? min_size : 2;
    if (static_cast<std::uint64_t>(e.count) > body.remaining() / per + 1)
      return Truncated(e.line, "element '" + e.name + "' announces " + std::to_string(e.count) +
                                   " records, more than the data holds");
    if (is_vertex) {
      have_vertices = true;
      out.Reserve(static_cast<std::size_t>(e.count), 0);
    }
    if (!is_vertex && !is_face) ++skipped_elements;

    for (std::int64_t r = 0; r < e.count; ++r) {
      double c[3] = {0, 0, 0};
      for (std::size_t i = 0; i < e.properties.size(); ++i) {
        const PlyProperty& p = e.properties[i];
        double value = 0;
        if (!p.is_list) {
          SKL_RETURN_IF_ERROR(body.Read(p.type, &value));
          for (int k = 0; k < 3; ++k)
            if (xyz[k] == static_cast<int>(i)) c[k] = value;
          continue;
        }
        double count = 0;
        SKL_RETURN_IF_ERROR(body.Read(p.count_type, &count));
        if (!(count >= 0) || count != std::floor(count) || count > 1e6)
          return ErrorAt(body, "MALFORMED", "bad list length " + std::to_string(count));
        bool keep = is_face && static_cast<int>(i) == index_list;
        PendingFace face{indices.size(), 0, 0, {}};
        for (std::int64_t k = 0; k < static_cast<std::int64_t>(count); ++k) {
          SKL_RETURN_IF_ERROR(body.Read(p.type, &value));
          if (!keep) continue;
          if (value != std::floor(value) || !std::isfinite(value))
            return ErrorAt(body, "MALFORMED", "a vertex index is not an integer");
          if (std::fabs(value) > 9.0e18)  // beyond int64: no vertex has it
            return ErrorAt(body, "BAD_INDEX", "a vertex index is out of range");
          indices.push_back(static_cast<std::int64_t>(value));
        }
        if (keep) {
          face.end = indices.size();
          face.line = body.line();
          face.where = body.Where();
          faces.push_back(std::move(face));
        }
      }
      if (is_vertex) {
        if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
          return ErrorAt(body, "NON_FINITE", "coordinate is not finite");
        out.AddVertex(Vec3(c[0], c[1], c[2]));
      }
    }
  }
  if (!have_vertices && !faces.empty())
    return Malformed(lines.line(), "faces without a vertex element");

  std::vector<std::uint32_t> corners;
  for (const PendingFace& face : faces) {
    corners.clear();
    for (std::size_t i = face.begin; i < face.end; ++i) {
      if (indices[i] < 0 || indices[i] >= static_cast<std::int64_t>(out.vertex_count())) {
        Status s = Status::InvalidArgument(face.where + ": vertex index " +
                                           std::to_string(indices[i]) + " out of range (" +
                                           std::to_string(out.vertex_count()) + " vertices)")
                       .WithReason("BAD_INDEX");
        return std::move(s).WithLine(face.line);
      }
      corners.push_back(static_cast<std::uint32_t>(indices[i]));
    }
    out.AddPolygon(corners);
  }
  if (skipped_elements > 0)
    out.AddNote("skipped " + std::to_string(skipped_elements) +
                " PLY elements other than vertex and face");
  return out.Finish();
}

}  // namespace skeletonlab::mesh_internal
