// skeletonlab_test_certs DIR: writes the TLS test certificates (test_certs.h)
// into DIR, for the client tests written in Python.
#include <cstdio>
#include <string>

#include "test_certs.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: skeletonlab_test_certs DIR\n");
    return 2;
  }
  std::string error;
  if (!skeletonlab::testing::WriteTestCerts(argv[1], &error)) {
    std::fprintf(stderr, "skeletonlab_test_certs: %s\n", error.c_str());
    return 1;
  }
  return 0;
}
