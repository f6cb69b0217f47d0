// A TCP port for a test server: one the kernel handed out on 127.0.0.1 and
// that nobody listened on a moment ago. No dependencies, so any test binary
// (client tests and benchmarks included) may link it.
#ifndef SKELETONLAB_TESTS_TESTING_FREE_PORT_H_
#define SKELETONLAB_TESTS_TESTING_FREE_PORT_H_

namespace skeletonlab::testing {

int FreePort();

}  // namespace skeletonlab::testing

#endif  // SKELETONLAB_TESTS_TESTING_FREE_PORT_H_
