// Internal: grouping of seed nodes by connectivity with simultaneous
// breadth-first searches, for any graph given as a neighbour visitor.
#pragma once

#include <algorithm>
#include <deque>
#include <numeric>
#include <unordered_map>
#include <vector>

#include "skeletonlab/graph/ids.h"

namespace skeletonlab::internal {

// Returns, for each seed, the index of a representative seed of its group
// (seeds are in one group when connected). One search per seed advances in
// turns; searches that meet merge; a search that runs dry closes its group. It
// stops when at most one group is still open, so the cost is about the size of
// all but the largest side. `for_each_neighbor(NodeId, F)` calls F(NodeId) for
// every neighbour. REQUIRES: seeds are distinct nodes of the graph.
template <typename ForEachNeighbor>
std::vector<std::size_t> SeedGroups(const std::vector<NodeId>& seeds,
                                    ForEachNeighbor&& for_each_neighbor) {
  std::size_t k = seeds.size();
  std::vector<std::size_t> parent(k);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::size_t open = k;
  std::unordered_map<NodeId, std::size_t> owner;
  std::vector<std::deque<NodeId>> frontier(k);
  for (std::size_t i = 0; i < k; ++i) {
    owner.emplace(seeds[i], i);
    frontier[i].push_back(seeds[i]);
  }
  std::vector<bool> closed(k, false);
  while (open > 1) {
    for (std::size_t i = 0; i < k && open > 1; ++i) {
      if (find(i) != i || closed[i]) continue;
      if (frontier[i].empty()) {
        closed[i] = true;
        --open;
        continue;
      }
      NodeId cur = frontier[i].front();
      frontier[i].pop_front();
      std::size_t mine = i;
      for_each_neighbor(cur, [&](NodeId nb) {
        auto [it, inserted] = owner.emplace(nb, mine);
        if (inserted) {
          frontier[mine].push_back(nb);
          return;
        }
        std::size_t other = find(it->second);
        if (other == mine) return;
        std::size_t root = frontier[other].size() >= frontier[mine].size() ? other : mine;
        std::size_t child = root == other ? mine : other;
        parent[child] = root;
        for (NodeId x : frontier[child]) frontier[root].push_back(x);
        frontier[child].clear();
        mine = root;
        --open;
      });
    }
  }
  std::vector<std::size_t> group(k);
  for (std::size_t i = 0; i < k; ++i) group[i] = find(i);
  return group;
}

inline std::size_t CountGroups(const std::vector<std::size_t>& group) {
  std::vector<std::size_t> g = group;
  std::sort(g.begin(), g.end());
  return static_cast<std::size_t>(std::unique(g.begin(), g.end()) - g.begin());
}

}  // namespace skeletonlab::internal
