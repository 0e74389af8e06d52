#pragma once
// What the raster passes over scene geometry (GBufferPass, ForwardPass, TranslucentPass)
// share: the vertex layout, the per-material set, the per-draw state, and the draw loop
// with its opaque/mask variants.
#include "gloam/scene.hpp"
#include "graph/frame_graph.h"
#include "scene/gpu_scene.h"
#include "shared/gpu_types.h"
#include "vk/program.h"

namespace gloam {

// The scene buffers a raster pass reads, imported into the frame graph.
struct SceneBuffers {
  graph::BufferRef vertices, indices, materials, instances;
  const GpuScene* scene = nullptr;  // the execute step's draws (null in pure graph tests)
};

// A pipeline for scene geometry with shaders/gbuffer.vert; set 1 is the material's textures.
graph::GraphicsProgram sceneRasterProgram(const std::string& name, spv::Blob fragment);
// Set 1 of the raster passes: the glTF texture slots (shaders/lib/material.glsl).
vk::SetLayout materialSetLayout();

// Declares the vertex, index and instance buffers' use by a raster pass (the instances at set 0
// binding GLOAM_BINDING_INSTANCES).
void useSceneGeometry(graph::PassBuilder& b, const SceneBuffers& s);

// The per-draw push constants: instance (placement) and material.
shared::GpuDrawPush drawPush(const GpuScene& scene, const GpuScene::DrawRange& d);

// The state every scene draw loop starts from: full viewport and scissor, counter-clockwise
// front faces, the scene's vertex and index buffers.
void bindSceneGeometry(VkCommandBuffer cmd, const GpuScene& scene, uint32_t width, uint32_t height);
// The dynamic state of a screen-space raster pass (no vertex buffers, no culling): viewport
// and scissor over width x height (PresentPass, LightVolumePass).
void setScreenRaster(VkCommandBuffer cmd, uint32_t width, uint32_t height);

// One draw's own state (cull mode, front face for mirrored transforms), then the draw.
// `backFaces`: cull the front faces instead (the second depth layer); double-sided draws keep
// both either way.
void drawRange(VkCommandBuffer cmd, const vk::Program& program, const GpuScene::DrawRange& d,
               const shared::GpuDrawPush& push, bool backFaces = false);

// Which pipelines a scene pass builds: opaque or alpha-tested (specialization constant 0),
// each with its texture fetches or, for materials that sample no texture, without them
// (constant 8, kTextured in shaders/lib/material.glsl). Only those the scene's draws need.
struct RasterVariants {
  bool opaque = true, opaqueUntextured = false;
  bool mask = false, maskUntextured = false;
  static RasterVariants of(const SceneFeatures& f);
  bool anyMask() const { return mask || maskUntextured; }
  bool operator==(const RasterVariants&) const = default;
};

// The pipelines `variants` asks for, from `p` (the textured opaque one, named `name`); the
// others are named name + ".untextured", maskName and maskName + ".untextured". The pass's
// execute step draws the scene with them (drawScene).
void declareSceneDraws(graph::PassBuilder& b, graph::GraphicsProgram p, const std::string& maskName,
                       const RasterVariants& variants, const GpuScene* scene, uint32_t width,
                       uint32_t height);

// A scene pass's pipelines, null where not built: [alpha-tested][untextured].
struct ScenePrograms {
  const vk::Program* program[2][2] = {{nullptr, nullptr}, {nullptr, nullptr}};
};

// Draws every opaque and masked draw (blended draws belong to the translucent pass), each
// with its variant; an untextured draw without its own variant takes the textured one, and a
// draw whose variant was not built at all is skipped.
void drawScene(VkCommandBuffer cmd, const GpuScene& scene, const ScenePrograms& programs,
               VkDescriptorSet frameSet, uint32_t width, uint32_t height, bool backFaces = false);

}  // namespace gloam
