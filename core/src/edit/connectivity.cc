#include "skeletonlab/edit/connectivity.h"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

#include "internal/seed_search.h"

namespace skeletonlab {

Status CheckNoSplit(const Skeleton& s, const Edit& e) {
  if (e.removed_links.empty()) return Status::Ok();
  std::unordered_set<NodeId> removed_nodes;
  for (const Node& n : e.removed_nodes) removed_nodes.insert(n.id);
  std::unordered_set<Link, LinkHash> removed_links(e.removed_links.begin(), e.removed_links.end());
  std::unordered_map<NodeId, std::vector<NodeId>> added_adjacency;
  for (const Link& l : e.added_links) {
    added_adjacency[l.a].push_back(l.b);
    added_adjacency[l.b].push_back(l.a);
  }
  std::vector<NodeId> seeds;
  for (const Link& l : e.removed_links)
    for (NodeId n : {l.a, l.b})
      if (!removed_nodes.count(n)) seeds.push_back(n);
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  if (seeds.size() < 2) return Status::Ok();

  auto after_neighbors = [&](NodeId n, auto&& visit) {
    if (s.Contains(n)) {
      for (NodeId nb : s.Neighbors(n))
        if (!removed_links.count(MakeLink(n, nb))) visit(nb);
    }
    auto it = added_adjacency.find(n);
    if (it != added_adjacency.end())
      for (NodeId nb : it->second) visit(nb);
  };
  std::vector<std::size_t> after = internal::SeedGroups(seeds, after_neighbors);
  std::size_t after_count = internal::CountGroups(after);
  if (after_count == 1) return Status::Ok();

  // Several groups afterwards: were their representatives connected before?
  std::vector<NodeId> reps;
  for (std::size_t i = 0; i < seeds.size(); ++i)
    if (after[i] == i) reps.push_back(seeds[i]);
  std::vector<NodeId> present_reps;
  for (NodeId r : reps)
    if (s.Contains(r)) present_reps.push_back(r);
  std::size_t new_reps = reps.size() - present_reps.size();  // nodes the edit adds
  std::vector<std::size_t> before = internal::SeedGroups(
      present_reps, [&](NodeId n, auto&& visit) {
        for (NodeId nb : s.Neighbors(n)) visit(nb);
      });
  std::size_t before_count = internal::CountGroups(before) + new_reps;
  if (after_count <= before_count) return Status::Ok();
  // Name two representatives that were together before and apart afterwards.
  std::vector<NodeId> named;
  for (std::size_t i = 0; i < present_reps.size() && named.empty(); ++i)
    for (std::size_t j = i + 1; j < present_reps.size(); ++j)
      if (before[i] == before[j]) {
        named = {present_reps[i], present_reps[j]};
        break;
      }
  return Status::FailedPrecondition(
             "the operation would split the skeleton into more components" +
             (named.size() == 2 ? " (nodes " + ToString(named[0]) + " and " +
                                      ToString(named[1]) + " would be disconnected)"
                                : std::string()))
      .WithReason("WOULD_SPLIT")
      .WithNodes(named);
}

}  // namespace skeletonlab
