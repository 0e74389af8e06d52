// A NaN in one depth texel must stay local through SsaoPass and SsaoBlurPass: no NaN in
// either output, and pixels farther than the blur footprint plus the rays' reach are
// unchanged. The passes are run directly on uploaded inputs (the renderer would never
// produce a NaN depth itself).
#include <cmath>
#include <cstring>

#include <glm/gtc/packing.hpp>

#include "gpu_fixture.h"
#include "passes/ssao_pass.h"
#include "shared/depth.h"
#include "shared/gpu_types.h"
#include "shared/octahedral.h"
#include "vk/device.h"

using namespace gloam;
using gloam::test::GpuTest;

namespace {

constexpr uint32_t kW = 48, kH = 27;

std::vector<float> runSsao(vk::Device& device, const std::vector<float>& depth) {
  const VkImageUsageFlags in = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  vk::Image depthImg(device, {"test.depth", VK_FORMAT_D32_SFLOAT, kW, kH, 1,
                              in | VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT});
  vk::Image normals(device, {"test.normals", VK_FORMAT_R16G16_SNORM, kW, kH, 1, in});
  vk::Image noise(device, {"test.noise", VK_FORMAT_R8G8B8A8_UNORM, 4, 4, 1, in});
  const VkImageUsageFlags out =
      VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  vk::Image aoRaw(device, {"test.ao_raw", VK_FORMAT_R16_SFLOAT, kW, kH, 1, out});
  vk::Image ao(device, {"test.ao", VK_FORMAT_R16_SFLOAT, kW, kH, 1, out});

  // A plane facing the camera, normals +Z, camera at the origin looking down -Z.
  Camera cam;
  cam.zNear = 0.1f;
  shared::GpuCamera c{};
  c.view = cam.view();
  c.proj = cam.projection(float(kW) / kH);
  c.viewProj = c.proj * c.view;
  c.invViewProj = glm::inverse(c.viewProj);
  c.depthParams = glm::vec4(cam.zNear, cam.zFar, 0, 0);
  c.viewport = glm::vec4(kW, kH, 1.0f / kW, 1.0f / kH);
  vk::Buffer camera(device, "test.camera", sizeof(c), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true);
  std::memcpy(camera.mapped(), &c, sizeof(c));

  const size_t n = size_t(kW) * kH;
  vk::Buffer upload(device, "test.upload", n * 8 + 64, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  char* up = static_cast<char*>(upload.mapped());
  std::memcpy(up, depth.data(), n * 4);
  std::vector<int16_t> nrm(n * 2);
  const glm::vec2 e = shared::octEncode({0, 0, 1});
  for (size_t i = 0; i < n; ++i) {
    nrm[i * 2] = int16_t(std::lround(e.x * 32767));
    nrm[i * 2 + 1] = int16_t(std::lround(e.y * 32767));
  }
  std::memcpy(up + n * 4, nrm.data(), n * 4);
  const auto tile = SsaoPass::noiseTile();
  std::memcpy(up + n * 8, tile.data(), 64);
  vk::Buffer readback(device, "test.readback", n * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);

  SsaoSettings s;
  s.rays = 8;
  s.radius = s.range = 0.3f;
  vk::DescriptorPool pool(device, "test.pool", 4);
  SsaoPass pass = SsaoPass::create(device, s, pool);
  pass.bind(device, {camera.handle(), depthImg, normals, noise}, {aoRaw, ao});
  device.submitAndWait(
      [&](VkCommandBuffer cmd) {
        vk::BarrierBatch b;
        for (vk::Image* img : {&depthImg, &normals, &noise}) img->use(b, vk::Use::TransferDst);
        b.flush(cmd);
        auto copy = [&](vk::Image& img, VkDeviceSize offset, uint32_t w, uint32_t h) {
          VkBufferImageCopy r{};
          r.bufferOffset = offset;
          r.imageSubresource = {img.aspect(), 0, 0, 1};
          r.imageExtent = {w, h, 1};
          vkCmdCopyBufferToImage(cmd, upload.handle(), img.handle(),
                                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &r);
        };
        copy(depthImg, 0, kW, kH);
        copy(normals, n * 4, kW, kH);
        copy(noise, n * 8, 4, 4);
        for (vk::Image* img : {&depthImg, &normals, &noise}) img->use(b, vk::Use::SampledCompute);
        aoRaw.use(b, vk::Use::StorageWriteCompute);
        b.flush(cmd);
        pass.recordAo(cmd, kW, kH, s);
        aoRaw.use(b, vk::Use::SampledCompute);
        ao.use(b, vk::Use::StorageWriteCompute);
        b.flush(cmd);
        pass.recordBlur(cmd, kW, kH, s);
        aoRaw.use(b, vk::Use::TransferSrc);
        ao.use(b, vk::Use::TransferSrc);
        b.flush(cmd);
        VkBufferImageCopy r{};
        r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        r.imageExtent = {kW, kH, 1};
        vkCmdCopyImageToBuffer(cmd, aoRaw.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               readback.handle(), 1, &r);
        r.bufferOffset = n * 2;
        vkCmdCopyImageToBuffer(cmd, ao.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               readback.handle(), 1, &r);
        b.addBuffer(readback.handle(), VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                    VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
        b.flush(cmd);
      },
      "ssao nan test");
  std::vector<float> result(n * 2);
  const uint16_t* h = static_cast<const uint16_t*>(readback.mapped());
  for (size_t i = 0; i < n * 2; ++i) result[i] = glm::unpackHalf1x16(h[i]);
  return result;
}

}  // namespace

TEST_F(GpuTest, NanDepthTexelStaysLocalThroughSsaoAndBlur) {
  // Reversed-Z depth of a plane 3 m away, with a step (a 1 m nearer block) on the left so
  // the AO is not trivially 1 everywhere.
  std::vector<float> depth(size_t(kW) * kH);
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) depth[y * kW + x] = 0.1f / (x < kW / 3 ? 2.0f : 3.0f);
  const std::vector<float> clean = runSsao(ctx->device(), depth);
  const uint32_t nx = kW / 2, ny = kH / 2;
  depth[ny * kW + nx] = NAN;
  const std::vector<float> dirty = runSsao(ctx->device(), depth);
  const size_t n = size_t(kW) * kH;
  size_t changedFar = 0;
  for (size_t i = 0; i < 2 * n; ++i) {
    ASSERT_TRUE(std::isfinite(dirty[i]))
        << "NaN escaped at " << (i % n) << " (image " << i / n << ")";
    const int x = int(i % n % kW), y = int(i % n / kW);
    const bool far = std::abs(x - int(nx)) > 12 || std::abs(y - int(ny)) > 12;
    if (far && dirty[i] != clean[i]) ++changedFar;
  }
  EXPECT_EQ(changedFar, 0u) << "the NaN texel changed pixels far from it";
}
