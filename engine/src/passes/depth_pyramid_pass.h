#pragma once
#include "graph/frame_graph.h"

namespace gloam {

// Compute: closest and farthest reversed-Z depth per mip (Hi-Z). Mip 0 is half the depth
// buffer (ceil), each further mip half the previous (ceil), so a mip-k texel covers exactly
// the 2^(k+1) x 2^(k+1) pixels below it, odd sizes included. Farthest ignores sky pixels.
// One graph pass per mip ("depth_pyramid/mipK"): each reads the mip before it, so the graph
// puts a per-mip barrier between them.
struct DepthPyramidPass {
  struct Outputs {
    graph::ImageRef closest;   // R32_SFLOAT, `levels` mips
    graph::ImageRef farthest;  // R32_SFLOAT, `levels` mips
  };

  // Mips of a full chain down to 1x1 for a w x h depth buffer (at least 1).
  static uint32_t fullChainLevels(uint32_t w, uint32_t h);
  static uint32_t levelSize(uint32_t size, uint32_t level);  // ceil(size / 2^(level+1))
  // The images' base size: a power of two, because Vulkan mips halve with floor and the
  // pyramid with ceil; a power-of-two base keeps every Vulkan mip at least as large.
  static uint32_t baseSize(uint32_t size);

  // `depth` is w x h; `levels` <= fullChainLevels(w, h).
  static Outputs add(graph::FrameGraph& g, graph::ImageRef depth, uint32_t w, uint32_t h,
                     uint32_t levels);
};

}  // namespace gloam
