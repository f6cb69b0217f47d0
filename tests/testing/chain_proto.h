// API skeletons for the tests that talk to a server (protocol, end-to-end,
// client library). Needs only the generated API, not the core.
#pragma once

#include "skeletonlab/v1/types.pb.h"

namespace skeletonlab::testing {

// A chain 0-1-...-(n-1) along +x (node i at x = i) with every radius `radius`,
// next id n, as an API skeleton.
::skeletonlab::v1::Skeleton ChainProto(int n, double radius = 0.25);

}  // namespace skeletonlab::testing
