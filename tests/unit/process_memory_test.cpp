// The memory figures /metrics and the soak read: the heap in use follows what the program
// holds, and releasing free memory gives a freed block's pages back.
#include "vergence/app/process_memory.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <vector>

namespace vergence::app {
namespace {

constexpr std::size_t kMiB = 1024 * 1024;

TEST(ProcessMemory, HeapInUseFollowsWhatIsHeldAndResidentFollowsTouchedPages) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer replaces malloc: glibc's arenas, which this reads, are unused";
#endif
  // Earlier tests in the same process leave freed pages resident in the arenas, which the
  // blocks below would reuse without the resident size growing: hand them back first.
  releaseFreeMemory();
  const ProcessMemory before = readProcessMemory();
  ASSERT_GT(before.resident_bytes, 0u);
  // Many blocks below the mmap threshold: they come from the arenas, not from mmap.
  std::vector<char*> blocks;
  for (int i = 0; i < 512; ++i) {
    char* block = static_cast<char*>(std::malloc(64 * 1024));
    ASSERT_NE(block, nullptr);
    std::memset(block, i, 64 * 1024);
    blocks.push_back(block);
  }
  const ProcessMemory holding = readProcessMemory();
  EXPECT_GE(holding.heap_in_use_bytes, before.heap_in_use_bytes + 30 * kMiB);
  EXPECT_GE(holding.resident_bytes, before.resident_bytes + 28 * kMiB);
  // Freed except the last block, which keeps the heap's top from simply shrinking by itself.
  for (std::size_t i = 0; i + 1 < blocks.size(); ++i) std::free(blocks[i]);
  const ProcessMemory freed = readProcessMemory();
  EXPECT_LE(freed.heap_in_use_bytes, before.heap_in_use_bytes + 2 * kMiB);
  EXPECT_GE(freed.heap_free_bytes, 28 * kMiB);  // kept by malloc, still resident
  releaseFreeMemory();
  const ProcessMemory released = readProcessMemory();
  EXPECT_LE(released.resident_bytes + 20 * kMiB, freed.resident_bytes);
  std::free(blocks.back());
}

}  // namespace
}  // namespace vergence::app
