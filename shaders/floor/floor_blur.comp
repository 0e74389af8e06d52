#version 460
// Floor kernel of the SSAO blur: the real pass's memory path without its weights. Each 8x8
// work group stages the 11x11 texels its 4x4 windows touch (offsets -2..+1), one vec4 each
// of raw AO, depth and the stored normal, in shared memory; then per pixel the 16 AO taps
// of its window are read from there and their mean, plus the centre's depth and normal
// channels, is written (R16F). The same image reads (each staged texel once) and the same
// 16 shared reads per pixel as ssao_blur.comp, and nothing else.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/floor.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform texture2D aoRaw;
layout(set = 0, binding = 1) uniform texture2D depthImage;
layout(set = 0, binding = 2) uniform texture2D gbuffer1;
layout(set = 0, binding = 3, r16f) uniform writeonly image2D aoOut;
layout(push_constant, std430) uniform Push { GpuFloorPush pc; };

const int kApron = 11;
shared vec4 sTexel[kApron * kApron];

void main() {
  ivec2 origin = ivec2(gl_WorkGroupID.xy) * 8 - 2;
  ivec2 hi = ivec2(pc.extent.xy) - 1;
  for (uint i = gl_LocalInvocationIndex; i < uint(kApron * kApron); i += 64u) {
    ivec2 q = clamp(origin + ivec2(int(i) % kApron, int(i) / kApron), ivec2(0), hi);
    // Each image clamped to its own size (a half-size raw AO: its texels at full-size
    // coordinates, clamped; the floor does not upsample).
    sTexel[i] = vec4(texelFetch(aoRaw, min(q, textureSize(aoRaw, 0) - 1), 0).r,
                     texelFetch(depthImage, q, 0).r, texelFetch(gbuffer1, q, 0).rg);
  }
  barrier();
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(uvec2(p), pc.extent.xy))) return;
  ivec2 local = ivec2(gl_LocalInvocationID.xy) + 2;
  float sum = 0.0;
  for (int dy = -2; dy <= 1; ++dy)
    for (int dx = -2; dx <= 1; ++dx) sum += sTexel[(local.y + dy) * kApron + local.x + dx].x;
  vec4 c = sTexel[local.y * kApron + local.x];
  imageStore(aoOut, p, vec4(sum / 16.0 + c.y + c.z + c.w));
}
