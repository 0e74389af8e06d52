#include <vulkan/vulkan.h>

#include <cstdlib>
#include <memory>
#include <vector>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "gpu_fixture.h"
#include "vk/device.h"

using namespace gloam;
using gloam::test::GpuTest;

TEST_F(GpuTest, HeadlessContextHasValidationAndADevice) {
  EXPECT_TRUE(ctx->validationEnabled());
  EXPECT_TRUE(ctx->ownsDevice());
  EXPECT_FALSE(ctx->deviceName().empty());
  std::printf("device: %s, driver: %s\n", ctx->deviceName().c_str(), ctx->driverInfo().c_str());
}

// ContextOptions::keepHostHeap: on a CPU device (lavapipe) creating the context raises
// glibc's trim threshold, so memory freed at the top of the heap stays mapped for the next
// frame (docs/embedding.md, "A CPU device's heap"). Shown by glibc's own count of the heap's
// size: 8 MiB of small blocks allocated and freed leave the heap as large as it was, where
// glibc's default (128 KiB) would shrink it. Off for other devices, and when asked.
TEST_F(GpuTest, ACpuDeviceKeepsTheHostHeap) {
  if (ctx->device().properties().deviceType != VK_PHYSICAL_DEVICE_TYPE_CPU)
    GTEST_SKIP() << "not a CPU device: " << ctx->deviceName();
  const char* env = std::getenv("GLOAM_KEEP_HOST_HEAP");
  if (env && std::string(env) == "0") GTEST_SKIP() << "GLOAM_KEEP_HOST_HEAP=0 in the environment";
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's allocator replaces glibc's (its mallopt does nothing)";
#endif
  EXPECT_TRUE(ctx->hostHeapKept());
#if defined(__GLIBC__)
  std::vector<std::unique_ptr<char[]>> blocks;
  for (int i = 0; i < 8192; ++i) {
    blocks.emplace_back(new char[1024]);
    blocks.back()[0] = char(i);  // touched: the pages are the process's
  }
  const size_t grown = mallinfo2().arena;
  blocks.clear();
  const size_t after = mallinfo2().arena;
  std::printf("heap %zu bytes with the blocks, %zu after freeing them\n", grown, after);
  EXPECT_GE(after + (1u << 20), grown) << "the freed top of the heap was given back";
#endif
}

TEST(Context, KeepHostHeapIsOffWhenAsked) {
  ContextOptions o;
  o.validation = true;
  o.keepHostHeap = false;
  EXPECT_FALSE(Context::createHeadless(o)->hostHeapKept());
}

TEST(Context, UnknownDeviceNameIsAClearError) {
  ContextOptions o;
  o.deviceName = "no-such-gpu-xyz";
  try {
    Context::createHeadless(o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-gpu-xyz"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("found:"), std::string::npos) << e.what();
  }
}

TEST(Context, BorrowRejectsNullHandles) {
  BorrowedDevice host;
  EXPECT_THROW(Context::borrow(host), Error);
}

// The validation layer really reports problems through our callback: misuse the API on
// purpose (a zero-sized buffer is invalid usage) and expect a message with a VUID.
TEST_F(GpuTest, ValidationMessagesReachTheCallback) {
  const uint32_t before = ctx->validationMessageCount();
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = 0;  // VUID-VkBufferCreateInfo-size-00912
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  VkBuffer buffer = VK_NULL_HANDLE;
  VkResult r = vkCreateBuffer(ctx->device().handle(), &info, nullptr, &buffer);
  if (r == VK_SUCCESS && buffer) vkDestroyBuffer(ctx->device().handle(), buffer, nullptr);
  auto messages = ctx->validationMessages();
  ASSERT_GT(messages.size(), before);
  EXPECT_NE(messages.back().vuid.find("VUID-VkBufferCreateInfo-size"), std::string::npos)
      << messages.back().vuid;
  messagesBefore_ = ctx->validationMessageCount();  // expected message: don't fail TearDown
}
