// What a tiled culling mode costs the shading pass and how much of that is wasted, computed on
// the CPU from a frame's read-back depth and tile lists (docs/lighting.md, "Culling modes").
#pragma once
#include <cstddef>
#include <cstdint>

#include "frame/lights.h"
#include "gloam/frame.hpp"
#include "gloam/scene.hpp"

namespace gloam::reference {

// Over the pixels covered by geometry (depth AOV > 0; sky is not shaded by local lights):
// - evaluated: pixel-light pairs the shading pass evaluates, i.e. for every covered pixel the
//   length of its tile's list (local lights only; directional lights light every pixel and
//   are not culled). lightsPerPixel() = evaluated / pixels.
// - a pixel false positive: an evaluated pair whose light does not reach the pixel's surface
//   point (lightReaches: outside the range sphere, or outside a spot light's outer cone), so
//   it adds exactly 0 for every normal. pixelFalsePositiveRate() = that / evaluated.
// - a tile false positive: a listed light-tile pair that reaches no covered pixel of the tile
//   (the rate docs/lighting.md reported before the mask mode: what culling per tile could
//   remove at best). tileFalsePositiveRate() = that / listed.
// - a false negative: a light that reaches a covered pixel but is not in its tile's list
//   (brute force over every local light; counted only when `bruteForce`).
// - necessary: pixel-light pairs that reach (the shading work a per-pixel oracle would do).
// - tileOracle: the pairs a per-tile oracle would evaluate (each tile listing exactly the
//   lights that reach one of its pixels): the least any per-tile list can cost, so
//   tileOraclePerPixel() is the floor of lightsPerPixel() for this tile size.
struct CullingMetrics {
  uint64_t pixels = 0;
  uint64_t evaluated = 0, pixelFalsePositives = 0, tileOracle = 0;
  uint64_t listed = 0, tileFalsePositives = 0;
  uint64_t falseNegatives = 0, necessary = 0;
  bool bruteForce = false;

  double lightsPerPixel() const { return pixels ? double(evaluated) / double(pixels) : 0.0; }
  double necessaryPerPixel() const { return pixels ? double(necessary) / double(pixels) : 0.0; }
  double tileOraclePerPixel() const { return pixels ? double(tileOracle) / double(pixels) : 0.0; }
  double pixelFalsePositiveRate() const {
    return evaluated ? double(pixelFalsePositives) / double(evaluated) : 0.0;
  }
  double tileFalsePositiveRate() const {
    return listed ? double(tileFalsePositives) / double(listed) : 0.0;
  }
};

// `depth`: the depth AOV (linear view depth, channel 0) of a w x h frame seen by `camera`;
// `tiles`: its lists, read back (Settings::readTileLists); `lights`: packed as the frame
// packed them (packLights with the frame's lightCutoff). Without brute force the necessary
// pairs are those listed that reach (equal to all reaching pairs when there are no false
// negatives).
CullingMetrics cullingMetrics(const Camera& camera, const ImageData& depth, const TileLists& tiles,
                              const PackedLights& lights, bool bruteForce);

}  // namespace gloam::reference
