// Renderer::record into host images of every supported format, order and size, against the
// frame render() returns: a same-size target holds the PNG's bytes (in its channel order),
// another size holds a bilinear resample in linear light computed here on the CPU. And a
// target Gloam cannot write is an error that names why, before anything is recorded.
#include <cmath>
#include <cstring>

#include "gpu_fixture.h"
#include "vk/device.h"
#include "vk/resources.h"

using namespace gloam;
using gloam::test::GpuTest;

namespace {

float decode(float e) {
  return e <= 0.04045f ? e / 12.92f : std::pow((e + 0.055f) / 1.055f, 2.4f);
}
float encode(float l) {
  l = std::clamp(l, 0.0f, 1.0f);
  return l <= 0.0031308f ? l * 12.92f : 1.055f * std::pow(l, 1.0f / 2.4f) - 0.055f;
}

// The host target's expected bytes (RGBA order) from render()'s sRGB bytes: the same at the
// same size, else the four nearest texels decoded, blended and encoded again (pixel centres
// mapped as the fragment pass maps them).
std::vector<float> expected(const std::vector<uint8_t>& ldr, uint32_t w, uint32_t h,
                            uint32_t tw, uint32_t th) {
  std::vector<float> out(size_t(tw) * th * 3);
  auto at = [&](int x, int y, int c) {
    x = std::clamp(x, 0, int(w) - 1), y = std::clamp(y, 0, int(h) - 1);
    return decode(ldr[(size_t(y) * w + x) * 4 + c] / 255.0f);
  };
  for (uint32_t y = 0; y < th; ++y)
    for (uint32_t x = 0; x < tw; ++x)
      for (int c = 0; c < 3; ++c) {
        float v;
        if (tw == w && th == h) {
          v = ldr[(size_t(y) * w + x) * 4 + c] / 255.0f;
        } else {
          const float px = (x + 0.5f) * float(w) / float(tw) - 0.5f;
          const float py = (y + 0.5f) * float(h) / float(th) - 0.5f;
          const int ix = int(std::floor(px)), iy = int(std::floor(py));
          const float fx = px - std::floor(px), fy = py - std::floor(py);
          const float top = at(ix, iy, c) * (1 - fx) + at(ix + 1, iy, c) * fx;
          const float bot = at(ix, iy + 1, c) * (1 - fx) + at(ix + 1, iy + 1, c) * fx;
          v = encode(top * (1 - fy) + bot * fy);
        }
        out[(size_t(y) * tw + x) * 3 + c] = v * 255.0f;
      }
  return out;
}

// The largest difference, in 8-bit steps over RGB, between a host target's bytes (RGBA) and
// the expected values (RGB).
float worstStep(const std::vector<uint8_t>& got, const std::vector<float>& want, uint32_t w,
                uint32_t h) {
  float worst = 0.0f;
  for (size_t i = 0, n = size_t(w) * h; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(float(got[i * 4 + c]) - want[i * 3 + c]));
  return worst;
}

bool bgra(VkFormat f) {
  return f == VK_FORMAT_B8G8R8A8_UNORM || f == VK_FORMAT_B8G8R8A8_SRGB;
}

// Records one frame into a fresh host image and reads the image back (RGBA order).
std::vector<uint8_t> recordInto(vk::Device& d, Renderer& r, const Scene& scene,
                                const Camera& cam, VkFormat format, uint32_t tw, uint32_t th,
                                VkImageUsageFlags usage) {
  vk::Image target(d, {"test.host_target", format, tw, th, 1,
                       usage | VK_IMAGE_USAGE_TRANSFER_SRC_BIT});
  vk::Buffer readback(d, "test.host_readback", VkDeviceSize(tw) * th * 4,
                      VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::Readback);
  HostTarget t;
  t.image = target.handle();
  t.format = format;
  t.width = tw, t.height = th;
  t.usage = usage;
  t.layoutAfter = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  t.stageAfter = VK_PIPELINE_STAGE_2_COPY_BIT;
  t.accessAfter = VK_ACCESS_2_TRANSFER_READ_BIT;
  VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  d.submitAndWait(
      [&](VkCommandBuffer cmd) {
        const FrameSignal done = r.record(cmd, scene, cam, t);
        signal.semaphore = done.semaphore;
        signal.value = done.value;
        signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {tw, th, 1};
        vkCmdCopyImageToBuffer(cmd, target.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               readback.handle(), 1, &region);
      },
      "test.host_frame", &signal);
  readback.invalidate();
  std::vector<uint8_t> px(size_t(tw) * th * 4);
  std::memcpy(px.data(), readback.mapped(), px.size());
  if (bgra(format))
    for (size_t i = 0; i < px.size(); i += 4) std::swap(px[i], px[i + 2]);
  return px;
}

}  // namespace

