#include "io/weld.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "io/text_scan.h"

namespace skeletonlab::io_internal {
namespace {

struct Key {
  std::int64_t x, y, z;
  friend bool operator==(const Key&, const Key&) = default;
};

struct KeyHash {
  std::size_t operator()(const Key& k) const noexcept {
    std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

std::int64_t Bits(double v) {
  v += 0.0;  // -0.0 becomes +0.0
  std::int64_t b;
  std::memcpy(&b, &v, sizeof(b));
  return b;
}

}  // namespace

double DefaultWeldTolerance(std::span<const Vec3> points) {
  if (points.size() < 2) return 0.0;
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return 1e-6 * (hi - lo).norm();
}

WeldResult WeldPoints(std::span<const Vec3> points, double tolerance) {
  WeldResult out;
  out.welded_of.resize(points.size());
  if (tolerance <= 0) {
    std::unordered_map<Key, std::uint32_t, KeyHash> seen;
    seen.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Vec3& p = points[i];
      auto [it, inserted] = seen.emplace(Key{Bits(p.x()), Bits(p.y()), Bits(p.z())},
                                         static_cast<std::uint32_t>(out.first_of.size()));
      if (inserted) out.first_of.push_back(static_cast<std::uint32_t>(i));
      out.welded_of[i] = it->second;
    }
    return out;
  }

  // Cells at least as large as the tolerance, and large enough that cell
  // indices of huge coordinates stay far inside int64.
  double max_abs = 0;
  for (const Vec3& p : points) max_abs = std::max(max_abs, p.cwiseAbs().maxCoeff());
  const double cell = std::max(tolerance, max_abs * 1e-15);
  const double tol2 = tolerance * tolerance;
  auto key_of = [cell](const Vec3& p) {
    return Key{static_cast<std::int64_t>(std::floor(p.x() / cell)),
               static_cast<std::int64_t>(std::floor(p.y() / cell)),
               static_cast<std::int64_t>(std::floor(p.z() / cell))};
  };
  // Each cell holds the welded points whose first occurrence lies in it; the
  // first is stored inline, more (rare) in an overflow list.
  struct Cell {
    std::uint32_t first;
    std::uint32_t overflow = UINT32_MAX;  // index into `more`
  };
  std::unordered_map<Key, Cell, KeyHash> grid;
  grid.reserve(points.size());
  std::vector<std::vector<std::uint32_t>> more;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    const Key k = key_of(p);
    std::uint32_t best = UINT32_MAX;
    auto consider = [&](std::uint32_t w) {
      if (w < best && (points[out.first_of[w]] - p).squaredNorm() <= tol2) best = w;
    };
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          auto it = grid.find(Key{k.x + dx, k.y + dy, k.z + dz});
          if (it == grid.end()) continue;
          consider(it->second.first);
          if (it->second.overflow != UINT32_MAX)
            for (std::uint32_t w : more[it->second.overflow]) consider(w);
        }
    if (best == UINT32_MAX) {
      best = static_cast<std::uint32_t>(out.first_of.size());
      out.first_of.push_back(static_cast<std::uint32_t>(i));
      auto [it, inserted] = grid.try_emplace(k, Cell{best});
      if (!inserted) {
        if (it->second.overflow == UINT32_MAX) {
          it->second.overflow = static_cast<std::uint32_t>(more.size());
          more.emplace_back();
        }
        more[it->second.overflow].push_back(best);
      }
    }
    out.welded_of[i] = best;
  }
  return out;
}

Status CheckWeldTolerance(std::optional<double> tolerance) {
  if (tolerance && (!std::isfinite(*tolerance) || *tolerance < 0))
    return Status::InvalidArgument("the weld tolerance must be finite and >= 0")
        .WithReason("BAD_OPTION");
  return Status::Ok();
}

StatusOr<ImportResult> AssembleWelded(const WeldedInput& input, std::optional<double> tolerance,
                                      SkeletonFormat format, RepairLog* log) {
  const double tol = tolerance ? *tolerance : DefaultWeldTolerance(input.points);
  WeldResult weld = WeldPoints(input.points, tol);
  SkeletonAssembler assembler(log);
  assembler.Reserve(weld.first_of.size(), input.segments.size());
  for (std::size_t w = 0; w < weld.first_of.size(); ++w) {
    Node node;
    node.id = NodeId{w};
    node.position = input.points[weld.first_of[w]];
    Status s = assembler.AddNode(node, input.point_lines[weld.first_of[w]]);
    SKL_CHECK(s.ok());  // finite values were checked by the parser; ids are new
  }
  const std::size_t merged = input.points.size() - weld.first_of.size();
  if (merged > 0) {
    std::string message = "points closer than ";
    AppendDouble(&message, tol);
    message += tolerance ? " (the given tolerance)" : " (1e-6 x the bounding-box diagonal)";
    message += " welded into one node";
    log->Add(repair_kind::kWeldedPoints, message, 0, std::nullopt, merged);
    std::size_t examples = 0;
    for (std::size_t i = 0; i < input.points.size() && examples < Repair::kMaxExamples; ++i) {
      std::uint32_t w = weld.welded_of[i];
      if (weld.first_of[w] == i) continue;
      log->Add(repair_kind::kWeldedPoints, message, input.point_lines[i], NodeId{w}, 0);
      ++examples;
    }
  }
  for (const WeldedInput::Segment& seg : input.segments)
    assembler.RequestLink(weld.welded_of[seg.a], weld.welded_of[seg.b], seg.line);
  if (!input.points.empty())
    log->Add(repair_kind::kNoRadii, "the format has no radii; every radius is 0", 0, std::nullopt,
             input.points.size() - merged);
  SkeletonAssembler::Options options;
  options.has_radii = false;
  return assembler.Finish(format, options);
}

void AddLostWelds(const std::vector<Vec3>& positions, ExportReport* report) {
  WeldResult weld = WeldPoints(positions, DefaultWeldTolerance(positions));
  std::size_t merged = positions.size() - weld.first_of.size();
  if (merged > 0)
    report->lost.push_back(
        {"coincident nodes", merged,
         std::to_string(merged) +
             " nodes lie within the default weld tolerance of another node and merge with it "
             "on reload"});
}

}  // namespace skeletonlab::io_internal
