#pragma once
#include "gloam/settings.hpp"
#include "graph/frame_graph.h"

namespace gloam {

// Compute: per screen tile, the local lights whose bounding sphere meets the tile's
// view-space box (from the depth pyramid's bounds). Tile size is a specialization constant.
// Two graph passes: "light_culling/reset" zeroes the list header (overflow counters),
// "light_culling/cull" fills the lists.
struct LightCullingPass {
  struct Inputs {
    graph::BufferRef camera, lights;
    graph::ImageRef pyramidClosest, pyramidFarthest;
    graph::ImageRef depth;  // the full-resolution depth, read by CullingMode::Mask only
    uint32_t pyramidClosestBase = 0;  // DepthPyramidPass::Outputs::closestBase
  };
  struct Settings {
    uint32_t width = 1, height = 1;
    uint32_t tileSize = 16;
    uint32_t capacity = 256;
    uint32_t directionalCount = 0, lightCount = 0;
    CullingMode mode = CullingMode::Bounds;
  };

  static uint32_t pyramidLevelFor(uint32_t tileSize);  // mip whose texels are one tile
  static uint64_t tileBufferBytes(uint32_t w, uint32_t h, uint32_t tileSize, uint32_t capacity,
                                  CullingMode mode = CullingMode::Bounds);

  // Returns the tile lists: header, counts[tiles], indices[tiles * capacity], and with
  // CullingMode::Mask or Boxes each tile's 32-bin depth mask after them, masks[tiles] (read back
  // for tests; shading reads only the counts and indices, at the same offsets in either mode).
  static graph::BufferRef add(graph::FrameGraph& g, const Inputs& in, const Settings& s);
};

}  // namespace gloam
