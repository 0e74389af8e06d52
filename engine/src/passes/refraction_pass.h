#pragma once
#include "graph/frame_graph.h"

namespace gloam {

// Compute: the source of screen-space refraction (docs/transmission.md). Level 0 copies the lit
// opaque image (RGB) with each pixel's view distance (A; GLOAM_HDR_MAX for sky) into
// `frame.refraction` (RGBA16F, w x h); each further level halves the previous one (Vulkan's
// floor sizes) through a 4x4 tent filter (weights 1 3 3 1 per axis), so level k is the image
// blurred over about 2^k pixels: what a rough transmitting surface reads, picking the level
// from its lobe's footprint on the surface behind it (the mip chain Filament's screen-space
// refraction samples by roughness). One graph pass per level ("refraction/mipK").
struct RefractionPass {
  struct Inputs {
    graph::BufferRef camera;
    graph::ImageRef hdr;    // the lit opaque image (after reflections)
    graph::ImageRef depth;  // reversed-Z, w x h
  };
  // Levels of the chain for a w x h image when at most `maxLevels` are wanted (>= 1).
  static uint32_t levels(uint32_t w, uint32_t h, uint32_t maxLevels);
  static graph::ImageRef add(graph::FrameGraph& g, const Inputs& in, uint32_t w, uint32_t h,
                             uint32_t levels);
};

}  // namespace gloam
