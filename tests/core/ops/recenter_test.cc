#include "skeletonlab/ops/recenter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mesh_ops_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "testing/fake_surfaces.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab::ops {
namespace {

using namespace skeletonlab::testing;

const RecenterMethod kAllMethods[] = {RecenterMethod::kIterative, RecenterMethod::kEllipseFit,
                                      RecenterMethod::kSqem, RecenterMethod::kCuttingPlane};

const char* Name(RecenterMethod m) {
  switch (m) {
    case RecenterMethod::kIterative:
      return "ITERATIVE";
    case RecenterMethod::kEllipseFit:
      return "ELLIPSE_FIT";
    case RecenterMethod::kSqem:
      return "SQEM";
    case RecenterMethod::kCuttingPlane:
      return "CUTTING_PLANE";
  }
  return "?";
}

// Distance from p to the z axis.
double OffAxis(const Vec3& p) { return std::hypot(p.x(), p.y()); }

// A chain 0..6 on the axis of a cylinder along z (radius 2, from z = 0 to 12),
// spacing 1 from z = 3, with node 3 pushed off the axis by `offset` (within
// its plane across the axis).
Skeleton ChainInCylinder(const Vec3& offset) {
  std::vector<NodeSpec> nodes;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> links;
  for (std::uint64_t i = 0; i < 7; ++i) {
    Vec3 p(0, 0, 3.0 + i);
    if (i == 3) p += offset;
    nodes.push_back({i, p.x(), p.y(), p.z(), 0.5});
    if (i > 0) links.push_back({i - 1, i});
  }
  return Build(nodes, links);
}

TEST(RecenterTest, EveryMethodReturnsADisplacedNodeToTheCylinderAxis) {
  CylinderSurface cylinder(Vec3(0, 0, 0), Vec3(0, 0, 12), 2.0);
  Skeleton s = ChainInCylinder(Vec3(0.7, -0.4, 0));
  for (RecenterMethod m : kAllMethods) {
    SCOPED_TRACE(Name(m));
    RecenterParams p;
    p.method = m;
    p.iterations = 40;  // ITERATIVE halves the offset each pass (see below)
    StatusOr<OpResult> r = Recenter(s, p, cylinder);
    ASSERT_OK(r);
    Skeleton after;
    ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
    EXPECT_TRUE(r->report.nodes.empty());
    after.ForEachNode([&](const Node& n) {
      EXPECT_LT(OffAxis(n.position), 1e-9) << ToString(n);
      EXPECT_NEAR(n.position.z(), s.Get(n.id).position.z(), 1e-9);  // stays in its plane
      EXPECT_NEAR(n.radius, 2.0, 1e-9) << ToString(n);              // the cylinder's radius
    });
  }
}

TEST(RecenterTest, IterativeIteratesForReal) {
  // On a circular section, the opposite-ray midpoints of a point at offset d
  // from the centre average to d / 2: each pass halves the offset exactly.
  CylinderSurface cylinder(Vec3(0, 0, 0), Vec3(0, 0, 12), 2.0);
  Skeleton s = ChainInCylinder(Vec3(0.8, 0, 0));
  for (int iterations : {1, 2, 5}) {
    RecenterParams p;
    p.iterations = iterations;
    StatusOr<OpResult> r = Recenter(s, p, cylinder);
    ASSERT_OK(r);
    Skeleton after = Applied(s, r->edit);
    EXPECT_NEAR(after.Get(NodeId{3}).position.x(), 0.8 / std::pow(2.0, iterations), 1e-12)
        << iterations;
  }
  // More rays change nothing on a circle; an odd or tiny count is refused.
  RecenterParams p;
  p.iterations = 1;
  p.rays = 64;
  StatusOr<OpResult> r = Recenter(s, p, cylinder);
  ASSERT_OK(r);
  EXPECT_NEAR(Applied(s, r->edit).Get(NodeId{3}).position.x(), 0.4, 1e-12);
  p.rays = 7;
  EXPECT_CODE(Recenter(s, p, cylinder), kInvalidArgument);
  p.rays = 0;
  EXPECT_CODE(Recenter(s, p, cylinder), kInvalidArgument);
  p.rays = 16;
  p.iterations = -1;
  EXPECT_CODE(Recenter(s, p, cylinder), kInvalidArgument);
  p.iterations = 0;
  p.convergence = 0;
  EXPECT_CODE(Recenter(s, p, cylinder), kInvalidArgument);
  p.convergence = std::nan("");
  EXPECT_CODE(Recenter(s, p, cylinder), kInvalidArgument);
  p.convergence = 0.01;
  p.max_passes = 0;
  EXPECT_CODE(Recenter(s, p, cylinder), kInvalidArgument);
}

double ReportValue(const OpResult& r, const std::string& name) {
  for (const auto& [n, v] : r.report.values)
    if (n == name) return v;
  ADD_FAILURE() << "no report value " << name;
  return -1;
}

TEST(RecenterTest, ByDefaultIterativeIteratesUntilTheNodesAreCentred) {
  // A straight tube with a noisy skeleton: every joint off the axis by up to
  // 0.4 radii in a different direction. One pass leaves half of each offset;
  // the default keeps passing until a pass moves the nodes by less than 1% of
  // their radius on average.
  CylinderSurface cylinder(Vec3(0, 0, 0), Vec3(0, 0, 12), 2.0);
  std::vector<NodeSpec> nodes;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> links;
  for (std::uint64_t i = 0; i < 9; ++i) {
    double a = 2.3 * static_cast<double>(i), d = 0.2 + 0.075 * static_cast<double>(i % 5);
    Vec3 p(d * std::cos(a), d * std::sin(a), 2.0 + static_cast<double>(i));
    nodes.push_back({i, p.x(), p.y(), p.z(), 1.0});
    if (i > 0) links.push_back({i - 1, i});
  }
  Skeleton s = Build(nodes, links);
  RecenterParams p;
  StatusOr<OpResult> r = Recenter(s, p, cylinder);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  // The ends' planes tilt with their neighbours' offsets, so they settle with
  // the others rather than exactly; every node ends within 2% of the radius.
  after.ForEachNode([&](const Node& n) { EXPECT_LT(OffAxis(n.position), 0.04) << ToString(n); });
  double passes = ReportValue(*r, "passes");
  EXPECT_GE(passes, 4);
  EXPECT_LT(passes, 100);
  EXPECT_NE(r->report.summary.find("passes"), std::string::npos) << r->report.summary;

  // One pass, as before: about half of the offsets remain.
  p.iterations = 1;
  StatusOr<OpResult> once = Recenter(s, p, cylinder);
  ASSERT_OK(once);
  EXPECT_EQ(ReportValue(*once, "passes"), 1);
  Skeleton half = Applied(s, once->edit);
  double worst = 0;
  half.ForEachNode([&](const Node& n) { worst = std::max(worst, OffAxis(n.position)); });
  EXPECT_GT(worst, 0.1);

  // A cap below what it needs says so.
  p.iterations = 0;
  p.max_passes = 2;
  StatusOr<OpResult> capped = Recenter(s, p, cylinder);
  ASSERT_OK(capped);
  EXPECT_EQ(ReportValue(*capped, "passes"), 2);
  EXPECT_NE(capped->report.summary.find("not converged"), std::string::npos)
      << capped->report.summary;
}

TEST(RecenterTest, SphereAndItsBranchingNode) {
  // A star of three arms in the plane z = 0.6 inside a sphere of radius 3
  // centred at the origin: every incident branch's plane through the centre
  // node (0, 0, 0.6) is vertical, so it cuts the sphere in a great circle.
  SphereSurface sphere(Vec3::Zero(), 3.0);
  std::vector<NodeSpec> nodes = {{0, 0, 0, 0.6, 1.0}};
  std::vector<std::pair<std::uint64_t, std::uint64_t>> links;
  for (std::uint64_t a = 0; a < 3; ++a) {
    double angle = 2 * std::numbers::pi * a / 3;
    for (std::uint64_t k = 1; k <= 2; ++k) {
      std::uint64_t id = 1 + 2 * a + (k - 1);
      nodes.push_back({id, 0.9 * k * std::cos(angle), 0.9 * k * std::sin(angle), 0.6, 0.3});
      links.push_back({k == 1 ? 0 : id - 1, id});
    }
  }
  Skeleton s = Build(nodes, links);
  for (RecenterMethod m : kAllMethods) {
    SCOPED_TRACE(Name(m));
    RecenterParams p;
    p.method = m;
    p.nodes = {NodeId{0}};
    StatusOr<OpResult> r = Recenter(s, p, sphere);
    ASSERT_OK(r);
    Skeleton after;
    ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
    const Node& centre = after.Get(NodeId{0});
    if (m == RecenterMethod::kIterative) {
      // Until converged (the default): near the centre, from 0.6 away.
      EXPECT_LT(centre.position.norm(), 0.05) << centre.position;
      EXPECT_NEAR(centre.radius, 3.0, 0.06);
      // One pass: every plane's answer is halfway to the circle's centre.
      p.iterations = 1;
      StatusOr<OpResult> once = Recenter(s, p, sphere);
      ASSERT_OK(once);
      Vec3 half = Applied(s, once->edit).Get(NodeId{0}).position;
      EXPECT_TRUE(half.isApprox(Vec3(0, 0, 0.3), 1e-12)) << half;
    } else {
      EXPECT_LT(centre.position.norm(), 1e-9);
      EXPECT_NEAR(centre.radius, 3.0, 1e-9);  // the sphere's radius
    }
    for (std::uint64_t id = 1; id < 7; ++id)  // not selected: unchanged
      EXPECT_EQ(after.Get(NodeId{id}), s.Get(NodeId{id}));
  }
}

TEST(RecenterTest, SqemRadiusDoesNotCollapseOnATube) {
  // The original tool set SQEM radii to 0 on tubes.
  CylinderSurface cylinder(Vec3(0, 0, 0), Vec3(0, 0, 12), 1.5);
  Skeleton s = ChainInCylinder(Vec3(0.3, 0.3, 0));
  RecenterParams p;
  p.method = RecenterMethod::kSqem;
  StatusOr<OpResult> r = Recenter(s, p, cylinder);
  ASSERT_OK(r);
  Skeleton after = Applied(s, r->edit);
  after.ForEachNode([&](const Node& n) { EXPECT_NEAR(n.radius, 1.5, 1e-9); });
  // z-score filtering keeps what a circle gives (all within sqrt 2 deviations)
  // and the fit stays exact with a strict limit too.
  p.z_score_limit = 1.0;
  r = Recenter(s, p, cylinder);
  ASSERT_OK(r);
  EXPECT_LT(OffAxis(Applied(s, r->edit).Get(NodeId{3}).position), 1e-9);
  p.z_score_limit = 0;
  EXPECT_CODE(Recenter(s, p, cylinder), kInvalidArgument);
}

TEST(RecenterTest, RadiiAreKeptWhenAsked) {
  CylinderSurface cylinder(Vec3(0, 0, 0), Vec3(0, 0, 12), 2.0);
  Skeleton s = ChainInCylinder(Vec3(0.5, 0, 0));
  for (RecenterMethod m : kAllMethods) {
    RecenterParams p;
    p.method = m;
    p.update_radii = false;
    StatusOr<OpResult> r = Recenter(s, p, cylinder);
    ASSERT_OK(r);
    Skeleton after = Applied(s, r->edit);
    after.ForEachNode([&](const Node& n) { EXPECT_EQ(n.radius, 0.5) << Name(m); });
    EXPECT_LT(after.Get(NodeId{3}).position.x(), 0.5) << Name(m);
  }
}

TEST(RecenterTest, NodesWithoutAnAnswerStayAndAreReported) {
  CylinderSurface cylinder(Vec3(0, 0, 0), Vec3(0, 0, 12), 2.0);
  // Node 3 beyond the cylinder's side: the plane across the axis still cuts
  // the tube, but from outside no pair of opposite rays both leave the solid.
  // Node 6 above the top cap: its plane misses the mesh for every method.
  Skeleton s = Build({{0, 0, 0, 3, 0.5},
                      {1, 0, 0, 4, 0.5},
                      {2, 0, 0, 5, 0.5},
                      {3, 3, 0, 6, 0.5},
                      {4, 0, 0, 7, 0.5},
                      {5, 0, 0, 12.5, 0.5},
                      {6, 0, 0, 13.5, 0.5}},
                     {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 6}});
  for (RecenterMethod m : kAllMethods) {
    SCOPED_TRACE(Name(m));
    RecenterParams p;
    p.method = m;
    StatusOr<OpResult> r = Recenter(s, p, cylinder);
    ASSERT_OK(r);
    Skeleton after;
    ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
    const std::vector<NodeId>& failed = r->report.nodes;
    EXPECT_NE(std::find(failed.begin(), failed.end(), NodeId{6}), failed.end());
    for (NodeId id : failed) EXPECT_EQ(after.Get(id), s.Get(id));
    if (m == RecenterMethod::kIterative) {
      EXPECT_NE(std::find(failed.begin(), failed.end(), NodeId{3}), failed.end());
    }
    EXPECT_EQ(r->report.values[1].first, "no_answer");
    EXPECT_EQ(r->report.values[1].second, static_cast<double>(failed.size()));
  }
}

