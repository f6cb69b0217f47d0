#include "testing/real_skeletons.h"

#include <gtest/gtest.h>

#include "skeletonlab/io/skeleton_io.h"

namespace skeletonlab::testing {

std::string TestDataPath(std::string_view relative) {
  return std::string(SKELETONLAB_TEST_DATA_DIR) + "/" + std::string(relative);
}

ImportResult LoadTestSkeleton(std::string_view file_name) {
  std::string path = TestDataPath("skeletons/" + std::string(file_name));
  StatusOr<ImportResult> result = ReadSkeletonFile(path);
  if (!result.ok()) {
    ADD_FAILURE() << "cannot import " << path << ": " << result.status().ToString();
    return {};
  }
  return std::move(result).value();
}

std::vector<NamedSkeleton> RealSkeletons() {
  std::vector<NamedSkeleton> out;
  out.push_back({"cactus", LoadTestSkeleton("cactus.skel").skeleton});
  out.push_back({"dino", LoadTestSkeleton("dino.skel").skeleton});
  out.push_back({"neuron", LoadTestSkeleton("neuron.swc").skeleton});
  return out;
}

std::vector<NamedSkeleton> AllTestSkeletons() {
  std::vector<NamedSkeleton> out = HandMadeSkeletons();
  for (NamedSkeleton& s : RealSkeletons()) out.push_back(std::move(s));
  return out;
}

}  // namespace skeletonlab::testing
