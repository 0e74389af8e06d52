#pragma once
#include "graph/frame_graph.h"

namespace gloam {

// Compute: exposure + ACES fit + sRGB into an RGBA8 image (shaders/tonemap.comp).
struct TonemapPass {
  // Returns the LDR image (RGBA8 UNORM holding sRGB-encoded values).
  static graph::ImageRef add(graph::FrameGraph& g, graph::ImageRef hdr, uint32_t width,
                             uint32_t height, float exposure);
};

}  // namespace gloam
