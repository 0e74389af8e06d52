#version 460
// SsaoBlurPass: a bilateral box over exactly one 4x4 noise period (offsets -2..+1), so the
// 16 direction sets average out, weighted by depth and normal similarity so AO does not
// bleed across silhouettes or between surfaces. Each 8x8 workgroup first decodes the
// 11x11 texels its taps touch (depth, normal, raw AO) into shared memory once, instead of
// 16 times per pixel: decoding dominated the blur's cost.
// SSAO_HALF: the raw AO is half size (ssao.comp's SSAO_HALF); the same 4x4 box over one noise
// period of half-size texels around the pixel's own texel, weighted against the full-size
// pixel's own depth and normal, upsamples it without crossing silhouettes (a depth-aware
// upsample). A texel's depth and normal are those of the nearest of its 2x2 pixels, as
// SsaoPass chose them.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/depth.h"
#include "shared/gpu_types.h"
#include "shared/octahedral.h"

// Normal weights cost a decode per texel; the fast preset blurs on depth alone.
layout(constant_id = 0) const bool kNormalWeights = true;
// Temporal AO accumulated before the blur (docs/temporal.md): the input holds AO and its age
// (RG), and the neighbours' weight shrinks with the centre's age, from 1 at age 1 to 0 at
// kShrinkAge frames: history that already averaged that many direction sets needs no blur.
layout(constant_id = 1) const uint kShrinkAge = 0;  // 0: a plain blur
// BLUR_TILES (with kShrinkAge, TemporalSettings::blurTiles): the temporal resolve has written
// every pixel's result whose footprint is none (age kShrinkAge or more: the blur is a copy
// there) and listed the 8x8 tiles holding a younger pixel; this variant blurs only those,
// one tile per work group iteration, striding through the list by the groups dispatched.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
#include "lib/camera.glsl"
layout(set = 0, binding = 1) uniform texture2D depthImage;
layout(set = 0, binding = 2) uniform texture2D gbuffer1;
layout(set = 0, binding = 3) uniform texture2D aoRaw;
layout(set = 0, binding = 4, r16f) uniform writeonly image2D aoOut;
#ifdef SSAO_HALF
const int kApron = 7;  // 4 half-size texels per 8 pixels + 3
#else
const int kApron = 11;  // 8 + 3: taps reach 2 texels left/up and 1 right/down
#endif
layout(push_constant, std430) uniform Push { GpuSsaoPush pc; };  // extent: output, raw AO size
#ifdef BLUR_TILES
layout(set = 0, binding = 12, std430) readonly buffer Tiles { uint tileCount; uint tiles[]; };
#endif
// Per texel, one vec4: linear depth (0 for sky), raw AO (-1: unusable), the octahedral
// normal as stored (decoded per tap). One shared load per tap: on llvmpipe each shared load
// is a loop over the SIMD lanes, so three arrays cost three loops per tap (docs/benchmarks.md).
shared vec4 sTexel[kApron * kApron];

