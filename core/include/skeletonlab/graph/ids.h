// Stable, typed identifiers. A node id is given once in a document's life and
// never reused or compacted; links are named by their two ends.
#pragma once

#include <compare>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>

namespace skeletonlab {

// A node's id. Distinct type: NodeId{7}; Value(id) gives the number back.
enum class NodeId : std::uint64_t {};

constexpr std::uint64_t Value(NodeId id) { return static_cast<std::uint64_t>(id); }

// Every node id of a document is below kNodeIdLimit (2^62) and its next_id is
// at most kNodeIdLimit, so that giving one new id per new node can never wrap
// around 2^64 onto ids in use. The limit is a refusal, never a crash: readers
// and CreateDocument refuse skeletons past it (CheckIdRoom in skeleton.h), and
// a command whose edit would give an id past it is refused (CheckIdRoom in
// edit.h), both RESOURCE_EXHAUSTED with reason IDS_EXHAUSTED. No document comes
// near it by adding nodes: 2^62 ids at a billion per second last 146 years.
inline constexpr std::uint64_t kNodeIdLimit = std::uint64_t{1} << 62;

inline std::string ToString(NodeId id) { return std::to_string(Value(id)); }

// An undirected link, stored with a < b. Construct with MakeLink.
struct Link {
  NodeId a{};
  NodeId b{};
  friend auto operator<=>(const Link&, const Link&) = default;
  // The end that is not `n`. REQUIRES: n is an end.
  NodeId Other(NodeId n) const { return n == a ? b : a; }
  bool Has(NodeId n) const { return n == a || n == b; }
};

constexpr Link MakeLink(NodeId x, NodeId y) { return x < y ? Link{x, y} : Link{y, x}; }
inline std::string ToString(const Link& l) { return ToString(l.a) + "-" + ToString(l.b); }

struct LinkHash {
  std::size_t operator()(const Link& l) const noexcept {
    std::uint64_t h = Value(l.a) * 0x9E3779B97F4A7C15ull;
    h ^= Value(l.b) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

}  // namespace skeletonlab
