#include "passes/gbuffer_pass.h"

#include "gloam_spv.h"
#include "shared/gpu_types.h"
#include "vk/device.h"

namespace gloam {

vk::SetLayout GBufferPass::frameSetLayout() {
  return {{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_SHADER_STAGE_VERTEX_BIT},
          {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT}};
}

GBufferPass GBufferPass::create(vk::Device& device, const SceneFeatures& features,
                                VkFormat hdrFormat) {
  vk::GraphicsProgramDesc desc;
  desc.name = "gbuffer.opaque";
  desc.vertex = spv::gbuffer_vert;
  desc.fragment = spv::gbuffer_frag;
  desc.sets = {frameSetLayout(),
               {{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT}}};
  desc.pushBytes = sizeof(shared::GpuDrawPush);
  desc.vertexLayout.bindings = {{0, sizeof(shared::GpuVertex), VK_VERTEX_INPUT_RATE_VERTEX}};
  desc.vertexLayout.attributes = {
      {0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(shared::GpuVertex, positionU)},
      {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(shared::GpuVertex, normalV)},
      {2, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(shared::GpuVertex, tangent)}};
  desc.colorFormats = {kGBuffer0Format, kGBuffer1Format, kGBuffer2Format, hdrFormat};
  desc.depthFormat = kDepthFormat;
  desc.fragmentSpec = {{0, 0}};
  GBufferPass pass;
  pass.opaque = vk::Program(device, desc);
  if (features.maskDraws > 0) {
    desc.name = "gbuffer.mask";
    desc.fragmentSpec = {{0, 1}};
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
  VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  depth.imageView = out.depth.view();
  depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  depth.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  depth.clearValue.depthStencil = {0.0f, 0};  // reversed-Z: 0 is the far plane

  const uint32_t w = out.depth.width(), h = out.depth.height();
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {w, h}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 4;
  ri.pColorAttachments = colors;
  ri.pDepthAttachment = &depth;
  vkCmdBeginRendering(cmd, &ri);

  VkViewport vp{0.0f, 0.0f, float(w), float(h), 0.0f, 1.0f};
  VkRect2D scissor{{0, 0}, {w, h}};
  vkCmdSetViewport(cmd, 0, 1, &vp);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
  // World triangles are counter-clockwise from outside; the projection flips y for Vulkan,
  // which keeps them counter-clockwise in framebuffer space.
  vkCmdSetFrontFace(cmd, VK_FRONT_FACE_COUNTER_CLOCKWISE);
  VkDeviceSize offset = 0;
  VkBuffer vb = in.scene.vertices.handle();
  vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
  vkCmdBindIndexBuffer(cmd, in.scene.indices.handle(), 0, VK_INDEX_TYPE_UINT32);

  const vk::Program* bound = nullptr;
  for (const GpuScene::DrawRange& d : in.scene.draws) {
    if (d.alphaMode == AlphaMode::Blend) continue;  // the translucent pass's job
    const vk::Program* program = d.alphaMode == AlphaMode::Mask ? &mask : &opaque;
    if (!*program) continue;  // planFrame did not ask for this variant
    if (program != bound) {
      program->bind(cmd);
      program->bindSet(cmd, 0, in.frameSet);
      bound = program;
    }
    program->bindSet(cmd, 1, in.scene.materialSets[d.material]);
    vkCmdSetCullMode(cmd, d.doubleSided ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT);
    shared::GpuDrawPush push{};
    push.model = d.model;
    glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(d.model)));
    // Rows of the normal matrix (the shader transposes them back).
    for (int r = 0; r < 3; ++r) push.normalMatrix[r] = glm::vec4(nm[0][r], nm[1][r], nm[2][r], 0);
    push.materialIndex = d.material;
    program->push(cmd, &push, sizeof(push));
    vkCmdDrawIndexed(cmd, d.indexCount, 1, d.firstIndex, d.vertexOffset, 0);
  }
  vkCmdEndRendering(cmd);
}

}  // namespace gloam
