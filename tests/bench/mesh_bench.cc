// The mesh operations at the size the README's targets name ("Measured
// figures"): 1 000 nodes over a 100 000-face mesh, each operation under 1 s,
// with the spatial index built once (its build time is a figure of its own),
// and extraction of the real test meshes. Prints times and a summary against
// the 1 s target; this is not a timed test.
//
// The mesh is a closed tube of radius 1 around a smooth curve 100 units long
// (1 000 rings of 50 vertices: 100 000 faces). The skeleton is a chain of
// 1 000 nodes along the curve (spacing 0.1), each pushed off it by up to the
// spacing, every tenth one by 1.2 radii (outside the tube), with radii of 0.1.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "skeletonlab/cgal/extract.h"
#include "skeletonlab/cgal/surface_index.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/mesh/mesh_io.h"
#include "skeletonlab/mesh/shapes.h"
#include "skeletonlab/ops/check.h"
#include "skeletonlab/ops/estimate_radii.h"
#include "skeletonlab/ops/fix_external.h"
#include "skeletonlab/ops/recenter.h"

namespace skeletonlab {
namespace {

constexpr int kRings = 1000;
constexpr int kSegments = 50;
constexpr int kNodes = 1000;

struct Scene {
  TriangleMesh mesh;
  std::shared_ptr<const SurfaceQuery> surface;
  Skeleton skeleton;
};

std::vector<Vec3> Axis() {
  std::vector<Vec3> axis;
  for (int i = 0; i < kRings; ++i) {
    double t = 100.0 * i / (kRings - 1);
    axis.push_back(Vec3(t, 4 * std::sin(0.15 * t), 2 * std::cos(0.1 * t)));
  }
  return axis;
}

const Scene& TheScene() {
  static const Scene* scene = [] {
    auto* s = new Scene;
    std::vector<Vec3> axis = Axis();
    std::vector<double> radius = {1.0};
    s->mesh = MakeTubeMesh(axis, radius, kSegments);
    StatusOr<std::shared_ptr<const SurfaceQuery>> q = BuildSurfaceQuery(s->mesh);
    if (!q.ok()) {
      std::fprintf(stderr, "index: %s\n", q.status().ToString().c_str());
      std::abort();
    }
    s->surface = *q;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> angle(0, 2 * M_PI), amount(0.0, 0.1);
    NodeId previous{0};
    for (int i = 0; i < kNodes; ++i) {
      int k = std::clamp(i * (kRings - 1) / (kNodes - 1), 1, kRings - 2);
      Vec3 tangent = (axis[k + 1] - axis[k - 1]).normalized();
      Vec3 u = tangent.unitOrthogonal(), v = tangent.cross(u);
      double a = angle(rng), d = i % 10 == 5 ? 1.2 : amount(rng);
      NodeId id = s->skeleton.AddNewNode(axis[k] + d * (std::cos(a) * u + std::sin(a) * v), 0.1);
      if (i > 0) (void)s->skeleton.AddLink(previous, id);
      previous = id;
    }
    return s;
  }();
  return *scene;
}

std::map<std::string, double> g_seconds;  // mean time per run, by benchmark

template <typename F>
void Timed(benchmark::State& state, const std::string& name, F&& f) {
  double total = 0;
  int runs = 0;
  for (auto _ : state) {
    auto start = std::chrono::steady_clock::now();
    f();
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++runs;
  }
  if (runs > 0) g_seconds[name] = total / runs;
}

void BM_BuildIndex(benchmark::State& state) {
  const Scene& scene = TheScene();
  Timed(state, "index build", [&] {
    StatusOr<std::shared_ptr<const SurfaceQuery>> q = BuildSurfaceQuery(scene.mesh);
    benchmark::DoNotOptimize(q);
  });
  state.counters["faces"] = double(scene.mesh.FaceCount());
}

void BM_FixExternal(benchmark::State& state) {
  const Scene& scene = TheScene();
  std::size_t moved = 0;
  Timed(state, "fix-external", [&] {
    StatusOr<OpResult> r = ops::FixExternal(scene.skeleton, {}, *scene.surface);
    if (r.ok()) moved = r->report.nodes.size();
  });
  state.counters["moved"] = double(moved);
}

void BM_EstimateRadii(benchmark::State& state) {
  const Scene& scene = TheScene();
  Timed(state, "estimate-radii", [&] {
    StatusOr<OpResult> r = ops::EstimateRadii(scene.skeleton, {}, *scene.surface);
    benchmark::DoNotOptimize(r);
  });
}

const char* MethodName(ops::RecenterMethod m) {
  switch (m) {
    case ops::RecenterMethod::kIterative:
      return "recenter ITERATIVE";
    case ops::RecenterMethod::kEllipseFit:
      return "recenter ELLIPSE_FIT";
    case ops::RecenterMethod::kSqem:
      return "recenter SQEM";
    case ops::RecenterMethod::kCuttingPlane:
      return "recenter CUTTING_PLANE";
  }
  return "recenter";
}

void BM_Recenter(benchmark::State& state) {
  const Scene& scene = TheScene();
  ops::RecenterParams p;
  p.method = static_cast<ops::RecenterMethod>(state.range(0));
  std::size_t no_answer = 0;
  double passes = 0;
  Timed(state, MethodName(p.method), [&] {
    StatusOr<OpResult> r = ops::Recenter(scene.skeleton, p, *scene.surface);
    if (r.ok()) {
      no_answer = r->report.nodes.size();
      for (const auto& [name, value] : r->report.values)
        if (name == "passes") passes = value;
    }
  });
  state.SetLabel(MethodName(p.method));
  state.counters["no_answer"] = double(no_answer);
  state.counters["passes"] = passes;
}

void BM_CheckWithMesh(benchmark::State& state) {
  const Scene& scene = TheScene();
  double centeredness = 0;
  Timed(state, "check with mesh", [&] {
    StatusOr<ops::CheckReport> r = ops::Check(scene.skeleton, {}, scene.surface.get());
    if (r.ok()) centeredness = r->centeredness;
  });
  state.counters["centeredness"] = centeredness;
}

const char* kRealMeshes[] = {"elephant.off", "cactus.off", "octopus.off"};

void BM_Extract(benchmark::State& state) {
  const char* name = kRealMeshes[state.range(0)];
  StatusOr<MeshImport> m = ReadMeshFile(std::string(SKELETONLAB_TEST_MESH_DIR) + "/" + name);
  if (!m.ok()) {
    state.SkipWithError(m.status().ToString().c_str());
    return;
  }
  std::size_t nodes = 0;
  int iterations = 0;
  Timed(state, std::string("extract ") + name, [&] {
    StatusOr<ExtractResult> r = ExtractSkeleton(m->mesh, ExtractParams{});
    if (r.ok()) {
      nodes = r->skeleton.NodeCount();
      iterations = r->iterations[0];
    }
  });
  state.SetLabel(name);
  state.counters["faces"] = double(m->mesh.FaceCount());
  state.counters["nodes"] = double(nodes);
  state.counters["iterations"] = double(iterations);
}

BENCHMARK(BM_BuildIndex)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_FixExternal)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_EstimateRadii)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_Recenter)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_CheckWithMesh)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Extract)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace skeletonlab

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  std::printf("\n%d nodes over a %zu-face mesh (target: each operation under 1 s):\n",
              skeletonlab::kNodes, skeletonlab::TheScene().mesh.FaceCount());
  for (const auto& [name, seconds] : skeletonlab::g_seconds) {
    bool op = name.rfind("extract", 0) != 0 && name != "index build";
    std::printf("  %-24s %9.1f ms%s\n", name.c_str(), 1e3 * seconds,
                op ? (seconds < 1.0 ? "  (under 1 s)" : "  (OVER 1 s)") : "");
  }
  benchmark::Shutdown();
  return 0;
}
