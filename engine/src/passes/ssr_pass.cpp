#include "passes/ssr_pass.h"

#include "gloam_spv.h"
#include "shared/gpu_types.h"
#include "vk/device.h"

namespace gloam {

SsrPass SsrPass::create(vk::Device& device, const SsrSettings& s, bool hdr32,
                        vk::DescriptorPool& pool) {
  const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
  const VkDescriptorType img = VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE;
  vk::ComputeProgramDesc desc;
  desc.name = std::string("ssr.") + (s.hiz ? "hiz" : "linear");
  desc.shader = spv::ssr_comp;
  desc.sets = {{{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cs},
                {1, img, cs},
                {2, img, cs},
                {3, img, cs},
                {4, img, cs},
                {5, img, cs},
                {6, img, cs},
                {7, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs},
                {8, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs}}};
  desc.pushBytes = sizeof(shared::GpuSsrPush);
  desc.spec = {{0, s.hiz ? 1u : 0u},
               {1, s.hiz ? s.maxIterations : s.steps},
               {2, s.steps},
               {3, s.recover},
               {4, s.readHits ? 1u : 0u}};
  SsrPass pass;
  pass.trace = vk::Program(device, desc);
  pass.traceSet = pool.allocate(pass.trace.setLayout(0), "ssr.set");
  desc.name = "ssr_composite";
  desc.shader = hdr32 ? spv::ssr_composite_comp_HDR32 : spv::ssr_composite_comp;
  desc.sets = {{{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cs},
                {1, img, cs},
                {2, img, cs},
                {3, img, cs},
                {4, img, cs},
                {5, img, cs},
                {6, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs}}};
  desc.spec = {};
  pass.composite = vk::Program(device, desc);
  pass.compositeSet = pool.allocate(pass.composite.setLayout(0), "ssr_composite.set");
  return pass;
}

void SsrPass::bind(vk::Device& device, const Inputs& in, const Outputs& out) {
  const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  const VkDescriptorType img = VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE;
  vk::DescriptorWriter(traceSet)
      .buffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, in.camera)
      .image(1, img, in.depth.view(), ro)
      .image(2, img, in.gbuffer1.view(), ro)
      .image(3, img, in.gbuffer2.view(), ro)
      .image(4, img, in.reflected.view(), ro)
      .image(5, img, in.pyramidClosest.view(), ro)
      .image(6, img, in.noise.view(), ro)
      .image(7, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, out.reflection.view(), VK_IMAGE_LAYOUT_GENERAL)
      .image(8, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, out.hits.view(), VK_IMAGE_LAYOUT_GENERAL)
      .commit(device.handle());
  vk::DescriptorWriter(compositeSet)
      .buffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, in.camera)
      .image(1, img, in.depth.view(), ro)
      .image(2, img, in.gbuffer0.view(), ro)
      .image(3, img, in.gbuffer1.view(), ro)
      .image(4, img, in.gbuffer2.view(), ro)
      .image(5, img, out.reflection.view(), ro)
      .image(6, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, out.hdr.view(), VK_IMAGE_LAYOUT_GENERAL)
      .commit(device.handle());
}

namespace {
shared::GpuSsrPush push(uint32_t w, uint32_t h, uint32_t mips, const SsrSettings& s) {
  shared::GpuSsrPush p{};
  p.params = glm::vec4(s.maxDistance, s.thickness, s.roughnessCutoff, 0.0f);
  p.extent = glm::uvec4(w, h, mips, 0);
  return p;
}
}  // namespace

void SsrPass::recordTrace(VkCommandBuffer cmd, uint32_t w, uint32_t h, uint32_t mips,
                          const SsrSettings& s) const {
  const shared::GpuSsrPush p = push(w, h, mips, s);
  trace.bind(cmd);
  trace.bindSet(cmd, 0, traceSet);
  trace.push(cmd, &p, sizeof(p));
  vkCmdDispatch(cmd, (w + 7) / 8, (h + 7) / 8, 1);
}

void SsrPass::recordComposite(VkCommandBuffer cmd, uint32_t w, uint32_t h,
                              const SsrSettings& s) const {
  const shared::GpuSsrPush p = push(w, h, 0, s);
  composite.bind(cmd);
  composite.bindSet(cmd, 0, compositeSet);
  composite.push(cmd, &p, sizeof(p));
  vkCmdDispatch(cmd, (w + 7) / 8, (h + 7) / 8, 1);
}

}  // namespace gloam
