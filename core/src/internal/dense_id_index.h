// Internal: id -> index for algorithms over a whole set of node ids (a file's
// samples, a skeleton's nodes). A table indexed by id when the ids are dense
// (the largest at most about twice their count, as files and documents number
// nodes), else one hash map: a million ids cost one array, not a million
// hash-map nodes. `Table` is the table's vector type (the readers' populated
// vectors, io/populated_vector.h, or std::vector).
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace skeletonlab::internal {

template <typename Table = std::vector<std::uint32_t>>
class DenseIdIndex {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;

  // For up to `count` ids, none above `max_id`.
  DenseIdIndex(std::uint64_t max_id, std::size_t count)
      : dense_(max_id < 2 * static_cast<std::uint64_t>(count) + 1024) {
    if (dense_) table_.assign(static_cast<std::size_t>(max_id) + 1, kNone);
    else map_.reserve(count);
  }
  // False (and nothing changes) when `id` has an index already.
  // REQUIRES: id <= max_id, index != kNone.
  bool Insert(std::uint64_t id, std::uint32_t index) {
    if (!dense_) return map_.emplace(id, index).second;
    std::uint32_t& slot = table_[static_cast<std::size_t>(id)];
    if (slot != kNone) return false;
    slot = index;
    return true;
  }
  // The index of `id`, or kNone.
  std::uint32_t Find(std::uint64_t id) const {
    if (dense_) return id < table_.size() ? table_[static_cast<std::size_t>(id)] : kNone;
    auto it = map_.find(id);
    return it == map_.end() ? kNone : it->second;
  }

 private:
  bool dense_;
  Table table_;
  std::unordered_map<std::uint64_t, std::uint32_t> map_;
};

}  // namespace skeletonlab::internal
