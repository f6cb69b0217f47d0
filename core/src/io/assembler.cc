#include "io/assembler.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "internal/dense_id_index.h"
#include "io/text_scan.h"

namespace skeletonlab::io_internal {

namespace {

// Keeps `v` sorted, without repeats, holding the kMaxExamples smallest values.
template <typename T>
void KeepSmallest(std::vector<T>* v, T x) {
  if (v->size() == Repair::kMaxExamples && !(x < v->back())) return;
  auto it = std::lower_bound(v->begin(), v->end(), x);
  if (it != v->end() && *it == x) return;
  v->insert(it, x);
  if (v->size() > Repair::kMaxExamples) v->pop_back();
}

}  // namespace

void RepairLog::Add(std::string_view kind, std::string_view message, std::int64_t line,
                    std::optional<NodeId> node, std::size_t count) {
  Repair* item = nullptr;
  if (last_ < items_.size() && items_[last_].kind == kind) {
    item = &items_[last_];
  } else {
    for (std::size_t i = 0; i < items_.size(); ++i) {
      if (items_[i].kind == kind) {
        item = &items_[i];
        last_ = i;
        break;
      }
    }
  }
  if (item == nullptr) {
    items_.push_back(Repair{std::string(kind), 0, std::string(message), {}, {}});
    last_ = items_.size() - 1;
    item = &items_.back();
  }
  item->count += count;
  if (line > 0) KeepSmallest(&item->lines, line);
  if (node) KeepSmallest(&item->nodes, *node);
}

void RepairLog::Drop(std::string_view kind) {
  for (std::size_t i = 0; i < items_.size(); ++i) {
    if (items_[i].kind == kind) {
      items_.erase(items_.begin() + static_cast<std::ptrdiff_t>(i));
      last_ = 0;
      return;
    }
  }
}

std::size_t CappedReserve(std::uint64_t records, std::size_t content_size, std::size_t min_bytes) {
  std::uint64_t cap = content_size / (min_bytes == 0 ? 1 : min_bytes) + 1;
  return static_cast<std::size_t>(std::min(records, cap));
}

void SkeletonAssembler::Reserve(std::size_t nodes, std::size_t link_requests) {
  nodes_.reserve(nodes);
  node_lines_.reserve(nodes);
  links_.reserve(link_requests);
}

Status SkeletonAssembler::AddNode(const Node& node, std::int64_t line) {
  if (!node.position.allFinite())
    return LineError(line, kNonFinite,
                     "node " + ToString(node.id) + " has a non-finite coordinate");
  if (!std::isfinite(node.radius))
    return LineError(line, kNonFinite, "node " + ToString(node.id) + " has a non-finite radius");
  if (node.radius < 0) {
    std::string m = "node " + ToString(node.id) + " has a negative radius ";
    AppendDouble(&m, node.radius);
    return LineError(line, kNegativeRadius, std::move(m));
  }
  if (!node.tags.empty()) {
    if (node.tags.size() > kMaxTagsPerNode)
      return LineError(line, kBadTag,
                       "node " + ToString(node.id) + " has " + std::to_string(node.tags.size()) +
                           " tags, more than " + std::to_string(kMaxTagsPerNode))
          .WithNodes({node.id});
    for (const std::string& tag : node.tags.items())
      if (Status st = ValidateTag(tag); !st.ok())
        return LineError(line, kBadTag, "node " + ToString(node.id) + ": " + st.message())
            .WithNodes({node.id});
  }
  if (Value(node.id) >= kNodeIdLimit)
    return IdsExhaustedError(line, "node id " + ToString(node.id) +
                                       " leaves no room for new nodes: ids must be below 2^62 (" +
                                       std::to_string(kNodeIdLimit) + ")")
        .WithNodes({node.id});
  if (nodes_.size() >= 0xfffffffeull) return LineError(line, kParseError, "too many nodes");
  nodes_.push_back(node);
  node_lines_.push_back(ClampLine(line));
  return Status::Ok();
}

namespace {

constexpr std::uint32_t kNone32 = internal::DenseIdIndex<>::kNone;

// Node id -> dense index (internal/dense_id_index.h) of `nodes`, or the
// position of the first node whose id repeats an earlier one.
using IdIndex = internal::DenseIdIndex<PopulatedVector<std::uint32_t>>;
std::pair<IdIndex, std::size_t> BuildIdIndex(const PopulatedVector<Node>& nodes) {
  std::uint64_t max_id = 0;
  for (const Node& n : nodes) max_id = std::max(max_id, Value(n.id));
  std::pair<IdIndex, std::size_t> out{IdIndex(max_id, nodes.size()), nodes.size()};
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!out.first.Insert(Value(nodes[i].id), static_cast<std::uint32_t>(i))) {
      out.second = i;
      break;
    }
  }
  return out;
}

