#pragma once
#include "vk/program.h"
#include "vk/resources.h"

namespace gloam {

// Compute: closest and farthest reversed-Z depth per mip (Hi-Z). Mip 0 is half the depth
// buffer (ceil), each further mip half the previous (ceil), so a mip-k texel covers exactly
// the 2^(k+1) x 2^(k+1) pixels below it, odd sizes included. Farthest ignores sky pixels.
struct DepthPyramidPass {
  struct Inputs {
    vk::Image& depth;
  };
  struct Outputs {
    vk::Image& closest;   // R32_SFLOAT, `levels` mips
    vk::Image& farthest;  // R32_SFLOAT, `levels` mips
  };

  // Mips of a full chain down to 1x1 for a w x h depth buffer (at least 1).
  static uint32_t fullChainLevels(uint32_t w, uint32_t h);
  static uint32_t levelSize(uint32_t size, uint32_t level);  // ceil(size / 2^(level+1))

  static DepthPyramidPass create(vk::Device& device);
  void bindImages(vk::Device& device, const Inputs& in, const Outputs& out);
  // Records every level; inserts the barriers between levels itself.
  void record(vk::Device& device, VkCommandBuffer cmd, const Inputs& in, const Outputs& out);

  vk::Program program;
  vk::DescriptorPool pool;
  std::vector<VkDescriptorSet> sets;  // one per level
};

}  // namespace gloam
