// What a node carries besides its geometry: its type, its tags and its lock.
//
// - type: SWC's structure type, a non-negative integer (0 undefined, 1 soma,
//   2 axon, 3 basal dendrite, 4 apical dendrite, 5 fork point, 6 end point,
//   7 and up custom). The names of the standard ones live in the API
//   (skeletonlab.v1.NodeType) so that every client shows the same words.
// - tags: a set of short strings (CATMAID-style annotations: "ends",
//   "uncertain", "synapse"), sorted and unique.
// - locked: "keep this node": explicit edits that would remove it, move it or
//   change its radius are refused (NODE_LOCKED), and automatic operations keep
//   it where it is.
//
// Automatic operations also keep the nodes whose type the call protects
// (Protection: somas by default).
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "skeletonlab/status.h"

namespace skeletonlab {

inline constexpr std::uint32_t kUndefinedType = 0;
inline constexpr std::uint32_t kSomaType = 1;

// Limits that keep one node's annotations small and printable.
inline constexpr std::size_t kMaxTagBytes = 64;
inline constexpr std::size_t kMaxTagsPerNode = 32;

// OK when `tag` can be a tag: 1 to kMaxTagBytes bytes of valid UTF-8, no
// control characters, no leading or trailing space. INVALID_ARGUMENT (reason
// BAD_TAG) otherwise, naming the problem.
Status ValidateTag(std::string_view tag);

// A node's tags: sorted, unique. One pointer, null when empty, so that the many
// nodes without tags cost 8 bytes and copy for free.
class TagSet {
 public:
  TagSet() = default;
  TagSet(std::initializer_list<std::string_view> tags);
  // Sorts and removes duplicates.
  explicit TagSet(std::vector<std::string> tags);
  TagSet(const TagSet& o);
  TagSet(TagSet&& o) noexcept = default;
  TagSet& operator=(const TagSet& o);
  TagSet& operator=(TagSet&& o) noexcept = default;
  ~TagSet() = default;

  bool empty() const { return !tags_ || tags_->empty(); }
  std::size_t size() const { return tags_ ? tags_->size() : 0; }
  std::span<const std::string> items() const {
    return tags_ ? std::span<const std::string>(*tags_) : std::span<const std::string>();
  }
  bool contains(std::string_view tag) const;
  // True when the set changed.
  bool insert(std::string_view tag);
  bool erase(std::string_view tag);
  // "a, b, c".
  std::string Join(std::string_view separator = ", ") const;

  friend bool operator==(const TagSet& x, const TagSet& y);

 private:
  std::unique_ptr<std::vector<std::string>> tags_;
};

// Which nodes an automatic operation keeps as they are: locked nodes always,
// and nodes of the protected types (somas unless the call says otherwise).
struct Protection {
  std::vector<std::uint32_t> types{kSomaType};  // sorted, each once

  // No type protected: only locks count.
  static Protection LocksOnly() { return Protection{{}}; }
  bool ProtectsType(std::uint32_t type) const;
};

}  // namespace skeletonlab
