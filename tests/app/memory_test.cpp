// keepFreedMemory: a block of megabytes (what software GL allocates per draw) comes from the heap,
// and stays there when freed, instead of going back to the kernel to be faulted in again.
#include "crumple/app/game.hpp"

#include <gtest/gtest.h>
#include <malloc.h>

#include <cstdlib>
#include <cstring>

namespace {

void* volatile escaped = nullptr;  // so that the compiler cannot drop the allocation

TEST(KeepFreedMemory, ABlockOfMegabytesComesFromTheHeapAndStaysThereWhenFreed) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's allocator replaces glibc's";
#endif
  ASSERT_TRUE(crumple::app::keepFreedMemory());
  constexpr size_t kBlock = size_t(16) << 20;
  const size_t mappedBefore = mallinfo2().hblkhd;
  void* block = std::malloc(kBlock);
  ASSERT_NE(block, nullptr);
  std::memset(block, 1, kBlock);
  escaped = block;
  EXPECT_EQ(mallinfo2().hblkhd, mappedBefore) << "the block was mapped on its own (glibc's default above 128 kB)";
  std::free(block);
  EXPECT_GE(mallinfo2().fordblks, kBlock) << "the freed block went back to the kernel";
}

}  // namespace
