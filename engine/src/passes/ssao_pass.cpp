#include "passes/ssao_pass.h"

#include <cmath>

#include "gloam_spv.h"
#include "shared/gpu_types.h"
#include "vk/device.h"

namespace gloam {

std::array<uint8_t, 64> SsaoPass::noiseTile() {
  static constexpr uint8_t kBayer[16] = {0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5};
  std::array<uint8_t, 64> t{};
  for (uint32_t i = 0; i < 16; ++i) {
    const double rotation = (kBayer[i] + 0.5) / 16.0;
    const double offset = std::fmod(0.5 + i * 0.6180339887498949, 1.0) * 0.9 + 0.05;
    t[i * 4 + 0] = uint8_t(std::lround(rotation * 255.0));
    t[i * 4 + 1] = uint8_t(std::lround(offset * 255.0));
    t[i * 4 + 2] = 0;
    t[i * 4 + 3] = 255;
  }
  return t;
}

SsaoPass SsaoPass::create(vk::Device& device, const SsaoSettings& s, vk::DescriptorPool& pool) {
  const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
  vk::ComputeProgramDesc desc;
  desc.name = "ssao." + std::to_string(s.rays) + "x" + std::to_string(s.steps);
  desc.shader = spv::ssao_comp;
  desc.sets = {{{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cs},
                {1, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, cs},
                {2, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, cs},
                {3, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, cs},
                {4, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs}}};
  desc.pushBytes = sizeof(shared::GpuSsaoPush);
  desc.spec = {{0, s.rays}, {1, s.steps}, {2, s.noise ? 1u : 0u}, {3, s.rangeCheck ? 1u : 0u}};
  SsaoPass pass;
  pass.ao = vk::Program(device, desc);
  pass.aoSet = pool.allocate(pass.ao.setLayout(0), "ssao.set");
  if (s.blur) {
    desc.name = "ssao_blur";
    desc.shader = spv::ssao_blur_comp;
    desc.spec = {{0, s.blurNormals ? 1u : 0u}};
    pass.blur = vk::Program(device, desc);
    pass.blurSet = pool.allocate(pass.blur.setLayout(0), "ssao_blur.set");
  }
  return pass;
}

void SsaoPass::bind(vk::Device& device, const Inputs& in, const Outputs& out) {
  const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  vk::DescriptorWriter(aoSet)
      .buffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, in.camera)
      .image(1, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.depth.view(), ro)
      .image(2, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.gbuffer1.view(), ro)
      .image(3, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.noise.view(), ro)
      .image(4, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, out.aoRaw.view(), VK_IMAGE_LAYOUT_GENERAL)
      .commit(device.handle());
  if (blur)
    vk::DescriptorWriter(blurSet)
        .buffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, in.camera)
        .image(1, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.depth.view(), ro)
        .image(2, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.gbuffer1.view(), ro)
        .image(3, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, out.aoRaw.view(), ro)
        .image(4, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, out.ao.view(), VK_IMAGE_LAYOUT_GENERAL)
        .commit(device.handle());
}

namespace {
shared::GpuSsaoPush push(uint32_t w, uint32_t h, const SsaoSettings& s) {
  shared::GpuSsaoPush p{};
  p.params = glm::vec4(s.radius, s.range, s.bias, 0.0f);
  p.extent = glm::uvec4(w, h, 0, 0);
  return p;
}
}  // namespace

void SsaoPass::recordAo(VkCommandBuffer cmd, uint32_t w, uint32_t h, const SsaoSettings& s) const {
  shared::GpuSsaoPush p = push(w, h, s);
  ao.bind(cmd);
  ao.bindSet(cmd, 0, aoSet);
  ao.push(cmd, &p, sizeof(p));
  vkCmdDispatch(cmd, (w + 7) / 8, (h + 7) / 8, 1);
}

void SsaoPass::recordBlur(VkCommandBuffer cmd, uint32_t w, uint32_t h,
                          const SsaoSettings& s) const {
  shared::GpuSsaoPush p = push(w, h, s);
  blur.bind(cmd);
  blur.bindSet(cmd, 0, blurSet);
  blur.push(cmd, &p, sizeof(p));
  vkCmdDispatch(cmd, (w + 7) / 8, (h + 7) / 8, 1);
}

}  // namespace gloam
