#include <vulkan/vulkan.h>

#include <cstdlib>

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
