#pragma once
#include "gloam/settings.hpp"
#include "graph/frame_graph.h"

namespace gloam {

// Compute: one AOV visualised into the RGBA8 LDR image in place of the tonemap
// (Settings::view; shaders/debug_view.comp, mappings in shaders/shared/debug_view.h).
struct DebugViewPass {
  struct Inputs {
    graph::ImageRef source;   // the image the view reads (G-buffer image, AO, reflection,
                              // emissive, the shadow atlas)
    graph::ImageRef depth;    // sky mask and the depth view (any image for the shadow-map view)
    graph::BufferRef tiles;   // tile light lists, or any storage buffer when `tiled` is false
    graph::BufferRef camera;  // the cascades view's split distances and matrices
  };
  struct Params {
    uint32_t width = 1, height = 1;
    View view = View::Beauty;
    float exposure = 1.0f;
    float zNear = 0.05f, zFar = 0.0f;
    bool ortho = false;  // orthographic camera: depth is linear in view distance
    bool tiled = false;  // the tile lists are bound
    uint32_t tileSize = 16, tilesX = 1, capacity = 1;
    uint32_t fullScale = 1;      // lights (history view: frames) at which the heat map reaches red
    bool ageInRed = false;       // history view: the source is SSR's age image (age in R)
    uint32_t cascades = 0;       // shadow views: the directional light's cascades (FramePlan)
    uint32_t shadowMapSize = 1;  // shadow-map view: texels per map side
  };

  static graph::ImageRef add(graph::FrameGraph& g, const Inputs& in, const Params& p);
};

}  // namespace gloam
