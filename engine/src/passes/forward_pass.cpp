#include "passes/forward_pass.h"

#include "gloam_spv.h"
#include "passes/gbuffer_pass.h"
#include "passes/scene_raster.h"

namespace gloam {

vk::SetLayout ForwardPass::frameSetLayout() {
  const VkShaderStageFlags both = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  return {{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, both},
          {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT},
          {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT}};
}

ForwardPass ForwardPass::create(vk::Device& device, const SceneFeatures& features,
                                VkFormat hdrFormat, bool matchCompactGBuffer) {
  const uint32_t match = matchCompactGBuffer ? 1u : 0u;
  vk::GraphicsProgramDesc desc =
      sceneRasterDesc("forward.opaque", spv::forward_frag, frameSetLayout(), {hdrFormat});
  desc.fragmentSpec = {{0, 0}, {1, match}};
  ForwardPass pass;
  pass.opaque = vk::Program(device, desc);
  if (features.maskDraws > 0) {
    desc.name = "forward.mask";
    desc.fragmentSpec = {{0, 1}, {1, match}};
    pass.mask = vk::Program(device, desc);
  }
  return pass;
}

void ForwardPass::record(VkCommandBuffer cmd, const Inputs& in, const Outputs& out,
                         glm::vec3 sky) const {
  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color.imageView = out.hdr.view();
  color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  color.clearValue.color = {{sky.r, sky.g, sky.b, 1.0f}};
  VkRenderingAttachmentInfo depth = GBufferPass::depthAttachment(out.depth);
  const uint32_t w = out.depth.width(), h = out.depth.height();
  beginRendering(cmd, w, h, &color, 1, &depth);
  drawScene(cmd, in.scene, opaque, mask, in.frameSet, w, h);
  vkCmdEndRendering(cmd);
}

}  // namespace gloam
