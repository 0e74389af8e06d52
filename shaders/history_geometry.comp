#version 460
// TemporalPass, history geometry: what the next frame's temporal passes test their history
// against (docs/temporal.md): per pixel this frame's view distance and normal (RG32_UINT: x
// the float's bits, y the normal as three 10-bit signed integers, packNormal10 in
// shared/normal10.h, so the resolve's four taps read it without an octahedral decode each; 0
// where nothing was drawn, which no surface matches).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/depth.h"
#include "shared/gpu_types.h"
#include "shared/octahedral.h"
#include "shared/normal10.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
#include "lib/camera.glsl"
layout(set = 0, binding = 1) uniform texture2D depthImage;
layout(set = 0, binding = 2) uniform texture2D gbuffer1;
layout(set = 0, binding = 3, rg32ui) uniform writeonly uimage2D geometry;
layout(push_constant, std430) uniform Push { GpuTemporalPush pc; };

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(uvec2(p), pc.extent.xy))) return;
  float d = texelFetch(depthImage, p, 0).r;
  if (!(d > 0.0)) {
    imageStore(geometry, p, uvec4(0u));
    return;
  }
  vec3 n = octDecode(texelFetch(gbuffer1, p, 0).rg);
  imageStore(geometry, p, uvec4(floatBitsToUint(viewDistance(d)), packNormal10(n), 0u, 0u));
}
