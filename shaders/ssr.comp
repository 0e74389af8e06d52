#version 460
// ReflectionPass: screen-space reflections of the lit HDR image.
//
// For a pixel with roughness below the cutoff: the view ray is reflected about the
// G-buffer normal (jittered for rough surfaces by the 4x4 noise tile: R' = normalize(R +
// roughness^2 x a tangent-plane offset of length <= 1)), clipped to the near plane and
// projected. Along the projected segment both screen position and reversed-Z depth are
// affine, so the ray is a line in (x, y, d).
//
// kHiZ: the traversal steps through the closest-depth pyramid (level 0 = the depth buffer or
// its copy, level k = pyramid level k-1, 2^k px cells): if the segment of the ray inside the
// current cell stays in front of the cell's closest surface, the cell is empty: skip to its
// exit and ascend a level; otherwise descend; at level 0 the pixel is tested. Otherwise (the linear
// baseline) the ray advances kSteps equal steps. Both share the hit logic:
//   - a sample whose surface is behind the ray within `thickness` (world) and faces the ray
//     is a hit candidate, unless the ray crosses that pixel's tangent plane more than a pixel
//     further on; the candidate with the smallest depth error of the first run of samples
//     within the shell is kept (the ray stops when that run ends: a later surface does not
//     replace the first one it crossed);
//   - a surface more than `thickness` in front of the ray is an occluder: the ray stops,
//     unless kRecover > 0 occluders may be passed (consecutive occluded samples are one
//     occluder);
//   - iterations are capped (kMaxIterations), and the ray stops at the screen edge.
// The weight fades with the depth error, near the screen border, for nearly back-facing
// hits, with roughness, and with ray length. Output: reflected colour + weight.
// DEPTH_BACK (Settings::depthLayers = 2): where the second depth layer knows a surface's back
// face, a ray behind that back face passes behind the object and goes on (no occluder, no
// hit); in front of it, and where no back face is known (double-sided surfaces, none behind),
// the constant `thickness` rules stay. The Hi-Z skip still
// uses the front pyramid (docs/ssr.md, "Second depth layer").
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#ifdef SSR_COMPACT_DEPTH_BACK  // the compacted trace with the second depth layer
#define SSR_COMPACT 1
#define DEPTH_BACK 1
#endif
#include "shared/depth.h"
#include "shared/gpu_types.h"
#include "shared/octahedral.h"
#include "shared/probe.h"

layout(constant_id = 0) const bool kHiZ = true;
layout(constant_id = 1) const uint kMaxIterations = 64;
layout(constant_id = 2) const uint kSteps = 32;
layout(constant_id = 3) const uint kRecover = 0;
// Tests and the bench read where each ray hit and how many iterations it took.
layout(constant_id = 4) const bool kWriteHits = false;
// Environment fallback (SsrSettings::fallback: 0 none, 1 sky, 2 probe): what the screen cannot
// answer reflects the sky or the probe, blended by the hit's own weight; the roughness fade
// still applies to the whole.
layout(constant_id = 5) const int kFallback = 0;
// 1: the closest chain's mip 0 is a copy of the depth buffer (FramePlan::pyramidFullRes), so
// level k is its mip k and every Hi-Z iteration fetches one image; 0: level 0 is the depth
// buffer and level k the chain's mip k - 1 (a divergent row then runs both fetches).
layout(constant_id = 6) const uint kPyramidBase = 0;
const bool kAnyFallback = kFallback != 0;  // any fallback
const bool kProbe = kFallback == 2;
layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
#include "lib/camera.glsl"
layout(set = 0, binding = 1) uniform texture2D depthImage;
layout(set = 0, binding = 2) uniform texture2D gbuffer1;
layout(set = 0, binding = 3) uniform texture2D gbuffer2;
layout(set = 0, binding = 4) uniform texture2D hdr;
layout(set = 0, binding = 5) uniform texture2D pyramidClosest;
layout(set = 0, binding = 6) uniform texture2D noiseTile;
layout(set = 0, binding = 7, rgba16f) uniform writeonly image2D reflection;
layout(set = 0, binding = 8, rgba32f) uniform writeonly image2D hits;  // x, y, iterations, fallback share
#ifdef DEPTH_BACK
// The second depth layer (Settings::depthLayers = 2): the nearest back face behind each
// pixel's visible surface; 0 where none, equal to the depth where the surface is double-sided.
layout(set = 0, binding = 9) uniform texture2D depthBack;
#endif
// The probe (shared/probe.h): six faces of lit colour and distance; a 1x1 placeholder unless
// kProbe.
layout(set = 0, binding = 10) uniform texture2DArray probeImage;
layout(push_constant, std430) uniform Push { GpuSsrPush pc; };

