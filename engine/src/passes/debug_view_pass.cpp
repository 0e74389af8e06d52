#include "passes/debug_view_pass.h"

#include "gloam_spv.h"
#include "shared/debug_view.h"
#include "shared/gpu_types.h"
#include "vk/device.h"

namespace gloam {

// The shader's view numbers are gloam::View's values.
static_assert(GLOAM_VIEW_ALBEDO == uint32_t(View::Albedo));
static_assert(GLOAM_VIEW_NORMAL == uint32_t(View::Normal));
static_assert(GLOAM_VIEW_DEPTH == uint32_t(View::Depth));
static_assert(GLOAM_VIEW_ROUGHNESS == uint32_t(View::Roughness));
static_assert(GLOAM_VIEW_METALLIC == uint32_t(View::Metallic));
static_assert(GLOAM_VIEW_AO == uint32_t(View::Ao));
static_assert(GLOAM_VIEW_AO_RAW == uint32_t(View::AoRaw));
static_assert(GLOAM_VIEW_REFLECTION == uint32_t(View::Reflection));
static_assert(GLOAM_VIEW_REFLECTION_WEIGHT == uint32_t(View::ReflectionWeight));
static_assert(GLOAM_VIEW_LIGHTS == uint32_t(View::Lights));
static_assert(GLOAM_VIEW_EMISSIVE == uint32_t(View::Emissive));
static_assert(uint32_t(View::Count) == 12);

DebugViewPass DebugViewPass::create(vk::Device& device, vk::DescriptorPool& pool) {
  vk::ComputeProgramDesc desc;
  desc.name = "debug_view";
  desc.shader = spv::debug_view_comp;
  desc.sets = {{{0, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT},
                {1, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT},
                {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT},
                {3, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT}}};
  desc.pushBytes = sizeof(shared::GpuViewPush);
  DebugViewPass pass;
  pass.program = vk::Program(device, desc);
  pass.set = pool.allocate(pass.program.setLayout(0), "debug_view.set");
  return pass;
}

void DebugViewPass::bind(vk::Device& device, const Inputs& in, const Outputs& out) {
  vk::DescriptorWriter(set)
      .image(0, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.source.view(),
             VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL)
      .image(1, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.depth.view(),
             VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL)
      .buffer(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, in.tiles)
      .image(3, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, out.ldr.view(), VK_IMAGE_LAYOUT_GENERAL)
      .commit(device.handle());
}

void DebugViewPass::record(VkCommandBuffer cmd, uint32_t width, uint32_t height,
                           const Params& p) const {
  shared::GpuViewPush push{};
  push.extent = glm::uvec4(width, height, uint32_t(p.view), p.tiled ? GLOAM_VIEW_TILES_BIT : 0u);
  push.tiles = glm::uvec4(p.tileSize, p.tilesX, p.capacity, p.fullScale);
  push.params = glm::vec4(p.exposure, p.zNear, p.zFar, shared::viewDepthFar(p.zNear, p.zFar));
  program.bind(cmd);
  program.bindSet(cmd, 0, set);
  program.push(cmd, &push, sizeof(push));
  vkCmdDispatch(cmd, (width + 7) / 8, (height + 7) / 8, 1);
}

}  // namespace gloam
