#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/huge_pages.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace tray {

TEST(HugePages, AdvisedBuffersKeepWhatIsWrittenToThem) {
  // Large, small, unaligned, empty and null: the advice never changes what a buffer holds.
  for (size_t bytes : {size_t(0), size_t(1), size_t(4096), size_t(3) << 20, (size_t(9) << 20) + 12345}) {
    std::vector<uint32_t> v;
    v.reserve(bytes / 4 + 1);
    advise_huge_pages(reinterpret_cast<const uint8_t*>(v.data()) + 1, bytes);
    v.resize(bytes / 4 + 1);
    for (size_t i = 0; i < v.size(); ++i) v[i] = uint32_t(i * 2654435761u);
    for (size_t i = 0; i < v.size(); ++i) ASSERT_EQ(v[i], uint32_t(i * 2654435761u)) << bytes;
  }
  advise_huge_pages(nullptr, size_t(64) << 20);
}

#if defined(__linux__)
// The THPeligible flag of the mapping that holds address a in /proc/self/smaps, or -1.
int thp_eligible(uintptr_t a) {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = a >= lo && a < hi;
    } else if (inside && line.rfind("THPeligible:", 0) == 0) {
      return std::stoi(line.substr(12));
    }
  }
  return -1;
}

TEST(HugePages, LargeBuffersAreOfferedToTheKernel) {
  std::ifstream mode_file("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  std::getline(mode_file, mode);
  if (mode.find("[madvise]") == std::string::npos) GTEST_SKIP() << "transparent huge pages are not in madvise mode: " << mode;
  // A mapping of its own, so that no earlier advice to the heap around it counts.
  constexpr size_t kBytes = size_t(32) << 20;
  void* p = mmap(nullptr, kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(p, MAP_FAILED);
  const uintptr_t middle = reinterpret_cast<uintptr_t>(p) + kBytes / 2;
  // Without the advice a fresh anonymous mapping is not eligible in madvise mode.
  EXPECT_EQ(thp_eligible(middle), 0);
  advise_huge_pages(p, kBytes);
  EXPECT_EQ(thp_eligible(middle), 1);
  munmap(p, kBytes);
}
#endif

}  // namespace tray
