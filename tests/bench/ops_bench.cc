// Whole-skeleton branch operations on a generated skeleton of 1 000 000 nodes
// (resample, approximate and remove-spurious over every branch, plus smooth
// and cleanup-clusters), and one single-branch resample at 10 000 and
// 1 000 000 nodes to show that a local operation does not pay for the size of
// the skeleton. Prints times, nodes per second, edit sizes and the 1M / 10k
// ratio of the single-branch case; this is not a timed test.
//
// The skeleton is a random tree of branches: each new branch of 20-80 joints
// grows from a random existing node along a smooth noisy curve, with radii
// shrinking along it, one in five branches carries an articulation, and one in
// four is a short twig whose leaf lies inside its attachment's ball (a
// spurious branch). The last 64 nodes are a probe: the same leaf-ending branch
// at every size, for the single-branch case.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include "skeletonlab/graph/topology.h"
#include "skeletonlab/ops/approximate.h"
#include "skeletonlab/ops/cleanup_clusters.h"
#include "skeletonlab/ops/remove_spurious.h"
#include "skeletonlab/ops/resample.h"
#include "skeletonlab/ops/smooth.h"

namespace skeletonlab {
namespace {

constexpr int kProbeLength = 64;

Skeleton MakeBranchyTree(std::int64_t n, unsigned seed, Link* probe) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> length(20, 80);
  std::uniform_int_distribution<int> kind(0, 19);
  Skeleton s;
  s.Reserve(static_cast<std::size_t>(n));
  std::vector<NodeId> ids;
  ids.reserve(static_cast<std::size_t>(n));
  ids.push_back(s.AddNewNode(Vec3::Zero(), 1.0));
  auto random_dir = [&] {
    Vec3 d(unit(rng), unit(rng), unit(rng));
    return d.norm() > 1e-6 ? Vec3(d.normalized()) : Vec3(Vec3::UnitX());
  };
  const std::int64_t grown = n - kProbeLength;
  while (std::int64_t(ids.size()) < grown) {
    std::uniform_int_distribution<std::size_t> pick(0, ids.size() - 1);
    NodeId from = ids[pick(rng)];
    const Node start = s.Get(from);
    const int k = kind(rng);
    const bool twig = k < 5;
    const bool articulated = k >= 16;
    int count = twig ? 1 + int(rng() % 3) : length(rng);
    count = int(std::min<std::int64_t>(count, grown - std::int64_t(ids.size())));
    Vec3 dir = random_dir();
    Vec3 p = start.position;
    double r = std::max(0.05, start.radius * 0.9);
    const double step = twig ? 0.2 * start.radius / count : 0.3;
    NodeId prev = from;
    for (int i = 0; i < count; ++i) {
      dir = (dir + 0.3 * random_dir()).normalized();
      p += step * dir;
      r = twig ? 0.1 * start.radius : std::max(0.05, r * 0.995);
      NodeId id = s.AddNewNode(p, r);
      if (!s.AddLink(prev, id).ok()) std::abort();
      if (articulated && i == count / 2 && i + 1 < count) {
        Node a = s.Get(id);
        a.articulation = true;
        s.SetNode(a);
      }
      ids.push_back(id);
      prev = id;
    }
  }
  // The probe: a branching node hanging off the first node, with two stubs and
  // a gently bent branch of 60 joints and a leaf.
  NodeId hub = s.AddNewNode(Vec3(0, 0, -3.0), 0.4);
  if (!s.AddLink(ids.front(), hub).ok()) std::abort();
  for (double side : {-1.0, 1.0}) {
    NodeId stub = s.AddNewNode(Vec3(0, side * 2, -3.0), 0.2);
    if (!s.AddLink(hub, stub).ok()) std::abort();
  }
  NodeId prev = hub;
  for (int i = 1; i <= kProbeLength - 3; ++i) {
    NodeId id = s.AddNewNode(Vec3(-0.25 * i, 0.01 * i * i, -3.0), 0.2);
    if (!s.AddLink(prev, id).ok()) std::abort();
    if (i == 1) *probe = MakeLink(prev, id);
    prev = id;
  }
  return s;
}

struct Generated {
  Skeleton skeleton;
  Link probe;
};

const Generated& Generate(std::int64_t n) {
  static std::map<std::int64_t, Generated> trees;
  auto it = trees.find(n);
  if (it == trees.end()) {
    auto t0 = std::chrono::steady_clock::now();
    Link probe{};
    Skeleton s = MakeBranchyTree(n, 2024, &probe);
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    BranchCounts b = CountBranches(s);
    KindCounts k = CountKinds(s);
    std::printf(
        "skeleton of %zu nodes: %zu branches (%zu leaf-ending, %zu internal), %zu "
        "branching nodes, %zu articulations, built in %.2f s\n",
        s.NodeCount(), b.total(), b.leaf_ending, b.internal, k.branching, k.articulation, secs);
    it = trees.emplace(n, Generated{std::move(s), probe}).first;
  }
  return it->second;
}

const Skeleton& Tree(std::int64_t n) { return Generate(n).skeleton; }

void Report(benchmark::State& state, const Skeleton& s, const StatusOr<OpResult>& r) {
  if (!r.ok()) {
    state.SkipWithError(r.status().ToString().c_str());
    return;
  }
  state.counters["edit_entries"] = double(r->edit.size());
  state.counters["nodes_per_s"] =
      benchmark::Counter(double(s.NodeCount()), benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(r->report.summary);
}

constexpr std::int64_t kMillion = 1'000'000;

void BM_ResampleAllHalf(benchmark::State& state) {
  const Skeleton& s = Tree(kMillion);
  ops::ResampleParams p;
  p.mode = ops::ResampleMode::kPercentage;
  p.percentage = 50;
  StatusOr<OpResult> r = Status::Internal("not run");
  for (auto _ : state) r = ops::Resample(s, p);
  Report(state, s, r);
}

void BM_ResampleAllCatmullRomTwice(benchmark::State& state) {
  const Skeleton& s = Tree(kMillion);
  ops::ResampleParams p;
  p.mode = ops::ResampleMode::kPercentage;
  p.percentage = 200;
  p.curve = ops::ResampleCurve::kCatmullRom;
  StatusOr<OpResult> r = Status::Internal("not run");
  for (auto _ : state) r = ops::Resample(s, p);
  Report(state, s, r);
}

void BM_ApproximateAllDouglasPeucker(benchmark::State& state) {
  const Skeleton& s = Tree(kMillion);
  StatusOr<OpResult> r = Status::Internal("not run");
  for (auto _ : state) r = ops::Approximate(s, {});
  Report(state, s, r);
}

void BM_ApproximateAllRadiusDistance(benchmark::State& state) {
  const Skeleton& s = Tree(kMillion);
  ops::ApproximateParams p;
  p.method = ops::ApproximateMethod::kRadiusDistance;
  StatusOr<OpResult> r = Status::Internal("not run");
  for (auto _ : state) r = ops::Approximate(s, p);
  Report(state, s, r);
}

void BM_RemoveSpuriousAll(benchmark::State& state) {
  const Skeleton& s = Tree(kMillion);
  StatusOr<OpResult> r = Status::Internal("not run");
  for (auto _ : state) r = ops::RemoveSpurious(s, {});
  Report(state, s, r);
}

void BM_SmoothAll(benchmark::State& state) {
  const Skeleton& s = Tree(kMillion);
  StatusOr<OpResult> r = Status::Internal("not run");
  for (auto _ : state) r = ops::Smooth(s, {});
  Report(state, s, r);
}

void BM_CleanupClusters(benchmark::State& state) {
  const Skeleton& s = Tree(kMillion);
  StatusOr<OpResult> r = Status::Internal("not run");
  for (auto _ : state) r = ops::CleanupClusters(s, {});
  Report(state, s, r);
}

std::map<std::int64_t, double> single_branch_ns;

void BM_ResampleOneBranch(benchmark::State& state) {
  const Generated& g = Generate(state.range(0));
  const Skeleton& s = g.skeleton;
  ops::ResampleParams p;
  p.branches = {g.probe};
  p.mode = ops::ResampleMode::kCount;
  p.count = 40;
  StatusOr<OpResult> r = Status::Internal("not run");
  double total = 0;
  std::int64_t runs = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    r = ops::Resample(s, p);
    total +=
        std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    ++runs;
  }
  single_branch_ns[state.range(0)] = total / double(runs);
  if (!r.ok())
    state.SkipWithError(r.status().ToString().c_str());
  else
    state.counters["edit_entries"] = double(r->edit.size());
}

BENCHMARK(BM_ResampleOneBranch)->Arg(10'000)->Arg(kMillion);
BENCHMARK(BM_ResampleAllHalf)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_ResampleAllCatmullRomTwice)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_ApproximateAllDouglasPeucker)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_ApproximateAllRadiusDistance)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RemoveSpuriousAll)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_SmoothAll)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_CleanupClusters)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace skeletonlab

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  auto& ns = skeletonlab::single_branch_ns;
  if (ns.count(10'000) && ns.count(skeletonlab::kMillion))
    std::printf("\nsingle-branch resample: 10k %.0f ns, 1M %.0f ns, 1M / 10k ratio %.2f\n",
                ns[10'000], ns[skeletonlab::kMillion], ns[skeletonlab::kMillion] / ns[10'000]);
  benchmark::Shutdown();
  return 0;
}
