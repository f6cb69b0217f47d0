// The real skeletons of tests/data/skeletons (files other tools wrote, with
// their quirks; attribution in tests/data/SOURCES.md), loaded through the
// readers, for tests that run an operation over every test skeleton.
//
//   cactus  cactus.skel   180 nodes, 179 links, a tree (header "D Cx ..."; links
//                         listed from both ends; trailing spaces)
//   dino    dino.skel     199 nodes, 198 links, a tree
//   neuron  neuron.swc    847 samples, one root
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/io/report.h"
#include "testing/test_skeletons.h"

namespace skeletonlab::testing {

// The absolute path of a file under tests/data ("skeletons/cactus.skel").
std::string TestDataPath(std::string_view relative);

// Reads tests/data/skeletons/<file_name> (ReadSkeletonFile: the format from
// its name and content); records a test failure (and returns an empty result)
// when it cannot.
ImportResult LoadTestSkeleton(std::string_view file_name);

// cactus, dino and neuron, in that order.
std::vector<NamedSkeleton> RealSkeletons();

// HandMadeSkeletons() followed by RealSkeletons().
std::vector<NamedSkeleton> AllTestSkeletons();

}  // namespace skeletonlab::testing