TEST_F(GpuTest, HostTargetsOfEveryFormatAndSizeHoldTheRenderedFrame) {
  vk::Device& d = ctx->device();
  Scene scene = Scene::demo("courtyard", {16, 1});
  Settings s;
  s.width = 96, s.height = 54;
  s.aovs = AovSet::of({Aov::Beauty});
  Renderer r(ctx, s);
  const Camera cam = scene.cameras.at(0);
  const Frame ref = r.render(scene, cam);
  ASSERT_EQ(ref.ldrRgba8.size(), size_t(s.width) * s.height * 4);

  const VkFormat formats[] = {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R8G8B8A8_SRGB,
                              VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_B8G8R8A8_SRGB};
  struct Size {
    uint32_t w, h;
  };
  // The same size, a window twice as large (upscale), one of odd size smaller (downscale).
  const Size sizes[] = {{s.width, s.height}, {2 * s.width, 2 * s.height}, {61, 37}};
  for (VkFormat f : formats)
    for (Size z : sizes) {
      SCOPED_TRACE("format " + std::to_string(int(f)) + " size " + std::to_string(z.w) + "x" +
                   std::to_string(z.h));
      const bool copy = !bgra(f) && z.w == s.width && z.h == s.height;
      const VkImageUsageFlags usage =
          copy ? VK_IMAGE_USAGE_TRANSFER_DST_BIT : VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
      const std::vector<uint8_t> got = recordInto(d, r, scene, cam, f, z.w, z.h, usage);
      const std::vector<float> want = expected(ref.ldrRgba8, s.width, s.height, z.w, z.h);
      // Same size: the bytes themselves (an SRGB attachment's decode and encode round-trips
      // 8-bit values exactly); another size: within one step of 8 bits plus the GPU's pow.
      const float tol = (z.w == s.width && z.h == s.height) ? 0.0f : 1.5f;
      EXPECT_LE(worstStep(got, want, z.w, z.h), tol) << "largest difference in 8-bit steps";
      for (size_t i = 0, n = size_t(z.w) * z.h; i < n; ++i) ASSERT_EQ(got[i * 4 + 3], 255);
    }
}

TEST_F(GpuTest, AHostTargetGloamCannotWriteIsAnErrorNamingWhy) {
  Scene scene = Scene::demo("courtyard", {16, 1});
  Settings s;
  s.width = 32, s.height = 18;
  s.aovs = AovSet::of({Aov::Beauty});
  Renderer r(ctx, s);
  vk::Device& d = ctx->device();
  vk::Image image(d, {"test.host_target", VK_FORMAT_R8G8B8A8_UNORM, s.width, s.height, 1,
                      VK_IMAGE_USAGE_TRANSFER_DST_BIT});
  auto error = [&](const HostTarget& t) -> std::string {
    std::string what;
    VkCommandBuffer cmd = d.allocateCommandBuffer("test.rejected");
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    vkBeginCommandBuffer(cmd, &bi);
    try {
      r.record(cmd, scene, scene.cameras.at(0), t);
    } catch (const Error& e) {
      what = e.what();
    }
    vkEndCommandBuffer(cmd);
    d.freeCommandBuffer(cmd);
    return what;
  };
  HostTarget t;
  t.image = image.handle();
  t.width = s.width, t.height = s.height;
  t.format = VK_FORMAT_R16G16B16A16_SFLOAT;
  EXPECT_NE(error(t).find("not supported"), std::string::npos) << error(t);
  t.format = VK_FORMAT_B8G8R8A8_UNORM;  // drawn, but the image has no attachment usage
  EXPECT_NE(error(t).find("COLOR_ATTACHMENT"), std::string::npos) << error(t);
  t.format = VK_FORMAT_R8G8B8A8_UNORM;
  t.width = 2 * s.width;  // another size is drawn too
  EXPECT_NE(error(t).find("at another size"), std::string::npos) << error(t);
  t.width = 0;
  EXPECT_NE(error(t).find("needs an image and a size"), std::string::npos) << error(t);
  // After the refusals the Renderer records normally (nothing was left half-recorded).
  t.width = s.width;
  VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  EXPECT_NO_THROW(d.submitAndWait(
      [&](VkCommandBuffer cmd) {
        const FrameSignal done = r.record(cmd, scene, scene.cameras.at(0), t);
        signal.semaphore = done.semaphore;
        signal.value = done.value;
        signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
      },
      "test.accepted", &signal));
}

