#pragma once
#include "vk/program.h"
#include "vk/resources.h"

namespace gloam {

// Compute: deferred shading of the G-buffer. `tiled` loops over the pixel's tile list,
// otherwise over every light (the untiled deferred baseline). Both variants are
// specialization constants of one shader, so they share every line of lighting code.
struct ShadingPass {
  struct Inputs {
    VkBuffer camera;
    VkBuffer lights;
    VkBuffer tiles;  // may be a dummy buffer in deferred mode
    vk::Image& depth;
    vk::Image& gbuffer0;
    vk::Image& gbuffer1;
    vk::Image& gbuffer2;
    vk::Image& ao;  // 1x1 white until SSAO exists
  };
  struct Outputs {
    vk::Image& hdr;      // emissive on entry, lit colour on exit
    vk::Image& diffuse;  // the lit colour's diffuse part (writeDiffuse), or any RGBA16F image
  };

  // writeDiffuse: also write the view-independent part of the lit colour (SSR's
  // diffuse-only option).
  static ShadingPass create(vk::Device& device, bool tiled, uint32_t tileSize, bool hdr32,
                            bool writeDiffuse, vk::DescriptorPool& pool);
  void bind(vk::Device& device, const Inputs& in, const Outputs& out);
  void record(VkCommandBuffer cmd, uint32_t width, uint32_t height, uint32_t directionalCount,
              uint32_t lightCount, uint32_t capacity) const;

  vk::Program program;
  VkDescriptorSet set = VK_NULL_HANDLE;
  uint32_t tileSize = 16;
};

}  // namespace gloam
