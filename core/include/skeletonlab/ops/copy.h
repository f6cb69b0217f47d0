// copy (docs/architecture.md, "Node mode"; paper 4.2.3): the induced subgraph
// of a connected node set, for a later paste (possibly into another document).
//
// Parameters:
//   nodes   the nodes to copy (distinct, at least one; connected through links
//           among themselves).
//   source  one of `nodes`: the node that paste merges into its destination.
// The clipboard holds the nodes' values (ids, positions, radii, flags) sorted by
// id and every link between two of them. Copy reads the skeleton only.
//
// Copy returns NOT_FOUND for unknown nodes; INVALID_ARGUMENT for an empty or
// repeated list, or a source that is not listed (SOURCE_NOT_COPIED);
// FAILED_PRECONDITION (NOT_CONNECTED, naming the nodes not reached from the
// source) when the induced subgraph is not connected.
// ValidateClipboard returns INVALID_ARGUMENT (MALFORMED_CLIPBOARD) for a
// clipboard copy could not have made: empty, repeated ids, invalid values, bad
// or repeated links, a missing source, or a disconnected subgraph.
// REQUIRES: nothing; every input is checked. Cost O(k log k + links of the k).
#pragma once

#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct Clipboard {
  std::vector<Node> nodes;  // values as copied, sorted by id
  std::vector<Link> links;  // links among `nodes`, sorted
  NodeId source{};          // one of `nodes`
};

struct CopyParams {
  std::vector<NodeId> nodes;
  NodeId source{};
};

StatusOr<Clipboard> Copy(const Skeleton& s, const CopyParams& p);

Status ValidateClipboard(const Clipboard& c);

}  // namespace skeletonlab::ops
