#include "passes/depth_pyramid_pass.h"

#include <bit>

#include "gloam_spv.h"
#include "graph/executor.h"
#include "shared/gpu_types.h"

namespace gloam {

uint32_t DepthPyramidPass::levelSize(uint32_t size, uint32_t level) {
  uint32_t s = size;
  for (uint32_t i = 0; i <= level; ++i) s = (s + 1) / 2;
  return s;
}

uint32_t DepthPyramidPass::fullChainLevels(uint32_t w, uint32_t h) {
  uint32_t levels = 1;
  while (levelSize(w, levels - 1) > 1 || levelSize(h, levels - 1) > 1) ++levels;
  return levels;
}

uint32_t DepthPyramidPass::baseSize(uint32_t size) {
  return std::bit_ceil(levelSize(size, 0));
}

DepthPyramidPass::Outputs DepthPyramidPass::add(graph::FrameGraph& g, graph::ImageRef depth,
                                                uint32_t w, uint32_t h, uint32_t levels,
                                                bool fullResClosest) {
  Outputs out;
  const uint32_t base = out.closestBase = fullResClosest ? 1 : 0;
  uint32_t srcW = w, srcH = h;
  for (uint32_t l = 0; l < levels; ++l) {
    // Floor (gloam bench --floor, engine/src/bench/floor_bench.cpp, docs/benchmarks.md): per level
    // 2x2 taps of both chains below (the depth at mip 0), both R32F chains stored.
    g.addPass("depth_pyramid/mip" + std::to_string(l), [&](graph::PassBuilder& b) {
      if (l == 0) {
        const uint32_t pw = baseSize(w), ph = baseSize(h);
        out.closest = b.createImage({"frame.pyramid_closest", VK_FORMAT_R32_SFLOAT, pw << base,
                                     ph << base, levels + base});
        out.farthest =
            b.createImage({"frame.pyramid_farthest", VK_FORMAT_R32_SFLOAT, pw, ph, levels});
        b.sampled(0, depth);
        b.sampled(1, depth);
      } else {
        b.sampled(0, out.closest, vk::SubRange::mip(base + l - 1));
        b.sampled(1, out.farthest, vk::SubRange::mip(l - 1));
      }
      b.storage(2, out.closest, vk::Use::StorageWriteCompute, vk::SubRange::mip(base + l));
      b.storage(3, out.farthest, vk::Use::StorageWriteCompute, vk::SubRange::mip(l));
      const bool copy = l == 0 && fullResClosest;  // this dispatch also fills the copy
      if (copy) b.storage(4, out.closest, vk::Use::StorageWriteCompute, vk::SubRange::mip(0));
      const graph::ProgramRef prog = b.program(
          {copy ? "depth_pyramid.full_res" : "depth_pyramid",
           copy ? spv::depth_pyramid_comp_PYRAMID_FULL_RES : spv::depth_pyramid_comp, {},
           sizeof(shared::GpuPyramidPush)});
      const uint32_t dstW = levelSize(w, l), dstH = levelSize(h, l);
      shared::GpuPyramidPush push{};
      // Every source is a single-mip view, so the shader reads its level 0.
      push.src = glm::uvec4(srcW, srcH, 0, l == 0 ? 1 : 0);
      push.dst = glm::uvec4(dstW, dstH, 0, 0);
      graph::dispatch8x8(b, prog, push, dstW, dstH);
      srcW = dstW;
      srcH = dstH;
    });
  }
  return out;
}

}  // namespace gloam