// The hemispherical ambient (sky above, ground below) in direction r: the environment a ray
// that leaves the screen reflects with the fallback on.
vec3 environment(vec3 r) {
  return mix(camera.ambientGround.rgb, camera.ambientSky.rgb, clamp(r.y * 0.5 + 0.5, 0.0, 1.0));
}

// The probe's texel nearest direction d: colour and distance (0: the sky).
vec4 probeNearest(vec3 d) {
  uint face = probeFaceOf(d);
  ivec2 size = textureSize(probeImage, 0).xy;
  ivec2 t = clamp(ivec2(probeFaceUv(d, face) * vec2(size)), ivec2(0), size - 1);
  return texelFetch(probeImage, ivec3(t, int(face)), 0);
}

// The probe's colour in direction d, bilinear within the face (clamped at its edges).
vec3 probeColor(vec3 d) {
  uint face = probeFaceOf(d);
  ivec2 size = textureSize(probeImage, 0).xy;
  vec2 x = probeFaceUv(d, face) * vec2(size) - 0.5;
  ivec2 i0 = ivec2(floor(x));
  vec2 f = x - floor(x);
  ivec2 a = clamp(i0, ivec2(0), size - 1), b = clamp(i0 + 1, ivec2(0), size - 1);
  int l = int(face);
  vec3 c00 = texelFetch(probeImage, ivec3(a.x, a.y, l), 0).rgb;
  vec3 c10 = texelFetch(probeImage, ivec3(b.x, a.y, l), 0).rgb;
  vec3 c01 = texelFetch(probeImage, ivec3(a.x, b.y, l), 0).rgb;
  vec3 c11 = texelFetch(probeImage, ivec3(b.x, b.y, l), 0).rgb;
  return mix(mix(c00, c10, f.x), mix(c01, c11, f.x), f.y);
}

// Where the ray P + t R meets what the probe saw (distance impostors, Szirmay-Kalos et al.
// 2005, "Approximate Ray-Tracing on the GPU with Distance Impostors"). The march steps so that
// the point's direction from the probe turns by about kProbeTexels texels per step (the step
// grows with the distance from the probe, and along rays that run away from it), at most
// kProbeSteps steps up to pc.probe.w. A step whose point lies behind the surface the probe sees
// in its direction brackets a crossing, which bisection refines. A crossing whose remaining gap
// exceeds the thickness (plus 2 % of the distance) is the ray passing behind something the
// probe sees in front of it: the march goes on. No crossing: the sky in the ray's direction, as
// without the probe.
const int kProbeSteps = 64;
const int kProbeBisections = 5;
const float kProbeTexels = 4.0;
vec3 probeRadiance(vec3 P, vec3 R) {
  vec3 C = pc.probe.xyz;
  // Where the ray leaves the box of everything drawn (and the probe): nothing lies beyond.
  vec3 invR = 1.0 / mix(min(R, vec3(-1e-12)), max(R, vec3(1e-12)), step(vec3(0.0), R));
  vec3 tFar = max((pc.probeBoxMin.xyz - P) * invR, (pc.probeBoxMax.xyz - P) * invR);
  float tMax = min(pc.probe.w, max(min(tFar.x, min(tFar.y, tFar.z)), 0.0));
  float texel = 2.0 / float(textureSize(probeImage, 0).x);  // radians at a face's centre
  float tPrev = 0.0;
  for (int i = 0; i < kProbeSteps && tPrev < tMax; ++i) {
    vec3 v0 = P + R * tPrev - C;
    float l0 = max(length(v0), 1e-6);
    float turn = max(length(cross(R, v0 / l0)), 0.25);
    float t = min(tPrev + kProbeTexels * texel * l0 / turn, tMax);
    vec3 v = P + R * t - C;
    float stored = probeNearest(v).a;
    if (stored > 0.0 && length(v) >= stored) {
      float a = tPrev, b = t;
      for (int k = 0; k < kProbeBisections; ++k) {
        float m = 0.5 * (a + b);
        vec3 vm = P + R * m - C;
        float sm = probeNearest(vm).a;
        if (sm > 0.0 && length(vm) >= sm) b = m;
        else a = m;
      }
      vec3 vh = P + R * b - C;
      vec4 seen = probeNearest(vh);
      if (length(vh) - seen.a <= pc.params.y + 0.02 * length(vh)) return probeColor(vh);
    }
    tPrev = t;
  }
  return environment(R);
}

