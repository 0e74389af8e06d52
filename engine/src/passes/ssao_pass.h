#pragma once
#include <array>
#include <cstdint>

#include "gloam/settings.hpp"
#include "graph/frame_graph.h"
#include "passes/temporal_pass.h"

namespace gloam {

// Compute: raw AO from depth + normals (shaders/ssao.comp), then the bilateral 4x4 blur
// (shaders/ssao_blur.comp). Rays, steps, noise and the range check are specialization
// constants: each preset is its own pipeline. At half resolution (SSAO_HALF shader variants)
// the raw AO is half size each way and the blur upsamples it.
struct SsaoPass {
  struct Inputs {
    graph::BufferRef camera;
    graph::ImageRef depth, gbuffer1, noise;
    graph::ImageRef pyramidClosest, pyramidFarthest;  // half resolution: mip 0 is half-size depth
    graph::ImageRef depthBack;  // the second depth layer (full resolution), or null
    uint32_t pyramidClosestBase = 0;  // DepthPyramidPass::Outputs::closestBase
  };
  struct Settings {
    uint32_t width = 1, height = 1;
    SsaoSettings ssao;
    // The blur's input is accumulated AO (R: AO, G: age) and its footprint shrinks to none
    // at this age (TemporalSettings::shrinkAge); 0: a plain blur of raw AO.
    uint32_t shrinkAge = 0;
  };

  // The 4x4 noise tile, RGBA8: r = rotation of the direction set (x 2 pi), g = start offset
  // of the march in (0, 1). Generated, not random: rotations are the 16 multiples of 1/16
  // placed by a 4x4 Bayer matrix (neighbours differ most), offsets a shifted golden-ratio
  // sequence. Same bytes every run.
  static std::array<uint8_t, 64> noiseTile();
  // The raw AO's size for a w x h frame.
  static uint32_t rawSize(uint32_t size, SsaoResolution r);

  // "ssao": the raw AO (R16F; half size, ceil, at half resolution).
  static graph::ImageRef addAo(graph::FrameGraph& g, const Inputs& in, const Settings& s);
  // "ssao" with the temporal AO resolve fused in (TemporalSettings::fusedResolve; ssao.comp's
  // SSAO_TEMPORAL), then "ao_temporal/store": what TemporalPass::addAo with `tiles` returns
  // for the raw AO addAo would write (the accumulated AO, R: AO, G: age), with tiles' outputs
  // filled ("ao_temporal/clear" first). Full resolution and one depth layer only
  // (fusedResolvePossible). With `raw`, the raw AO is stored too, into *raw (R16F), as
  // addAo writes it.
  static graph::ImageRef addAoResolved(graph::FrameGraph& g, const Inputs& in, const Settings& s,
                                       const TemporalPass::Inputs& tin,
                                       const TemporalPass::History& h,
                                       const TemporalPass::Settings& ts,
                                       TemporalPass::BlurTiles& tiles,
                                       graph::ImageRef* raw = nullptr);
  static bool fusedResolvePossible(const Inputs& in, const Settings& s) {
    return s.ssao.resolution == SsaoResolution::Full && !in.depthBack;
  }
  // The tiles left to blur, listed by the temporal resolve (TemporalPass::BlurTiles), which
  // has written the output image everywhere else.
  struct Listed {
    graph::ImageRef ao;
    graph::BufferRef tiles, dispatch;
  };
  // "ssao_blur": the blurred (and, at half resolution, upsampled) AO, R16F, full size. With
  // `listed` (full resolution, shrinkAge > 1): only the listed tiles, into listed->ao.
  static graph::ImageRef addBlur(graph::FrameGraph& g, const Inputs& in, graph::ImageRef aoRaw,
                                 const Settings& s, const Listed* listed = nullptr);
};

}  // namespace gloam
