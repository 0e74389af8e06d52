// Push constants of the floor kernels (shaders/floor/, engine/src/bench/floor_kernels.h): the
// least work a pass with a given image traffic and sample or light count can do, timed by
// `gloam bench --floor` beside the real passes (docs/benchmarks.md, "Floors").
#ifndef GLOAM_SHARED_FLOOR_H
#define GLOAM_SHARED_FLOOR_H
#include "compat.h"
GLOAM_NAMESPACE_BEGIN

// The taps of input i (specialization constant i) are a side x side window, side the smallest
// with side^2 >= taps, row by row, `stride` texels apart, clamped to the input: centred on the
// output texel when scale is 1, starting at texel * scale otherwise (a 2x2 reduction).
GLOAM_STRUCT(GpuFloorPush) {
  uvec4 extent;   // xy output size; z lights (shading, culling); w pyramid level (culling)
  uvec4 scaleA;   // inputs 0-3
  uvec4 scaleB;   // inputs 4-5 (zw unused)
  uvec4 strideA;  // inputs 0-3
  uvec4 strideB;  // inputs 4-5 (zw unused)
};
GLOAM_ASSERT_SIZE(GpuFloorPush, 80)

GLOAM_NAMESPACE_END
#endif
