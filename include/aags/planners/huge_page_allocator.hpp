#pragma once
// An allocator for the planners' large flat arrays (search_graph.hpp, state_storage.hpp):
// a block of at least kHugePageThreshold = 1 MB is mapped on its own, in whole 2 MB pages
// aligned to 2 MB, and advised for transparent huge pages (madvise(MADV_HUGEPAGE)); smaller
// blocks come from operator new as with std::allocator. A block of 1 to 2 MB thus takes one
// huge page, at most twice its size: the arrays of a graph of ~25 000 nodes and more (a
// budget of 10⁶ makes ~20 arrays of 2 to 50 MB each).
//
// Why: a decision at a budget of 10⁶ writes ~0.3 GB of fresh memory. With 4 kB pages that
// is ~10⁵ page faults, and on a virtual machine a fault can cost 10 µs (measured here: as
// much as the search itself, docs/BENCHMARKS.md "Cost per sample"); with 2 MB pages it is a
// few hundred, and the TLB covers the whole graph. The kernel's default THP mode, `madvise`,
// gives huge pages only to memory advised so, which glibc's malloc does not do unless told
// (GLIBC_TUNABLES=glibc.malloc.hugetlb=1, a setting of the user's environment). Where THP is
// off or unavailable madvise fails and the mapping keeps 4 kB pages: the memory is the same,
// only the faults are more. A mapping's pages are zero-filled and touched only when written,
// so capacity reserved and never used costs address space only.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace aags {

inline constexpr std::size_t kHugePageSize = std::size_t{2} << 20;       // x86-64's and arm64's PMD size
inline constexpr std::size_t kHugePageThreshold = std::size_t{1} << 20;  // smaller blocks: operator new

namespace detail {

inline std::size_t round_up_to_huge_page(std::size_t bytes) noexcept {
  return (bytes + kHugePageSize - 1) & ~(kHugePageSize - 1);
}

// `bytes` (>= kHugePageThreshold) of zeroed memory at a 2 MB boundary, advised for huge pages.
inline void* allocate_huge(std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  const std::size_t length = round_up_to_huge_page(bytes);
  if (length < bytes || length > std::numeric_limits<std::size_t>::max() - kHugePageSize) throw std::bad_alloc();
  // Map one huge page more than needed and unmap the unaligned head and tail.
  void* raw = mmap(nullptr, length + kHugePageSize, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const auto start = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t aligned = (start + kHugePageSize - 1) & ~static_cast<std::uintptr_t>(kHugePageSize - 1);
  if (aligned > start) munmap(raw, aligned - start);
  const std::uintptr_t tail = aligned + length;
  const std::uintptr_t end = start + length + kHugePageSize;
  if (end > tail) munmap(reinterpret_cast<void*>(tail), end - tail);
  void* block = reinterpret_cast<void*>(aligned);
  madvise(block, length, MADV_HUGEPAGE);  // fails harmlessly (EINVAL) where THP is not built in
  return block;
#else
  return ::operator new(bytes);
#endif
}

inline void deallocate_huge(void* block, std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  munmap(block, round_up_to_huge_page(bytes));
#else
  ::operator delete(block, bytes);
#endif
}

}  // namespace detail

template <class T>
struct HugePageAllocator {
  using value_type = T;

  HugePageAllocator() noexcept = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}  // NOLINT(google-explicit-constructor)

  static bool huge(std::size_t n) noexcept { return n >= kHugePageThreshold / sizeof(T); }

  T* allocate(std::size_t n) {
    if (n > std::numeric_limits<std::size_t>::max() / sizeof(T)) throw std::bad_array_new_length();
    if (huge(n)) return static_cast<T*>(detail::allocate_huge(n * sizeof(T)));
    return std::allocator<T>().allocate(n);
  }
  // n is the count given to allocate() (the allocator requirements guarantee it), so the
  // block's kind follows from it.
  void deallocate(T* block, std::size_t n) noexcept {
    if (huge(n)) {
      detail::deallocate_huge(block, n * sizeof(T));
    } else {
      std::allocator<T>().deallocate(block, n);
    }
  }

  template <class U>
  friend bool operator==(const HugePageAllocator&, const HugePageAllocator<U>&) noexcept {
    return true;
  }
};

// A vector whose buffer, once it reaches kHugePageThreshold bytes, lives in huge pages.
template <class T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace aags
