#pragma once
// The frame function: the planned passes declared into a frame graph, in pipeline order
// (DESIGN.md §1). This is the one place where the order of the pipeline is written down;
// docs/architecture.md shows the compiled graph and what adding a pass takes.
#include <array>
#include <vector>

#include "gloam/frame_plan.hpp"
#include "graph/frame_graph.h"
#include "passes/scene_raster.h"
#include "passes/ssr_pass.h"
#include "passes/temporal_pass.h"
#include "passes/translucent_pass.h"

namespace gloam {

// Resources that live outside the frame graph, imported into it each frame.
struct FrameImports {
  graph::BufferRef camera, lights, drawLights;
  SceneBuffers scene;
  graph::ImageRef noise;          // the SSAO/SSR 4x4 noise tile
  graph::ImageRef aoWhite;        // the AO input when SSAO is off: 1x1, value 1
  graph::ImageRef unusedDiffuse;  // bound when shading writes no diffuse image (RGBA16F)
  graph::ImageRef unusedHits;     // bound when SSR keeps no hits (RGBA32F)
  graph::ImageRef unusedShadow;   // bound when shading writes no shadow AOV (R16F)
  // The SSR probe fallback's faces (SsrSettings::fallback = Probe), else a 1x1 placeholder.
  graph::ImageRef probe;
  // A moving scene's world step (GpuScene::step): its staged records in the slot's upload
  // ring, copied into the scene's instances and materials by the scene-update pass. Null
  // while the scene has never changed (no pass). Read when the frame is recorded.
  graph::BufferRef upload;
  const GpuScene::Updates* updates = nullptr;
  // Temporal reuse (plan has AoTemporal or SsrTemporal): the persistent history images, and an
  // RGBA16F image bound in place of the velocity target when motion is rebuilt from depth.
  TemporalPass::History history;
  graph::ImageRef unusedVelocity;
};

// Per-frame values the passes bake into their push constants.
struct FrameParams {
  uint32_t directionalLights = 0, lights = 0;
  float zNear = 0.05f, zFar = 0.0f;
  bool ortho = false;  // Camera::orthographic
  RasterVariants raster;  // the scene passes' pipelines (opaque/masked x textured/untextured)
  const std::vector<TranslucentPass::DrawOrder>* translucentOrder = nullptr;
  // This frame's shadow maps (frame/shadows.cpp), read when the frame is recorded.
  const std::array<shared::GpuShadowMap, GLOAM_MAX_SHADOW_MAPS>* shadowMaps = nullptr;
  const uint32_t* shadowMapCount = nullptr;
  ProbeParams probe;  // the SSR probe's position and box (GpuSsrPush::probe*)
};

// What the frame produced, for read-back, the host target and debug views.
struct FrameOutputs {
  graph::ImageRef depth, gbuffer0, gbuffer1, gbuffer2, hdr, ldr;
  graph::ImageRef emissive, pyramidClosest, pyramidFarthest, aoRaw, ao, diffuse;
  uint32_t pyramidClosestBase = 0;  // DepthPyramidPass::Outputs::closestBase
  graph::ImageRef reflection, reflectionHits;
  graph::ImageRef velocity, aoTemporal, reflectionTemporal, reflectionAge;
  graph::ImageRef aoFinal;  // the AO shading reads (the AO AOV and view): one of the above
  graph::ImageRef shadowAtlas;
  graph::ImageRef depthBack;  // the second depth layer (Settings::depthLayers = 2), else null
  graph::ImageRef refraction;  // RefractionPass: what transmitting surfaces see behind them
  graph::ImageRef shadow;  // the `shadow` AOV (R16F), only when asked for with shadow maps
  graph::BufferRef tiles;
};

FrameOutputs buildFrame(graph::FrameGraph& g, const FramePlan& plan, const Settings& s,
                        const FrameImports& in, const FrameParams& p);

// The images a frame's read-back copies for the AOVs the plan reads back: beauty and the
// display image always, the rest only when an AOV needs them.
struct ReadbackItem {
  graph::ImageRef image;
  uint64_t offset;
  uint64_t bytes;
  // The region copied: the whole image, or with a guard band its view-sized centre.
  uint32_t x = 0, y = 0, width = 0, height = 0;
};
struct ReadbackLayout {
  std::vector<ReadbackItem> images;
  uint64_t tilesOffset = 0, tilesBytes = 0;  // the tile buffer's header and counts (or all)
  uint64_t size = 0;
  const ReadbackItem* find(graph::ImageRef image) const;
};
ReadbackLayout readbackLayout(const graph::FrameGraph& g, const FramePlan& plan,
                              const FrameOutputs& out, const Settings& s);
// "readback/<image>" passes: copy the layout's images and tile lists into `buffer` (host-read
// after), each as soon as its image is final (hoisted).
void addReadback(graph::FrameGraph& g, const ReadbackLayout& layout, const FrameOutputs& out,
                 graph::BufferRef buffer);

// A pure frame for tests and tools: the plan, its graph with placeholder imports, compiled
// with estimated sizes (no device).
struct PureFrame {
  FramePlan plan;
  graph::FrameGraph graph;
  FrameOutputs outputs;
  graph::CompiledGraph compiled;
  const graph::Resource* image(std::string_view name) const;  // "frame.hdr", ...
};
PureFrame describeFrame(const SceneFeatures& features, const Settings& settings,
                        const DeviceLimits& limits, bool readback = true);

}  // namespace gloam
