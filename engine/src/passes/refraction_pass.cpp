#include "passes/refraction_pass.h"

#include <algorithm>

#include "gloam_spv.h"
#include "graph/executor.h"
#include "shared/gpu_types.h"

namespace gloam {

uint32_t RefractionPass::levels(uint32_t w, uint32_t h, uint32_t maxLevels) {
  uint32_t n = 1;
  while (n < maxLevels && (std::max(w, h) >> n) > 0) ++n;
  return n;
}

graph::ImageRef RefractionPass::add(graph::FrameGraph& g, const Inputs& in, uint32_t w, uint32_t h,
                                    uint32_t levels) {
  graph::ImageRef out;
  for (uint32_t l = 0; l < levels; ++l) {
    g.addPass("refraction/mip" + std::to_string(l), [&](graph::PassBuilder& b) {
      if (l == 0) {
        out = b.createImage({"frame.refraction", VK_FORMAT_R16G16B16A16_SFLOAT, w, h, levels});
        b.sampled(1, in.hdr);
      } else {
        b.sampled(1, out, vk::SubRange::mip(l - 1));
      }
      b.uniform(0, in.camera);
      b.sampled(2, in.depth);  // read at level 0 only
      b.storage(3, out, vk::Use::StorageWriteCompute, vk::SubRange::mip(l));
      const graph::ProgramRef prog = b.program(
          {"refraction_mips", spv::refraction_mips_comp, {}, sizeof(shared::GpuPyramidPush)});
      const uint32_t srcW = std::max(1u, w >> (l ? l - 1 : 0)),
                     srcH = std::max(1u, h >> (l ? l - 1 : 0));
      const uint32_t dstW = std::max(1u, w >> l), dstH = std::max(1u, h >> l);
      shared::GpuPyramidPush push{};
      push.src = glm::uvec4(srcW, srcH, 0, l == 0 ? 1 : 0);
      push.dst = glm::uvec4(dstW, dstH, 0, 0);
      graph::dispatch8x8(b, prog, push, dstW, dstH);
    });
  }
  return out;
}

}  // namespace gloam
