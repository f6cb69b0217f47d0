// Tagliasacchi `.cg` reader and writer, and its `.cgr` variant with radii.
//
// Syntax: a header `# D:3 NV:n NE:m`, then `v x y z` lines (model units) and
// `e a b` lines with 1-based vertex indices. In `.cgr` (and in `.cg` files
// whose header says D:4) `v` lines carry a radius: `v x y z r`. Nodes get ids
// in file order from 0.
//
// Real files: a widespread dialect writes 0-based indices. The base is
// inferred from the edges: an index 0 means 0-based, an index NV means 1-based;
// with neither the format's 1-based definition holds, with both the base that
// leaves fewer edges dangling wins (INDEX_BASE, a note, says which and why).
// Values after z on `v` lines of a plain `.cg` are ignored (EXTRA_VALUES);
// D:4 makes the fourth value the radius (HEADER_DIMENSION). Edges to vertices
// that do not exist are dropped (MISSING_NODE_LINKS), as are self-links and
// repeated edges. A header with NV:0 NE:0 and no records is an empty skeleton
// (EMPTY); a missing header is accepted (HEADER_REPAIRED) and counts are then
// not checked. Without radii every radius is 0 (NO_RADII).
//
// Errors: INVALID_ARGUMENT with the 1-based line for an empty file, counts that
// do not match the header (COUNT_MISMATCH) or a file that ends early
// (TRUNCATED), lines that are neither `v`, `e` nor `#`, non-numeric or
// non-finite values, negative radii, or `v` lines that carry a radius in some
// lines and not in others.
#pragma once

#include <string>
#include <string_view>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/io/report.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

StatusOr<ImportResult> ReadCg(std::string_view content);
// As ReadCg, the fourth value of `v` lines being the radius.
StatusOr<ImportResult> ReadCgr(std::string_view content);

// `# D:3 NV NE`, nodes in id order, 1-based edges. Loses radii, articulation
// flags, types, tags, locks, the header, ids other than 0.. and the next id;
// `report` lists what applies.
std::string WriteCg(const Skeleton& skeleton, ExportReport* report = nullptr);
// `# D:4 NV NE` and `v x y z r`: keeps radii, loses the rest as WriteCg.
std::string WriteCgr(const Skeleton& skeleton, ExportReport* report = nullptr);

}  // namespace skeletonlab