// What the fallback reflects at P in direction r: the probe, or the sky.
vec3 fallbackColor(vec3 P, vec3 r) {
  return kProbe ? probeRadiance(P, r) : environment(r);
}

// With the fallback, every reflective pixel writes: the hit's colour blended with the sky (or
// the probe) by the hit's weight (0 without a hit), at the roughness fade. A full-weight hit
// reads no fallback.
// kWriteHits: what the trace found (hit pixel, iterations), stored with the fallback's share.
vec3 traced = vec3(-1.0, -1.0, 0.0);
void writeFallback(ivec2 p, vec3 P, vec3 r, vec3 hitColor, float hitWeight, float wRough) {
  float w = clamp(hitWeight, 0.0, 1.0);
  if (kWriteHits) imageStore(hits, p, vec4(traced, 1.0 - w));
  vec3 c = w >= 1.0 ? hitColor : mix(fallbackColor(P, r), hitColor, w);
  if (!(wRough > 0.0) || any(isnan(c))) return;
  imageStore(reflection, p, vec4(clamp(c, vec3(0.0), vec3(GLOAM_HDR_MAX)), wRough));
}

vec3 worldAt(vec2 pix, float d) {
  vec2 ndc = pix * camera.viewport.zw * 2.0 - 1.0;
  vec4 w = camera.invViewProj * vec4(ndc, d, 1.0);
  return w.xyz / w.w;
}

// Closest depth of the level-`level` cell containing pixel p (level 0: the depth buffer, or
// its copy in the chain's mip 0).
float closestAt(ivec2 p, int level) {
  if (kPyramidBase == 1u) return texelFetch(pyramidClosest, p >> level, level).r;
  if (level == 0) return texelFetch(depthImage, p, 0).r;
  return texelFetch(pyramidClosest, p >> level, level - 1).r;
}

