#version 460
// RefractionPass: one level of the refraction source (docs/transmission.md). Level 0 (src.w = 1)
// copies the lit opaque image and stores each pixel's view distance in alpha (GLOAM_HDR_MAX
// for sky, where nothing was drawn); a further level filters the level above it with a 4x4
// tent (1 3 3 1 per axis, source texels 2x-1 .. 2x+2 clamped to the image), a smooth blur of
// about twice the previous level's width.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/gpu_types.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
#include "lib/camera.glsl"
layout(set = 0, binding = 1) uniform texture2D srcColor;
layout(set = 0, binding = 2) uniform texture2D srcDepth;
layout(set = 0, binding = 3, rgba16f) uniform writeonly image2D dst;
layout(push_constant, std430) uniform Push { GpuPyramidPush pc; };

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  if (any(greaterThanEqual(p, pc.dst.xy))) return;
  vec4 r;
  if (pc.src.w != 0u) {
    vec3 c = texelFetch(srcColor, ivec2(p), 0).rgb;
    float d = texelFetch(srcDepth, ivec2(p), 0).r;
    float t = d > 0.0 ? viewDistance(d) : GLOAM_HDR_MAX;
    if (!(t < GLOAM_HDR_MAX)) t = GLOAM_HDR_MAX;  // also NaN
    r = vec4(c, t);
  } else {
    const float w[4] = float[4](1.0, 3.0, 3.0, 1.0);
    r = vec4(0.0);
    ivec2 hi = ivec2(pc.src.xy) - 1;
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        ivec2 s = clamp(ivec2(p) * 2 + ivec2(x - 1, y - 1), ivec2(0), hi);
        r += w[x] * w[y] * texelFetch(srcColor, s, 0);
      }
    r /= 64.0;
  }
  imageStore(dst, ivec2(p), r);
}
