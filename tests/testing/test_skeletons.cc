#include "testing/test_skeletons.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace skeletonlab::testing {

Skeleton Build(const std::vector<NodeSpec>& nodes,
               const std::vector<std::pair<std::uint64_t, std::uint64_t>>& links) {
  Skeleton s;
  for (const NodeSpec& n : nodes) {
    Node node;
    node.id = NodeId{n.id};
    node.position = Vec3(n.x, n.y, n.z);
    node.radius = n.r;
    node.articulation = n.articulation;
    Status st = s.AddNode(node);
    if (!st.ok()) ADD_FAILURE() << "Build: " << st.ToString();
  }
  for (auto [a, b] : links) {
    Status st = s.AddLink(NodeId{a}, NodeId{b});
    if (!st.ok()) ADD_FAILURE() << "Build: " << st.ToString();
  }
  return s;
}

Skeleton MakeChain(int n) {
  std::vector<NodeSpec> nodes;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> links;
  for (int i = 0; i < n; ++i) {
    nodes.push_back({static_cast<std::uint64_t>(i), double(i), 0, 0, 0.25});
    if (i > 0) links.emplace_back(i - 1, i);
  }
  return Build(nodes, links);
}

Skeleton MakeStar(int arms, int length) {
  std::vector<NodeSpec> nodes{{0, 0, 0, 0, 0.5}};
  std::vector<std::pair<std::uint64_t, std::uint64_t>> links;
  std::uint64_t id = 1;
  for (int a = 0; a < arms; ++a) {
    double ang = 2 * M_PI * a / arms;
    Vec3 dir(std::cos(ang), std::sin(ang), 0.1 * a);
    std::uint64_t prev = 0;
    for (int k = 1; k <= length; ++k, ++id) {
      Vec3 p = dir * k;
      nodes.push_back({id, p.x(), p.y(), p.z(), 0.5 - 0.05 * k});
      links.emplace_back(prev, id);
      prev = id;
    }
  }
  return Build(nodes, links);
}

Skeleton MakeRing(int n) {
  std::vector<NodeSpec> nodes;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> links;
  double scale = n / 6.0;
  for (int i = 0; i < n; ++i) {
    double ang = 2 * M_PI * i / n;
    nodes.push_back({static_cast<std::uint64_t>(i), scale * std::cos(ang), scale * std::sin(ang),
                     0, 0.2});
    links.emplace_back(i, (i + 1) % n);
  }
  return Build(nodes, links);
}

Skeleton MakeLasso() {
  return Build({{0, 0, 0, 0, 0.3},
                {1, 1, 1, 0, 0.2},
                {2, 2, 0, 0, 0.2},
                {3, 1, -1, 0, 0.2},
                {4, -1, 0, 0, 0.25},
                {5, -2, 0, 0, 0.2}},
               {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 4}, {4, 5}});
}

Skeleton MakeTheta() {
  return Build({{0, 0, 0, 0, 0.3},
                {1, 4, 0, 0, 0.3},
                {2, 2, 0, 0, 0.2},
                {3, 1, 1, 0, 0.2},
                {4, 3, 1, 0, 0.2},
                {5, 1, -1, 0, 0.2},
                {6, 2, -1.2, 0, 0.2},
                {7, 3, -1, 0, 0.2}},
               {{0, 2}, {2, 1}, {0, 3}, {3, 4}, {4, 1}, {0, 5}, {5, 6}, {6, 7}, {7, 1}});
}

Skeleton MakeHuman() {
  // 0 head, 1 neck (branching: head, shoulders... simplified), 2 chest, 3 pelvis (branching)
  return Build(
      {
          {0, 0, 7, 0, 0.6},    // head (leaf)
          {1, 0, 6, 0, 0.4},    // neck joint
          {2, 0, 5, 0, 0.8},    // shoulders (branching: neck, arms, spine)
          {3, -1, 5, 0, 0.3},   // left upper arm
          {4, -2, 5, 0, 0.25, true},  // left elbow (articulation)
          {5, -3, 5, 0, 0.2},   // left hand (leaf)
          {6, 1, 5, 0, 0.3},    // right upper arm
          {7, 2, 5, 0, 0.25, true},   // right elbow
          {8, 3, 5, 0, 0.2},    // right hand
          {9, 0, 4, 0, 0.7},    // spine
          {10, 0, 3, 0, 0.7},   // pelvis (branching)
          {11, -0.5, 2, 0, 0.35},   // left thigh
          {12, -0.5, 1, 0, 0.3, true},  // left knee
          {13, -0.5, 0, 0, 0.25},   // left foot
          {14, 0.5, 2, 0, 0.35},    // right thigh
          {15, 0.5, 1, 0, 0.3, true},   // right knee
          {16, 0.5, 0, 0, 0.25},    // right foot
      },
      {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {2, 6}, {6, 7}, {7, 8}, {2, 9}, {9, 10},
       {10, 11}, {11, 12}, {12, 13}, {10, 14}, {14, 15}, {15, 16}});
}

Skeleton MakeTwoComponents() {
  return Build({{0, 0, 0, 0, 0.2},
                {1, 1, 0, 0, 0.2},
                {2, 2, 0, 0, 0.2},
                {10, 10, 0, 0, 0.4},
                {11, 11, 0, 0, 0.2},
                {12, 10, 1, 0, 0.2},
                {13, 10, -1, 0, 0.2}},
               {{0, 1}, {1, 2}, {10, 11}, {10, 12}, {10, 13}});
}

Skeleton MakeRandomTree(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-10, 10), rad(0.05, 1.0);
  Skeleton s;
  for (int i = 0; i < n; ++i) {
    NodeId id = s.AddNewNode(Vec3(coord(rng), coord(rng), coord(rng)), rad(rng));
    if (i > 0) {
      std::uniform_int_distribution<int> parent(0, i - 1);
      Status st = s.AddLink(id, NodeId{static_cast<std::uint64_t>(parent(rng))});
      if (!st.ok()) ADD_FAILURE() << st.ToString();
    }
  }
  return s;
}

std::vector<NamedSkeleton> HandMadeSkeletons() {
  std::vector<NamedSkeleton> out;
  out.push_back({"single", Build({{0, 0, 0, 0, 1}}, {})});
  out.push_back({"pair", MakeChain(2)});
  out.push_back({"chain7", MakeChain(7)});
  out.push_back({"star3x3", MakeStar(3, 3)});
  out.push_back({"star5x2", MakeStar(5, 2)});
  out.push_back({"ring8", MakeRing(8)});
  out.push_back({"lasso", MakeLasso()});
  out.push_back({"theta", MakeTheta()});
  out.push_back({"human", MakeHuman()});
  out.push_back({"two_components", MakeTwoComponents()});
  out.push_back({"random_tree40", MakeRandomTree(40, 7)});
  out.push_back({"annotated_star", MakeAnnotatedStar()});
  return out;
}

Skeleton MakeAnnotatedStar() {
  Skeleton s = MakeStar(4, 3);
  std::vector<Node> nodes;
  s.ForEachNode([&](const Node& n) { nodes.push_back(n); });
  for (Node n : nodes) {
    const std::uint64_t id = Value(n.id);
    n.type = id == 0 ? 5 : 2 + std::uint32_t((id - 1) / 3) % 3;  // a fork, then arms 2, 3, 4, 2
    if (id != 0 && id % 3 == 0) n.tags = TagSet{"ends"};
    if (id == 5) n.tags = TagSet{"uncertain", "\u00e9tiquette", "two words"};
    s.SetNode(n);
  }
  return s;
}

}  // namespace skeletonlab::testing
