#include "passes/gbuffer_pass.h"

#include "gloam_spv.h"
#include "passes/scene_raster.h"
#include "vk/device.h"

namespace gloam {

vk::SetLayout GBufferPass::frameSetLayout() {
  return {{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_SHADER_STAGE_VERTEX_BIT},
          {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT}};
}

GBufferPass::Layout GBufferPass::layout(GBufferPrecision p) {
  if (p == GBufferPrecision::High)
    return {{kHighGBuffer0Format, kHighGBuffer1Format, kHighGBuffer2Format}, {8, 8, 8}};
  return {{kGBuffer0Format, kGBuffer1Format, kGBuffer2Format}, {4, 4, 4}};
}

GBufferPass GBufferPass::create(vk::Device& device, const SceneFeatures& features,
                                VkFormat hdrFormat, GBufferPrecision precision) {
  const Layout l = layout(precision);
  vk::GraphicsProgramDesc desc = sceneRasterDesc(
      precision == GBufferPrecision::High ? "gbuffer.opaque.high" : "gbuffer.opaque",
      spv::gbuffer_frag, frameSetLayout(), {l.formats[0], l.formats[1], l.formats[2], hdrFormat});
  GBufferPass pass;
  pass.opaque = vk::Program(device, desc);
  if (features.maskDraws > 0) {
    desc.name = precision == GBufferPrecision::High ? "gbuffer.mask.high" : "gbuffer.mask";
    desc.fragmentSpec = {{0, 1}, {1, 1}};
    pass.mask = vk::Program(device, desc);
  }
  return pass;
}

void GBufferPass::record(vk::Device&, VkCommandBuffer cmd, const Inputs& in,
                         const Outputs& out) const {
  auto color = [](const vk::Image& img) {
    VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    a.imageView = img.view();
    a.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    a.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    a.clearValue.color = {{0.0f, 0.0f, 0.0f, 0.0f}};
    return a;
  };
  VkRenderingAttachmentInfo colors[4] = {color(out.gbuffer0), color(out.gbuffer1),
                                         color(out.gbuffer2), color(out.hdr)};
  VkRenderingAttachmentInfo depth = depthAttachment(out.depth);
  const uint32_t w = out.depth.width(), h = out.depth.height();
  beginRendering(cmd, w, h, colors, 4, &depth);
  drawScene(cmd, in.scene, opaque, mask, in.frameSet, w, h);
  vkCmdEndRendering(cmd);
}

VkRenderingAttachmentInfo GBufferPass::depthAttachment(const vk::Image& depth) {
  VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  a.imageView = depth.view();
  a.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  a.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  a.clearValue.depthStencil = {0.0f, 0};  // reversed-Z: 0 is the far plane
  return a;
}

}  // namespace gloam