// Union-find over dense indices, for the component count.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) {
    for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<std::uint32_t>(i);
  }
  std::uint32_t Root(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void Unite(std::uint32_t a, std::uint32_t b) {
    a = Root(a);
    b = Root(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }
  std::size_t CountRoots() {
    std::size_t roots = 0;
    for (std::size_t i = 0; i < parent_.size(); ++i)
      roots += Root(static_cast<std::uint32_t>(i)) == i;
    return roots;
  }

 private:
  PopulatedVector<std::uint32_t> parent_;
};

}  // namespace

StatusOr<ImportResult> SkeletonAssembler::Finish(SkeletonFormat format, const Options& options) {
  // Ids are below the limit (AddNode); the recorded next id must leave them
  // room too, or the document's first new node would be refused.
  if (next_id_ && *next_id_ > kNodeIdLimit)
    return IdsExhaustedError(next_id_line_,
                             "the next id " + std::to_string(*next_id_) +
                                 " leaves no room for new nodes: it must be at most 2^62 (" +
                                 std::to_string(kNodeIdLimit) + ")");
  const std::size_t n = nodes_.size();
  auto [index, dup] = BuildIdIndex(nodes_);
  if (dup != n) {
    Status s = LineError(node_lines_[dup], kDuplicateId,
                         "node id " + ToString(nodes_[dup].id) + " appears twice");
    s.WithNodes({nodes_[dup].id});
    return s;
  }

  // Resolve requests to index pairs (lo < hi), bucketed by lo (counting sort).
  constexpr std::uint8_t kByLo = 1, kByHi = 2;
  struct Entry {
    std::uint32_t hi;
    std::uint32_t line;
    std::uint8_t lister;  // kByLo / kByHi / 0
  };
  PopulatedVector<std::uint32_t> start(n + 1, 0);
  PopulatedVector<std::uint32_t> lo_of(links_.size(), kNone32);
  for (std::size_t k = 0; k < links_.size(); ++k) {
    const LinkRequest& r = links_[k];
    if (r.a == r.b) {
      std::uint32_t i = index.Find(r.a);
      log_->Add(repair_kind::kSelfLinks, "links from a node to itself, dropped", r.line,
                i == kNone32 ? std::nullopt : std::optional<NodeId>(NodeId{r.a}));
      continue;
    }
    std::uint32_t ia = index.Find(r.a), ib = index.Find(r.b);
    if (ia == kNone32 || ib == kNone32) {
      std::optional<NodeId> present;
      if (ia != kNone32) present = NodeId{r.a};
      if (ib != kNone32) present = NodeId{r.b};
      log_->Add(options.missing_kind, options.missing_message, r.line, present);
      continue;
    }
    lo_of[k] = std::min(ia, ib);
    ++start[lo_of[k] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  PopulatedVector<Entry> entries(start[n]);
  {
    PopulatedVector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < links_.size(); ++k) {
      if (lo_of[k] == kNone32) continue;
      const LinkRequest& r = links_[k];
      std::uint32_t ia = index.Find(r.a), ib = index.Find(r.b);
      std::uint32_t lo = std::min(ia, ib), hi = std::max(ia, ib);
      std::uint8_t lister = 0;
      if (r.lister == static_cast<std::uint8_t>(Lister::kFirst)) lister = ia == lo ? kByLo : kByHi;
      if (r.lister == static_cast<std::uint8_t>(Lister::kSecond)) lister = ib == lo ? kByLo : kByHi;
      entries[fill[lo]++] = Entry{hi, r.line, lister};
    }
  }
  PopulatedVector<LinkRequest>().swap(links_);
  PopulatedVector<std::uint32_t>().swap(lo_of);

  // Unique links, degrees and components.
  PopulatedVector<std::pair<std::uint32_t, std::uint32_t>> unique;
  unique.reserve(entries.size() / (options.listed_from_both_ends ? 2 : 1) + 1);
  PopulatedVector<std::uint32_t> degree(n, 0);
  DisjointSets sets(n);
  std::size_t listed_twice = 0;
  for (std::size_t lo = 0; lo < n; ++lo) {
    Entry* b = entries.data() + start[lo];
    Entry* e = entries.data() + start[lo + 1];
    if (e - b > 1)
      std::sort(b, e, [](const Entry& x, const Entry& y) {
        return x.hi != y.hi ? x.hi < y.hi : x.line < y.line;
      });
    for (Entry* g = b; g < e;) {
      Entry* h = g + 1;
      std::uint8_t listers = g->lister;
      while (h < e && h->hi == g->hi) listers |= (h++)->lister;
      const std::uint32_t hi = g->hi;
      const NodeId lo_id = nodes_[lo].id, hi_id = nodes_[hi].id;
      unique.emplace_back(static_cast<std::uint32_t>(lo), hi);
      ++degree[lo];
      ++degree[hi];
      sets.Unite(static_cast<std::uint32_t>(lo), hi);
      std::size_t duplicates = static_cast<std::size_t>(h - g) - 1;
      if (options.listed_from_both_ends) {
        if (listers == (kByLo | kByHi)) {
          --duplicates;
          ++listed_twice;
        } else {
          log_->Add(repair_kind::kOneSidedLinks,
                    "links listed by one end only, kept (the other end's list was short)", g->line,
                    (listers & kByLo) ? hi_id : lo_id);
        }
      }
      if (duplicates > 0) {
        for (Entry* d = g + 1; d < h; ++d)
          log_->Add(repair_kind::kDuplicateLinks, "links listed more than once, duplicates dropped",
                    d->line, lo_id, 0);
        log_->Add(repair_kind::kDuplicateLinks, "links listed more than once, duplicates dropped",
                  0, std::nullopt, duplicates);
      }
      g = h;
    }
  }
  if (listed_twice > 0)
    log_->Add(repair_kind::kLinksListedTwice,
              "links listed from both ends (the format's convention), merged", 0, std::nullopt,
              listed_twice);
  PopulatedVector<Entry>().swap(entries);
  PopulatedVector<std::uint32_t>().swap(start);

  for (const FlagRequest& f : articulations_) {
    std::uint32_t i = index.Find(f.id);
    if (i == kNone32 || degree[i] != 2) {
      log_->Add(repair_kind::kArticulationCleared,
                "articulation flags on missing nodes or on nodes that are not joints, cleared",
                f.line, i == kNone32 ? std::nullopt : std::optional<NodeId>(NodeId{f.id}));
      continue;
    }
    nodes_[i].articulation = true;
  }
  std::vector<FlagRequest>().swap(articulations_);

  // Annotations given apart from the nodes.
  auto missing_annotation = [&](std::int64_t line) {
    log_->Add(repair_kind::kMissingNodeAnnotations,
              "types, tags or locks given to nodes that do not exist, dropped", line);
  };
  for (const TypeRequest& t : types_) {
    std::uint32_t i = index.Find(t.id);
    if (i == kNone32) {
      missing_annotation(t.line);
      continue;
    }
    nodes_[i].type = t.type;
  }
  for (const TagRequest& t : tags_) {
    std::uint32_t i = index.Find(t.id);
    if (i == kNone32) {
      missing_annotation(t.line);
      continue;
    }
    TagSet& tags = nodes_[i].tags;
    if (tags.insert(t.tag) && tags.size() > kMaxTagsPerNode) {
      Status s = LineError(t.line, kBadTag,
                           "node " + ToString(nodes_[i].id) + " has more than " +
                               std::to_string(kMaxTagsPerNode) + " tags");
      s.WithNodes({nodes_[i].id});
      return s;
    }
  }
  for (const FlagRequest& f : locks_) {
    std::uint32_t i = index.Find(f.id);
    if (i == kNone32) {
      missing_annotation(f.line);
      continue;
    }
    nodes_[i].locked = true;
  }
  std::vector<TypeRequest>().swap(types_);
  std::vector<TagRequest>().swap(tags_);
  std::vector<FlagRequest>().swap(locks_);

  // Isolated nodes and zero radii.
  std::size_t isolated = 0, zero = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (degree[i] == 0) {
      ++isolated;
      log_->Add(repair_kind::kIsolatedNodes, "nodes without links (valence 0), kept", 0,
                nodes_[i].id, 0);
    }
    if (options.has_radii && nodes_[i].radius == 0) {
      ++zero;
      log_->Add(repair_kind::kZeroRadii, "nodes with a zero radius, kept", 0, nodes_[i].id, 0);
    }
  }
  if (isolated > 0)
    log_->Add(repair_kind::kIsolatedNodes, "nodes without links (valence 0), kept", 0, std::nullopt,
              isolated);
  if (zero > 0)
    log_->Add(repair_kind::kZeroRadii, "nodes with a zero radius, kept", 0, std::nullopt, zero);
  if (n == 0) log_->Add(repair_kind::kEmpty, "the file holds no nodes", 0);

  ImportResult result;
  result.report.format = format;
  result.report.nodes = n;
  result.report.links = unique.size();
  result.report.components = sets.CountRoots();

  // The skeleton itself.
  Skeleton& s = result.skeleton;
  s.Reserve(n);
  for (const Node& node : nodes_) {
    Status st = s.AddNode(node);  // values checked by AddNode() above
    SKL_CHECK(st.ok());
  }
  for (auto [lo, hi] : unique) {
    Status st = s.AddLink(nodes_[lo].id, nodes_[hi].id);
    SKL_CHECK(st.ok());
  }
  PopulatedVector<Node>().swap(nodes_);
  PopulatedVector<std::uint32_t>().swap(node_lines_);
  if (next_id_) {
    if (NodeId{*next_id_} < s.next_id()) {
      log_->Add(
          repair_kind::kNextIdRaised,
          "the recorded next id was not above every node id; raised to " + ToString(s.next_id()),
          next_id_line_);
    }
    s.ReserveIdsBelow(NodeId{*next_id_});
  }
  result.report.repairs = log_->Take();
  return result;
}

}  // namespace skeletonlab::io_internal
