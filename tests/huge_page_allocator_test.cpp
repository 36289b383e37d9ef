// Tests of the allocator of the planners' large arrays (include/aags/planners/huge_page_allocator.hpp).
#include "aags/planners/huge_page_allocator.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>

namespace aags {
namespace {

// The VmFlags line of the mapping of /proc/self/smaps that contains `address`, or "" if no
// mapping does.
std::string vm_flags_of(const void* address) {
  const auto a = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t begin = 0, end = 0;
    char dash = 0;
    std::istringstream header(line);
    if (header >> std::hex >> begin >> dash >> end && dash == '-' && line.find(':') > line.find(' ')) {
      inside = begin <= a && a < end;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return line;
  }
  return "";
}

bool thp_available() {
  std::ifstream enabled("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  return std::getline(enabled, modes) && modes.find("[never]") == std::string::npos;
}

TEST(HugePageAllocator, SmallBlocksComeFromOperatorNew) {
  HugePageAllocator<double> allocator;
  const std::size_t n = kHugePageThreshold / sizeof(double) - 1;
  EXPECT_FALSE(HugePageAllocator<double>::huge(n));
  double* block = allocator.allocate(n);
  block[0] = 1.0;
  block[n - 1] = 2.0;
  EXPECT_EQ(block[0] + block[n - 1], 3.0);
  allocator.deallocate(block, n);
}

TEST(HugePageAllocator, LargeBlocksAreAlignedZeroedAndUnmapped) {
  HugePageAllocator<std::uint32_t> allocator;
  const std::size_t n = kHugePageThreshold / sizeof(std::uint32_t) + 12'345;  // not a whole number of huge pages
  ASSERT_TRUE(HugePageAllocator<std::uint32_t>::huge(n));
  std::uint32_t* block = allocator.allocate(n);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(block) % kHugePageSize, 0u);
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < n; i += 1024) sum += block[i];
  EXPECT_EQ(sum, 0u);  // fresh anonymous memory
  for (std::size_t i = 0; i < n; ++i) block[i] = static_cast<std::uint32_t>(i);
  EXPECT_EQ(block[n - 1], n - 1);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  const std::string flags = vm_flags_of(block);
  ASSERT_FALSE(flags.empty());
  EXPECT_EQ(vm_flags_of(block + n - 1), flags);  // one mapping from the first element to the last
#endif
  allocator.deallocate(block, n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  EXPECT_EQ(vm_flags_of(block), "");  // unmapped
#endif
}

#if defined(__linux__) && defined(MADV_HUGEPAGE)
// "hg" in smaps: the mapping is advised for huge pages. Only a kernel with THP can say so;
// without it the test is skipped (and says why), the allocation itself is tested above.
TEST(HugePageAllocator, LargeBlocksAreAdvisedForHugePages) {
  if (!thp_available()) GTEST_SKIP() << "transparent huge pages are off or absent (/sys/kernel/mm/transparent_hugepage/enabled)";
  HugePageAllocator<std::uint32_t> allocator;
  const std::size_t n = kHugePageThreshold / sizeof(std::uint32_t) + 12'345;
  std::uint32_t* block = allocator.allocate(n);
  const std::string flags = vm_flags_of(block);
  EXPECT_NE(flags.find(" hg"), std::string::npos) << flags;
  allocator.deallocate(block, n);
}
#endif

TEST(HugePageAllocator, VectorKeepsItsElementsAcrossTheThreshold) {
  HugePageVector<std::uint64_t> v;
  const std::size_t n = 3 * kHugePageThreshold / sizeof(std::uint64_t);
  for (std::size_t i = 0; i < n; ++i) v.push_back(i * i);  // grows from operator new into mappings
  ASSERT_TRUE(HugePageAllocator<std::uint64_t>::huge(v.capacity()));
  for (std::size_t i = 0; i < n; i += 997) ASSERT_EQ(v[i], i * i);
  HugePageVector<std::uint64_t> copy = v;
  EXPECT_EQ(copy, v);
  v.clear();
  v.shrink_to_fit();
  EXPECT_EQ(copy[n - 1], (n - 1) * (n - 1));
}

}  // namespace
}  // namespace aags
