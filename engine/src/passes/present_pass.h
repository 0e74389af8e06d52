#pragma once
#include "graph/frame_graph.h"

namespace gloam {

// Raster: the display image into a host's target image of another format order or size
// (shaders/present.frag): decoded to linear light, filtered there when the sizes differ,
// written encoded for UNORM targets or linear for _SRGB ones (the attachment encodes).
struct PresentPass {
  // `target` is an imported host image with a view (its attachment), `unorm` its encoding.
  static void add(graph::FrameGraph& g, graph::ImageRef ldr, graph::ImageRef target, bool unorm);
};

}  // namespace gloam
