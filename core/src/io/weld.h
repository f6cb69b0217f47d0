// Welding of points closer than a tolerance into one node (CGAL polylines and
// OBJ import, and the writers that predict what a reload would merge).
// Internal to the io library.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "io/assembler.h"
#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/io/report.h"

namespace skeletonlab::io_internal {

struct WeldResult {
  // For each input point, the index of the welded point it became.
  std::vector<std::uint32_t> welded_of;
  // For each welded point, the input index of its first occurrence (its
  // position is that point's position). Welded points are in order of first
  // occurrence.
  std::vector<std::uint32_t> first_of;
};

// 1e-6 x the bounding-box diagonal of `points` (0 for fewer than two distinct
// points, which then weld only when identical).
double DefaultWeldTolerance(std::span<const Vec3> points);

// Greedy welding in input order: a point joins the earliest welded point within
// `tolerance` (Euclidean distance <= tolerance), else starts a new one.
// tolerance == 0 welds identical coordinates only (0.0 and -0.0 are identical).
// Expected O(n) (a hash grid with cells of the tolerance).
// REQUIRES: tolerance finite and >= 0; points finite; points.size() < 2^32.
WeldResult WeldPoints(std::span<const Vec3> points, double tolerance);

// Points and segments read from a format without shared vertices.
struct WeldedInput {
  struct Segment {
    std::uint32_t a, b;  // point indices
    std::int64_t line;
  };
  std::vector<Vec3> points;
  std::vector<std::int64_t> point_lines;  // the line of each point
  std::vector<Segment> segments;
};

// INVALID_ARGUMENT (reason BAD_OPTION, line 0) unless nullopt or finite >= 0.
Status CheckWeldTolerance(std::optional<double> tolerance);

// Welds the points (WELDED_POINTS, with the tolerance used in the message),
// gives the welded points ids 0.. in order of first occurrence, and links the
// segments through the assembler (self-links and duplicates reported there).
// Radii are 0 (NO_RADII).
StatusOr<ImportResult> AssembleWelded(const WeldedInput& input, std::optional<double> tolerance,
                                      SkeletonFormat format, RepairLog* log);

// For writers: how many of `positions` (in file order) a reload with the
// default tolerance merges into an earlier one; added to `report` as
// "coincident nodes" when any.
void AddLostWelds(const std::vector<Vec3>& positions, ExportReport* report);

}  // namespace skeletonlab::io_internal
