#include "passes/light_culling_pass.h"

#include "gloam_spv.h"
#include "passes/depth_pyramid_pass.h"
#include "shared/gpu_types.h"
#include "vk/device.h"

namespace gloam {

uint32_t LightCullingPass::pyramidLevelFor(uint32_t tileSize) {
  uint32_t level = 0;
  while ((2u << level) < tileSize) ++level;
  return level;  // 8 -> 2, 16 -> 3, 32 -> 4
}

uint64_t LightCullingPass::tileBufferBytes(uint32_t w, uint32_t h, const Settings& s) {
  const uint64_t tiles =
      uint64_t((w + s.tileSize - 1) / s.tileSize) * ((h + s.tileSize - 1) / s.tileSize);
  return 4ull * (GLOAM_TILE_HEADER_UINTS + tiles + tiles * s.capacity);
}

LightCullingPass LightCullingPass::create(vk::Device& device, uint32_t tileSize,
                                          vk::DescriptorPool& pool) {
  vk::ComputeProgramDesc desc;
  desc.name = "light_culling.tile" + std::to_string(tileSize);
  desc.shader = spv::light_culling_comp;
  desc.sets = {{{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                {3, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT},
                {4, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT}}};
  desc.pushBytes = sizeof(shared::GpuCullPush);
  desc.spec = {{0, tileSize}};
  LightCullingPass pass;
  pass.program = vk::Program(device, desc);
  pass.set = pool.allocate(pass.program.setLayout(0), "light_culling.set");
  return pass;
}

void LightCullingPass::bind(vk::Device& device, const Inputs& in, const Outputs& out) {
  const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  vk::DescriptorWriter(set)
      .buffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, in.camera)
      .buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, in.lights)
      .buffer(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, out.tiles)
      .image(3, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.pyramidClosest.view(), ro)
      .image(4, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.pyramidFarthest.view(), ro)
      .commit(device.handle());
}

void LightCullingPass::record(VkCommandBuffer cmd, const Inputs& in, uint32_t width,
                              uint32_t height, uint32_t directionalCount, uint32_t lightCount,
                              const Settings& s) const {
  const uint32_t tx = (width + s.tileSize - 1) / s.tileSize;
  const uint32_t ty = (height + s.tileSize - 1) / s.tileSize;
  uint32_t level = pyramidLevelFor(s.tileSize);
  uint32_t wholeImage = 0;
  if (level >= in.pyramidClosest.mipLevels()) {
    // The image is smaller than one pyramid texel per tile: the last (1x1) mip bounds it.
    level = in.pyramidClosest.mipLevels() - 1;
    wholeImage = 1;
  }
  shared::GpuCullPush push{};
  push.extent = glm::uvec4(width, height, tx, ty);
  push.lights = glm::uvec4(directionalCount, lightCount, s.capacity, level);
  push.pyramid = glm::uvec4(DepthPyramidPass::levelSize(width, level),
                            DepthPyramidPass::levelSize(height, level), wholeImage, 0);
  program.bind(cmd);
  program.bindSet(cmd, 0, set);
  program.push(cmd, &push, sizeof(push));
  vkCmdDispatch(cmd, tx, ty, 1);
}

}  // namespace gloam
