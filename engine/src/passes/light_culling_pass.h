#pragma once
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
  };
  struct Settings {
    uint32_t width = 1, height = 1;
    uint32_t tileSize = 16;
    uint32_t capacity = 256;
    uint32_t directionalCount = 0, lightCount = 0;
  };

  static uint32_t pyramidLevelFor(uint32_t tileSize);  // mip whose texels are one tile
  static uint64_t tileBufferBytes(uint32_t w, uint32_t h, uint32_t tileSize, uint32_t capacity);

  // Returns the tile lists: header, counts[tiles], indices[tiles * capacity].
  static graph::BufferRef add(graph::FrameGraph& g, const Inputs& in, const Settings& s);
};

}  // namespace gloam
