#pragma once
// What the raster passes over scene geometry (GBufferPass, ForwardPass, TranslucentPass)
// share: the vertex layout, the per-material set, the rendering and draw state, and the
// draw loop with its opaque/mask variants.
#include "scene/gpu_scene.h"
#include "shared/gpu_types.h"
#include "vk/program.h"

namespace gloam {

// A pipeline description for scene geometry with shaders/gbuffer.vert; set 1 is the
// material's base colour texture.
vk::GraphicsProgramDesc sceneRasterDesc(const std::string& name, spv::Blob fragment,
                                        vk::SetLayout frameSet, std::vector<VkFormat> colorFormats);

// The per-draw push constants: model and normal matrix, material.
shared::GpuDrawPush drawPush(const GpuScene::DrawRange& d);

// Begins dynamic rendering over the full w x h area with these attachments.
void beginRendering(VkCommandBuffer cmd, uint32_t width, uint32_t height,
                    const VkRenderingAttachmentInfo* colors, uint32_t colorCount,
                    const VkRenderingAttachmentInfo* depth);

// The state every scene draw loop starts from: full viewport and scissor, counter-clockwise
// front faces, the scene's vertex and index buffers.
void bindSceneGeometry(VkCommandBuffer cmd, const GpuScene& scene, uint32_t width, uint32_t height);

// One draw's own state (cull mode, front face for mirrored transforms), then the draw.
void drawRange(VkCommandBuffer cmd, const vk::Program& program, const GpuScene::DrawRange& d,
               const shared::GpuDrawPush& push);

// Draws every opaque and masked draw (blended draws belong to the translucent pass), binding
// `mask` for masked materials; a variant that was not built skips its draws.
void drawScene(VkCommandBuffer cmd, const GpuScene& scene, const vk::Program& opaque,
               const vk::Program& mask, VkDescriptorSet frameSet, uint32_t width, uint32_t height);

}  // namespace gloam
