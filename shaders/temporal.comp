#version 460
// TemporalPass: blends this frame's AO (or, with TEMPORAL_SSR, reflection colour and weight)
// with its history reprojected to this frame (docs/temporal.md).
// - Motion: each pixel's position in the previous frame (UV) and its view distance there,
//   from the G-buffer's velocity target (kVelocityTarget: right for moving draws) or rebuilt
//   from depth with the previous camera (static geometry).
// - Rejection: the history is read with bilinear weights over its 4 nearest texels, and a
//   texel counts only when the surface stored there (the previous frame's depth, linearized
//   with its camera, and its G-buffer normal: copies the frame kept) is this surface: view
//   distance within depthTolerance (relative) of the expected one, normals within
//   normalTolerance (cosine). Texels outside the image, a reset (camera.frame.y == 0) and
//   non-finite values count as rejected.
// - Blend: an exponential blend whose weight for the new frame is 1/age, age = the accepted
//   history's age + 1, at most maxHistory; a rejected pixel starts again at age 1 (the new
//   frame alone). The first maxHistory frames are therefore a plain average.
// - SSR: the history colour and weight are clamped to the 3x3 range of the new frame
//   (kClamp), which bounds the ghosting of reflections that moved differently from their
//   surface (their history is found through the surface's motion, not the hit's). Colours
//   blend premultiplied by their weights.
// Output values are always finite and AO within [0, 1], reflection weight within [0, 1].
// TEMPORAL_AO_TILES (AO accumulated before a blur whose footprint shrinks to none at
// kShrinkAge, TemporalSettings::blurTiles): the blur would copy every pixel whose age reached
// kShrinkAge, so this pass writes the blur's output for every pixel itself (the accumulated AO;
// 1 for the sky, as the blur writes it) and lists the 8x8 tiles that hold a younger covered
// pixel: the blur then runs over those tiles only (ssao_blur.comp's BLUR_TILES). By default
// SsaoPass runs this resolve itself (ssao.comp's SSAO_TEMPORAL, TemporalSettings::fusedResolve);
// this variant serves two depth layers and fusedResolve off. The plain AO variant resolves
// AO accumulated after the blur (aoBeforeBlur off, half resolution, blurTiles off).
// The history reads are lib/temporal_history.glsl's, shared with ssao.comp.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#ifdef TEMPORAL_SSR_COMPACT  // SSR over the pixels reflections/classify listed only
#define TEMPORAL_SSR 1
#define SSR_COMPACT 1
#endif
#include "shared/depth.h"
#include "shared/gpu_types.h"
#include "shared/octahedral.h"

layout(constant_id = 0) const bool kVelocityTarget = false;
layout(constant_id = 1) const bool kClamp = true;
layout(constant_id = 2) const uint kShrinkAge = 8u;  // TEMPORAL_AO_TILES: SsaoPass's shrinkAge
layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
#include "lib/camera.glsl"
layout(set = 0, binding = 1) uniform texture2D depthImage;
layout(set = 0, binding = 2) uniform texture2D gbuffer1;
layout(set = 0, binding = 3) uniform texture2D velocity;  // xy UV motion, z previous view distance
layout(set = 0, binding = 4) uniform texture2D current;
layout(set = 0, binding = 5) uniform texture2D history;
layout(set = 0, binding = 6) uniform texture2D historyDepth;    // the previous frame's depth
layout(set = 0, binding = 16) uniform texture2D historyNormal;  // ... and its gbuffer1 normal
#ifdef TEMPORAL_SSR
layout(set = 0, binding = 7, rgba16f) uniform writeonly image2D resolved;
layout(set = 0, binding = 8) uniform texture2D historyAge;
layout(set = 0, binding = 9, r16f) uniform writeonly image2D resolvedAge;
layout(set = 0, binding = 10) uniform texture2D gbuffer2;  // roughness
#define Value vec4
#else
layout(set = 0, binding = 7, rg16f) uniform writeonly image2D resolved;  // x AO, y age
#define Value float
#endif
#ifdef TEMPORAL_AO_TILES
layout(set = 0, binding = 11, r16f) uniform writeonly image2D aoFinal;  // the blur's output
// count, then x | y << 16 per listed 8x8 tile (cleared to 0 before this pass).
layout(set = 0, binding = 12, std430) buffer Tiles { uint tileCount; uint tiles[]; };
// vkCmdDispatchIndirect's x, y, z for the blur (cleared to 0, 1, 1).
layout(set = 0, binding = 13, std430) buffer TileArgs { uint tileGroups[3]; };
// One flag per 8x8 tile: listed already (cleared to 0).
layout(set = 0, binding = 14, std430) buffer TileFlags { uint tileFlags[]; };
#endif
layout(push_constant, std430) uniform Push { GpuTemporalPush pc; };
#include "lib/temporal_history.glsl"