TEST(RecenterTest, ProtectBranchingZonesInterpolates) {
  // A star in a sphere: the branching node's ball (radius 1.5) holds the first
  // node of each arm; with protection those keep out of the first step, then
  // lie on the segment between the (unmoved) centre and the recentred second
  // node, at their arc-length fraction.
  SphereSurface sphere(Vec3::Zero(), 10.0);
  std::vector<NodeSpec> nodes = {{0, 0.2, 0.1, 0, 1.5}};
  std::vector<std::pair<std::uint64_t, std::uint64_t>> links;
  std::uint64_t id = 1;
  for (int a = 0; a < 3; ++a) {
    double angle = 2 * std::numbers::pi * a / 3;
    Vec3 dir(std::cos(angle), std::sin(angle), 0);
    for (int k = 1; k <= 4; ++k, ++id) {
      Vec3 q = dir * k + Vec3(0, 0, k == 1 ? 0.3 : 0.2 * (k % 2));
      nodes.push_back({id, q.x(), q.y(), q.z(), 0.4});
      links.push_back({k == 1 ? 0 : id - 1, id});
    }
  }
  Skeleton s = Build(nodes, links);
  RecenterParams p;
  p.method = RecenterMethod::kCuttingPlane;
  p.protect_branching_zones = true;
  StatusOr<OpResult> r = Recenter(s, p, sphere);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.Get(NodeId{0}), s.Get(NodeId{0}));  // the branching node keeps its place
  for (std::uint64_t arm = 0; arm < 3; ++arm) {
    NodeId first{1 + 4 * arm}, second{2 + 4 * arm};
    double l0 = (s.Get(first).position - s.Get(NodeId{0}).position).norm();
    double l1 = (s.Get(second).position - s.Get(first).position).norm();
    double t = l0 / (l0 + l1);
    Vec3 expected = (1 - t) * after.Get(NodeId{0}).position + t * after.Get(second).position;
    EXPECT_TRUE(after.Get(first).position.isApprox(expected, 1e-12)) << arm;
    double expected_r = (1 - t) * after.Get(NodeId{0}).radius + t * after.Get(second).radius;
    EXPECT_NEAR(after.Get(first).radius, expected_r, 1e-12);
    EXPECT_NE(after.Get(second).position, s.Get(second).position);  // recentred
  }
  EXPECT_EQ(r->report.values[2].first, "protected");
  EXPECT_EQ(r->report.values[2].second, 4.0);

  // Without protection the branching node moves (its sections are great
  // circles through it) and the first nodes are recentred on their own.
  p.protect_branching_zones = false;
  r = Recenter(s, p, sphere);
  ASSERT_OK(r);
  EXPECT_NE(Applied(s, r->edit).Get(NodeId{0}).position, s.Get(NodeId{0}).position);
}

