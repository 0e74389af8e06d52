#version 460
// LightCullingPass: per screen tile, the depth bounds come from the depth pyramid; the tile's
// view-space box (the frustum slice between those bounds, boxed) is tested against each local
// light's bounding sphere. Conservative by construction: a light that can reach any pixel of
// the tile is in its list (zero false negatives); the box is looser than the slice, so some
// lights are listed that reach no pixel.
//
// Bounds (the default): one invocation per tile tests the lights in turn (work groups of 8 x 8
// tiles share the lights' view-space spheres), so its lists are in light order. CULL_GROUPS
// (the mask and boxes modes, and bounds above GLOAM_CULL_SERIAL_MAX_LIGHTS lights): one work
// group per tile, whose invocations bin the tile's pixels (mask, boxes), then test the lights
// side by side; lists in the order the tests finish.
//
// CULL_MASK (Settings::culling = mask): the 2.5D culling of T. Harada, "A 2.5D Culling for
// Forward+" (SIGGRAPH Asia 2012 Technical Briefs), after Harada, McKee and Yang's Forward+
// (Eurographics 2012 short paper). The tile's depth range [tMin, tMax] is cut into 32
// equal bins of view distance; every pixel of the tile sets the bit of its own bin, so the
// 32-bit mask says which depths hold surfaces. A light's sphere covers the bins its view
// distance interval [t - r, t + r] overlaps; a light whose bins hold no surface of the tile
// cannot reach any of its pixels and is dropped. Still conservative: a pixel a sphere
// contains lies within r of its centre along the view axis too, so its bin is in the light's.
// The mask is stored after the lists (tests read it back; shading never looks).
//
// CULL_BOXES (Settings::culling = boxes): the mask, and per occupied bin the view-space
// bounding box of the surface points in it (the pixel centres, reconstructed), as the
// "explicit bounds" of Olsson, Billeter and Assarsson's clustered shading (HPG 2012) with the
// tile's 32 depth bins as clusters. A light is kept only where its sphere meets one of the
// boxes of the bins it overlaps: a light above a floor, inside the tile's frustum and depth
// range but out of reach of the floor, is dropped, which neither the box nor the mask can do.
#ifdef CULL_BOXES
#define CULL_MASK
#endif
#ifdef CULL_MASK
#define CULL_GROUPS
#endif
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/depth.h"
#include "shared/gpu_types.h"

layout(constant_id = 0) const uint kTileSize = 16;
#ifdef CULL_GROUPS
layout(local_size_x = GLOAM_CULL_GROUP) in;
#else
// Bounds: one invocation per tile, 8 x 8 tiles per work group, which stage the local lights in
// view space through shared memory, 64 at a time.
layout(local_size_x = 8, local_size_y = 8) in;
shared vec4 staged[64];
#endif

layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
#include "lib/camera.glsl"
layout(set = 0, binding = 1, std430) readonly buffer Lights { GpuLight lights[]; };
layout(set = 0, binding = 2, std430) buffer Tiles { uint header[GLOAM_TILE_HEADER_UINTS]; uint data[]; };
layout(set = 0, binding = 3) uniform texture2D pyramidClosest;
layout(set = 0, binding = 4) uniform texture2D pyramidFarthest;
layout(push_constant, std430) uniform Push { GpuCullPush pc; };
#ifdef CULL_MASK
layout(set = 0, binding = 5) uniform texture2D depthBuffer;
shared uint tileMask;
shared float binScale;  // bins per unit of view distance
#endif
#ifdef CULL_BOXES
// Per bin and axis, the surface points' bounds as order-preserving uints (atomicMin/Max).
shared uint binLo[96];
shared uint binHi[96];
uint orderedBits(float f) {
  uint u = floatBitsToUint(f);
  return (u & 0x80000000u) != 0u ? ~u : u | 0x80000000u;
}
float fromOrderedBits(uint u) {
  return uintBitsToFloat((u & 0x80000000u) != 0u ? u & 0x7FFFFFFFu : ~u);
}
#endif

#ifdef CULL_GROUPS
shared uint tileCount;
shared vec3 boxMin;
shared vec3 boxMax;
shared bool tileEmpty;
shared float tileNear;  // the widened view-distance bounds the box was built from
#endif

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

