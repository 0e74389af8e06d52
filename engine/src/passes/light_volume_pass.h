#pragma once
#include "graph/frame_graph.h"

namespace gloam {

// Classic deferred shading's light pass (LightingMode::Volumes, the honest baseline of
// docs/benchmarks.md; bgfx's deferred example works this way): after the shading pass has
// lit every pixel with ambient, emission and the directional lights, each point and spot
// light draws the screen rectangle bounding its range sphere, and every covered pixel within
// its range adds that light's BRDF term (blend ONE, ONE). Cost follows the pixels each
// light's bounds cover, not lights x pixels.
struct LightVolumePass {
  struct Inputs {
    graph::BufferRef camera, lights;
    graph::ImageRef depth, gbuffer0, gbuffer1, gbuffer2;
    graph::ImageRef hdr;  // lit by ShadingPass; the lights are added to it
  };
  struct Settings {
    uint32_t width = 0, height = 0;
    uint32_t directionalCount = 0, lightCount = 0;  // local lights: [directional, light)
  };
  static void add(graph::FrameGraph& g, const Inputs& in, const Settings& s);
};

}  // namespace gloam
