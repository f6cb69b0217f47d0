// The mesh operations end to end on the real index (CGAL AABB tree): real
// meshes, extracted skeletons and a generated tube with a known axis.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "skeletonlab/algo/polyline.h"
#include "skeletonlab/cgal/extract.h"
#include "skeletonlab/cgal/surface_index.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/mesh/mesh_io.h"
#include "skeletonlab/mesh/shapes.h"
#include "skeletonlab/ops/align_to_mesh.h"
#include "skeletonlab/ops/check.h"
#include "skeletonlab/ops/estimate_radii.h"
#include "skeletonlab/ops/fix_external.h"
#include "skeletonlab/ops/move.h"
#include "skeletonlab/ops/recenter.h"
#include "testing/test_util.h"
#include "testing/real_skeletons.h"

namespace skeletonlab {
namespace {

using testing::ApplyValidateUndo;

const std::string kMeshDir = std::string(SKELETONLAB_TEST_DATA_DIR) + "/meshes/";

struct Loaded {
  TriangleMesh mesh;
  std::shared_ptr<const SurfaceQuery> surface;
};

Loaded Load(const char* name) {
  Loaded out;
  StatusOr<MeshImport> m = ReadMeshFile(kMeshDir + name);
  EXPECT_OK(m);
  if (!m.ok()) return out;
  out.mesh = m->mesh;
  StatusOr<std::shared_ptr<const SurfaceQuery>> q = BuildSurfaceQuery(out.mesh);
  EXPECT_OK(q);
  if (q.ok()) out.surface = *q;
  return out;
}

std::size_t CountOutside(const Skeleton& s, const SurfaceQuery& surface) {
  std::size_t outside = 0;
  s.ForEachNode([&](const Node& n) { outside += !surface.IsInside(n.position); });
  return outside;
}

TEST(MeshOpsOnMeshesTest, FixExternalLeavesNoNodeOutsideExtractedSkeletons) {
  for (const char* name : {"elephant.off", "octopus.off"}) {
    SCOPED_TRACE(name);
    Loaded m = Load(name);
    ASSERT_TRUE(m.surface);
    StatusOr<ExtractResult> x = ExtractSkeleton(m.mesh, ExtractParams{});
    ASSERT_OK(x);
    const Skeleton& s = x->skeleton;
    std::size_t before = CountOutside(s, *m.surface);
    EXPECT_GT(before, 0u);  // mean-curvature flow leaves some nodes out in thin parts
    StatusOr<OpResult> r = ops::FixExternal(s, ops::FixExternalParams{}, *m.surface);
    ASSERT_OK(r);
    Skeleton after;
    ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
    EXPECT_EQ(CountOutside(after, *m.surface), 0u);
    EXPECT_EQ(r->report.nodes.size(), before);

    // And the quality report agrees.
    StatusOr<ops::CheckReport> check = ops::Check(after, ops::CheckParams{}, m.surface.get());
    ASSERT_OK(check);
    EXPECT_TRUE(check->outside_nodes.empty());
    EXPECT_EQ(check->components, 1u);
    EXPECT_GT(check->centeredness_nodes, after.NodeCount() / 2);
    EXPECT_GT(check->centeredness, 0.0);
    EXPECT_LT(check->centeredness, 1.0);
    std::printf("  %s: %zu nodes moved inside; centeredness %.3f (max %.3f) over %zu nodes\n", name,
                before, check->centeredness, check->max_centeredness, check->centeredness_nodes);
  }
}

TEST(MeshOpsOnMeshesTest, EveryOperationValidatesAndUndoesOnARealMesh) {
  Loaded m = Load("elephant.off");
  ASSERT_TRUE(m.surface);
  StatusOr<ExtractResult> x = ExtractSkeleton(m.mesh, ExtractParams{});
  ASSERT_OK(x);
  const Skeleton& s = x->skeleton;
  auto check = [&](const char* what, const StatusOr<OpResult>& r) {
    SCOPED_TRACE(what);
    ASSERT_OK(r);
    EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
  };
  check("fix-external", ops::FixExternal(s, {}, *m.surface));
  check("estimate-radii", ops::EstimateRadii(s, {}, *m.surface));
  check("align-to-mesh", ops::AlignToMesh(s, {}, *m.surface));
  for (ops::RecenterMethod method :
       {ops::RecenterMethod::kIterative, ops::RecenterMethod::kEllipseFit,
        ops::RecenterMethod::kSqem, ops::RecenterMethod::kCuttingPlane})
    for (bool protect : {false, true}) {
      ops::RecenterParams p;
      p.method = method;
      p.iterations = 2;
      p.protect_branching_zones = protect;
      StatusOr<OpResult> r = ops::Recenter(s, p, *m.surface);
      check("recenter", r);
      if (r.ok()) {
        EXPECT_LT(r->report.nodes.size(), s.NodeCount() / 2);
      }
    }
}

TEST(MeshOpsOnMeshesTest, MoveWithKeepInsideOnARealMesh) {
  Loaded m = Load("cactus.off");
  ASSERT_TRUE(m.surface);
  StatusOr<ExtractResult> x = ExtractSkeleton(m.mesh, ExtractParams{});
  ASSERT_OK(x);
  const Skeleton& s = x->skeleton;
  // A node well inside (its ball is its distance to the surface) moves by a
  // third of its radius and stays inside; by twice its radius along the
  // closest point's direction, it would leave.
  NodeId deepest{0};
  double depth = -1;
  s.ForEachNode([&](const Node& n) {
    if (m.surface->IsInside(n.position) && n.radius > depth) {
      depth = n.radius;
      deepest = n.id;
    }
  });
  ASSERT_GT(depth, 0);
  const Vec3 out =
      (m.surface->Closest(s.Get(deepest).position).point - s.Get(deepest).position).normalized();
  ops::MoveParams p;
  p.nodes = {deepest};
  p.keep_inside = true;
  p.translation = depth / 3 * out;
  StatusOr<OpResult> r = ops::Move(s, p, m.surface.get());
  ASSERT_OK(r);
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
  p.translation = 2 * depth * out;
  Status refused = ops::Move(s, p, m.surface.get()).status();
  EXPECT_EQ(refused.reason(), "WOULD_LEAVE_MESH");
  EXPECT_EQ(refused.nodes(), std::vector<NodeId>{deepest});
}

// A gently curved tube of radius 0.5 around a known axis, and a chain along
// the axis pushed off it by noise.
struct Tube {
  std::vector<Vec3> axis;
  TriangleMesh mesh;
  Skeleton noisy;
  double noise_mean = 0;
};

Tube MakeNoisyTube() {
  Tube t;
  for (int i = 0; i <= 240; ++i) {
    double u = 12.0 * i / 240;
    t.axis.push_back(Vec3(u, 1.5 * std::sin(0.5 * u), 0.5 * std::cos(0.3 * u)));
  }
  std::vector<double> radius = {0.5};
  t.mesh = MakeTubeMesh(t.axis, radius, 48);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), amount(0.05, 0.25);
  NodeId previous{0};
  for (int i = 0; i < 50; ++i) {
    // Nodes from axis sample 20 to 220, pushed across the local tangent.
    int k = 20 + 4 * i;
    Vec3 tangent = (t.axis[k + 1] - t.axis[k - 1]).normalized();
    Vec3 u = tangent.unitOrthogonal(), v = tangent.cross(u);
    double a = angle(rng), d = amount(rng);
    Vec3 p = t.axis[k] + d * (std::cos(a) * u + std::sin(a) * v);
    NodeId id = t.noisy.AddNewNode(p, 0.1);
    if (i > 0) EXPECT_OK(t.noisy.AddLink(previous, id));
    previous = id;
    t.noise_mean += d / 50;
  }
  return t;
}

double MeanDistanceToAxis(const Skeleton& s, const std::vector<Vec3>& axis) {
  double sum = 0;
  s.ForEachNode([&](const Node& n) { sum += algo::DistanceToPolyline(n.position, axis); });
  return sum / s.NodeCount();
}

TEST(MeshOpsOnMeshesTest, RecenteringANoisyTubeSkeletonImprovesCentring) {
  Tube tube = MakeNoisyTube();
  StatusOr<std::shared_ptr<const SurfaceQuery>> q = BuildSurfaceQuery(tube.mesh);
  ASSERT_OK(q);
  const double before = MeanDistanceToAxis(tube.noisy, tube.axis);
  EXPECT_NEAR(before, tube.noise_mean, 0.01);
  struct Case {
    ops::RecenterMethod method;
    int iterations;
    double at_most;  // of `before`
  };
  for (Case c :
       {Case{ops::RecenterMethod::kIterative, 1, 0.7},
        Case{ops::RecenterMethod::kIterative, 8, 0.2},
        Case{ops::RecenterMethod::kEllipseFit, 1, 0.2}, Case{ops::RecenterMethod::kSqem, 1, 0.2},
        Case{ops::RecenterMethod::kCuttingPlane, 1, 0.2}}) {
    ops::RecenterParams p;
    p.method = c.method;
    p.iterations = c.iterations;
    StatusOr<OpResult> r = ops::Recenter(tube.noisy, p, **q);
    ASSERT_OK(r);
    Skeleton after;
    ASSERT_TRUE(ApplyValidateUndo(tube.noisy, r->edit, &after));
    double mean = MeanDistanceToAxis(after, tube.axis);
    double radius = 0;
    after.ForEachNode([&](const Node& n) { radius += n.radius / after.NodeCount(); });
    std::printf(
        "  method %d, %d pass(es): mean distance to the axis %.4f -> %.4f, mean radius %.3f\n",
        static_cast<int>(c.method), c.iterations, before, mean, radius);
    EXPECT_LT(mean, c.at_most * before) << static_cast<int>(c.method);
    EXPECT_NEAR(radius, 0.5, 0.05) << static_cast<int>(c.method);
    EXPECT_TRUE(r->report.nodes.empty());
  }
  // Check's centeredness figure sees the improvement.
  StatusOr<ops::CheckReport> noisy = ops::Check(tube.noisy, ops::CheckParams{}, q->get());
  ops::RecenterParams p;
  p.method = ops::RecenterMethod::kEllipseFit;
  StatusOr<OpResult> r = ops::Recenter(tube.noisy, p, **q);
  ASSERT_OK(r);
  StatusOr<ops::CheckReport> centred =
      ops::Check(testing::Applied(tube.noisy, r->edit), ops::CheckParams{}, q->get());
  ASSERT_OK(noisy);
  ASSERT_OK(centred);
  EXPECT_LT(centred->centeredness, 0.3 * noisy->centeredness);
}

TEST(MeshOpsOnMeshesTest, EstimateRadiiOnATube) {
  Tube tube = MakeNoisyTube();
  StatusOr<std::shared_ptr<const SurfaceQuery>> q = BuildSurfaceQuery(tube.mesh);
  ASSERT_OK(q);
  StatusOr<OpResult> r = ops::EstimateRadii(tube.noisy, {}, **q);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(tube.noisy, r->edit, &after));
  after.ForEachNode([&](const Node& n) {
    // Radius + distance to the axis = the tube's radius, within the 48-gon's sag.
    double off = algo::DistanceToPolyline(n.position, tube.axis);
    EXPECT_NEAR(n.radius + off, 0.5, 0.01) << ToString(n);
  });
}

TEST(MeshOpsOnMeshesTest, AlignsTheCactusSkeletonToItsMesh) {
  // cactus.skel and cactus.off come from different tools, in different
  // orientations and scales.
  Loaded m = Load("cactus.off");
  ASSERT_TRUE(m.surface);
  ImportResult skel = testing::LoadTestSkeleton("cactus.skel");
  const Skeleton& s = skel.skeleton;
  ASSERT_FALSE(s.empty());
  std::size_t inside_before = s.NodeCount() - CountOutside(s, *m.surface);
  StatusOr<OpResult> r = ops::AlignToMesh(s, {}, *m.surface);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  std::size_t inside_after = after.NodeCount() - CountOutside(after, *m.surface);
  std::printf("  cactus.skel inside cactus.off: %zu -> %zu of %zu nodes\n", inside_before,
              inside_after, s.NodeCount());
  EXPECT_GT(inside_after, inside_before);
  EXPECT_GT(inside_after, s.NodeCount() / 2);
}

}  // namespace
}  // namespace skeletonlab
