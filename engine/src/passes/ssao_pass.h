#pragma once
#include <array>
#include <cstdint>

#include "gloam/settings.hpp"
#include "graph/frame_graph.h"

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
