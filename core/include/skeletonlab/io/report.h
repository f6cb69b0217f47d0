// What every skeleton reader and writer returns besides the skeleton or the
// text: the import report (what was read, and everything dropped, repaired or
// worth knowing) and the export report (what the format could not hold).
//
// Import reports list items by a kind token (the constants in `repair_kind`).
// Most are repairs (data dropped or changed); a few are notes that change
// nothing but that a careful user wants to know (links listed from both ends in
// `.skel`, the inferred index base of `.cg`, zero radii). Each item carries a
// count, a fixed description and up to kMaxExamples example lines and nodes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "skeletonlab/graph/ids.h"
#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/io/format.h"

namespace skeletonlab {

// Kind tokens of import report items.
namespace repair_kind {
// Repairs: something was dropped, added or changed.
inline constexpr std::string_view kHeaderRepaired =
    "HEADER_REPAIRED";  // .skel header typo / missing
inline constexpr std::string_view kDuplicateLinks = "DUPLICATE_LINKS";       // dropped
inline constexpr std::string_view kSelfLinks = "SELF_LINKS";                 // dropped
inline constexpr std::string_view kMissingNodeLinks = "MISSING_NODE_LINKS";  // dropped
inline constexpr std::string_view kOneSidedLinks = "ONE_SIDED_LINKS";        // .skel: kept
inline constexpr std::string_view kWeldedPoints = "WELDED_POINTS";           // merged
inline constexpr std::string_view kExtraValues = "EXTRA_VALUES";             // ignored
inline constexpr std::string_view kIgnoredRecords = "IGNORED_RECORDS";       // ignored lines
inline constexpr std::string_view kRepeatedIds = "REPEATED_IDS";             // SWC
inline constexpr std::string_view kMissingParents = "MISSING_PARENTS";       // SWC: made roots
inline constexpr std::string_view kArticulationCleared = "ARTICULATION_CLEARED";
inline constexpr std::string_view kNextIdRaised = "NEXT_ID_RAISED";       // native JSON
inline constexpr std::string_view kNoRadii = "NO_RADII";                  // radii set to 0
inline constexpr std::string_view kTypesCleared = "TYPES_CLEARED";        // SWC: set to 0
inline constexpr std::string_view kCommentsDropped = "COMMENTS_DROPPED";  // SWC: not the header
inline constexpr std::string_view kHeaderEscaped = "HEADER_ESCAPED";      // bytes as \xNN
inline constexpr std::string_view kHeaderCut = "HEADER_CUT";              // past kMaxHeaderBytes
inline constexpr std::string_view kMissingNodeAnnotations =
    "MISSING_NODE_ANNOTATIONS";  // .skel: dropped
// Notes: nothing changed.
inline constexpr std::string_view kIsolatedNodes = "ISOLATED_NODES";  // kept
inline constexpr std::string_view kLinksListedTwice = "LINKS_LISTED_TWICE";
inline constexpr std::string_view kIndexBase = "INDEX_BASE";              // .cg
inline constexpr std::string_view kHeaderDimension = "HEADER_DIMENSION";  // .cg D:4
inline constexpr std::string_view kZeroRadii = "ZERO_RADII";
inline constexpr std::string_view kSeveralRoots = "SEVERAL_ROOTS";          // SWC
inline constexpr std::string_view kUnorderedSamples = "UNORDERED_SAMPLES";  // SWC
inline constexpr std::string_view kIgnoredFields = "IGNORED_FIELDS";        // read, not kept
inline constexpr std::string_view kEmpty = "EMPTY";                         // no nodes
inline constexpr std::string_view kFormatFromContent = "FORMAT_FROM_CONTENT";
}  // namespace repair_kind

struct Repair {
  static constexpr std::size_t kMaxExamples = 8;

