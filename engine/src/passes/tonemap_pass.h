#pragma once
#include "vk/program.h"
#include "vk/resources.h"

namespace gloam {

// Compute: exposure + ACES fit + sRGB into an RGBA8 image (shaders/tonemap.comp).
struct TonemapPass {
  static TonemapPass create(vk::Device& device, vk::DescriptorPool& pool);
  void bind(vk::Device& device, vk::Image& hdr, vk::Image& ldr);
  void record(VkCommandBuffer cmd, uint32_t width, uint32_t height, float exposure) const;

  vk::Program program;
  VkDescriptorSet set = VK_NULL_HANDLE;
};

}  // namespace gloam