// A new frame's value, made safe: a non-finite one is "nothing known" (AO 1, no reflection).
Value loadCurrent(ivec2 q) {
  vec4 v = texelFetch(current, q, 0);
#ifdef TEMPORAL_SSR
  return finite4(v) ? vec4(clamp(v.rgb, vec3(0.0), vec3(GLOAM_HDR_MAX)), clamp(v.a, 0.0, 1.0))
                    : vec4(0.0);
#else
  return finite4(v) ? clamp(v.r, 0.0, 1.0) : 1.0;
#endif
}

void store(ivec2 p, Value v, float age) {
#ifdef TEMPORAL_SSR
  imageStore(resolved, p, v);
  imageStore(resolvedAge, p, vec4(age));
#else
#ifdef TEMPORAL_AO_TILES
  storeAoTiles(p, v, age, ivec2(pc.extent.xy));  // the sky: resolvePixel's storeSkyTiles
#else
  imageStore(resolved, p, vec4(v, age, 0.0, 0.0));
#endif
#endif
}

void resolvePixel(ivec2 p) {
  ivec2 size = ivec2(pc.extent.xy);
  if (any(greaterThanEqual(p, size))) return;
  float d = texelFetch(depthImage, p, 0).r;
#ifdef TEMPORAL_SSR
  // The sky and a surface that does not reflect show no reflection, whatever the history
  // holds (a texel of a mirror beside a rough surface, with the same depth and normal, passes
  // the geometry tests): the pixels the compacted trace does not list, as it leaves them.
  if (!(d > 0.0) || !(texelFetch(gbuffer2, p, 0).r < pc.params.w)) {
    store(p, Value(0.0), 0.0);
    return;
  }
#endif
  Value cur = loadCurrent(p);
  if (!(d > 0.0)) {  // sky: nothing to accumulate
#ifdef TEMPORAL_AO_TILES
    storeSkyTiles(p, cur);
#else
    store(p, cur, 1.0);
#endif
    return;
  }
  vec2 ndc = (vec2(p) + 0.5) * camera.viewport.zw * 2.0 - 1.0;
  vec4 w = camera.invViewProj * vec4(ndc, d, 1.0);
  vec2 prevUv;
  float prevDepth;
  previousPosition(p, w.xyz / w.w, prevUv, prevDepth);
  vec3 N = octDecode(texelFetch(gbuffer1, p, 0).rg);
  Value hist;
  float histAge;
  float weight = readHistory(size, prevUv, prevDepth, N, pc.params.y, pc.params.z, hist, histAge);
#ifdef TEMPORAL_SSR
  if (!(weight > 1e-3)) {  // disoccluded, off-screen, reset: the new frame alone
    store(p, cur, 1.0);
    return;
  }
  hist.rgb = hist.a > 0.0 ? hist.rgb / hist.a : vec3(0.0);
  float age = min(histAge + 1.0, pc.params.x);
  float alpha = 1.0 / age;
  if (kClamp) {
    // The colour range of the new frame's reflecting neighbours (a texel that reflects
    // nothing this frame has no colour to bound it with) and the range of their weights.
    vec3 lo = vec3(GLOAM_HDR_MAX), hi = vec3(0.0);
    float wlo = cur.a, whi = cur.a;
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x) {
        vec4 c = loadCurrent(clamp(p + ivec2(x, y), ivec2(0), size - 1));
        wlo = min(wlo, c.a);
        whi = max(whi, c.a);
        if (c.a > 0.0) {
          lo = min(lo, c.rgb);
          hi = max(hi, c.rgb);
        }
      }
    if (all(lessThanEqual(lo, hi))) hist.rgb = clamp(hist.rgb, lo, hi);
    hist.a = clamp(hist.a, wlo, whi);
  }
  // Colours blend weighted by their reflection weights (premultiplied): a frame whose ray
  // found nothing adds weight 0, not black.
  float a = mix(hist.a, cur.a, alpha);
  vec3 rgb = mix(hist.rgb * hist.a, cur.rgb * cur.a, alpha) / max(a, 1e-6);
  Value v = a > 0.0 ? vec4(clamp(rgb, vec3(0.0), vec3(GLOAM_HDR_MAX)), clamp(a, 0.0, 1.0))
                    : vec4(0.0);
  store(p, v, age);
#else
  float age;
  float v = blendAo(cur, hist, histAge, weight, pc.params.x, age);
  store(p, v, age);
#endif
}

#ifdef SSR_COMPACT
// SSR_COMPACT: only the pixels the trace listed (roughness below the cutoff, not the sky); every
// other pixel keeps the cleared 0 (no reflection, age 0), what resolvePixel gives it.
#include "lib/pixel_list.glsl"
void main() {
  for (uint i = listFirst(); i < listCount; i += listStride()) resolvePixel(listedPixel(i));
}
#else
void main() { resolvePixel(ivec2(gl_GlobalInvocationID.xy)); }
#endif
