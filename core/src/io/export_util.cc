#include "io/export_util.h"

#include <string>

#include "io/text_scan.h"

namespace skeletonlab::io_internal {

void BeginReport(const Skeleton& s, SkeletonFormat format, std::size_t links_written,
                 ExportReport* report) {
  *report = ExportReport();
  report->format = format;
  report->nodes = s.NodeCount();
  report->links = links_written;
}

VertexIndex::VertexIndex(const Skeleton& s, std::uint64_t base) : ids_(s.SortedIds()) {
  index_.reserve(ids_.size());
  for (NodeId id : ids_) index_.emplace(id, index_.size() + base);
}

void VertexIndex::AppendLink(Link l, std::string* out) const {
  AppendUint(out, (*this)[l.a]);
  *out += ' ';
  AppendUint(out, (*this)[l.b]);
}

void AddLostRadii(const Skeleton& s, ExportReport* report) {
  std::size_t n = 0;
  s.ForEachNode([&](const Node& node) { n += node.radius != 0; });
  if (n > 0)
    report->lost.push_back({"radii", n,
                            "the format has no radii: " + std::to_string(n) +
                                " non-zero radii were not written (they read back as 0)"});
}

void AddLostArticulations(const Skeleton& s, ExportReport* report) {
  std::size_t n = 0;
  s.ForEachNode([&](const Node& node) { n += node.articulation; });
  if (n > 0)
    report->lost.push_back(
        {"articulation flags", n,
         "the format has no articulation flags: " + std::to_string(n) + " were not written"});
}

namespace {

struct AnnotationCounts {
  std::size_t types = 0, tags = 0, locks = 0;
};

AnnotationCounts CountAnnotations(const Skeleton& s) {
  AnnotationCounts c;
  s.ForEachNode([&](const Node& node) {
    c.types += node.type != kUndefinedType;
    c.tags += !node.tags.empty();
    c.locks += node.locked;
  });
  return c;
}

void PushLostTypes(std::size_t n, ExportReport* report) {
  if (n > 0)
    report->lost.push_back({"types", n,
                            "the format has no node types: " + std::to_string(n) +
                                " nodes with a type other than 0 read back undefined"});
}
void PushLostTags(std::size_t n, ExportReport* report) {
  if (n > 0)
    report->lost.push_back(
        {"tags", n,
         "the format has no tags: the tags of " + std::to_string(n) + " nodes were not written"});
}
void PushLostLocks(std::size_t n, ExportReport* report) {
  if (n > 0)
    report->lost.push_back(
        {"locks", n,
         "the format has no locks: " + std::to_string(n) + " locked nodes read back unlocked"});
}

}  // namespace

void AddLostTags(const Skeleton& s, ExportReport* report) {
  PushLostTags(CountAnnotations(s).tags, report);
}
void AddLostLocks(const Skeleton& s, ExportReport* report) {
  PushLostLocks(CountAnnotations(s).locks, report);
}

void AddLostAnnotations(const Skeleton& s, ExportReport* report) {
  AnnotationCounts c = CountAnnotations(s);
  PushLostTypes(c.types, report);
  PushLostTags(c.tags, report);
  PushLostLocks(c.locks, report);
}

void AddLostHeader(const Skeleton& s, ExportReport* report) {
  if (s.header().empty()) return;
  std::size_t lines = 1;
  for (char c : s.header()) lines += c == '\n';
  report->lost.push_back({"header", lines,
                          "the format keeps no header: its " + std::to_string(lines) +
                              (lines == 1 ? " line was" : " lines were") + " not written"});
}

void AddLostNextId(const Skeleton& s, const std::vector<NodeId>& sorted_ids, ExportReport* report) {
  std::uint64_t implied = sorted_ids.empty() ? 0 : Value(sorted_ids.back()) + 1;
  if (Value(s.next_id()) > implied)
    report->lost.push_back({"next id", 0,
                            "the next id " + ToString(s.next_id()) +
                                " is not kept; after a reload new nodes may reuse ids from " +
                                std::to_string(implied)});
}

void AddLostIds(const std::vector<NodeId>& order, ExportReport* report) {
  std::size_t changed = 0;
  for (std::size_t i = 0; i < order.size(); ++i) changed += Value(order[i]) != i;
  if (changed > 0)
    report->lost.push_back({"node ids", changed,
                            "the format numbers nodes in file order from 0: " +
                                std::to_string(changed) + " nodes read back under other ids"});
}

void AddLostIndexed(const Skeleton& s, const VertexIndex& index, ExportReport* report) {
  AddLostArticulations(s, report);
  AddLostAnnotations(s, report);
  AddLostHeader(s, report);
  AddLostIds(index.ids(), report);
  AddLostNextId(s, index.ids(), report);
}

}  // namespace skeletonlab::io_internal
