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

uint32_t SsaoPass::rawSize(uint32_t size, SsaoResolution r) {
  return r == SsaoResolution::Half ? (size + 1) / 2 : size;  // the depth pyramid's mip 0
}

SsaoPass SsaoPass::create(vk::Device& device, const SsaoSettings& s, vk::DescriptorPool& pool) {
  const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
  const bool half = s.resolution == SsaoResolution::Half;
  vk::ComputeProgramDesc desc;
  desc.name = std::string(half ? "ssao.half." : "ssao.") + std::to_string(s.rays) + "x" +
              std::to_string(s.steps);
  desc.shader = half ? spv::ssao_comp_SSAO_HALF : spv::ssao_comp;
  desc.sets = {{{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cs},
                {1, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, cs},
                {2, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, cs},
                {3, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, cs},
                {4, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs}}};
  if (half) {
    desc.sets[0].push_back({5, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, cs});
    desc.sets[0].push_back({6, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, cs});
  }
  desc.pushBytes = sizeof(shared::GpuSsaoPush);
  desc.spec = {{0, s.rays}, {1, s.steps}, {2, s.noise ? 1u : 0u}, {3, s.rangeCheck ? 1u : 0u}};
  SsaoPass pass;
  pass.half = half;
  pass.ao = vk::Program(device, desc);
  pass.aoSet = pool.allocate(pass.ao.setLayout(0), "ssao.set");
  if (half) desc.sets[0].resize(5);
  if (s.blur) {
    desc.name = half ? "ssao_blur.half_upsample" : "ssao_blur";
    desc.shader = half ? spv::ssao_blur_comp_SSAO_HALF : spv::ssao_blur_comp;
    desc.spec = {{0, s.blurNormals ? 1u : 0u}};
    pass.blur = vk::Program(device, desc);
    pass.blurSet = pool.allocate(pass.blur.setLayout(0), "ssao_blur.set");
  }
  return pass;
}

void SsaoPass::bind(vk::Device& device, const Inputs& in, const Outputs& out) {
  const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  vk::DescriptorWriter w(aoSet);
  w.buffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, in.camera)
      .image(1, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.depth.view(), ro)
      .image(2, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.gbuffer1.view(), ro)
      .image(3, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.noise.view(), ro)
      .image(4, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, out.aoRaw.view(), VK_IMAGE_LAYOUT_GENERAL);
  if (half)
    w.image(5, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.pyramidClosest->view(), ro)
        .image(6, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, in.pyramidFarthest->view(), ro);
  w.commit(device.handle());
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
shared::GpuSsaoPush push(uint32_t w, uint32_t h, uint32_t w2, uint32_t h2, const SsaoSettings& s) {
  shared::GpuSsaoPush p{};
  p.params = glm::vec4(s.radius, s.range, s.bias, 0.0f);
  p.extent = glm::uvec4(w, h, w2, h2);
  return p;
}
}  // namespace

void SsaoPass::recordAo(VkCommandBuffer cmd, uint32_t w, uint32_t h, const SsaoSettings& s) const {
  // Half resolution: extent = (AO size, full size); one invocation per half-size texel.
  const uint32_t aw = rawSize(w, s.resolution), ah = rawSize(h, s.resolution);
  shared::GpuSsaoPush p = push(aw, ah, half ? w : 0, half ? h : 0, s);
  ao.bind(cmd);
  ao.bindSet(cmd, 0, aoSet);
  ao.push(cmd, &p, sizeof(p));
  vkCmdDispatch(cmd, (aw + 7) / 8, (ah + 7) / 8, 1);
}

void SsaoPass::recordBlur(VkCommandBuffer cmd, uint32_t w, uint32_t h,
                          const SsaoSettings& s) const {
  shared::GpuSsaoPush p =
      push(w, h, half ? rawSize(w, s.resolution) : 0, half ? rawSize(h, s.resolution) : 0, s);
  blur.bind(cmd);
  blur.bindSet(cmd, 0, blurSet);
  blur.push(cmd, &p, sizeof(p));
  vkCmdDispatch(cmd, (w + 7) / 8, (h + 7) / 8, 1);
}

}  // namespace gloam