  std::string kind;                 // a repair_kind token
  std::size_t count = 0;            // how many (links, nodes, points, lines, ...)
  std::string message;              // what it is and what was done, e.g. "self-links dropped"
  std::vector<std::int64_t> lines;  // up to kMaxExamples 1-based example lines
  std::vector<NodeId> nodes;        // up to kMaxExamples example nodes (ids as imported)
};

struct ImportReport {
  SkeletonFormat format = SkeletonFormat::kSkel;
  std::size_t nodes = 0;        // in the imported skeleton
  std::size_t links = 0;        // in the imported skeleton
  std::size_t components = 0;   // connected components of the imported skeleton
  std::vector<Repair> repairs;  // in order of first occurrence

  // The item of that kind, nullptr when absent.
  const Repair* Find(std::string_view kind) const;
  // The count of that kind, 0 when absent.
  std::size_t Count(std::string_view kind) const;
  // "180 nodes, 179 links, 1 component; 179 links listed from both ends, merged; ..."
  std::string Summary() const;
};

// A review comment of a document (docs/architecture.md, "Selections, presence
// and comments"), carried by the native JSON format so that the server can
// round-trip it. A plain value; core gives it no behaviour.
struct DocumentComment {
  enum class Anchor { kDocument, kNode, kBranch };

  std::uint64_t id = 0;
  std::string author;
  std::string text;
  bool resolved = false;
  Anchor anchor = Anchor::kDocument;
  NodeId node{};  // the anchor node when anchor == kNode
  Link branch{};  // any link of the anchor branch when anchor == kBranch
  // Last known position of the anchor (kept when the anchor node is deleted).
  std::optional<Vec3> position;
  std::int64_t time_ms = 0;  // creation time, milliseconds since the Unix epoch (UTC)
  std::int64_t update_time_ms = 0;  // last change (0: unknown, the creation time)
  std::uint64_t revision = 0;       // the document revision of the last change
  std::string resolved_by;          // empty while open
  std::int64_t resolved_time_ms = 0;
  std::uint64_t reply_to = 0;  // the id of the thread's first comment; 0 for a first comment
  bool orphaned = false;       // its node or branch is gone

  friend bool operator==(const DocumentComment&, const DocumentComment&) = default;
};

// One user's review mark on a node (server/document_reviews.h), carried by the
// native JSON format.
struct DocumentReview {
  std::string user;
  NodeId node{};
  std::uint64_t revision = 0;  // reviewed at
  std::int64_t time_ms = 0;
  std::uint64_t stale_revision = 0;  // 0 while fresh
  std::string stale_by;

  friend bool operator==(const DocumentReview&, const DocumentReview&) = default;
};

// What the native document holds besides the skeleton. Other formats leave it
// empty.
struct DocumentExtras {
  std::string name;
  std::vector<DocumentComment> comments;
  std::vector<DocumentReview> reviews;  // by user, then node
};

// The most a file's header (Skeleton::header: an SWC file's comment lines, the
// `HEADER` lines of `.skel`, the "header" of native JSON) keeps: the header
// travels in every reply that carries the skeleton. Longer ones are cut at a
// character boundary (HEADER_CUT).
inline constexpr std::size_t kMaxHeaderBytes = 64 * 1024;

struct ImportOptions {
  // Forces the format; nullopt = detect from the content and the file name.
  std::optional<SkeletonFormat> format;
  // Distance (model units) below which points of CGAL polylines and OBJ vertices
  // are welded into one node. nullopt = 1e-6 x the bounding-box diagonal of all
  // the file's points (0 welds only identical coordinates). Must be finite, >= 0.
  std::optional<double> weld_tolerance;
};

struct ImportResult {
  Skeleton skeleton;
  ImportReport report;
  DocumentExtras extras;  // name and comments (native JSON only)
};

struct ExportReport {
  struct Loss {
    std::string what;       // "radii", "articulation flags", "types", "tags", "locks",
                            // "header", "node ids", "next id", "links closing loops",
                            // "comments", ...
    std::size_t count = 0;  // nodes, links or comments affected
    std::string message;    // one line for people
  };

  SkeletonFormat format = SkeletonFormat::kSkel;
  std::size_t nodes = 0;   // written
  std::size_t links = 0;   // written
  std::vector<Loss> lost;  // empty when the file holds the skeleton in full

  bool Lost(std::string_view what) const;
  std::string Summary() const;
};

}  // namespace skeletonlab
