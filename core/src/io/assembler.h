// Shared back end of the readers: collects an import's nodes, link requests and
// flags, resolves the links (duplicates, self-links, links to missing nodes,
// links listed from both ends), and produces the skeleton with its report.
// Internal to the io library.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/populated_vector.h"
#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/io/report.h"
#include "skeletonlab/status.h"

namespace skeletonlab::io_internal {

// Report items keyed by kind, in order of first occurrence.
class RepairLog {
 public:
  // Adds `count` to the item `kind` (created with `message` the first time),
  // remembering `line` (when > 0) and `node` as examples.
  void Add(std::string_view kind, std::string_view message, std::int64_t line = 0,
           std::optional<NodeId> node = std::nullopt, std::size_t count = 1);
  // Forgets the item `kind` (examples gathered for a note that turned out not to apply).
  void Drop(std::string_view kind);
  std::vector<Repair> Take() { return std::move(items_); }

 private:
  std::vector<Repair> items_;
  std::size_t last_ = 0;
};

class SkeletonAssembler {
 public:
  // Which end of a link request listed it (formats where each node lists its
  // neighbours, such as `.skel`); kNone elsewhere.
  enum class Lister : std::uint8_t { kNone, kFirst, kSecond };

  struct Options {
    // Each node lists its neighbours, so a link normally appears twice.
    bool listed_from_both_ends = false;
    // Whether the format has radii (zero radii are then noted), or they were set to 0.
    bool has_radii = true;
    // The kind and message under which links to missing nodes are reported.
    std::string_view missing_kind = repair_kind::kMissingNodeLinks;
    std::string_view missing_message = "links to nodes that do not exist, dropped";
  };

  explicit SkeletonAssembler(RepairLog* log) : log_(log) {}

  // Capacity hints; capped by the caller to what the input can hold.
  void Reserve(std::size_t nodes, std::size_t link_requests);

  // Adds a node with its values and annotations (type, tags, lock).
  // INVALID_ARGUMENT (with `line`) for non-finite values, a negative radius or
  // bad tags (BAD_TAG: ValidateTag, more than kMaxTagsPerNode),
  // RESOURCE_EXHAUSTED (IDS_EXHAUSTED) for an id not below kNodeIdLimit. A
  // repeated id is refused by Finish() (DUPLICATE_ID, with the line of the
  // later node).
  Status AddNode(const Node& node, std::int64_t line);

  // Asks for link a-b (node ids), resolved in Finish().
  void RequestLink(std::uint64_t a, std::uint64_t b, std::int64_t line,
                   Lister lister = Lister::kNone) {
    links_.push_back(LinkRequest{a, b, ClampLine(line), static_cast<std::uint8_t>(lister)});
  }

  // Marks a node as an articulation, applied in Finish() (cleared and reported
  // when the node is missing or not a joint).
  void RequestArticulation(std::uint64_t id, std::int64_t line) {
    articulations_.push_back({id, line});
  }
  // Annotations a file gives apart from the node records (`.skel` extension
  // lines), applied in Finish() on top of the node's own: a later type
  // replaces an earlier one, tags add up. Requests for nodes that do not exist
  // are dropped and reported (MISSING_NODE_ANNOTATIONS). REQUIRES: `tag`
  // passes ValidateTag.
  void RequestType(std::uint64_t id, std::uint32_t type, std::int64_t line) {
    types_.push_back({id, line, type});
  }
  void RequestTag(std::uint64_t id, std::string tag, std::int64_t line) {
    tags_.push_back({id, line, std::move(tag)});
  }
  void RequestLock(std::uint64_t id, std::int64_t line) { locks_.push_back({id, line}); }
  // The next id the file records (native JSON, `.skel` extension line).
  void RequestNextId(std::uint64_t next, std::int64_t line) {
    next_id_ = next;
    next_id_line_ = line;
  }

  // Resolves links, flags and annotations, notes isolated nodes and zero radii,
  // builds the skeleton and its report (format, counts, components, the log's
  // items). RESOURCE_EXHAUSTED (IDS_EXHAUSTED, the line of the request) for a
  // next id above kNodeIdLimit; INVALID_ARGUMENT (BAD_TAG, the line of the
  // request) when tag requests give a node more than kMaxTagsPerNode tags.
  // Everything but the final Skeleton is computed on dense indices: no hash
  // lookups for dense ids, no comparison sort of the links. O(n + m) expected.
  StatusOr<ImportResult> Finish(SkeletonFormat format, const Options& options);

 private:
  struct LinkRequest {
    std::uint64_t a, b;  // ids; `a` is the lister when lister == kFirst
    std::uint32_t line;
    std::uint8_t lister;
  };
  struct FlagRequest {
    std::uint64_t id;
    std::int64_t line;
  };
  struct TypeRequest {
    std::uint64_t id;
    std::int64_t line;
    std::uint32_t type;
  };
  struct TagRequest {
    std::uint64_t id;
    std::int64_t line;
    std::string tag;
  };
  static std::uint32_t ClampLine(std::int64_t line) {
    return static_cast<std::uint32_t>(line < 0 ? 0 : (line > 0xffffffffll ? 0xffffffffll : line));
  }

  RepairLog* log_;
  PopulatedVector<Node> nodes_;
  PopulatedVector<std::uint32_t> node_lines_;
  PopulatedVector<LinkRequest> links_;
  std::vector<FlagRequest> articulations_;
  std::vector<TypeRequest> types_;
  std::vector<TagRequest> tags_;
  std::vector<FlagRequest> locks_;
  std::optional<std::uint64_t> next_id_;
  std::int64_t next_id_line_ = 0;
};

// Total capacity a reader may reserve for `records` announced by a header, so
// that a garbage count cannot trigger a huge allocation: at most one record per
// `min_bytes` bytes of content.
std::size_t CappedReserve(std::uint64_t records, std::size_t content_size, std::size_t min_bytes);

}  // namespace skeletonlab::io_internal
