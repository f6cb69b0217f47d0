// Helpers the writers share to fill ExportReport::lost. Internal.
#pragma once

#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/io/report.h"

namespace skeletonlab::io_internal {

// "radii" when any node has a non-zero radius.
void AddLostRadii(const Skeleton& s, ExportReport* report);
// "articulation flags" when any node has one.
void AddLostArticulations(const Skeleton& s, ExportReport* report);
// "next id" when next_id() is above the largest id + 1 (a reload would give an
// id that was already given once). `sorted_ids`: s.SortedIds().
void AddLostNextId(const Skeleton& s, const std::vector<NodeId>& sorted_ids, ExportReport* report);
// "node ids" for formats that number nodes in file order from 0, when the
// nodes written in `order` do not already have the ids 0, 1, 2, ...
void AddLostIds(const std::vector<NodeId>& order, ExportReport* report);

}  // namespace skeletonlab::io_internal