// One pixel's reflection ray (every return leaves the cleared outputs as they are).
void tracePixel(ivec2 p) {
  ivec2 size = ivec2(pc.extent.xy);
  if (any(greaterThanEqual(p, size))) return;
  // The outputs are cleared before the dispatch (reflection 0, hits -1): only pixels that
  // trace a ray write them.
  float roughness = texelFetch(gbuffer2, p, 0).r;
  if (roughness >= pc.params.z) return;
  float d = texelFetch(depthImage, p, 0).r;
  if (!(d > 0.0)) return;

  vec3 P = worldAt(vec2(p) + 0.5, d);
  vec3 N = octDecode(texelFetch(gbuffer1, p, 0).rg);
  vec3 V = -toViewer(P);
  vec3 R = reflect(V, N);
  if (roughness > 0.0) {
    vec2 noise = texelFetch(noiseTile, p & 3, 0).rg;
    // Temporal SSR: frame k shifts the jitter by the R2 sequence (docs/temporal.md).
    if ((camera.frame.z & 2u) != 0u) noise = fract(noise + camera.sequence.xy);
    noise = noise * 2.0 - 1.0;
    vec3 T = normalize(abs(N.y) < 0.99 ? cross(N, vec3(0, 1, 0)) : cross(N, vec3(1, 0, 0)));
    vec3 B = cross(N, T);
    R = normalize(R + roughness * roughness * (T * noise.x + B * noise.y));
  }
  if (dot(R, N) <= 0.0) return;
  float wRough = 1.0 - clamp(roughness / pc.params.z, 0.0, 1.0);

  // End point, clipped in front of the near plane (rays towards the camera).
  float len = pc.params.x;
  vec4 c0 = camera.viewProj * vec4(P, 1.0);
  vec4 c1 = camera.viewProj * vec4(P + R * len, 1.0);
  float zNear = camera.depthParams.x;
  float t0 = clipViewDistance(c0), t1 = clipViewDistance(c1);
  if (t1 < zNear) {
    float f = (t0 - zNear) / max(t0 - t1, 1e-12);
    len *= clamp(f, 0.0, 1.0) * 0.999;
    c1 = camera.viewProj * vec4(P + R * len, 1.0);
  }
  vec2 s0 = (c0.xy / c0.w * 0.5 + 0.5) * vec2(size);
  vec2 s1 = (c1.xy / c1.w * 0.5 + 0.5) * vec2(size);
  float d0 = c0.z / c0.w, d1 = c1.z / c1.w;
  vec2 delta = s1 - s0;
  float L = length(delta);
  if (!(L > 0.5)) {  // the ray stays within the pixel (straight at the camera)
    if (kAnyFallback) writeFallback(p, P, R, vec3(0.0), 0.0, wRough);
    return;
  }
  vec2 dir = delta / L;
  float dd = (d1 - d0) / L;  // reversed-Z depth per pixel of travel

  float thickness = pc.params.y;
  float t = 1.0;  // start one pixel away: the pixel itself is the reflector
  int level = 0;
  int maxLevel = int(pc.extent.z);
  uint occluders = 0u;
  bool inOccluder = false;  // the previous sample was behind an occluder
  float bestError = 1e30;
  vec2 bestPix = vec2(-1.0);
  uint iterations = 0u;
  float stepLinear = L / float(kSteps);
  // Per-ray constants of the cell-exit computation: the side of a cell the ray leaves
  // through (0 or 1 per axis) and 1 / direction (huge where the ray is parallel to an axis).
  vec2 exitSide = step(vec2(0.0), dir);
  vec2 invDir = 1.0 / mix(min(dir, vec2(-1e-12)), max(dir, vec2(1e-12)), exitSide);
  // The traversal ends at the ray's end or where it leaves the screen, whichever is first.
  vec2 tEdge = ((vec2(size) - 1e-3) * exitSide - s0) * invDir;
  float tEnd = min(L, min(tEdge.x, tEdge.y));
  for (; iterations < kMaxIterations && t < tEnd; ++iterations) {
    vec2 q = s0 + dir * t;
    ivec2 qi = clamp(ivec2(q), ivec2(0), size - 1);
    float tNext;
    float ds;  // the depth buffer at qi, once the traversal is at level 0
    if (kHiZ) {
      // Distance along the ray to the exit of the current level-`level` cell.
      float cell = float(1 << level);
      vec2 exitT = ((floor(q / cell) + exitSide) * cell - q) * invDir;
      tNext = t + max(min(exitT.x, exitT.y), 1e-3) + 1e-3;
      float closest = closestAt(qi, level);
      // The farther end of the segment in the cell (reversed-Z: the smaller depth).
      float dRayFar = d0 + dd * (dd < 0.0 ? min(tNext, L) : t);
      if (dRayFar > closest) {  // the segment stays in front of everything in the cell
        if (bestPix.x >= 0.0) break;  // the first crossing's run is over
        t = tNext;
        level = min(level + 1, maxLevel);
        inOccluder = false;
        continue;
      }
      if (level > 0) {  // a surface may be crossed here: look closer without moving
        --level;
        continue;
      }
      ds = closest;  // level 0: the cell is the pixel
    } else {
      // Equal steps; the 256-step reference never skips a pixel.
      tNext = t + (kSteps >= 256u ? min(stepLinear, 1.0) : max(stepLinear, 1.0));
      ds = texelFetch(depthImage, qi, 0).r;
    }
    // Level 0 (or a linear step): test the surface at this pixel. In reversed-Z the ray is
    // behind the surface exactly when its depth is smaller; only then linearize.
    float dRay = d0 + dd * t;
    bool occluded = false;
    bool inShell = false;
    if (ds > 0.0 && dRay < ds) {
      float tSurface = viewDistance(ds);
      float tRay = viewDistance(max(dRay, 1e-30));
      float behind = tRay - tSurface;  // > 0: the ray is behind the surface
      if (behind > 0.0) {
        // With the second layer, a ray behind the surface's back face (known: strictly behind
        // the surface) passes behind the object. In front of it the constant rules stay: a
        // candidate within `thickness`, an occluder beyond (an open mesh's "back face" may be
        // another object far behind it).
#ifdef DEPTH_BACK
        float db = texelFetch(depthBack, qi, 0).r;
        bool passes = db > 0.0 && db < ds && behind > viewDistance(db) - tSurface;
#else
        const bool passes = false;
#endif
        if (passes) {
          // The object hides nothing the ray could hit behind it: the ray goes on.
        } else if (behind <= thickness) {
          inShell = true;
          vec3 nh = octDecode(texelFetch(gbuffer1, qi, 0).rg);
          float facing = dot(nh, R);
          if (facing < 0.0 && behind < bestError) {  // faces the ray
            // Where the ray crosses the plane of the surface this pixel shows (its point and
            // normal), as a distance along the screen ray from this sample: more than a pixel
            // ahead, the ray only passes near the pixel's centre depth on its way to a crossing
            // further on (curved or sloped surfaces seen at a slant), not a hit here.
            vec3 Ph = worldAt(vec2(qi) + 0.5, ds);
            float s = dot(Ph - P, nh) / facing;
            vec4 ch = camera.viewProj * vec4(P + R * s, 1.0);
            float ahead = dot((ch.xy / ch.w * 0.5 + 0.5) * vec2(size) - q, dir);
            if (!(s > 0.0 && ch.w > 0.0) || ahead <= 1.0) {
              bestError = behind;
              bestPix = q;
            }
          }
          if (bestError < 0.25 * thickness) break;  // good enough: stop searching
        } else {
          // An occluder far in front of the ray hides whatever is behind it. Recovery counts
          // occluders, not samples: a run of occluded samples is one occluder.
          occluded = true;
          if (bestPix.x < 0.0 && !inOccluder && ++occluders > kRecover) break;
        }
      }
    }
    inOccluder = occluded;
    if (bestPix.x >= 0.0 && !inShell) break;  // the first crossing's run is over
    // The last sample before the ray leaves the screen lies at the edge itself: a ray that
    // crosses a surface in its last pixel (rays along the last row or column) is not lost.
    t = (tNext >= tEnd && t < tEnd - 0.01) ? tEnd - 0.005 : tNext;
    if (kHiZ) level = min(level + 1, maxLevel);
  }
  traced = vec3(bestPix, float(iterations));
  if (kWriteHits) imageStore(hits, p, vec4(traced, 0.0));
  if (bestPix.x < 0.0) {
    if (kAnyFallback) writeFallback(p, P, R, vec3(0.0), 0.0, wRough);
    return;
  }

  ivec2 hit = ivec2(bestPix);
  vec3 color = texelFetch(hdr, hit, 0).rgb;
  vec3 nh = octDecode(texelFetch(gbuffer1, hit, 0).rg);
  vec2 uv = bestPix / vec2(size);
  vec2 border = min(uv, 1.0 - uv);
  float wBorder = smoothstep(0.0, 0.08, min(border.x, border.y));
  float wError = 1.0 - clamp(bestError / thickness, 0.0, 1.0);
  float wFacing = smoothstep(0.0, 0.25, -dot(nh, R));
  float wLength = 1.0 - smoothstep(0.7, 1.0, t / L);
  if (kProbe) {
    // The probe answers for every doubt: the border band, the depth error, a grazing hit and
    // the end of the ray all blend the hit into what the probe sees (measured: docs/ssr.md).
    bool bad = any(isnan(color));
    writeFallback(p, P, R, bad ? vec3(0.0) : color, bad ? 0.0 : wBorder * wLength,
                  wRough * (bad ? 1.0 : wError * wFacing));
    return;
  }
  if (kAnyFallback) {
    // Where the screen runs out (the border band) the sky takes over; a doubtful hit (depth
    // error, grazing, the end of the ray) still fades the whole reflection, as without it.
    bool bad = any(isnan(color));
    writeFallback(p, P, R, bad ? vec3(0.0) : color, bad ? 0.0 : wBorder,
                  wRough * (bad ? 1.0 : wError * wFacing * wLength));
    return;
  }
  float weight = wBorder * wError * wFacing * wRough * wLength;
  if (any(isnan(color)) || !(weight > 0.0)) return;  // faded out: leave the cleared 0
  imageStore(reflection, p, vec4(clamp(color, vec3(0.0), vec3(GLOAM_HDR_MAX)), weight));
}

#ifdef SSR_COMPACT
// The pixels reflections/classify listed (ssr_classify.comp).
#include "lib/pixel_list.glsl"
void main() {
  for (uint i = listFirst(); i < listCount; i += listStride()) tracePixel(listedPixel(i));
}
#else
void main() { tracePixel(ivec2(gl_GlobalInvocationID.xy)); }
#endif
