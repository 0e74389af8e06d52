// DepthPyramidPass against a CPU reduction of the same depth buffer, at sizes that are
// square, odd, tiny and just over a power of two. Every mip of both pyramids must match
// exactly (min/max of floats is exact).
#include <bit>
#include <cstring>
#include <random>

#include "gpu_fixture.h"
#include "graph_run.h"
#include "passes/depth_pyramid_pass.h"
#include "vk/device.h"

using namespace gloam;
using gloam::test::GpuTest;

namespace {

struct CpuPyramid {
  std::vector<std::vector<float>> closest, farthest;
  std::vector<std::pair<uint32_t, uint32_t>> sizes;
};

// The definition, written independently of the shader: mip k texel covers every depth
// pixel in [x * 2^(k+1), (x + 1) * 2^(k+1)) x [...] that exists.
CpuPyramid reduce(const std::vector<float>& depth, uint32_t w, uint32_t h, uint32_t levels) {
  CpuPyramid p;
  for (uint32_t k = 0; k < levels; ++k) {
    const uint32_t span = 2u << k;
    const uint32_t lw = (w + span - 1) / span, lh = (h + span - 1) / span;
    std::vector<float> c(size_t(lw) * lh, 0.0f), f(size_t(lw) * lh, 2.0f);
    for (uint32_t y = 0; y < h; ++y)
      for (uint32_t x = 0; x < w; ++x) {
        const float d = depth[size_t(y) * w + x];
        float& cc = c[size_t(y / span) * lw + x / span];
        float& ff = f[size_t(y / span) * lw + x / span];
        cc = std::max(cc, d);
        if (d > 0.0f) ff = std::min(ff, d);
      }
    p.closest.push_back(c);
    p.farthest.push_back(f);
    p.sizes.push_back({lw, lh});
  }
  return p;
}

// With `fullRes` the closest chain's mip 0 must equal the depth buffer texel for texel and its
// mip k + 1 the pyramid's level k.
void checkSize(vk::Device& device, uint32_t w, uint32_t h, bool fullRes = false) {
  SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + (fullRes ? " full res" : ""));
  std::mt19937 rng(w * 7919u + h);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> depth(size_t(w) * h);
  for (float& d : depth) d = u(rng) < 0.15f ? 0.0f : u(rng);  // some sky (cleared) pixels
  const uint32_t levels = DepthPyramidPass::fullChainLevels(w, h);
  const CpuPyramid ref = reduce(depth, w, h, levels);
  ASSERT_EQ(ref.sizes.back(), (std::pair<uint32_t, uint32_t>{1, 1}));

  // The depth buffer is an import (uploaded by the graph); the pyramid is the pass's own.
  vk::Image depthImage(device, {"test.depth", VK_FORMAT_D32_SFLOAT, w, h, 1,
                                VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                                    VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT});
  vk::Buffer upload(device, "test.depth_upload", depth.size() * 4, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                    vk::MemoryUsage::Upload);
  std::memcpy(upload.mapped(), depth.data(), depth.size() * 4);
  size_t readBytes = 0;
  std::vector<size_t> offsets;
  for (auto [lw, lh] : ref.sizes) {
    offsets.push_back(readBytes);
    readBytes += size_t(lw) * lh * 4 * 2;
  }
  const size_t copyOffset = readBytes;
  if (fullRes) readBytes += depth.size() * 4;
  vk::Buffer readback(device, "test.pyramid_readback", readBytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      vk::MemoryUsage::Readback);

  graph::FrameGraph g;
  const graph::ImageRef d = g.importImage(depthImage);
  test::addUpload(g, d, g.importBuffer(upload), 0);
  const DepthPyramidPass::Outputs pyr = DepthPyramidPass::add(g, d, w, h, levels, fullRes);
  EXPECT_EQ(pyr.closestBase, fullRes ? 1u : 0u);
  const graph::BufferRef rb = test::importReadback(g, readback);
  if (fullRes) test::addDownload(g, pyr.closest, 0, rb, copyOffset, w, h);
  for (uint32_t k = 0; k < levels; ++k) {
    // The images are the power-of-two base; each mip's first lw x lh texels are the pyramid's.
    const auto [lw, lh] = ref.sizes[k];
    test::addDownload(g, pyr.closest, k + pyr.closestBase, rb, offsets[k], lw, lh);
    test::addDownload(g, pyr.farthest, k, rb, offsets[k] + size_t(lw) * lh * 4, lw, lh);
  }
  test::runGraph(device, std::move(g), "pyramid test");
  readback.invalidate();
  const float* data = static_cast<const float*>(readback.mapped());
  for (uint32_t k = 0; k < levels; ++k) {
    auto [lw, lh] = ref.sizes[k];
    const float* c = data + offsets[k] / 4;
    const float* f = c + size_t(lw) * lh;
    size_t bad = 0;
    for (size_t i = 0; i < size_t(lw) * lh; ++i)
      bad += c[i] != ref.closest[k][i] || f[i] != ref.farthest[k][i];
    EXPECT_EQ(bad, 0u) << "mip " << k << " (" << lw << "x" << lh << ")";
  }
  if (fullRes) {
    const float* c = data + copyOffset / 4;
    size_t bad = 0;
    for (size_t i = 0; i < depth.size(); ++i) bad += c[i] != depth[i];
    EXPECT_EQ(bad, 0u) << "full-resolution mip 0 (" << w << "x" << h << ")";
  }
}

}  // namespace

TEST_F(GpuTest, DepthPyramidMatchesCpuReductionAtOddAndTinySizes) {
  for (auto [w, h] :
       {std::pair{1u, 1u}, {2u, 2u}, {7u, 5u}, {17u, 9u}, {320u, 180u}, {1921u, 1079u}})
    checkSize(ctx->device(), w, h);
}

// The Hi-Z march's closest chain (FramePlan::pyramidFullRes): the same levels one mip up, and
// the depth buffer itself in mip 0, at odd and tiny sizes (a 1x1 image gets a 2x2 base).
TEST_F(GpuTest, FullResolutionClosestChainHoldsTheDepthAndThePyramid) {
  for (auto [w, h] : {std::pair{1u, 1u}, {2u, 2u}, {7u, 5u}, {17u, 9u}, {320u, 180u}})
    checkSize(ctx->device(), w, h, true);
}

TEST(DepthPyramid, LevelSizesAreCeilHalvings) {
  EXPECT_EQ(DepthPyramidPass::levelSize(1921, 0), 961u);
  EXPECT_EQ(DepthPyramidPass::levelSize(1921, 1), 481u);
  EXPECT_EQ(DepthPyramidPass::levelSize(1, 0), 1u);
  EXPECT_EQ(DepthPyramidPass::fullChainLevels(1, 1), 1u);
  EXPECT_EQ(DepthPyramidPass::fullChainLevels(2, 2), 1u);
  EXPECT_EQ(DepthPyramidPass::fullChainLevels(3, 1), 2u);
  EXPECT_EQ(DepthPyramidPass::fullChainLevels(1921, 1079), 11u);
}
