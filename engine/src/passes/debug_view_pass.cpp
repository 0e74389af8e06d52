#include "passes/debug_view_pass.h"

#include "gloam_spv.h"
#include "graph/executor.h"
#include "shared/debug_view.h"
#include "shared/gpu_types.h"

namespace gloam {

// The shader's view numbers are gloam::View's values.
static_assert(GLOAM_VIEW_ALBEDO == uint32_t(View::Albedo));
static_assert(GLOAM_VIEW_NORMAL == uint32_t(View::Normal));
static_assert(GLOAM_VIEW_DEPTH == uint32_t(View::Depth));
static_assert(GLOAM_VIEW_ROUGHNESS == uint32_t(View::Roughness));
static_assert(GLOAM_VIEW_METALLIC == uint32_t(View::Metallic));
static_assert(GLOAM_VIEW_AO == uint32_t(View::Ao));
static_assert(GLOAM_VIEW_AO_RAW == uint32_t(View::AoRaw));
static_assert(GLOAM_VIEW_REFLECTION == uint32_t(View::Reflection));
static_assert(GLOAM_VIEW_REFLECTION_WEIGHT == uint32_t(View::ReflectionWeight));
static_assert(GLOAM_VIEW_LIGHTS == uint32_t(View::Lights));
static_assert(GLOAM_VIEW_HISTORY == uint32_t(View::History));
static_assert(GLOAM_VIEW_EMISSIVE == uint32_t(View::Emissive));
static_assert(GLOAM_VIEW_CASCADES == uint32_t(View::Cascades));
static_assert(GLOAM_VIEW_SHADOW_MAP == uint32_t(View::ShadowMap));
static_assert(GLOAM_VIEW_DEPTH_BACK == uint32_t(View::DepthBack));
static_assert(GLOAM_VIEW_FALLBACK_WEIGHT == uint32_t(View::FallbackWeight));
static_assert(uint32_t(View::Count) == 17);

graph::ImageRef DebugViewPass::add(graph::FrameGraph& g, const Inputs& in, const Params& p) {
  graph::ImageRef ldr;
  g.addPass("debug_view", [&](graph::PassBuilder& b) {
    ldr = b.createImage({"frame.ldr", VK_FORMAT_R8G8B8A8_UNORM, p.width, p.height});
    b.sampled(0, in.source);
    b.sampled(1, in.depth);
    b.storage(2, in.tiles, vk::Use::StorageBufferReadCompute);
    b.storage(3, ldr, vk::Use::StorageWriteCompute);
    b.uniform(4, in.camera);
    const graph::ProgramRef prog =
        b.program({"debug_view", spv::debug_view_comp, {}, sizeof(shared::GpuViewPush)});
    shared::GpuViewPush push{};
    push.extent =
        glm::uvec4(p.width, p.height, uint32_t(p.view),
                   (p.tiled ? GLOAM_VIEW_TILES_BIT : 0u) | (p.ortho ? GLOAM_VIEW_ORTHO_BIT : 0u) |
                       (p.ageInRed ? GLOAM_VIEW_AGE_RED_BIT : 0u));
    const bool shadowView = p.view == View::Cascades || p.view == View::ShadowMap;
    push.tiles = shadowView ? glm::uvec4(p.shadowMapSize, 4, 0, p.cascades)
                            : glm::uvec4(p.tileSize, p.tilesX, p.capacity, p.fullScale);
    push.params = glm::vec4(p.exposure, p.zNear, p.zFar, shared::viewDepthFar(p.zNear, p.zFar));
    const uint32_t w = p.width, h = p.height;
    graph::dispatch8x8(b, prog, push, w, h);
  });
  return ldr;
}

}  // namespace gloam
