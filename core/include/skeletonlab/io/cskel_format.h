// Dey & Sun `.cskel` reader and writer.
//
// Syntax: `nv ne`, then nv vertices `x y z` (model units), then ne edge
// records `a b f1 f2 f3 k i1 .. ik`: 0-based vertex indices, three floats and a
// list of k integers, which are read and not kept (IGNORED_FIELDS). Values are
// read as a whitespace-separated stream, so records may wrap lines. Nodes get
// ids in file order from 0; the format has no radii (NO_RADII, every radius 0).
// Edges to vertices that do not exist, self-links and repeated edges are
// dropped and reported.
//
// Errors: INVALID_ARGUMENT with the 1-based line for an empty file, a file that
// ends before nv vertices and ne records (TRUNCATED), values after the last
// record (COUNT_MISMATCH), non-numeric or non-finite values.
#pragma once

#include <string>
#include <string_view>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/io/report.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

StatusOr<ImportResult> ReadCskel(std::string_view content);

// Nodes in id order, records `a b 0 0 0 0`. Loses radii, articulation flags,
// types, tags, locks, the header, ids other than 0.. and the next id; `report`
// lists what applies.
std::string WriteCskel(const Skeleton& skeleton, ExportReport* report = nullptr);

}  // namespace skeletonlab
