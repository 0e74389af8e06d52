#include "passes/tonemap_pass.h"

#include "gloam_spv.h"
#include "shared/gpu_types.h"
#include "vk/device.h"

namespace gloam {

TonemapPass TonemapPass::create(vk::Device& device, vk::DescriptorPool& pool) {
  vk::ComputeProgramDesc desc;
  desc.name = "tonemap";
  desc.shader = spv::tonemap_comp;
  desc.sets = {{{0, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT},
                {1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT}}};
  desc.pushBytes = sizeof(shared::GpuTonemapPush);
  TonemapPass pass;
  pass.program = vk::Program(device, desc);
  pass.set = pool.allocate(pass.program.setLayout(0), "tonemap.set");
  return pass;
}

void TonemapPass::bind(vk::Device& device, vk::Image& hdr, vk::Image& ldr) {
  vk::DescriptorWriter(set)
      .image(0, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, hdr.view(),
             VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL)
      .image(1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, ldr.view(), VK_IMAGE_LAYOUT_GENERAL)
      .commit(device.handle());
}

void TonemapPass::record(VkCommandBuffer cmd, uint32_t width, uint32_t height,
                         float exposure) const {
  shared::GpuTonemapPush push{};
  push.params = glm::vec4(exposure, 0, 0, 0);
  push.extent = glm::uvec4(width, height, 0, 0);
  program.bind(cmd);
  program.bindSet(cmd, 0, set);
  program.push(cmd, &push, sizeof(push));
  vkCmdDispatch(cmd, (width + 7) / 8, (height + 7) / 8, 1);
}

}  // namespace gloam
