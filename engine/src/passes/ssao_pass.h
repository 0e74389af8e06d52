#pragma once
#include <array>
#include <cstdint>

#include "gloam/settings.hpp"
#include "vk/program.h"
#include "vk/resources.h"

namespace gloam {

// Compute: raw AO from depth + normals (shaders/ssao.comp), then the bilateral 4x4 blur
// (shaders/ssao_blur.comp). Rays, steps, noise and the range check are specialization
// constants: each preset is its own pipeline. At half resolution (SSAO_HALF shader variants)
// the raw AO is half size each way and the blur upsamples it.
struct SsaoPass {
  struct Inputs {
    VkBuffer camera;
    vk::Image& depth;
    vk::Image& gbuffer1;
    vk::Image& noise;
    vk::Image* pyramidClosest = nullptr;   // half resolution: mip 0 is the half-size depth
    vk::Image* pyramidFarthest = nullptr;  // half resolution
  };
  struct Outputs {
    vk::Image& aoRaw;  // R16F; half size (ceil) at half resolution
    vk::Image& ao;     // R16F, blurred (unused when the blur is off); full size
  };

  // The 4x4 noise tile, RGBA8: r = rotation of the direction set (x 2 pi), g = start offset
  // of the march in (0, 1). Generated, not random: rotations are the 16 multiples of 1/16
  // placed by a 4x4 Bayer matrix (neighbours differ most), offsets a shifted golden-ratio
  // sequence. Same bytes every run.
  static std::array<uint8_t, 64> noiseTile();

  static SsaoPass create(vk::Device& device, const SsaoSettings& s, vk::DescriptorPool& pool);
  // The raw AO's size for a w x h frame.
  static uint32_t rawSize(uint32_t size, SsaoResolution r);
  void bind(vk::Device& device, const Inputs& in, const Outputs& out);
  void recordAo(VkCommandBuffer cmd, uint32_t w, uint32_t h, const SsaoSettings& s) const;
  void recordBlur(VkCommandBuffer cmd, uint32_t w, uint32_t h, const SsaoSettings& s) const;

  vk::Program ao;
  vk::Program blur;
  VkDescriptorSet aoSet = VK_NULL_HANDLE;
  VkDescriptorSet blurSet = VK_NULL_HANDLE;
  bool half = false;
};

}  // namespace gloam