// A guard-banded frame (Settings::guardBand) renders into an enlarged image; the host target
// gets its W x H view, as render() does: copied at the same size, drawn at another.
TEST_F(GpuTest, HostTargetsOfAGuardBandedFrameHoldTheView) {
  vk::Device& d = ctx->device();
  Scene scene = Scene::demo("courtyard", {16, 1});
  Settings s;
  s.width = 96, s.height = 54;
  s.guardBand = 12;
  s.aovs = AovSet::of({Aov::Beauty});
  Renderer r(ctx, s);
  const Camera cam = scene.cameras.at(0);
  const Frame ref = r.render(scene, cam);
  ASSERT_EQ(ref.ldrRgba8.size(), size_t(s.width) * s.height * 4);
  struct Case {
    VkFormat format;
    uint32_t w, h;
    VkImageUsageFlags usage;
  };
  for (const Case k : {Case{VK_FORMAT_R8G8B8A8_UNORM, 96, 54, VK_IMAGE_USAGE_TRANSFER_DST_BIT},
                       Case{VK_FORMAT_B8G8R8A8_SRGB, 96, 54, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT},
                       Case{VK_FORMAT_R8G8B8A8_SRGB, 61, 37, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT}}) {
    SCOPED_TRACE("format " + std::to_string(int(k.format)) + " size " + std::to_string(k.w));
    const std::vector<uint8_t> got = recordInto(d, r, scene, cam, k.format, k.w, k.h, k.usage);
    const std::vector<float> want = expected(ref.ldrRgba8, s.width, s.height, k.w, k.h);
    const float tol = (k.w == s.width && k.h == s.height) ? 0.0f : 1.5f;
    EXPECT_LE(worstStep(got, want, k.w, k.h), tol) << "largest difference in 8-bit steps";
  }
}

// The SSR probe fallback under record(): the first recorded frame renders the probe (six frames
// of a renderer of its own, submitted and waited for before anything is recorded into the host's
// command buffer) and writes what render() shows with the same settings and camera.
TEST_F(GpuTest, HostTargetOfAProbeFallbackFrameHoldsWhatRenderShows) {
  vk::Device& d = ctx->device();
  Scene scene = Scene::demo("courtyard", {16, 1});
  Settings s;
  s.width = 96, s.height = 54;
  s.ssr.fallback = SsrFallback::Probe;
  s.ssr.probeSize = 16;
  s.aovs = AovSet::of({Aov::Beauty});
  const Camera cam = scene.cameras.at(0);
  const Frame ref = Renderer(ctx, s).render(scene, cam);
  Renderer r(ctx, s);
  const std::vector<uint8_t> got =
      recordInto(d, r, scene, cam, VK_FORMAT_R8G8B8A8_UNORM, 96, 54, VK_IMAGE_USAGE_TRANSFER_DST_BIT);
  ASSERT_EQ(got.size(), ref.ldrRgba8.size());
  size_t differ = 0;
  for (size_t i = 0; i < got.size(); i += 4)
    for (int c = 0; c < 3; ++c) differ += got[i + c] != ref.ldrRgba8[i + c];
  EXPECT_EQ(differ, 0u) << "bytes that differ from render()'s";
}
