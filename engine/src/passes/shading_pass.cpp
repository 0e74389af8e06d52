#include "passes/shading_pass.h"

#include "gloam_spv.h"
#include "shared/gpu_types.h"
#include "vk/device.h"

namespace gloam {

ShadingPass ShadingPass::create(vk::Device& device, bool tiled, uint32_t tileSize, bool hdr32,
                                bool writeDiffuse, vk::DescriptorPool& pool) {
  vk::ComputeProgramDesc desc;
  desc.name = tiled ? "shading.tiled" : "shading.deferred";
  desc.shader = hdr32 ? spv::shading_comp_HDR32 : spv::shading_comp;
  const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
  desc.sets = {{{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cs},
                {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
                {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
                {3, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, cs},
                {4, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, cs},
                {5, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, cs},
                {6, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, cs},
                {7, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, cs},
                {8, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs},
                {9, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs}}};
  desc.pushBytes = sizeof(shared::GpuShadingPush);
  desc.spec = {{0, tileSize}, {1, tiled ? 1u : 0u}, {2, writeDiffuse ? 1u : 0u}};
  ShadingPass pass;
  pass.program = vk::Program(device, desc);
  pass.set = pool.allocate(pass.program.setLayout(0), desc.name + ".set");
  pass.tileSize = tileSize;
  return pass;
}

void ShadingPass::bind(vk::Device& device, const Inputs& in, const Outputs& out) {
  const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  vk::DescriptorWriter(set)
      .buffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, in.camera)
      .buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, in.lights)
      .buffer(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, in.tiles)
      .image(3, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.depth.view(), ro)
      .image(4, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.gbuffer0.view(), ro)
      .image(5, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.gbuffer1.view(), ro)
      .image(6, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.gbuffer2.view(), ro)
      .image(7, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.ao.view(), ro)
      .image(8, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, out.hdr.view(), VK_IMAGE_LAYOUT_GENERAL)
      .image(9, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, out.diffuse.view(), VK_IMAGE_LAYOUT_GENERAL)
      .commit(device.handle());
}

void ShadingPass::record(VkCommandBuffer cmd, uint32_t width, uint32_t height,
                         uint32_t directionalCount, uint32_t lightCount, uint32_t capacity) const {
  shared::GpuShadingPush push{};
  push.extent = glm::uvec4(width, height, (width + tileSize - 1) / tileSize,
                           (height + tileSize - 1) / tileSize);
  push.lights = glm::uvec4(directionalCount, lightCount, capacity, 0);
  program.bind(cmd);
  program.bindSet(cmd, 0, set);
  program.push(cmd, &push, sizeof(push));
  vkCmdDispatch(cmd, (width + 7) / 8, (height + 7) / 8, 1);
}

}  // namespace gloam
