#include "io/assembler.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "io/text_scan.h"
#include "skeletonlab/graph/topology.h"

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

std::size_t CappedReserve(std::uint64_t records, std::size_t content_size, std::size_t min_bytes) {
  std::uint64_t cap = content_size / (min_bytes == 0 ? 1 : min_bytes) + 1;
  return static_cast<std::size_t>(std::min(records, cap));
}

void SkeletonAssembler::Reserve(std::size_t nodes, std::size_t link_requests) {
  skeleton_.Reserve(nodes);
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
  if (skeleton_.Contains(node.id)) {
    Status s = LineError(line, kDuplicateId, "node id " + ToString(node.id) + " appears twice");
    s.WithNodes({node.id});
    return s;
  }
  Status s = skeleton_.AddNode(node);
  SKL_CHECK(s.ok());
  return Status::Ok();
}

void SkeletonAssembler::ResolveLinks(const Options& options) {
  std::sort(links_.begin(), links_.end(), [](const LinkRequest& x, const LinkRequest& y) {
    if (x.lo != y.lo) return x.lo < y.lo;
    if (x.hi != y.hi) return x.hi < y.hi;
    return x.line < y.line;
  });
  std::size_t i = 0;
  const std::size_t n = links_.size();
  while (i < n) {
    std::size_t j = i + 1;
    std::uint8_t listers = links_[i].lister;
    while (j < n && links_[j].lo == links_[i].lo && links_[j].hi == links_[i].hi) {
      listers |= links_[j].lister;
      ++j;
    }
    const LinkRequest& r = links_[i];
    const std::size_t requests = j - i;
    NodeId lo{r.lo}, hi{r.hi};
    if (r.lo == r.hi) {
      for (std::size_t k = i; k < j; ++k)
        log_->Add(repair_kind::kSelfLinks, "links from a node to itself, dropped", links_[k].line,
                  lo);
    } else if (!skeleton_.Contains(lo) || !skeleton_.Contains(hi)) {
      NodeId present = skeleton_.Contains(lo) ? lo : hi;
      log_->Add(options.missing_kind, options.missing_message, r.line,
                skeleton_.Contains(present) ? std::optional<NodeId>(present) : std::nullopt);
    } else {
      Status s = skeleton_.AddLink(lo, hi);
      SKL_CHECK(s.ok());
      std::size_t duplicates = requests - 1;
      if (options.listed_from_both_ends) {
        if (listers == (kListerLo | kListerHi)) {
          --duplicates;
          log_->Add(repair_kind::kLinksListedTwice,
                    "links listed from both ends (the format's convention), merged", 0,
                    std::nullopt);
        } else {
          NodeId silent = (listers & kListerLo) ? hi : lo;
          log_->Add(repair_kind::kOneSidedLinks,
                    "links listed by one end only, kept (the other end's list was short)", r.line,
                    silent);
        }
      }
      if (duplicates > 0) {
        for (std::size_t k = i + 1; k < j; ++k) {
          log_->Add(repair_kind::kDuplicateLinks, "links listed more than once, duplicates dropped",
                    links_[k].line, lo, 0);
        }
        // Count once per surplus listing.
        log_->Add(repair_kind::kDuplicateLinks, "links listed more than once, duplicates dropped",
                  0, std::nullopt, duplicates);
      }
    }
    i = j;
  }
  std::vector<LinkRequest>().swap(links_);
}

ImportResult SkeletonAssembler::Finish(SkeletonFormat format, const Options& options) {
  ResolveLinks(options);

  for (const FlagRequest& f : articulations_) {
    NodeId id{f.id};
    const Node* node = skeleton_.Find(id);
    if (node == nullptr || skeleton_.Degree(id) != 2) {
      log_->Add(repair_kind::kArticulationCleared,
                "articulation flags on missing nodes or on nodes that are not joints, cleared",
                f.line, node ? std::optional<NodeId>(id) : std::nullopt);
      continue;
    }
    Node flagged = *node;
    flagged.articulation = true;
    skeleton_.SetNode(flagged);
  }
  std::vector<FlagRequest>().swap(articulations_);

  if (next_id_) {
    if (NodeId{*next_id_} < skeleton_.next_id()) {
      log_->Add(repair_kind::kNextIdRaised,
                "the recorded next id was not above every node id; raised to " +
                    ToString(skeleton_.next_id()),
                next_id_line_);
    }
    skeleton_.ReserveIdsBelow(NodeId{*next_id_});
  }

  // Isolated nodes and radii, in id order so that examples are the smallest ids.
  std::size_t isolated = 0, zero = 0;
  std::vector<NodeId> isolated_examples, zero_examples;
  skeleton_.ForEachNode([&](const Node& node) {
    if (skeleton_.Degree(node.id) == 0) {
      ++isolated;
      isolated_examples.push_back(node.id);
      if (isolated_examples.size() > 4 * Repair::kMaxExamples) {
        std::sort(isolated_examples.begin(), isolated_examples.end());
        isolated_examples.resize(Repair::kMaxExamples);
      }
    }
    if (options.has_radii && node.radius == 0) {
      ++zero;
      zero_examples.push_back(node.id);
      if (zero_examples.size() > 4 * Repair::kMaxExamples) {
        std::sort(zero_examples.begin(), zero_examples.end());
        zero_examples.resize(Repair::kMaxExamples);
      }
    }
  });
  auto note = [&](std::string_view kind, std::string_view message, std::size_t count,
                  std::vector<NodeId>& examples) {
    if (count == 0) return;
    std::sort(examples.begin(), examples.end());
    if (examples.size() > Repair::kMaxExamples) examples.resize(Repair::kMaxExamples);
    log_->Add(kind, message, 0, std::nullopt, count);
    for (NodeId id : examples) log_->Add(kind, message, 0, id, 0);
  };
  note(repair_kind::kIsolatedNodes, "nodes without links (valence 0), kept", isolated,
       isolated_examples);
  note(repair_kind::kZeroRadii, "nodes with a zero radius, kept", zero, zero_examples);
  if (skeleton_.empty()) log_->Add(repair_kind::kEmpty, "the file holds no nodes", 0);

  ImportResult result;
  result.report.format = format;
  result.report.nodes = skeleton_.NodeCount();
  result.report.links = skeleton_.LinkCount();
  result.report.components = CountComponents(skeleton_);
  result.report.repairs = log_->Take();
  result.skeleton = std::move(skeleton_);
  skeleton_ = Skeleton();
  return result;
}

}  // namespace skeletonlab::io_internal
