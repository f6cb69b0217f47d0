#include "skeletonlab/algo/spurious.h"

#include <algorithm>

namespace skeletonlab::algo {

bool EndBallsIntersect(const BranchEnds& ends, double scale) {
  return (ends.a - ends.b).norm() < scale * (ends.radius_a + ends.radius_b);
}

std::vector<std::size_t> SpuriousShortestFirst(std::span<const BranchEnds> branches, double scale) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < branches.size(); ++i)
    if (EndBallsIntersect(branches[i], scale)) out.push_back(i);
  std::stable_sort(out.begin(), out.end(), [&](std::size_t x, std::size_t y) {
    return branches[x].length < branches[y].length;
  });
  return out;
}

}  // namespace skeletonlab::algo
