#version 460
// LightCullingPass: one workgroup per screen tile. The tile's depth bounds come from the
// depth pyramid; the tile's view-space box (the frustum slice between those bounds, boxed)
// is tested against each local light's bounding sphere. Conservative by construction: a
// light that can reach any pixel of the tile is in its list (zero false negatives); the
// box is looser than the slice, so some lights are listed that reach no pixel.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/depth.h"
#include "shared/gpu_types.h"

layout(constant_id = 0) const uint kTileSize = 16;
layout(local_size_x = GLOAM_CULL_GROUP) in;

layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
#include "lib/camera.glsl"
layout(set = 0, binding = 1, std430) readonly buffer Lights { GpuLight lights[]; };
layout(set = 0, binding = 2, std430) buffer Tiles { uint header[GLOAM_TILE_HEADER_UINTS]; uint data[]; };
layout(set = 0, binding = 3) uniform texture2D pyramidClosest;
layout(set = 0, binding = 4) uniform texture2D pyramidFarthest;
layout(push_constant, std430) uniform Push { GpuCullPush pc; };

shared uint tileCount;
shared vec3 boxMin;
shared vec3 boxMax;
shared bool tileEmpty;

// View distance t of reversed-Z depth d, from the projection matrix itself: d = clip.z / clip.w
// of (0, 0, -t, 1) solved for t, which holds for the perspective (finite or infinite far) and
// the orthographic projection alike. (A branch on the projection here, before the barrier
// below, made lavapipe 22.3 leak ~0.3 MiB of host memory per dispatch: Soak caught it.)
float projectedViewDistance(float d) {
  mat4 P = camera.proj;
  return (P[3][2] - d * P[3][3]) / max(P[2][2] - d * P[2][3], 1e-30);
}

// View-space point through framebuffer position q (pixels) at view distance t.
vec3 viewPoint(vec2 q, float t) {
  vec2 ndc = q / vec2(pc.extent.xy) * 2.0 - 1.0;
  // Perspective: proj[0][0] = f / aspect, proj[1][1] = -f (y down), x and y grow with t.
  // Orthographic: proj[0][0] = 1 / (ymag aspect), proj[1][1] = -1 / ymag, parallel rays (a
  // tile's volume is a box).
  float s = cameraOrtho() ? 1.0 : t;
  return vec3(ndc.x / camera.proj[0][0] * s, ndc.y / camera.proj[1][1] * s, -t);
}

void main() {
  uvec2 tile = gl_WorkGroupID.xy;
  uint tileIndex = tile.y * pc.extent.z + tile.x;
  if (gl_LocalInvocationIndex == 0u) {
    tileCount = 0u;
    ivec2 texel = pc.pyramid.z != 0u ? ivec2(0) : ivec2(tile);
    int level = int(pc.lights.w);
    float closest = texelFetch(pyramidClosest, texel, level).r;
    float farthest = texelFetch(pyramidFarthest, texel, level).r;
    tileEmpty = !(closest > 0.0);
    if (!tileEmpty) {
      float tMin = projectedViewDistance(closest);
      float tMax = projectedViewDistance(min(farthest, 1.0));
      // Float rounding must never shrink the box: widen it by a relative epsilon.
      tMin *= 1.0 - 1e-4;
      tMax *= 1.0 + 1e-4;
      vec2 q0 = vec2(tile * kTileSize);
      vec2 q1 = min(vec2((tile + 1u) * kTileSize), vec2(pc.extent.xy));
      vec3 lo = vec3(1e30), hi = vec3(-1e30);
      for (int c = 0; c < 8; ++c) {
        vec2 q = vec2((c & 1) != 0 ? q1.x : q0.x, (c & 2) != 0 ? q1.y : q0.y);
        vec3 v = viewPoint(q, (c & 4) != 0 ? tMax : tMin);
        lo = min(lo, v);
        hi = max(hi, v);
      }
      vec3 pad = 1e-4 * max(abs(lo), abs(hi)) + 1e-6;
      boxMin = lo - pad;
      boxMax = hi + pad;
    }
  }
  barrier();
  uint capacity = pc.lights.z;
  uint tiles = pc.extent.z * pc.extent.w;
  if (!tileEmpty) {
    for (uint i = pc.lights.x + gl_LocalInvocationIndex; i < pc.lights.y; i += GLOAM_CULL_GROUP) {
      vec4 s = lights[i].cullSphere;
      if (!(s.w > 0.0)) continue;
      vec3 c = (camera.view * vec4(s.xyz, 1.0)).xyz;
      vec3 d = c - clamp(c, boxMin, boxMax);
      if (dot(d, d) <= s.w * s.w * (1.0 + 1e-4)) {
        uint slot = atomicAdd(tileCount, 1u);
        if (slot < capacity) data[tiles + tileIndex * capacity + slot] = i;
      }
    }
  }
  barrier();
  if (gl_LocalInvocationIndex == 0u) {
    uint n = tileCount;
    data[tileIndex] = min(n, capacity);
    if (n > capacity) {
      atomicAdd(header[0], 1u);             // tiles that overflowed
      atomicAdd(header[1], n - capacity);   // light-tile pairs dropped
    }
    atomicMax(header[2], n);                // the most lights any tile wanted
  }
}
