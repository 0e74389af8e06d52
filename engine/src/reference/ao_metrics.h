#pragma once
// Error of an AO image against the ray-traced reference (bench --reference, docs/ssao.md).
#include "gloam/frame.hpp"

namespace gloam::reference {

struct AoError {
  double mae = 0.0;  // over pixels covered by geometry (sky excluded)
  double rmse = 0.0;
  double haloMae = 0.0;    // pixels within 2 px of a depth discontinuity
  double borderMae = 0.0;  // pixels within 5 % of the image size from an edge
  size_t pixels = 0, haloPixels = 0, borderPixels = 0;
};

// `depth`: the linear depth AOV (0 = sky). A discontinuity is a neighbour whose depth differs
// by more than 10 % (or is sky).
AoError aoError(const ImageData& ao, const ImageData& reference, const ImageData& depth);

}  // namespace gloam::reference
