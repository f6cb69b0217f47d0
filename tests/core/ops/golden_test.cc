// Golden, data-driven cases for resample and approximate:
// tests/data/golden/<algo>/<case>/ holds input.txt (a chain, one node per line:
// x y z radius [a]), options.txt (key value lines, including compare_tolerance)
// and expected.txt (x y z radius of the result, along the chain from node 0).
// The expected results come from an independent reference implementation
// (tests/data/golden/reference.py). Each case is compared coordinate by
// coordinate within its stated compare_tolerance (absolute, model units).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "branch_ops_test_util.h"
#include "skeletonlab/ops/approximate.h"
#include "skeletonlab/ops/resample.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using namespace skeletonlab::testing::branchops;
namespace fs = std::filesystem;

struct Row {
  Vec3 position;
  double radius = 0;
  bool articulation = false;
};

// Lines of numbers (and an optional trailing "a"); '#' starts a comment.
std::vector<Row> ReadRows(const fs::path& path) {
  std::vector<Row> rows;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream fields(line);
    Row row;
    if (!(fields >> row.position.x() >> row.position.y() >> row.position.z() >> row.radius))
      continue;
    std::string flag;
    row.articulation = (fields >> flag) && flag == "a";
    rows.push_back(row);
  }
  return rows;
}

std::map<std::string, std::string> ReadOptions(const fs::path& path) {
  std::map<std::string, std::string> out;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  std::string key, value;
  while (in >> key >> value) out[key] = value;
  return out;
}

Skeleton Chain(const std::vector<Row>& rows) {
  std::vector<NodeSpec> nodes;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> links;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    nodes.push_back({i, r.position.x(), r.position.y(), r.position.z(), r.radius, r.articulation});
    if (i > 0) links.emplace_back(i - 1, i);
  }
  return Build(nodes, links);
}

StatusOr<OpResult> Run(const std::string& algo, const Skeleton& s,
                       std::map<std::string, std::string>& o) {
  if (algo == "resample") {
    ops::ResampleParams p;
    const std::string mode = o["mode"];
    if (mode == "count") {
      p.mode = ops::ResampleMode::kCount;
      p.count = std::stoll(o["count"]);
    } else if (mode == "spacing") {
      p.mode = ops::ResampleMode::kSpacing;
      p.spacing = std::stod(o["spacing"]);
    } else {
      EXPECT_EQ(mode, "percentage");
      p.mode = ops::ResampleMode::kPercentage;
      p.percentage = std::stod(o["percentage"]);
    }
    p.curve = o["curve"] == "catmull_rom" ? ops::ResampleCurve::kCatmullRom
                                          : ops::ResampleCurve::kPolyline;
    return ops::Resample(s, p);
  }
  ops::ApproximateParams p;
  if (o["method"] == "douglas_peucker") {
    p.method = ops::ApproximateMethod::kDouglasPeucker;
    p.tolerance = std::stod(o["tolerance"]);
  } else {
    EXPECT_EQ(o["method"], "radius_distance");
    p.method = ops::ApproximateMethod::kRadiusDistance;
    p.scale = std::stod(o["scale"]);
  }
  return ops::Approximate(s, p);
}

void RunCases(const std::string& algo) {
  const fs::path dir = fs::path(SKELETONLAB_TEST_DATA_DIR) / "golden" / algo;
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  std::vector<fs::path> cases;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_directory()) cases.push_back(entry.path());
  std::sort(cases.begin(), cases.end());
  ASSERT_GE(cases.size(), 4u) << "golden cases missing in " << dir;
  for (const fs::path& c : cases) {
    SCOPED_TRACE(c.filename().string());
    std::vector<Row> input = ReadRows(c / "input.txt");
    std::vector<Row> expected = ReadRows(c / "expected.txt");
    std::map<std::string, std::string> options = ReadOptions(c / "options.txt");
    ASSERT_GE(input.size(), 2u);
    ASSERT_GE(expected.size(), 2u);
    ASSERT_TRUE(options.count("compare_tolerance"));
    const double tol = std::stod(options["compare_tolerance"]);
    Skeleton s = Chain(input);
    StatusOr<OpResult> r = Run(algo, s, options);
    ASSERT_OK(r);
    Skeleton after;
    ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
    std::vector<NodeId> chain = ChainFrom(after, N(0));
    ASSERT_EQ(chain.size(), expected.size());
    ASSERT_EQ(chain.size(), after.NodeCount());
    for (std::size_t i = 0; i < chain.size(); ++i) {
      const Node& n = after.Get(chain[i]);
      EXPECT_TRUE(Near(n.position, expected[i].position, tol)) << "node " << i;
      EXPECT_NEAR(n.radius, expected[i].radius, tol) << "node " << i;
    }
    // Articulations survive with their flag.
    std::size_t flagged_in = 0, flagged_out = 0;
    for (const Row& row : input) flagged_in += row.articulation;
    after.ForEachNode([&](const Node& n) { flagged_out += n.articulation; });
    EXPECT_EQ(flagged_out, flagged_in);
  }
}

TEST(GoldenTest, Resample) { RunCases("resample"); }
TEST(GoldenTest, Approximate) { RunCases("approximate"); }

}  // namespace
}  // namespace skeletonlab
