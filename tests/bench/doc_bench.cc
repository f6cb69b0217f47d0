// Cost of a local edit committed through the Document, at 10 000 and
// 1 000 000 nodes: a one-node move, the removal of a leaf followed by its
// undo, and an undo followed by its redo. A local edit must not pay for the
// size of the document (no whole-graph pass), so the 1M / 10k ratios should be
// close to 1 (the budget is 1.5). Prints the figures and the ratios; this is
// not a timed test.
//
// The edits come from ops::Move and ops::RemoveNodes.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include "skeletonlab/doc/document.h"
#include "skeletonlab/ops/move.h"
#include "skeletonlab/ops/remove_nodes.h"

namespace skeletonlab {
namespace {

constexpr const char* kUser = "alice";

// A comb: a spine of n/2 nodes along x, a leaf above every spine node. Spine
// node i has id 2i, its leaf 2i + 1.
Skeleton MakeComb(std::int64_t n) {
  Skeleton s;
  s.Reserve(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n / 2; ++i) {
    Node spine, leaf;
    spine.id = NodeId{static_cast<std::uint64_t>(2 * i)};
    spine.position = Vec3(double(i), 0, 0);
    spine.radius = 0.3;
    leaf.id = NodeId{static_cast<std::uint64_t>(2 * i + 1)};
    leaf.position = Vec3(double(i), 1, 0);
    leaf.radius = 0.2;
    if (!s.AddNode(spine).ok() || !s.AddNode(leaf).ok()) std::abort();
    if (!s.AddLink(spine.id, leaf.id).ok()) std::abort();
    if (i > 0 && !s.AddLink(NodeId{static_cast<std::uint64_t>(2 * i - 2)}, spine.id).ok())
      std::abort();
  }
  return s;
}

std::size_t ResidentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

// One document per size, built once and shared by the benchmarks.
Document& Doc(std::int64_t n) {
  static std::map<std::int64_t, std::unique_ptr<Document>> docs;
  auto it = docs.find(n);
  if (it == docs.end()) {
    std::size_t before = ResidentBytes();
    auto doc = std::make_unique<Document>(MakeComb(n));
    std::size_t after = ResidentBytes();
    std::printf("document of %lld nodes: %.0f bytes of memory per node, %zu change records\n",
                static_cast<long long>(n), double(after - before) / double(n),
                doc->ChangeRecordCount());
    it = docs.emplace(n, std::move(doc)).first;
  }
  return *it->second;
}

Edit MoveOne(const Skeleton& s, NodeId id, const Vec3& d) {
  ops::MoveParams p;
  p.nodes = {id};
  p.translation = d;
  StatusOr<OpResult> r = ops::Move(s, p, nullptr);
  if (!r.ok()) std::abort();
  return std::move(r->edit);
}

Edit RemoveOne(const Skeleton& s, NodeId id) {
  ops::RemoveNodesParams p;
  p.nodes = {id};
  StatusOr<OpResult> r = ops::RemoveNodes(s, p);
  if (!r.ok()) std::abort();
  return std::move(r->edit);
}

// A node in the middle of the spine, and its leaf.
NodeId MiddleSpine(std::int64_t n) { return NodeId{static_cast<std::uint64_t>(n / 2)}; }
NodeId MiddleLeaf(std::int64_t n) { return NodeId{Value(MiddleSpine(n)) + 1}; }

void BM_Move(benchmark::State& state) {
  Document& doc = Doc(state.range(0));
  NodeId id = MiddleSpine(state.range(0));
  double sign = 1;
  for (auto _ : state) {
    Edit e = MoveOne(doc.skeleton(), id, Vec3(0, 0, 0.01 * sign));
    sign = -sign;
    StatusOr<std::uint64_t> r = doc.Commit(kUser, e, "move");
    if (!r.ok()) state.SkipWithError(r.status().ToString().c_str());
    benchmark::DoNotOptimize(r);
  }
}

void BM_RemoveLeafAndUndo(benchmark::State& state) {
  Document& doc = Doc(state.range(0));
  NodeId leaf = MiddleLeaf(state.range(0));
  for (auto _ : state) {
    Edit e = RemoveOne(doc.skeleton(), leaf);
    StatusOr<std::uint64_t> r = doc.Commit(kUser, e, "remove");
    StatusOr<Committed> u = doc.Undo(kUser);
    if (!r.ok() || !u.ok()) state.SkipWithError("remove or undo failed");
    benchmark::DoNotOptimize(u);
  }
}

void BM_UndoAndRedo(benchmark::State& state) {
  Document& doc = Doc(state.range(0));
  NodeId id = MiddleSpine(state.range(0));
  if (!doc.Commit(kUser, MoveOne(doc.skeleton(), id, Vec3(0, 0.01, 0)), "move").ok())
    state.SkipWithError("move failed");
  for (auto _ : state) {
    StatusOr<Committed> u = doc.Undo(kUser);
    StatusOr<Committed> r = doc.Redo(kUser);
    if (!u.ok() || !r.ok()) state.SkipWithError("undo or redo failed");
    benchmark::DoNotOptimize(r);
  }
}

constexpr std::int64_t kSmall = 10'000;
constexpr std::int64_t kLarge = 1'000'000;

BENCHMARK(BM_Move)->Arg(kSmall)->Arg(kLarge)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_RemoveLeafAndUndo)
    ->Arg(kSmall)
    ->Arg(kLarge)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_UndoAndRedo)->Arg(kSmall)->Arg(kLarge)->Repetitions(5)->ReportAggregatesOnly(true);

// Prints as usual and keeps the median of every benchmark for the ratios.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median")
        medians_[r.run_name.function_name][r.run_name.args] = {r.GetAdjustedRealTime(),
                                                               r.GetAdjustedCPUTime()};
    ConsoleReporter::ReportRuns(runs);
  }
  void PrintRatios() const {
    std::printf("\nmedian ns per iteration (wall / cpu), 1M / 10k ratio (budget 1.5):\n");
    for (const auto& [name, by_size] : medians_) {
      auto small = by_size.find(std::to_string(kSmall));
      auto large = by_size.find(std::to_string(kLarge));
      if (small == by_size.end() || large == by_size.end()) continue;
      const Times& a = small->second;
      const Times& b = large->second;
      std::printf("  %-22s 10k %7.0f / %7.0f   1M %7.0f / %7.0f   ratio %.2f / %.2f\n",
                  name.c_str(), a.wall, a.cpu, b.wall, b.cpu, b.wall / a.wall, b.cpu / a.cpu);
    }
  }

 private:
  struct Times {
    double wall = 0, cpu = 0;
  };
  std::map<std::string, std::map<std::string, Times>> medians_;
};

}  // namespace
}  // namespace skeletonlab

int main(int argc, char** argv) {
  std::printf("edits from ops::Move and ops::RemoveNodes\n");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  skeletonlab::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.PrintRatios();
  benchmark::Shutdown();
  return 0;
}
