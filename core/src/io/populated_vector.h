// A std::vector whose large buffers are mapped with MAP_POPULATE: the pages are
// faulted in by the kernel in one pass instead of one fault per page on first
// touch. The readers' temporaries (node and link arrays of a million-node
// import) are written exactly once, so demand faulting is a large part of their
// cost, and on virtual machines where a fault is expensive the dominant one.
// Buffers under 1 MiB use the ordinary allocator. Internal to the io library.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <memory>
#include <new>
#include <vector>

namespace skeletonlab::io_internal {

template <typename T>
struct PopulatedAllocator {
  using value_type = T;
  static constexpr std::size_t kThreshold = std::size_t{1} << 20;

  PopulatedAllocator() = default;
  template <typename U>
  PopulatedAllocator(const PopulatedAllocator<U>&) {}  // NOLINT(runtime/explicit)

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kThreshold) return std::allocator<T>().allocate(n);
    void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE,
                     MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kThreshold) {
      std::allocator<T>().deallocate(p, n);
    } else {
      ::munmap(p, bytes);
    }
  }
  template <typename U>
  friend bool operator==(const PopulatedAllocator&, const PopulatedAllocator<U>&) {
    return true;
  }
};

template <typename T>
using PopulatedVector = std::vector<T, PopulatedAllocator<T>>;

}  // namespace skeletonlab::io_internal