// One pixel's blurred AO from the shared texels of its tile (origin: the texels' first).
void blurPixel(ivec2 p, ivec2 origin) {
  if (any(greaterThanEqual(uvec2(p), pc.extent.xy))) return;
#ifdef SSAO_HALF
  ivec2 local = (p >> 1) - origin;
  int c = local.y * kApron + local.x;
  float dc = texelFetch(depthImage, p, 0).r;
  if (!(dc > 0.0)) {
    imageStore(aoOut, p, vec4(1.0));
    return;
  }
  float tc = viewDistance(dc);
  vec3 nc = kNormalWeights ? octDecode(texelFetch(gbuffer1, p, 0).rg) : vec3(0.0);
#else
  ivec2 local = ivec2(gl_LocalInvocationID.xy) + 2;
  int c = local.y * kApron + local.x;
  float tc = sTexel[c].x;
  if (!(tc > 0.0)) {
    imageStore(aoOut, p, vec4(1.0));
    return;
  }
  vec3 nc = kNormalWeights ? octDecode(sTexel[c].zw) : vec3(0.0);
#endif
  float shrink = 1.0;
#ifndef SSAO_HALF
  if (kShrinkAge > 1u) {
    float age = texelFetch(aoRaw, p, 0).g;
    shrink = clamp((float(kShrinkAge) - age) / float(kShrinkAge - 1u), 0.0, 1.0);
  }
#endif
  float sum = 0.0, weight = 0.0;
  const float invRange = 1.0 / (0.05 * tc);  // the depth weight's 5 % of the centre's distance
  for (int dy = -2; dy <= 1; ++dy) {
    for (int dx = -2; dx <= 1; ++dx) {
      int i = (local.y + dy) * kApron + local.x + dx;
      vec4 q = sTexel[i];
      float tq = q.x;
      float ao = q.y;
      if (!(tq > 0.0) || ao < 0.0) continue;
      // Depth: linear falloff to 0 at a 5 % relative depth difference. Normal: cos^8.
      float wd = max(1.0 - abs(tq - tc) * invRange, 0.0);
      float wq = wd;
      if (kNormalWeights) {
        // cos^2 of the angle to the centre's unit normal from the tap's unnormalised
        // octahedral vector v: dot(v, nc)^2 / dot(v, v) where dot(v, nc) > 0, one division
        // where the normalisation cost a square root and a division (5 % of the pass on
        // lavapipe, docs/ssao.md).
        vec3 v = octUnfold(q.zw);
        float dn = max(dot(v, nc), 0.0);
        float c2 = dn * dn / dot(v, v), c4 = c2 * c2;
        wq *= c4 * c4;
      }
      if (dx != 0 || dy != 0) wq *= shrink;
      sum += ao * wq;
      weight += wq;
    }
  }
  float own = sTexel[c].y;
  float result = weight > 0.0 ? sum / weight : (own >= 0.0 ? own : 1.0);
  imageStore(aoOut, p, vec4(clamp(result, 0.0, 1.0)));
}

// The pixel of tile `group` that this invocation blurs, written to aoOut (none outside the
// image). Runs in uniform control flow: every invocation reaches its barrier.
void blurTile(uvec2 group) {
#ifdef SSAO_HALF
  ivec2 origin = ivec2(group) * 4 - 2;
  ivec2 hi = ivec2(pc.extent.zw) - 1;
  ivec2 full = ivec2(pc.extent.xy);
#else
  ivec2 origin = ivec2(group) * 8 - 2;
  ivec2 hi = ivec2(pc.extent.xy) - 1;
#endif
  for (uint i = gl_LocalInvocationIndex; i < uint(kApron * kApron); i += 64u) {
    ivec2 q = clamp(origin + ivec2(int(i) % kApron, int(i) / kApron), ivec2(0), hi);
#ifdef SSAO_HALF
    ivec2 src = 2 * q;
    float d = -1.0;
    for (int k = 0; k < 4; ++k) {
      ivec2 s = min(2 * q + ivec2(k & 1, k >> 1), full - 1);
      float ds = texelFetch(depthImage, s, 0).r;
      if (ds > d) {
        d = ds;
        src = s;
      }
    }
#else
    ivec2 src = q;
    float d = texelFetch(depthImage, q, 0).r;
#endif
    bool covered = d > 0.0;  // false for sky and NaN
    float ao = texelFetch(aoRaw, q, 0).r;
    sTexel[i] = vec4(covered ? viewDistance(d) : 0.0,
                     isnan(ao) ? -1.0 : ao,  // keep a bad texel local: -1 marks it unusable
                     covered && kNormalWeights ? texelFetch(gbuffer1, src, 0).rg : vec2(0.0));
  }
  barrier();
  blurPixel(ivec2(group * 8u + gl_LocalInvocationID.xy), origin);
}

void main() {
#ifdef BLUR_TILES
  for (uint t = gl_WorkGroupID.x; t < tileCount; t += gl_NumWorkGroups.x) {
    uint packed = tiles[t];
    blurTile(uvec2(packed & 0xFFFFu, packed >> 16u));
    barrier();  // the next tile's loads overwrite the shared texels
  }
#else
  blurTile(gl_WorkGroupID.xy);
#endif
}
