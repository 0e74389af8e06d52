#pragma once
#include "vk/program.h"
#include "vk/resources.h"

namespace gloam {

// Compute: per screen tile, the local lights whose bounding sphere meets the tile's
// view-space box (from the depth pyramid's bounds). Tile size is a specialization constant.
struct LightCullingPass {
  struct Inputs {
    VkBuffer camera;
    VkBuffer lights;
    vk::Image& pyramidClosest;
    vk::Image& pyramidFarthest;
  };
  struct Outputs {
    VkBuffer tiles;  // header, counts[tiles], indices[tiles * capacity]
  };
  struct Settings {
    uint32_t tileSize = 16;
    uint32_t capacity = 256;
  };

  static uint32_t pyramidLevelFor(uint32_t tileSize);  // mip whose texels are one tile
  static uint64_t tileBufferBytes(uint32_t w, uint32_t h, const Settings& s);

  static LightCullingPass create(vk::Device& device, uint32_t tileSize, vk::DescriptorPool& pool);
  void bind(vk::Device& device, const Inputs& in, const Outputs& out);
  void record(VkCommandBuffer cmd, const Inputs& in, uint32_t width, uint32_t height,
              uint32_t directionalCount, uint32_t lightCount, const Settings& s) const;

  vk::Program program;
  VkDescriptorSet set = VK_NULL_HANDLE;
};

}  // namespace gloam
