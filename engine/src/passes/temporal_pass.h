#pragma once
#include "gloam/settings.hpp"
#include "graph/frame_graph.h"
#include "shared/gpu_types.h"

namespace gloam {

// TemporalPass (shaders/temporal.comp, docs/temporal.md): AO and SSR accumulated over
// frames. Each resolve reprojects its history through the pixel's motion, rejects history
// whose surface differs, blends, and copies the result into the history for the next frame
// (a resolve cannot write the image it reads at reprojected positions). The history images
// are persistent resources the Renderer declares (History); the geometry they are tested
// against, the frame's depth and normals, is copied by addGeometryStore at the end of the
// frame.
struct TemporalPass {
  struct Inputs {
    graph::BufferRef camera;
    graph::ImageRef depth, gbuffer1;
    graph::ImageRef velocity;  // the G-buffer's velocity target, or any RGBA16F image when unused
    graph::ImageRef gbuffer2;  // roughness: the SSR resolve (a surface that does not reflect)
  };
  struct History {
    graph::ImageRef ao;         // RG16F: AO, age (frames)
    graph::ImageRef ssr;        // RGBA16F: reflection colour, weight
    graph::ImageRef ssrAge;     // R16F: frames
    // The previous frame's depth (GBufferPass::kDepthFormat; linearized with
    // GpuCamera::prevDepthParams) and G-buffer normals (gbuffer1's format).
    graph::ImageRef depth, normal;
  };
  struct Settings {
    uint32_t width = 1, height = 1;
    TemporalSettings temporal;
    bool velocityTarget = false;  // read motion from Inputs::velocity (else rebuild from depth)
    float roughnessCutoff = 1.0f;  // SsrSettings::roughnessCutoff: the SSR resolve's
  };

  static constexpr VkFormat kAoFormat = VK_FORMAT_R16G16_SFLOAT;
  static constexpr VkFormat kSsrFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
  static constexpr VkFormat kAgeFormat = VK_FORMAT_R16_SFLOAT;
  static constexpr VkFormat kVelocityFormat = VK_FORMAT_R16G16B16A16_SFLOAT;

  // The blur's work when the resolve lists its tiles (addAo's `tiles`).
  struct BlurTiles {
    uint32_t shrinkAge = 0;     // SsaoPass::Settings::shrinkAge (> 1)
    graph::ImageRef ao;         // out: R16F, the blurred AO, written here where it is a copy
    graph::BufferRef list;      // out: count, then x | y << 16 per 8x8 tile left to blur
    graph::BufferRef dispatch;  // out: the blur's indirect dispatch (one group per tile)
    graph::BufferRef flags;     // out: one word per tile, set once the tile is listed
  };
  // "ao_temporal/clear": creates tiles' list, dispatch and flags and clears them (count 0,
  // dispatch 0 x 1 x 1, no tile flagged), for the resolve that lists the tiles.
  static void addTileClear(graph::FrameGraph& g, const Settings& s, BlurTiles& tiles);
  // "ao_temporal/store": the resolved AO copied into the history the next frame reads.
  static void addAoStore(graph::FrameGraph& g, graph::ImageRef resolved, const History& h);
  // The resolve's push constants: max history, tolerances, roughness cutoff, size.
  static shared::GpuTemporalPush push(const Settings& s);
  // "ao_temporal/resolve" + "ao_temporal/store": the accumulated AO (R: AO, G: age), which
  // shading reads in place of `ao`. With `tiles` ("ao_temporal/clear" first): the resolve also
  // writes the blur's output for every pixel whose age reached tiles->shrinkAge and the sky,
  // and lists the 8x8 tiles holding a younger covered pixel, for SsaoPass::addBlur.
  static graph::ImageRef addAo(graph::FrameGraph& g, const Inputs& in, graph::ImageRef ao,
                               const History& h, const Settings& s, BlurTiles* tiles = nullptr);
  // "ssr_temporal/resolve" + "ssr_temporal/store": the accumulated reflection (colour, weight)
  // the composite adds in place of `reflection`.
  // `age` (optional) receives the resolved age image (the history AOV).
  // A pixel that does not reflect (roughness at or above the cutoff, or the sky) resolves to no
  // reflection, age 0, whatever its reprojected history holds. With the compacted trace's pixel
  // list and indirect dispatch (SsrPass::Outputs::list and dispatch), "ssr_temporal/clear"
  // writes that and the resolve runs over the listed pixels only.
  static graph::ImageRef addSsr(graph::FrameGraph& g, const Inputs& in,
                                graph::ImageRef reflection, const History& h, const Settings& s,
                                graph::ImageRef* age = nullptr, graph::BufferRef list = {},
                                graph::BufferRef dispatch = {});
  // "history/store": this frame's depth and normals copied into History::depth and normal,
  // for the next frame's tests.
  static void addGeometryStore(graph::FrameGraph& g, const Inputs& in, const History& h);
};

}  // namespace gloam
