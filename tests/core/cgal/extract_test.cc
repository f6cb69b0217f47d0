#include "skeletonlab/cgal/extract.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>

#include "skeletonlab/cgal/surface_index.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/graph/validate.h"
#include "skeletonlab/mesh/mesh_io.h"
#include "skeletonlab/mesh/shapes.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

const std::string kMeshDir = std::string(SKELETONLAB_TEST_DATA_DIR) + "/meshes/";

TriangleMesh Load(const char* name) {
  StatusOr<MeshImport> m = ReadMeshFile(kMeshDir + name);
  EXPECT_OK(m);
  return m.ok() ? m->mesh : TriangleMesh{};
}

// Radii are the distance to the surface. Mean-curvature flow does not keep
// every node inside where the shape is thin (ears, tentacle tips): that is
// what fix-external is for; nodes outside stay close to the surface.
void ExpectRadiiFromSurface(const Skeleton& s, const TriangleMesh& mesh) {
  StatusOr<std::shared_ptr<const SurfaceQuery>> q = BuildSurfaceQuery(mesh);
  ASSERT_OK(q);
  double diagonal = ComputeMeshInfo(mesh).Diagonal();
  std::size_t outside = 0;
  double mean_radius = 0;
  s.ForEachNode([&](const Node& n) {
    EXPECT_GT(n.radius, 0) << ToString(n.id);
    EXPECT_NEAR(n.radius, (*q)->Closest(n.position).distance, 1e-12);
    mean_radius += n.radius / s.NodeCount();
    if (!(*q)->IsInside(n.position)) {
      ++outside;
      EXPECT_LT(n.radius, 0.03 * diagonal) << ToString(n.id);
    }
  });
  EXPECT_LT(outside, s.NodeCount() / 4);
  EXPECT_GT(mean_radius, 0.005 * diagonal);
  std::printf("  %zu of %zu nodes outside the mesh\n", outside, s.NodeCount());
}

TEST(ExtractTest, ElephantHasThreeLoops) {
  TriangleMesh mesh = Load("elephant.off");
  int calls = 0, last_iteration = 0;
  std::vector<double> fractions;
  auto start = std::chrono::steady_clock::now();
  StatusOr<ExtractResult> r = ExtractSkeleton(mesh, ExtractParams{}, [&](const ExtractProgress& p) {
    ++calls;
    EXPECT_EQ(p.iteration, last_iteration + 1);
    last_iteration = p.iteration;
    EXPECT_EQ(p.components, 1u);
    fractions.push_back(p.fraction);
    EXPECT_DOUBLE_EQ(p.overall, p.fraction);  // one component
  });
  // Progress that moves: never backwards, below 1, and most of the way when
  // the contraction converges (far fewer steps than the 500-step cap, so the
  // step count alone would stay under 10%).
  ASSERT_GE(fractions.size(), 3u);
  for (std::size_t i = 1; i < fractions.size(); ++i) EXPECT_GE(fractions[i], fractions[i - 1]);
  EXPECT_LT(fractions.back(), 1.0);
  EXPECT_GT(fractions.back(), 0.8);
  EXPECT_GT(fractions[fractions.size() / 2], 0.1);
  ASSERT_OK(r);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Skeleton& s = r->skeleton;
  EXPECT_OK(Validate(s));
  EXPECT_EQ(CountComponents(s), 1u);
  EXPECT_EQ(CountLoops(s), 3u);  // genus 3
  EXPECT_GT(s.NodeCount(), 20u);
  EXPECT_EQ(r->components, 1u);
  ASSERT_EQ(r->iterations.size(), 1u);
  EXPECT_EQ(calls, r->iterations[0]);
  EXPECT_TRUE(r->converged[0]);
  ExpectRadiiFromSurface(s, mesh);
  std::printf("elephant: %zu nodes, %zu links, %d iterations, %.1f s\n", s.NodeCount(),
              s.LinkCount(), r->iterations[0], seconds);
}

TEST(ExtractTest, OctopusIsATreeWithEightArms) {
  TriangleMesh mesh = Load("octopus.off");
  auto start = std::chrono::steady_clock::now();
  StatusOr<ExtractResult> r = ExtractSkeleton(mesh, ExtractParams{});
  ASSERT_OK(r);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Skeleton& s = r->skeleton;
  EXPECT_OK(Validate(s));
  EXPECT_EQ(CountComponents(s), 1u);
  EXPECT_EQ(CountLoops(s), 0u);
  EXPECT_GE(CountBranches(s).leaf_ending, 8u);
  ExpectRadiiFromSurface(s, mesh);
  std::printf("octopus: %zu nodes, %zu leaf-ending branches, %d iterations, %.1f s\n",
              s.NodeCount(), CountBranches(s).leaf_ending, r->iterations[0], seconds);
}

