#version 460
// SsaoBlurPass: a bilateral box over exactly one 4x4 noise period (offsets -2..+1), so the
// 16 direction sets average out, weighted by depth and normal similarity so AO does not
// bleed across silhouettes or between surfaces.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/depth.h"
#include "shared/gpu_types.h"
#include "shared/octahedral.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
layout(set = 0, binding = 1) uniform texture2D depthImage;
layout(set = 0, binding = 2) uniform texture2D gbuffer1;
layout(set = 0, binding = 3) uniform texture2D aoRaw;
layout(set = 0, binding = 4, r16f) uniform writeonly image2D aoOut;
layout(push_constant, std430) uniform Push { GpuSsaoPush pc; };

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(uvec2(p), pc.extent.xy))) return;
  float d = texelFetch(depthImage, p, 0).r;
  if (!(d > 0.0)) {
    imageStore(aoOut, p, vec4(1.0));
    return;
  }
  float zNear = camera.depthParams.x, zFar = camera.depthParams.y;
  float tc = linearizeReversedZ(d, zNear, zFar);
  vec3 nc = octDecode(texelFetch(gbuffer1, p, 0).rg);
  float sum = 0.0, weight = 0.0;
  ivec2 hi = ivec2(pc.extent.xy) - 1;
  for (int dy = -2; dy <= 1; ++dy) {
    for (int dx = -2; dx <= 1; ++dx) {
      ivec2 q = clamp(p + ivec2(dx, dy), ivec2(0), hi);
      float dq = texelFetch(depthImage, q, 0).r;
      if (!(dq > 0.0)) continue;
      float tq = linearizeReversedZ(dq, zNear, zFar);
      vec3 nq = octDecode(texelFetch(gbuffer1, q, 0).rg);
      // Depth: linear falloff to 0 at a 5 % relative depth difference. Normal: cos^8.
      float wd = max(1.0 - abs(tq - tc) / (0.05 * tc), 0.0);
      float c = max(dot(nq, nc), 0.0);
      float c2 = c * c, c4 = c2 * c2;
      float wq = wd * c4 * c4;
      float ao = texelFetch(aoRaw, q, 0).r;
      if (isnan(ao)) continue;  // keep a bad texel local
      sum += ao * wq;
      weight += wq;
    }
  }
  float ao = weight > 0.0 ? sum / weight : texelFetch(aoRaw, p, 0).r;
  imageStore(aoOut, p, vec4(clamp(ao, 0.0, 1.0)));
}