// The tile's view-space box (the frustum slice between its pyramid depth bounds, boxed and
// widened so that float rounding never shrinks it) and the widened view-distance bounds it
// was built from; false where the tile shows only sky.
bool tileBox(uvec2 tile, out vec3 boxLo, out vec3 boxHi, out float tMin, out float tMax) {
  ivec2 texel = pc.pyramid.z != 0u ? ivec2(0) : ivec2(tile);
  int level = int(pc.lights.w);
  float closest = texelFetch(pyramidClosest, texel, level).r;
  float farthest = texelFetch(pyramidFarthest, texel, level).r;
  boxLo = boxHi = vec3(0.0);
  tMin = tMax = 0.0;
  if (!(closest > 0.0)) return false;
  tMin = projectedViewDistance(closest) * (1.0 - 1e-4);
  tMax = projectedViewDistance(min(farthest, 1.0)) * (1.0 + 1e-4);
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
  boxLo = lo - pad;
  boxHi = hi + pad;
  return true;
}

// Once a tile's count n is known: the count (clamped to the capacity), the frame's overflow
// totals and the largest count any tile wanted.
void storeCount(uint tileIndex, uint n, uint capacity) {
  data[tileIndex] = min(n, capacity);
  if (n > capacity) {
    atomicAdd(header[0], 1u);             // tiles that overflowed
    atomicAdd(header[1], n - capacity);   // light-tile pairs dropped
  }
  atomicMax(header[2], n);                // the most lights any tile wanted
}

