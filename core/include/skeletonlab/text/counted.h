// Counts in messages: "1 node", "3 nodes".
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace skeletonlab {

inline std::string Counted(std::size_t n, std::string_view one, std::string_view many) {
  return std::to_string(n) + " " + std::string(n == 1 ? one : many);
}

}  // namespace skeletonlab
