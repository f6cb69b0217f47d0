// STL, ASCII ("solid ... facet normal ... outer loop / vertex x y z ... /
// endloop endfacet ... endsolid") and binary (80-byte header, a uint32
// triangle count, 50 bytes per triangle, little-endian). STL is a triangle
// soup: corners with exactly equal coordinates are welded into one vertex so
// that the mesh's connectivity (closed, manifold) can be computed, and the
// report says how many were merged. Facet normals are ignored (orientation
// comes from the corner order).
#include <bit>
#include <cmath>
#include <cstring>
#include <string>
#include <unordered_map>

#include "mesh/mesh_readers.h"

namespace skeletonlab::mesh_internal {
namespace {

struct PointKey {
  double x, y, z;
  bool operator==(const PointKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PointKeyHash {
  std::size_t operator()(const PointKey& k) const noexcept {
    auto bits = [](double d) {
      if (d == 0) d = 0;  // -0 and +0 weld
      std::uint64_t u;
      std::memcpy(&u, &d, 8);
      return u;
    };
    std::uint64_t h = bits(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= bits(k.y) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= bits(k.z) + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

// Welds corners by exact coordinates.
class Welder {
 public:
  explicit Welder(MeshAssembler* out) : out_(out) {}
  std::uint32_t Add(const Vec3& p) {
    ++corners_;
    PointKey key{p.x() == 0 ? 0.0 : p.x(), p.y() == 0 ? 0.0 : p.y(), p.z() == 0 ? 0.0 : p.z()};
    auto [it, inserted] = index_.try_emplace(key, static_cast<std::uint32_t>(out_->vertex_count()));
    if (inserted) out_->AddVertex(p);
    return it->second;
  }
  std::size_t welded() const { return corners_ - out_->vertex_count(); }

 private:
  MeshAssembler* out_;
  std::unordered_map<PointKey, std::uint32_t, PointKeyHash> index_;
  std::size_t corners_ = 0;
};

StatusOr<MeshImport> Finish(MeshAssembler& out, const Welder& welder) {
  out.report().vertices_welded = welder.welded();
  if (welder.welded() > 0)
    out.AddNote("welded " + std::to_string(welder.welded()) +
                " triangle corners with equal coordinates into shared vertices");
  return out.Finish();
}

StatusOr<MeshImport> ParseBinary(std::string_view data) {
  if (data.size() < 84)
    return Status::InvalidArgument("byte " + std::to_string(data.size()) +
                                   ": file ends early: a binary STL needs an 84-byte header")
        .WithReason("TRUNCATED");
  std::uint32_t n;
  std::memcpy(&n, data.data() + 80, 4);
  if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
  std::uint64_t need = 84 + 50ull * n;
  if (data.size() < need)
    return Status::InvalidArgument("byte " + std::to_string(data.size()) +
                                   ": file ends early: the header announces " + std::to_string(n) +
                                   " triangles (" + std::to_string(need) + " bytes)")
        .WithReason("TRUNCATED");
  MeshAssembler out(MeshFormat::kStl);
  out.Reserve(n / 2 + 3, n);
  Welder welder(&out);
  for (std::uint32_t i = 0; i < n; ++i) {
    const char* rec = data.data() + 84 + 50ull * i;
    std::uint32_t corners[3];
    for (int k = 0; k < 3; ++k) {
      float c[3];
      std::memcpy(c, rec + 12 + 12 * k, 12);
      if constexpr (std::endian::native == std::endian::big) {
        for (float& f : c) {
          std::uint32_t u;
          std::memcpy(&u, &f, 4);
          u = __builtin_bswap32(u);
          std::memcpy(&f, &u, 4);
        }
      }
      if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
        return Status::InvalidArgument("byte " + std::to_string(84 + 50ull * i) + ": triangle " +
                                       std::to_string(i) + " has a non-finite coordinate")
            .WithReason("NON_FINITE");
      corners[k] = welder.Add(Vec3(c[0], c[1], c[2]));
    }
    out.AddPolygon(corners);
  }
  if (data.size() > need)
    out.AddNote("ignored " + std::to_string(data.size() - need) + " bytes after the last triangle");
  return Finish(out, welder);
}

StatusOr<MeshImport> ParseAscii(std::string_view data) {
  LineReader lines(data);
  MeshAssembler out(MeshFormat::kStl);
  Welder welder(&out);
  std::string_view line;
  enum class State { kStart, kSolid, kFacet, kLoop, kEndLoop, kEnd } state = State::kStart;
  std::vector<std::uint32_t> loop;
  while (lines.Next(&line)) {
    std::vector<std::string_view> t = Tokens(line);
    if (t.empty()) continue;
    std::string_view k = t[0];
    std::int64_t n = lines.line();
    switch (state) {
      case State::kStart:
        if (k != "solid") return Malformed(n, "an ASCII STL starts with 'solid'");
        state = State::kSolid;
        break;
      case State::kSolid:
        if (k == "endsolid") {
          state = State::kEnd;
        } else if (k == "facet") {
          state = State::kFacet;
        } else {
          return Malformed(n, "expected 'facet' or 'endsolid', found '" + std::string(k) + "'");
        }
        break;
      case State::kFacet:
        if (k != "outer" || t.size() < 2 || t[1] != "loop")
          return Malformed(n, "expected 'outer loop'");
        loop.clear();
        state = State::kLoop;
        break;
      case State::kLoop:
        if (k == "vertex") {
          if (t.size() < 4) return Malformed(n, "a vertex needs three coordinates");
          double c[3];
          for (int i = 0; i < 3; ++i)
            if (!ParseDouble(t[static_cast<std::size_t>(i) + 1], &c[i]))
              return Malformed(n, "a vertex coordinate is not a number");
          if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
            return NonFinite(n);
          loop.push_back(welder.Add(Vec3(c[0], c[1], c[2])));
        } else if (k == "endloop") {
          out.AddPolygon(loop);
          state = State::kEndLoop;
        } else {
          return Malformed(n, "expected 'vertex' or 'endloop'");
        }
        break;
      case State::kEndLoop:
        if (k != "endfacet") return Malformed(n, "expected 'endfacet'");
        state = State::kSolid;
        break;
      case State::kEnd:
        // Several solids may follow one another in one file.
        if (k != "solid") return Malformed(n, "unexpected '" + std::string(k) + "' after endsolid");
        state = State::kSolid;
        break;
    }
  }
  if (state != State::kEnd) return Truncated(lines.line(), "no 'endsolid'");
  return Finish(out, welder);
}

}  // namespace

StatusOr<MeshImport> ParseStl(std::string_view data) {
  bool ascii = data.size() >= 5 && data.substr(0, 5) == "solid";
  if (ascii && data.size() >= 84) {
    // Binary files may start with "solid" too: trust a matching size.
    std::uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
    if (84 + 50ull * n == data.size()) ascii = false;
  }
  return ascii ? ParseAscii(data) : ParseBinary(data);
}

}  // namespace skeletonlab::mesh_internal
