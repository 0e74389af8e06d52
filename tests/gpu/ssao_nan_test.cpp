// A NaN in one depth texel must stay local through SsaoPass and SsaoBlurPass: no NaN in
// either output, and pixels farther than the blur footprint plus the rays' reach are
// unchanged. The passes are run directly on uploaded inputs (the renderer would never
// produce a NaN depth itself).
#include <cmath>
#include <cstring>

#include <glm/gtc/packing.hpp>

#include "gpu_fixture.h"
#include "graph_run.h"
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
  vk::Buffer camera(device, "test.camera", sizeof(c), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                    vk::MemoryUsage::Upload);
  std::memcpy(camera.mapped(), &c, sizeof(c));

  const size_t n = size_t(kW) * kH;
  vk::Buffer upload(device, "test.upload", n * 8 + 64, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                    vk::MemoryUsage::Upload);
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
  vk::Buffer readback(device, "test.readback", n * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      vk::MemoryUsage::Readback);

  SsaoSettings s;
  s.rays = 8;
  s.radius = s.range = 0.3f;
  graph::FrameGraph g;
  const graph::BufferRef staging = g.importBuffer(upload);
  const SsaoPass::Inputs inputs{g.importBuffer(camera),
                                g.importImage(depthImg),
                                g.importImage(normals),
                                g.importImage(noise),
                                {},
                                {}};
  test::addUpload(g, inputs.depth, staging, 0);
  test::addUpload(g, inputs.gbuffer1, staging, n * 4);
  test::addUpload(g, inputs.noise, staging, n * 8);
  const SsaoPass::Settings settings{kW, kH, s};
  const graph::ImageRef aoRaw = SsaoPass::addAo(g, inputs, settings);
  const graph::ImageRef ao = SsaoPass::addBlur(g, inputs, aoRaw, settings);
  const graph::BufferRef rb = test::importReadback(g, readback);
  test::addDownload(g, aoRaw, 0, rb, 0);
  test::addDownload(g, ao, 0, rb, n * 2);
  test::runGraph(device, std::move(g), "ssao nan test");
  readback.invalidate();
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
