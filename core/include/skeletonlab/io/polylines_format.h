// CGAL polylines reader and writer (the text CGAL's skeleton examples write).
//
// Syntax: one polyline per line, `n x1 y1 z1 .. xn yn zn` (model units). CGAL's
// mean-curvature-flow example writes one `2 ...` record per edge. Polylines
// share no vertex indices: points closer than the weld tolerance are welded
// into one node (WELDED_POINTS), so that polylines meeting at a point are
// linked. Nodes get ids in order of first appearance from 0. The format has no
// radii: they are 0 (NO_RADII). Repeated segments (DUPLICATE_LINKS), segments
// whose ends weld together (SELF_LINKS) and `0` records (IGNORED_RECORDS) are
// dropped and reported; a `1 x y z` record is an isolated node.
//
// Errors: INVALID_ARGUMENT with the 1-based line for an empty file, a record
// whose value count is not 3n + 1, non-numeric or non-finite values, or a
// negative or non-finite weld tolerance (line 0).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/io/report.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

// `weld_tolerance`: model units; nullopt = 1e-6 x the bounding-box diagonal of
// all points of the file.
StatusOr<ImportResult> ReadPolylines(std::string_view content,
                                     std::optional<double> weld_tolerance = std::nullopt);

// One record per branch (rings and loops end where they start), `1 x y z` per
// isolated node. Loses radii, articulation flags, types, tags, locks, the
// header, ids other than 0.. in order of appearance, the next id, and distinct
// nodes closer than the default weld tolerance (they merge on reload); `report`
// lists what applies. An empty
// skeleton gives an empty text (reported: readers refuse empty files).
std::string WritePolylines(const Skeleton& skeleton, ExportReport* report = nullptr);

}  // namespace skeletonlab
