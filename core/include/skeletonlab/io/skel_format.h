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
//   `TYPE t k id1 .. idk`          the nodes of type t (one line per type
//                                  other than 0; graph/annotations.h),
//   `TAG tag k id1 .. idk`         the nodes tagged `tag` (one line per tag),
//                                  the tag percent-encoded: '%', spaces and
//                                  control bytes as %XX, UTF-8 as it is,
//   `LOCKED k id1 .. idk`          the locked nodes,
//   `NEXT_ID n`                    the id the next new node receives,
//   `HEADER text`                  one line of the skeleton's header
//                                  (Skeleton::header): the rest of the line
//                                  after one space, exactly,
// so that a round trip through `.skel` keeps ids, radii, articulation flags,
// types, tags, locks, the next id and the header exactly. Reading applies them
// in any order: a later TYPE of a node replaces an earlier one; types, tags and
// locks of nodes that do not exist are dropped (MISSING_NODE_ANNOTATIONS);
// HEADER text that is not UTF-8 is kept with its bad bytes as `\xNN`
// (HEADER_ESCAPED), and the header is cut at kMaxHeaderBytes (HEADER_CUT).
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
// non-finite values, a negative radius, a repeated node id, an extension line
// whose count does not match its ids (COUNT_MISMATCH), a type above 2^32 - 1 or
// a bad percent escape (PARSE_ERROR), a tag that is not valid or more than
// kMaxTagsPerNode tags on a node (BAD_TAG); RESOURCE_EXHAUSTED (IDS_EXHAUSTED)
// with the line for a node id not below 2^62 or a NEXT_ID above it
// (graph/ids.h).
#pragma once

#include <string>
#include <string_view>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/io/report.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

StatusOr<ImportResult> ReadSkel(std::string_view content);

// The file text: nodes in increasing id order, neighbours in increasing order,
// numbers in shortest round-trip form, then the extension lines that apply
// (types in increasing order, tags in byte order). Holds everything; `report`
// (optional) gets the counts and an empty `lost`.
std::string WriteSkel(const Skeleton& skeleton, ExportReport* report = nullptr);

}  // namespace skeletonlab
