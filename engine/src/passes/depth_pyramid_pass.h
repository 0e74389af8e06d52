#pragma once
#include "graph/frame_graph.h"

namespace gloam {

// Compute: closest and farthest reversed-Z depth per mip (Hi-Z). Mip 0 is half the depth
// buffer (ceil), each further mip half the previous (ceil), so a mip-k texel covers exactly
// the 2^(k+1) x 2^(k+1) pixels below it, odd sizes included. Farthest ignores sky pixels.
// One graph pass per mip ("depth_pyramid/mipK"): each reads the mip before it, so the graph
// puts a per-mip barrier between them.
// With `fullResClosest` the closest chain's image gets one more mip below the pyramid: mip 0
// a copy of the depth buffer (written by the first level's dispatch from the texels it reads),
// mip k + 1 the pyramid's level k, at twice the base size. The Hi-Z march then reads one image
// at every level (one fetch per iteration, docs/ssr.md); other readers bind the chain from
// `closestBase` on and see the same mips as without it.
struct DepthPyramidPass {
  struct Outputs {
    graph::ImageRef closest;   // R32_SFLOAT, `levels` mips (+1 below with fullResClosest)
    graph::ImageRef farthest;  // R32_SFLOAT, `levels` mips
    uint32_t closestBase = 0;  // the mip of `closest` that is the pyramid's level 0
  };
  // The closest chain as a reader of the pyramid's levels binds it (`base`: closestBase).
  static graph::SubRange closestLevels(uint32_t base) { return {base, vk::kAll, 0, vk::kAll}; }

  // Mips of a full chain down to 1x1 for a w x h depth buffer (at least 1).
  static uint32_t fullChainLevels(uint32_t w, uint32_t h);
  static uint32_t levelSize(uint32_t size, uint32_t level);  // ceil(size / 2^(level+1))
  // The images' base size: a power of two, because Vulkan mips halve with floor and the
  // pyramid with ceil; a power-of-two base keeps every Vulkan mip at least as large.
  static uint32_t baseSize(uint32_t size);

  // The full-resolution closest image's size per axis (2 x baseSize: at least `size`).
  static uint32_t fullResSize(uint32_t size) { return 2 * baseSize(size); }

  // `depth` is w x h; `levels` <= fullChainLevels(w, h).
  static Outputs add(graph::FrameGraph& g, graph::ImageRef depth, uint32_t w, uint32_t h,
                     uint32_t levels, bool fullResClosest = false);
};

}  // namespace gloam
