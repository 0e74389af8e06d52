#version 460
// Floor kernel of light culling: per tile (one invocation, not a work group), the depth
// bounds the real pass reads (the closest and farthest pyramid texel at the tile's level),
// then one sphere-box test per light, with the light in the kernel's tile space (x, y in
// tiles, z in depth), counted and written per tile. No frustum planes, no lists, no atomics.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/floor.h"

layout(local_size_x = 8, local_size_y = 8) in;
// One vec4 per light: centre (x, y in tiles, z in depth), radius (in tiles; depth alike).
layout(set = 0, binding = 0, std430) readonly buffer Lights { vec4 spheres[]; };
layout(set = 0, binding = 1) uniform texture2D pyramidClosest;
layout(set = 0, binding = 2) uniform texture2D pyramidFarthest;
layout(set = 0, binding = 3, r32ui) uniform writeonly uimage2D counts;
layout(push_constant, std430) uniform Push { GpuFloorPush pc; };

void main() {
  ivec2 t = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(uvec2(t), pc.extent.xy))) return;
  int level = int(pc.extent.w);
  ivec2 q = min(t, textureSize(pyramidClosest, level) - 1);
  float a = texelFetch(pyramidClosest, q, level).r;
  float b = texelFetch(pyramidFarthest, q, level).r;
  vec3 lo = vec3(vec2(t), min(a, b));
  vec3 hi = vec3(vec2(t + 1), max(a, b));
  uint n = 0u;
  for (uint i = 0u; i < pc.extent.z; ++i) {
    vec4 s = spheres[i];
    vec3 e = s.xyz - clamp(s.xyz, lo, hi);
    n += dot(e, e) <= s.w * s.w ? 1u : 0u;
  }
  imageStore(counts, t, uvec4(n));
}
