// OBJ polyline reader and writer: `v x y z` vertices and `l i j ..` lines.
//
// Reading: indices are 1-based, negative ones count back from the last vertex
// read, `i/t` forms use the vertex part. Vertices closer than the weld
// tolerance are welded into one node (WELDED_POINTS), as exporters often repeat
// a vertex per segment; nodes get ids in order of first appearance from 0 and
// radius 0 (NO_RADII). Values after z on `v` lines (w, colours) are ignored
// (EXTRA_VALUES); lines other than `v`, `l` and comments (faces, normals,
// groups, materials) are ignored and counted (IGNORED_RECORDS); `l` indices
// that name no vertex (MISSING_NODE_LINKS), repeated segments
// (DUPLICATE_LINKS) and segments whose ends weld together (SELF_LINKS) are
// dropped. Vertices no line uses are kept as isolated nodes; a file without
// vertices is an empty skeleton (EMPTY).
//
// Errors: INVALID_ARGUMENT with the 1-based line for an empty file, non-numeric
// or non-finite values, a `v` line with fewer than 3 values, an `l` line with
// fewer than 2 indices, or a negative or non-finite weld tolerance (line 0).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/io/report.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

// `weld_tolerance`: model units; nullopt = 1e-6 x the bounding-box diagonal of
// the vertices.
StatusOr<ImportResult> ReadObj(std::string_view content,
                               std::optional<double> weld_tolerance = std::nullopt);

// `v` per node in id order, one `l` polyline per branch. For other viewers:
// loses radii, articulation flags, types, tags, locks, the header, ids other
// than 0.., the next id, and distinct nodes closer than the default weld
// tolerance; `report` lists what applies.
std::string WriteObj(const Skeleton& skeleton, ExportReport* report = nullptr);

}  // namespace skeletonlab