TEST(RecenterTest, EditsValidateAndUndoOnEverySkeleton) {
  for (const NamedSkeleton& named : MeshOpsTestSkeletons()) {
    const Skeleton& s = named.skeleton;
    SphereSurface sphere(MeanPosition(s), BoundingBoxDiagonal(s) + 1.0);
    for (RecenterMethod m : kAllMethods)
      for (bool protect : {false, true}) {
        SCOPED_TRACE(named.name + " " + Name(m) + (protect ? " protected" : ""));
        RecenterParams p;
        p.method = m;
        p.iterations = 3;
        p.protect_branching_zones = protect;
        StatusOr<OpResult> r = Recenter(s, p, sphere);
        ASSERT_OK(r);
        Skeleton after;
        ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
        after.ForEachNode([&](const Node& n) {
          if (!(n == s.Get(n.id))) {
            EXPECT_TRUE(sphere.IsInside(n.position));
          }
        });
      }
  }
}

TEST(RecenterTest, Refusals) {
  CylinderSurface cylinder(Vec3(0, 0, 0), Vec3(0, 0, 12), 2.0);
  Skeleton s = ChainInCylinder(Vec3::Zero());
  RecenterParams p;
  p.nodes = {NodeId{1}, NodeId{99}};
  Status st = Recenter(s, p, cylinder).status();
  EXPECT_EQ(st.code(), StatusCode::kNotFound);
  EXPECT_EQ(st.nodes(), std::vector<NodeId>{NodeId{99}});
  p.nodes = {NodeId{1}, NodeId{1}};
  EXPECT_CODE(Recenter(s, p, cylinder), kInvalidArgument);
  // Open meshes work (no inside test is needed).
  CylinderSurface open(Vec3(0, 0, 0), Vec3(0, 0, 12), 2.0, /*capped=*/false);
  p.nodes = {};
  p.method = RecenterMethod::kEllipseFit;
  EXPECT_OK(Recenter(ChainInCylinder(Vec3(0.3, 0, 0)), p, open));
}

}  // namespace
}  // namespace skeletonlab::ops
