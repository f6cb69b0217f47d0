#include "skeletonlab/algo/spurious.h"

#include <gtest/gtest.h>

namespace skeletonlab::algo {
namespace {

BranchEnds Ends(double distance, double ra, double rb, double length = 1) {
  BranchEnds e;
  e.a = Point(0, 0, 0);
  e.b = Point(distance, 0, 0);
  e.radius_a = ra;
  e.radius_b = rb;
  e.length = length;
  return e;
}

TEST(SpuriousTest, EndBallsIntersectStrictly) {
  EXPECT_TRUE(EndBallsIntersect(Ends(1.0, 0.6, 0.5), 1.0));
  EXPECT_FALSE(EndBallsIntersect(Ends(1.0, 0.5, 0.5), 1.0));  // touching is not intersecting
  EXPECT_FALSE(EndBallsIntersect(Ends(1.0, 0.3, 0.3), 1.0));
  EXPECT_TRUE(EndBallsIntersect(Ends(1.0, 0.3, 0.3), 2.0));   // the scale widens the balls
  EXPECT_FALSE(EndBallsIntersect(Ends(0.0, 1.0, 1.0), 0.0));  // scale 0 never holds
}

TEST(SpuriousTest, ShortestFirst) {
  std::vector<BranchEnds> b = {Ends(0.5, 1, 1, 3.0), Ends(5, 1, 1, 5.0), Ends(0.1, 1, 1, 1.0),
                               Ends(0.2, 1, 1, 3.0)};
  EXPECT_EQ(SpuriousShortestFirst(b, 1.0), (std::vector<std::size_t>{2, 0, 3}));
  EXPECT_TRUE(SpuriousShortestFirst(b, 0.0).empty());
}

}  // namespace
}  // namespace skeletonlab::algo