TEST(ExtractTest, EachComponentIsContracted) {
  // Two separate closed shapes: two skeleton components, a ring for the torus.
  TriangleMesh torus = MakeTorusMesh(Vec3::Zero(), 3.0, 1.0, 96, 32);
  std::vector<Vec3> axis;
  for (int i = 0; i <= 30; ++i) axis.push_back(Vec3(10, 0, -3 + 0.2 * i));
  std::vector<double> radius = {0.6};
  TriangleMesh tube = MakeTubeMesh(axis, radius, 32);
  TriangleMesh both = torus;
  std::uint32_t base = static_cast<std::uint32_t>(both.vertices.size());
  both.vertices.insert(both.vertices.end(), tube.vertices.begin(), tube.vertices.end());
  for (Face f : tube.faces) both.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
  std::vector<std::size_t> components_seen;
  StatusOr<ExtractResult> r = ExtractSkeleton(both, ExtractParams{}, [&](const ExtractProgress& p) {
    components_seen.push_back(p.component);
  });
  ASSERT_OK(r);
  EXPECT_EQ(r->components, 2u);
  EXPECT_EQ(CountComponents(r->skeleton), 2u);
  EXPECT_EQ(CountLoops(r->skeleton), 1u);
  ASSERT_FALSE(components_seen.empty());
  EXPECT_EQ(components_seen.front(), 0u);
  EXPECT_EQ(components_seen.back(), 1u);
  // The torus's ring lies on its core circle, radius about the tube's.
  r->skeleton.ForEachNode([&](const Node& n) {
    if (n.position.x() > 7) return;
    EXPECT_NEAR(std::hypot(n.position.x(), n.position.y()), 3.0, 0.15);
    EXPECT_NEAR(n.radius, 1.0, 0.15);
  });
}

TEST(ExtractTest, RepeatedRunsGiveTheSameTopology) {
  TriangleMesh mesh = Load("cactus.off");
  StatusOr<ExtractResult> a = ExtractSkeleton(mesh, ExtractParams{});
  StatusOr<ExtractResult> b = ExtractSkeleton(mesh, ExtractParams{});
  ASSERT_OK(a);
  ASSERT_OK(b);
  for (const Skeleton* s : {&a->skeleton, &b->skeleton}) {
    EXPECT_EQ(CountComponents(*s), 1u);
    EXPECT_EQ(CountLoops(*s), 0u);  // genus 0
  }
  // CGAL's contraction is not bit-for-bit repeatable (two runs in one
  // process give 268 and 280 nodes; which depends on where memory lands), so
  // the small spurious branches it leaves may differ by one or two; the
  // topology (one component, no loop) may not.
  const double leaves_a = static_cast<double>(CountBranches(a->skeleton).leaf_ending);
  const double leaves_b = static_cast<double>(CountBranches(b->skeleton).leaf_ending);
  EXPECT_GE(leaves_a, 3);
  EXPECT_NEAR(leaves_a, leaves_b, 2);
  EXPECT_NEAR(static_cast<double>(a->skeleton.NodeCount()),
              static_cast<double>(b->skeleton.NodeCount()), 0.1 * a->skeleton.NodeCount());
}

TEST(ExtractTest, CancelProducesNothing) {
  TriangleMesh mesh = Load("elephant.off");
  std::atomic<bool> cancel{false};
  int calls = 0;
  StatusOr<ExtractResult> r = ExtractSkeleton(
      mesh, ExtractParams{},
      [&](const ExtractProgress& p) {
        ++calls;
        if (p.iteration == 2) cancel = true;
      },
      &cancel);
  EXPECT_CODE(r, kCancelled);
  EXPECT_EQ(calls, 2);  // stopped between iterations, right after the flag
  cancel = true;
  EXPECT_CODE(ExtractSkeleton(mesh, ExtractParams{}, nullptr, &cancel), kCancelled);
}

TEST(ExtractTest, ParametersAreUsed) {
  TriangleMesh mesh = Load("elephant.off");
  ExtractParams few;
  few.max_iterations = 3;
  StatusOr<ExtractResult> r = ExtractSkeleton(mesh, few);
  ASSERT_OK(r);
  EXPECT_EQ(r->iterations[0], 3);
  EXPECT_FALSE(r->converged[0]);
  EXPECT_OK(Validate(r->skeleton));

  ExtractParams bad;
  bad.max_triangle_angle = 45;
  EXPECT_CODE(ExtractSkeleton(mesh, bad), kInvalidArgument);
  bad = ExtractParams{};
  bad.min_edge_length = 0;
  EXPECT_CODE(ExtractSkeleton(mesh, bad), kInvalidArgument);
  bad = ExtractParams{};
  bad.max_iterations = 0;
  EXPECT_CODE(ExtractSkeleton(mesh, bad), kInvalidArgument);
  bad = ExtractParams{};
  bad.quality_speed_tradeoff = std::nan("");
  EXPECT_CODE(ExtractSkeleton(mesh, bad), kInvalidArgument);
}

TEST(ExtractTest, RefusesBrokenMeshes) {
  Status s = ExtractSkeleton(Load("open_cube.off"), ExtractParams{}).status();
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(s.reason(), "MESH_NOT_CLOSED");
  EXPECT_NE(s.message().find("4 boundary edges"), std::string::npos) << s.message();
  s = ExtractSkeleton(Load("non_manifold.off"), ExtractParams{}).status();
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(s.reason(), "MESH_NOT_MANIFOLD");
  s = ExtractSkeleton(TriangleMesh{}, ExtractParams{}).status();
  EXPECT_EQ(s.reason(), "EMPTY_MESH");
  TriangleMesh bad;
  bad.vertices = {Vec3(0, 0, 0)};
  bad.faces = {{0, 1, 2}};
  EXPECT_EQ(ExtractSkeleton(bad, ExtractParams{}).status().reason(), "BAD_MESH");
}

}  // namespace
}  // namespace skeletonlab
