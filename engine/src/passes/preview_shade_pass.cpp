#include "passes/preview_shade_pass.h"

#include "gloam_spv.h"
#include "shared/gpu_types.h"
#include "vk/device.h"

namespace gloam {

PreviewShadePass PreviewShadePass::create(vk::Device& device, bool hdr32,
                                          vk::DescriptorPool& pool) {
  vk::ComputeProgramDesc desc;
  desc.name = "preview_shade";
  desc.shader = hdr32 ? spv::preview_shade_comp_HDR32 : spv::preview_shade_comp;
  desc.sets = {{{0, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT},
                {1, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT},
                {2, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT},
                {3, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT}}};
  desc.pushBytes = sizeof(shared::GpuPreviewPush);
  PreviewShadePass pass;
  pass.program = vk::Program(device, desc);
  pass.set = pool.allocate(pass.program.setLayout(0), "preview_shade.set");
  return pass;
}

void PreviewShadePass::bindImages(vk::Device& device, const Inputs& in, const Outputs& out) {
  const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  vk::DescriptorWriter(set)
      .image(0, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.depth.view(), ro)
      .image(1, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.gbuffer0.view(), ro)
      .image(2, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.gbuffer1.view(), ro)
      .image(3, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, out.hdr.view(), VK_IMAGE_LAYOUT_GENERAL)
      .commit(device.handle());
}

void PreviewShadePass::record(VkCommandBuffer cmd, const Inputs&, const Outputs& out,
                              const Settings& s) const {
  shared::GpuPreviewPush push{};
  push.lightDirection = glm::vec4(glm::normalize(s.lightDirection), 0.0f);
  push.lightColor = glm::vec4(s.lightColor, 0.0f);
  push.ambient = glm::vec4(s.ambient, 0.0f);
  push.extent = glm::uvec4(out.hdr.width(), out.hdr.height(), 0, 0);
  program.bind(cmd);
  program.bindSet(cmd, 0, set);
  program.push(cmd, &push, sizeof(push));
  const uint32_t g = GLOAM_PREVIEW_GROUP;
  vkCmdDispatch(cmd, (out.hdr.width() + g - 1) / g, (out.hdr.height() + g - 1) / g, 1);
}

}  // namespace gloam
