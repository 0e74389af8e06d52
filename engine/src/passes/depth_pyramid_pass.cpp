#include "passes/depth_pyramid_pass.h"

#include "gloam_spv.h"
#include "shared/gpu_types.h"
#include "vk/device.h"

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

DepthPyramidPass DepthPyramidPass::create(vk::Device& device) {
  vk::ComputeProgramDesc desc;
  desc.name = "depth_pyramid";
  desc.shader = spv::depth_pyramid_comp;
  desc.sets = {{{0, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT},
                {1, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT},
                {2, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT},
                {3, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT}}};
  desc.pushBytes = sizeof(shared::GpuPyramidPush);
  DepthPyramidPass pass;
  pass.program = vk::Program(device, desc);
  return pass;
}

void DepthPyramidPass::bindImages(vk::Device& device, const Inputs& in, const Outputs& out) {
  const uint32_t levels = out.closest.mipLevels();
  pool = vk::DescriptorPool(device, "depth_pyramid.pool", levels);
  sets.clear();
  for (uint32_t l = 0; l < levels; ++l) {
    VkDescriptorSet set =
        pool.allocate(program.setLayout(0), "depth_pyramid.set.mip" + std::to_string(l));
    const bool fromDepth = l == 0;
    const VkImageLayout srcLayout =
        fromDepth ? VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL : VK_IMAGE_LAYOUT_GENERAL;
    vk::DescriptorWriter(set)
        .image(0, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE,
               fromDepth ? in.depth.view() : out.closest.view(), srcLayout)
        .image(1, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE,
               fromDepth ? in.depth.view() : out.farthest.view(), srcLayout)
        .image(2, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, out.closest.mipView(l), VK_IMAGE_LAYOUT_GENERAL)
        .image(3, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, out.farthest.mipView(l),
               VK_IMAGE_LAYOUT_GENERAL)
        .commit(device.handle());
    sets.push_back(set);
  }
}

void DepthPyramidPass::record(vk::Device&, VkCommandBuffer cmd, const Inputs& in,
                              const Outputs& out) {
  vk::BarrierBatch barriers;
  in.depth.use(barriers, vk::Use::SampledCompute);
  program.bind(cmd);
  uint32_t srcW = in.depth.width(), srcH = in.depth.height();
  for (uint32_t l = 0; l < uint32_t(sets.size()); ++l) {
    // Each level reads the one before: the whole chain is one image, so every dispatch
    // waits for the previous one's writes (and reads) before writing.
    out.closest.use(barriers, vk::Use::SampledStorageCompute);
    out.farthest.use(barriers, vk::Use::SampledStorageCompute);
    barriers.flush(cmd);
    const uint32_t dstW = levelSize(in.depth.width(), l), dstH = levelSize(in.depth.height(), l);
    shared::GpuPyramidPush push{};
    push.src = glm::uvec4(srcW, srcH, l == 0 ? 0 : l - 1, l == 0 ? 1 : 0);
    push.dst = glm::uvec4(dstW, dstH, 0, 0);
    program.bindSet(cmd, 0, sets[l]);
    program.push(cmd, &push, sizeof(push));
    vkCmdDispatch(cmd, (dstW + 7) / 8, (dstH + 7) / 8, 1);
    srcW = dstW;
    srcH = dstH;
  }
}

}  // namespace gloam
