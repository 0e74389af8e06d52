#pragma once
#include <vector>

#include "frame/lights.h"
#include "graph/frame_graph.h"
#include "passes/scene_raster.h"

namespace gloam {

// Raster forward pass for BLEND and transmitting materials over the shaded opaque image
// (transmission: screen-space refraction, docs/transmission.md): sorted back to
// front by the distance of each draw's bounds centre, depth-tested against the opaque
// depth without writing it, premultiplied-alpha blended into HDR, each draw lit by at most
// K lights chosen on the CPU (the restricted light set) plus ambient.
// Limits (docs/lighting.md): per-draw sorting cannot order intersecting or interleaved
// surfaces, nor the triangles within one mesh; no SSAO or SSR on translucent surfaces.
struct TranslucentPass {
  struct DrawOrder {
    uint32_t draw;         // index into GpuScene::draws
    uint32_t lightOffset;  // into the light-list buffer
    uint32_t lightCount;
  };
  struct Inputs {
    graph::BufferRef camera, lights, drawLights;
    SceneBuffers scene;
    graph::ImageRef depth;                          // opaque depth, read only
    graph::ImageRef hdr;                            // shaded opaque colour, blended onto
    const std::vector<DrawOrder>* order = nullptr;  // read by the execute step
    graph::ImageRef shadowAtlas;  // the shadow maps (ShadowPass), or any 1x1 sampled image
    // Transmitting draws refract this (RefractionPass: the lit opaque image and its blurred
    // levels), or any 1x1 sampled image when refractionLevels is 0.
    graph::ImageRef refraction;
    uint32_t refractionLevels = 0;  // 0: transmitting draws are drawn as their base layer
  };

  // Back-to-front order of the BLEND draws and each one's lights (appended to `lightList`):
  // the K lights with the largest estimated contribution at the closest point of the
  // draw's bounds (peak colour x intensity x distance falloff; directional lights by
  // illuminance). K >= the number of lights keeps every light that can reach the draw.
  // Back to front by the bounds centre's distance from the camera (perspective), or by its
  // depth along the view direction (orthographic: the camera's position along its axis is
  // arbitrary, and a distance to it orders by lateral offset as much as by depth).
  static std::vector<DrawOrder> order(const GpuScene& scene, const PackedLights& lights,
                                      const Camera& camera, uint32_t k,
                                      std::vector<uint32_t>& lightList);

  static void add(graph::FrameGraph& g, const Inputs& in);
};

}  // namespace gloam
