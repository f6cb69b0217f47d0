// Livesu `.skel` reader and writer.
//
// Syntax: a header line (`ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST`), a line
// with the node count, then one line per node: `id x y z r valence n1 .. nk`
// (coordinates and radius in model units, neighbours by id). Each link is
// normally listed from both of its ends.
//
// This product's extension, which other readers never see because they stop
// after `count` node lines: optional lines after the node records,
//   `ARTICULATIONS k id1 .. idk`   the joints flagged as articulations,
//   `NEXT_ID n`                    the id the next new node receives,
// so that a round trip through `.skel` keeps ids, radii, articulation flags and
// the next id exactly.
//
// Reading keeps the file's ids (sparse ids are kept as they are) and repairs,
// reporting each: any non-numeric first line is taken as the header
// (HEADER_REPAIRED; a missing header too), links listed from both ends are
// merged (LINKS_LISTED_TWICE, a note), links listed by one end only are kept
// (ONE_SIDED_LINKS), a node listing the same neighbour twice (DUPLICATE_LINKS),
// self-links (SELF_LINKS) and neighbours that are not nodes of the file
// (MISSING_NODE_LINKS) are dropped, valence-0 nodes are kept (ISOLATED_NODES),
// trailing whitespace is ignored.
//
// Errors: INVALID_ARGUMENT with the 1-based line for an empty file, a count or
// valence that does not match the records, a truncated file, non-numeric or
// non-finite values, a negative radius, or a repeated node id;
// RESOURCE_EXHAUSTED (IDS_EXHAUSTED) with the line for a node id not below 2^62
// or a NEXT_ID above it (graph/ids.h).
#pragma once

#include <string>
#include <string_view>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/io/report.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

StatusOr<ImportResult> ReadSkel(std::string_view content);

// The file text: nodes in increasing id order, neighbours in increasing order,
// numbers in shortest round-trip form. Holds everything; `report` (optional)
// gets the counts and an empty `lost`.
std::string WriteSkel(const Skeleton& skeleton, ExportReport* report = nullptr);

}  // namespace skeletonlab
