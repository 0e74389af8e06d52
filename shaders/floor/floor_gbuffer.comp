#version 460
// Floor kernel of the G-buffer raster pass: the bandwidth floor, a compute kernel that writes
// the G-buffer's bytes per pixel (depth 4 as R32F, the colour attachments 4 + 4 + 4, the HDR
// target's emissive 8 = 24 B) once, with no geometry, no overdraw and no texture reads.
#extension GL_GOOGLE_include_directive : require
#include "shared/floor.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, r32f) uniform writeonly image2D depthOut;
layout(set = 0, binding = 1, rgba8) uniform writeonly image2D gbuffer0;
layout(set = 0, binding = 2, rg16_snorm) uniform writeonly image2D gbuffer1;
layout(set = 0, binding = 3, rgba8) uniform writeonly image2D gbuffer2;
#ifdef HDR32
layout(set = 0, binding = 4, rgba32f) uniform writeonly image2D hdr;
#else
layout(set = 0, binding = 4, rgba16f) uniform writeonly image2D hdr;
#endif
layout(push_constant, std430) uniform Push { GpuFloorPush pc; };

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(uvec2(p), pc.extent.xy))) return;
  vec2 uv = (vec2(p) + 0.5) / vec2(pc.extent.xy);
  imageStore(depthOut, p, vec4(uv.x * uv.y));
  imageStore(gbuffer0, p, vec4(uv, 0.5, 1.0));
  imageStore(gbuffer1, p, vec4(uv * 2.0 - 1.0, 0.0, 0.0));
  imageStore(gbuffer2, p, vec4(uv.y, uv.x, 0.0, 0.0));
  imageStore(hdr, p, vec4(uv.x, 0.0, uv.y, 1.0));
}
