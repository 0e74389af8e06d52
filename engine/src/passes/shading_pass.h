#pragma once
#include "graph/frame_graph.h"

namespace gloam {

// Compute: deferred shading of the G-buffer. `tiled` loops over the pixel's tile list,
// otherwise over every light (the untiled deferred baseline). Both variants are
// specialization constants of one shader, so they share every line of lighting code.
struct ShadingPass {
  struct Inputs {
    graph::BufferRef camera, lights;
    graph::BufferRef tiles;  // none in deferred mode (the lights buffer is bound in its place)
    graph::ImageRef depth, gbuffer0, gbuffer1, gbuffer2;
    graph::ImageRef ao;             // the blurred or raw AO, or a 1x1 white image
    graph::ImageRef hdr;            // emissive on entry, lit colour on exit
    graph::ImageRef unusedDiffuse;  // any RGBA16F storage image, bound when no diffuse is written
    graph::ImageRef shadowAtlas;    // the shadow maps (ShadowPass), or any 1x1 sampled image
    graph::ImageRef noise;          // the 4x4 noise tile (contact shadows' jitter)
    graph::ImageRef unusedShadow;   // any R16F storage image, bound when no shadow AOV is written
  };
  struct Settings {
    uint32_t width = 1, height = 1;
    bool tiled = false;
    uint32_t tileSize = 16, capacity = 256;
    bool hdr32 = false;
    // Also write the view-independent part of the lit colour (SSR's diffuse-only option).
    bool writeDiffuse = false;
    uint32_t directionalCount = 0, lightCount = 0;
    uint32_t contactSteps = 0;  // screen-space contact shadows for lights with maps (0: off)
    // Also write the `shadow` AOV (docs/shadows.md): the shadowed lights' visibility.
    bool writeShadow = false;
    bool shadows = false;  // the atlas holds maps (else the lookups are compiled out)
    // Read the lights and the tile lists as uniform texel buffers (FramePlan::texelLightReads),
    // else as storage buffers. Both are bound either way; a specialization constant picks.
    bool texelReads = false;
    // Tiled: shade the tiles that list a light and the empty ones in two indirect dispatches,
    // the second without the light loop (FramePlan::shadingTileClasses).
    bool tileClasses = false;
    // Tiled with shadows: spot/point lights may have maps (FramePlan::shadowLocalLights > 0).
    // They are evaluated, with their shadows, in a loop over GpuCamera::shadowedLocal, and the
    // tile lists skip them without any shadow lookup.
    bool shadowedLocal = false;
  };
  struct Outputs {
    graph::ImageRef diffuse;  // writeDiffuse, else empty
    graph::ImageRef shadow;   // writeShadow: "frame.shadow", R16F, else empty
  };
  static Outputs add(graph::FrameGraph& g, const Inputs& in, const Settings& s);
  // Words of the tile classes' buffer (shaders/shading_classify.comp) for a w x h image: the
  // two dispatches' arguments, then a word per tile and class. planFrame checks them against
  // the texel-buffer limit; add() allocates them.
  static uint64_t tileClassWords(uint32_t w, uint32_t h, uint32_t tileSize);
};

}  // namespace gloam
