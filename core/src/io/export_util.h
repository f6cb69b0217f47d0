// Helpers the writers share: the start of every export report, the numbering
// of the formats that refer to vertices by index, and the items of
// ExportReport::lost. Internal.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/io/report.h"

namespace skeletonlab::io_internal {

// The start of every writer's report: resets `*report` and records the format,
// the node count and the number of links written (`links_written`).
void BeginReport(const Skeleton& s, SkeletonFormat format, std::size_t links_written,
                 ExportReport* report);

// The nodes of a skeleton as a format with vertex indices numbers them: in
// increasing id order, from `base` (0 or 1). O(n log n).
class VertexIndex {
 public:
  VertexIndex(const Skeleton& s, std::uint64_t base);
  // The nodes in file order (s.SortedIds()).
  const std::vector<NodeId>& ids() const { return ids_; }
  // REQUIRES: id is a node of the skeleton.
  std::uint64_t operator[](NodeId id) const { return index_.at(id); }
  // Appends "A B", the indices of the link's two nodes.
  void AppendLink(Link l, std::string* out) const;

 private:
  std::vector<NodeId> ids_;
  std::unordered_map<NodeId, std::uint64_t> index_;
};

// "radii" when any node has a non-zero radius.
void AddLostRadii(const Skeleton& s, ExportReport* report);
// "articulation flags" when any node has one.
void AddLostArticulations(const Skeleton& s, ExportReport* report);
// "tags" (nodes with tags) and "locks" (locked nodes), each when any node has
// one: formats that keep types only (SWC).
void AddLostTags(const Skeleton& s, ExportReport* report);
void AddLostLocks(const Skeleton& s, ExportReport* report);
// "types" (nodes whose type is not 0), "tags" and "locks", each when any node
// has one, in one pass: formats that hold no annotations.
void AddLostAnnotations(const Skeleton& s, ExportReport* report);
// "header" when the skeleton has one (Skeleton::header), for formats that do
// not write it.
void AddLostHeader(const Skeleton& s, ExportReport* report);
// "next id" when next_id() is above the largest id + 1 (a reload would give an
// id that was already given once). `sorted_ids`: s.SortedIds().
void AddLostNextId(const Skeleton& s, const std::vector<NodeId>& sorted_ids, ExportReport* report);
// "node ids" for formats that number nodes in file order from 0, when the
// nodes written in `order` do not already have the ids 0, 1, 2, ...
void AddLostIds(const std::vector<NodeId>& order, ExportReport* report);
// What every format that writes `index` loses besides the radii: articulation
// flags, annotations (types, tags, locks), the header, node ids and the next id.
void AddLostIndexed(const Skeleton& s, const VertexIndex& index, ExportReport* report);

}  // namespace skeletonlab::io_internal