#ifndef CULL_GROUPS
void main() {
  uvec2 tile = gl_GlobalInvocationID.xy;
  bool inGrid = all(lessThan(tile, pc.extent.zw));
  uint tileIndex = tile.y * pc.extent.z + tile.x;
  vec3 lo, hi;
  float tMin, tMax;
  bool live = inGrid && tileBox(tile, lo, hi, tMin, tMax);
  uint capacity = pc.lights.z;
  uint list = pc.extent.z * pc.extent.w + tileIndex * capacity;
  uint n = 0u;
  // Every invocation takes part in each chunk's barriers (the loop bounds are uniform); lists
  // come out in light order, so shading sums a pixel's lights in the same order everywhere.
  for (uint base = pc.lights.x; base < pc.lights.y; base += 64u) {
    uint i = base + gl_LocalInvocationIndex;
    vec4 sphere = i < pc.lights.y ? lights[i].cullSphere : vec4(0.0);
    staged[gl_LocalInvocationIndex] =
        sphere.w > 0.0 ? vec4((camera.view * vec4(sphere.xyz, 1.0)).xyz, sphere.w) : vec4(0.0);
    barrier();
    uint chunk = min(64u, pc.lights.y - base);
    if (live) {
      // The chunk's hits as a 64-bit mask, then the list from it in light order: a store per
      // hit, where a store per test ran for every lane of every test on a CPU device (a
      // masked store is a loop over the lanes): the 1024-light demo's culling 10.8-12.3 ->
      // 6.4-6.6 ms at 1280x720 (docs/lighting.md).
      uvec2 hits = uvec2(0u);
      for (uint j = 0u; j < chunk; ++j) {
        vec4 c = staged[j];
        vec3 d = c.xyz - clamp(c.xyz, lo, hi);
        bool hit = c.w > 0.0 && dot(d, d) <= c.w * c.w * (1.0 + 1e-4);
        uint b = 1u << (j & 31u);
        uvec2 bit = j < 32u ? uvec2(b, 0u) : uvec2(0u, b);
        hits |= hit ? bit : uvec2(0u);
      }
      for (uint w = 0u; w < 2u; ++w) {
        uint bits = w == 0u ? hits.x : hits.y;
        while (bits != 0u) {
          uint j = uint(findLSB(bits)) + 32u * w;
          bits &= bits - 1u;
          if (n < capacity) data[list + n] = base + j;
          ++n;
        }
      }
    }
    barrier();
  }
  if (inGrid) storeCount(tileIndex, n, capacity);
}
#else
void main() {
  uvec2 tile = gl_WorkGroupID.xy;
  uint tileIndex = tile.y * pc.extent.z + tile.x;
  if (gl_LocalInvocationIndex == 0u) {
    tileCount = 0u;
    vec3 lo, hi;
    float tMin, tMax;
    tileEmpty = !tileBox(tile, lo, hi, tMin, tMax);
    boxMin = lo;
    boxMax = hi;
    tileNear = tMin;
#ifdef CULL_MASK
    binScale = 32.0 / max(tMax - tMin, 1e-30);
    tileMask = 0u;
#endif
  }
#ifdef CULL_BOXES
  for (uint k = gl_LocalInvocationIndex; k < 96u; k += GLOAM_CULL_GROUP) {
    binLo[k] = 0xFFFFFFFFu;
    binHi[k] = 0u;
  }
#endif
  barrier();
  uint capacity = pc.lights.z;
  uint tiles = pc.extent.z * pc.extent.w;
#ifdef CULL_MASK
  // Each pixel's bin. Sky (depth 0) holds no surface and sets nothing.
  if (!tileEmpty) {
    uvec2 origin = tile * kTileSize;
    for (uint p = gl_LocalInvocationIndex; p < kTileSize * kTileSize; p += GLOAM_CULL_GROUP) {
      uvec2 q = origin + uvec2(p % kTileSize, p / kTileSize);
      if (q.x >= pc.extent.x || q.y >= pc.extent.y) continue;
      float d = texelFetch(depthBuffer, ivec2(q), 0).r;
      if (!(d > 0.0)) continue;
      float t = projectedViewDistance(d);
      uint bin = uint(clamp((t - tileNear) * binScale, 0.0, 31.0));
      atomicOr(tileMask, 1u << bin);
#ifdef CULL_BOXES
      vec3 v = viewPoint(vec2(q) + 0.5, t);
      for (uint a = 0u; a < 3u; ++a) {
        atomicMin(binLo[bin * 3u + a], orderedBits(v[a]));
        atomicMax(binHi[bin * 3u + a], orderedBits(v[a]));
      }
#endif
    }
  }
  barrier();
#endif
  if (!tileEmpty) {
    for (uint i = pc.lights.x + gl_LocalInvocationIndex; i < pc.lights.y; i += GLOAM_CULL_GROUP) {
      vec4 s = lights[i].cullSphere;
      if (!(s.w > 0.0)) continue;
      vec3 c = (camera.view * vec4(s.xyz, 1.0)).xyz;
      vec3 d = c - clamp(c, boxMin, boxMax);
      bool hit = dot(d, d) <= s.w * s.w * (1.0 + 1e-4);
#ifdef CULL_MASK
      if (hit) {
        // The sphere's view-distance interval, widened like the box so rounding never drops a
        // bin; the same monotonic mapping as the pixels' bins above.
        float r = s.w * (1.0 + 1e-4) + 1e-4 * abs(c.z) + 1e-6;
        float b0 = clamp((-c.z - r - tileNear) * binScale, 0.0, 31.0);
        float b1 = clamp((-c.z + r - tileNear) * binScale, 0.0, 31.0);
        uint bits = (0xFFFFFFFFu >> (31u - uint(b1))) & (0xFFFFFFFFu << uint(b0));
        hit = (bits & tileMask) != 0u;
#ifdef CULL_BOXES
        // The boxes of the occupied bins the sphere overlaps, widened like the tile's box.
        uint occupied = bits & tileMask;
        hit = false;
        while (occupied != 0u && !hit) {
          uint b = uint(findLSB(occupied));
          occupied &= occupied - 1u;
          vec3 lo = vec3(fromOrderedBits(binLo[b * 3u]), fromOrderedBits(binLo[b * 3u + 1u]),
                         fromOrderedBits(binLo[b * 3u + 2u]));
          vec3 hi = vec3(fromOrderedBits(binHi[b * 3u]), fromOrderedBits(binHi[b * 3u + 1u]),
                         fromOrderedBits(binHi[b * 3u + 2u]));
          vec3 pad = 1e-4 * max(abs(lo), abs(hi)) + 1e-6;
          vec3 e = c - clamp(c, lo - pad, hi + pad);
          hit = dot(e, e) <= s.w * s.w * (1.0 + 1e-4);
        }
#endif
      }
#endif
      if (hit) {
        uint slot = atomicAdd(tileCount, 1u);
        if (slot < capacity) data[tiles + tileIndex * capacity + slot] = i;
      }
    }
  }
  barrier();
  if (gl_LocalInvocationIndex == 0u) {
    storeCount(tileIndex, tileCount, capacity);
#ifdef CULL_MASK
    data[tiles + tiles * capacity + tileIndex] = tileEmpty ? 0u : tileMask;
#endif
  }
}
#endif
