#pragma once
#include "gloam/settings.hpp"
#include "vk/program.h"
#include "vk/resources.h"

namespace gloam {

// Compute: one AOV visualised into the RGBA8 LDR image in place of the tonemap
// (Settings::view; shaders/debug_view.comp, mappings in shaders/shared/debug_view.h).
struct DebugViewPass {
  struct Inputs {
    vk::Image& source;  // the image the view reads (G-buffer image, AO, reflection, emissive)
    vk::Image& depth;   // sky mask and the depth view
    VkBuffer tiles;     // tile light lists, or any storage buffer when `tiled` is false
  };
  struct Outputs {
    vk::Image& ldr;
  };
  struct Params {
    View view = View::Beauty;
    float exposure = 1.0f;
    float zNear = 0.05f, zFar = 0.0f;
    bool tiled = false;  // the tile lists are bound
    uint32_t tileSize = 16, tilesX = 1, capacity = 1;
    uint32_t fullScale = 1;  // lights at which the heat map reaches red
  };

  static DebugViewPass create(vk::Device& device, vk::DescriptorPool& pool);
  void bind(vk::Device& device, const Inputs& in, const Outputs& out);
  void record(VkCommandBuffer cmd, uint32_t width, uint32_t height, const Params& p) const;

  vk::Program program;
  VkDescriptorSet set = VK_NULL_HANDLE;
};

}  // namespace gloam
