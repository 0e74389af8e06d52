#version 460
// Floor kernel of a screen pass that gathers texels (SSAO, its blur, SSR, composite, tonemap,
// the depth pyramid): per output texel, kTapsI texel fetches of input I in the window that
// shared/floor.h describes, every channel added, the mean per input summed and written to
// one or two outputs of the real pass's format. No other arithmetic: what it costs is the
// image traffic and the fetch count, which is the floor of the pass it stands for.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/floor.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(constant_id = 0) const int kTaps0 = 0;
layout(constant_id = 1) const int kTaps1 = 0;
layout(constant_id = 2) const int kTaps2 = 0;
layout(constant_id = 3) const int kTaps3 = 0;
layout(constant_id = 4) const int kTaps4 = 0;
layout(constant_id = 5) const int kTaps5 = 0;
layout(constant_id = 6) const int kOutputs = 1;  // 1 or 2
layout(set = 0, binding = 0) uniform texture2D in0;
layout(set = 0, binding = 1) uniform texture2D in1;
layout(set = 0, binding = 2) uniform texture2D in2;
layout(set = 0, binding = 3) uniform texture2D in3;
layout(set = 0, binding = 4) uniform texture2D in4;
layout(set = 0, binding = 5) uniform texture2D in5;
#if defined(FLOOR_RGBA16F)
layout(set = 0, binding = 6, rgba16f) uniform writeonly image2D out0;
layout(set = 0, binding = 7, rgba16f) uniform writeonly image2D out1;
#elif defined(FLOOR_RGBA8)
layout(set = 0, binding = 6, rgba8) uniform writeonly image2D out0;
layout(set = 0, binding = 7, rgba8) uniform writeonly image2D out1;
#elif defined(FLOOR_R32F)
layout(set = 0, binding = 6, r32f) uniform writeonly image2D out0;
layout(set = 0, binding = 7, r32f) uniform writeonly image2D out1;
#else
layout(set = 0, binding = 6, r16f) uniform writeonly image2D out0;
layout(set = 0, binding = 7, r16f) uniform writeonly image2D out1;
#endif
layout(push_constant, std430) uniform Push { GpuFloorPush pc; };

float gather(texture2D t, int taps, uint scale, uint stride, ivec2 p) {
  if (taps == 0) return 0.0;
  int side = 1;
  while (side * side < taps) ++side;
  ivec2 size = textureSize(t, 0);
  ivec2 base = scale == 1u ? p - ivec2(side / 2) * int(stride) : p * int(scale);
  float sum = 0.0;
  for (int k = 0; k < taps; ++k) {
    ivec2 q = clamp(base + ivec2(k % side, k / side) * int(stride), ivec2(0), size - 1);
    vec4 v = texelFetch(t, q, 0);
    sum += (v.x + v.y) + (v.z + v.w);
  }
  return sum / float(taps);
}

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(uvec2(p), pc.extent.xy))) return;
  float v = gather(in0, kTaps0, pc.scaleA.x, pc.strideA.x, p);
  v += gather(in1, kTaps1, pc.scaleA.y, pc.strideA.y, p);
  v += gather(in2, kTaps2, pc.scaleA.z, pc.strideA.z, p);
  v += gather(in3, kTaps3, pc.scaleA.w, pc.strideA.w, p);
  v += gather(in4, kTaps4, pc.scaleB.x, pc.strideB.x, p);
  v += gather(in5, kTaps5, pc.scaleB.y, pc.strideB.y, p);
  imageStore(out0, p, vec4(v));
  if (kOutputs > 1) imageStore(out1, p, vec4(v));
}
