#version 460
// DepthPyramidPass: one level of the closest/farthest reversed-Z pyramid. Destination texel
// (x, y) covers source texels 2x..2x+1, 2y..2y+1, clamped at the edge: with ceil-halving
// sizes this covers every source texel exactly, odd sizes included (no dropped row/column).
// Closest = max d (reversed-Z). Farthest = min d over covered pixels only: the clear value 0
// (sky) is ignored, 2.0 marks "nothing drawn", so sky does not stretch tile bounds to infinity.
// PYRAMID_FULL_RES (DepthPyramidPass::add with fullResClosest): the closest chain's image has a
// full-resolution mip 0 below the pyramid's first level, so the Hi-Z march fetches one image
// at every level; the first level's dispatch also stores the 2x2 depth texels it reads there.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/gpu_types.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform texture2D srcClosest;
layout(set = 0, binding = 1) uniform texture2D srcFarthest;
layout(set = 0, binding = 2, r32f) uniform writeonly image2D dstClosest;
layout(set = 0, binding = 3, r32f) uniform writeonly image2D dstFarthest;
#ifdef PYRAMID_FULL_RES
layout(set = 0, binding = 4, r32f) uniform writeonly image2D dstClosestFull;
#endif
layout(push_constant, std430) uniform Push { GpuPyramidPush pc; };

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  if (any(greaterThanEqual(p, pc.dst.xy))) return;
  int level = int(pc.src.z);
  float closest = 0.0;
  float farthest = 2.0;
  for (uint dy = 0u; dy < 2u; ++dy) {
    for (uint dx = 0u; dx < 2u; ++dx) {
      uvec2 s = min(p * 2u + uvec2(dx, dy), pc.src.xy - 1u);
      float c = texelFetch(srcClosest, ivec2(s), level).r;
      float f = texelFetch(srcFarthest, ivec2(s), level).r;
      if (pc.src.w != 0u) f = c > 0.0 ? c : 2.0;  // from the depth buffer itself
#ifdef PYRAMID_FULL_RES
      // The clamped edge texel is this invocation's own twice: every pixel is stored once or
      // twice by one invocation, with the same value.
      imageStore(dstClosestFull, ivec2(s), vec4(c));
#endif
      closest = max(closest, c);
      farthest = min(farthest, f);
    }
  }
  imageStore(dstClosest, ivec2(p), vec4(closest));
  imageStore(dstFarthest, ivec2(p), vec4(farthest));
}
