#version 460
// SsaoPass: ambient occlusion from the depth buffer. Per pixel, kRays cosine-distributed
// directions in the hemisphere around the G-buffer normal, each marched in kSteps steps out
// to `radius` (world units) from a per-pixel start offset. A ray is occluded when a step
// lands behind the depth buffer's surface and that surface point rises above P's tangent
// plane (so a plane never occludes itself, however steep its depth gradient). The 4x4 noise tile rotates the direction set and
// shifts the start offset per pixel, so 16 neighbouring pixels sample 16 different sets
// (SsaoBlurPass then averages them). Range check: a surface much nearer the camera than the
// pixel (more than `range` world units) is not an occluder, so a floating foreground object
// does not darken the background. Border check: a ray that leaves the screen is ignored
// (counted as open), so AO fades out at the edges instead of darkening them.
// DEPTH_BACK (Settings::depthLayers = 2): where the second depth layer knows the back face of
// an object in front of P, a ray is occluded only where it steps through the object, not
// behind it (docs/ssao.md, "Second depth layer"); the range check stays as well.
// SSAO_HALF (Settings::ssao.resolution = half): one texel per 2x2 pixels. The texel stands for
// the nearest of its four pixels (the depth pyramid's closest depth, with that pixel's own
// position and normal), and occluders are looked up in the pyramid's half-size mip, rebuilt at
// the 2x2 block's centre. There the depth is the mean of the block's closest and farthest
// depth: for a plane (depth affine in screen space) that is exactly its depth at the centre,
// where the closest alone would stand up to a pixel's slope in front of it and make planes
// occlude themselves. Where the block spans more than 5 % in depth (a silhouette, or a plane
// seen at a grazing angle: two values cannot tell them apart) the farthest is used, which
// never stands in front of a plane: such a block never invents an occluder, at the price of
// missing one within a pixel of its own silhouette. SsaoBlurPass upsamples.
// SSAO_TEMPORAL (temporal AO accumulated before the blur, at full resolution, with one depth
// layer: TemporalSettings::fusedResolve): this pass also runs TemporalPass's AO resolve
// (temporal.comp's TEMPORAL_AO_TILES) at the pixel it has just traced, reusing its depth,
// normal and position: it writes the accumulated AO and its age, the blur's output where the
// blur would copy, and lists the tiles left to blur; the raw AO is stored only where it is an
// output (SSAO_TEMPORAL_RAW, the same with the raw AO stored).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#ifdef SSAO_TEMPORAL_RAW
#define SSAO_TEMPORAL 1
#define SSAO_STORE_RAW 1
#endif
#include "shared/depth.h"
#include "shared/gpu_types.h"
#include "shared/octahedral.h"

layout(constant_id = 0) const uint kRays = 4;
layout(constant_id = 1) const uint kSteps = 3;
layout(constant_id = 2) const bool kNoise = true;
layout(constant_id = 3) const bool kRangeCheck = true;
layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
#include "lib/camera.glsl"
layout(set = 0, binding = 1) uniform texture2D depthImage;
layout(set = 0, binding = 2) uniform texture2D gbuffer1;
layout(set = 0, binding = 3) uniform texture2D noiseTile;
#ifdef SSAO_TEMPORAL
layout(constant_id = 4) const bool kVelocityTarget = false;
layout(constant_id = 5) const uint kShrinkAge = 8u;  // the blur's TemporalSettings::shrinkAge
#ifdef SSAO_STORE_RAW
layout(set = 0, binding = 15, r16f) uniform writeonly image2D aoRaw;
#endif
layout(set = 0, binding = 4, rg16f) uniform writeonly image2D resolved;  // x AO, y age
layout(set = 0, binding = 7) uniform texture2D velocity;  // xy UV motion, z previous distance
layout(set = 0, binding = 8) uniform texture2D history;   // the resolved image of last frame
layout(set = 0, binding = 9) uniform texture2D historyDepth;   // the previous frame's depth
layout(set = 0, binding = 10) uniform texture2D historyNormal; // ... and its gbuffer1 normal
layout(set = 0, binding = 11, r16f) uniform writeonly image2D aoFinal;  // the blur's output
// The blur's tile list: count, then x | y << 16 per listed tile; its indirect dispatch; one
// flag per tile (all cleared before this pass).
layout(set = 0, binding = 12, std430) buffer Tiles { uint tileCount; uint tiles[]; };
layout(set = 0, binding = 13, std430) buffer TileArgs { uint tileGroups[3]; };
layout(set = 0, binding = 14, std430) buffer TileFlags { uint tileFlags[]; };
#define TEMPORAL_AO_TILES 1
#define Value float
#else
layout(set = 0, binding = 4, r16f) uniform writeonly image2D aoRaw;
#endif
#ifdef SSAO_HALF
layout(set = 0, binding = 5) uniform texture2D pyramidClosest;   // mip 0: half size
layout(set = 0, binding = 6) uniform texture2D pyramidFarthest;  // 2.0: nothing drawn
#endif
#ifdef DEPTH_BACK
// The second depth layer (Settings::depthLayers = 2): the nearest back face behind each
// pixel's visible surface; 0 where none, equal to the depth where the surface is double-sided.
layout(set = 0, binding = 5) uniform texture2D depthBack;
#endif
#ifdef SSAO_TEMPORAL
layout(push_constant, std430) uniform Push { GpuSsaoTemporalPush pc; };
#include "lib/temporal_history.glsl"

// TemporalPass's AO resolve of pixel p (at P, normal N), whose new AO is `cur`.
void resolveAo(ivec2 p, vec3 P, vec3 N, float cur) {
  ivec2 size = ivec2(pc.extent.xy);
  vec2 prevUv;
  float prevDepth;
  previousPosition(p, P, prevUv, prevDepth);
  float hist, histAge;
  float weight = readHistory(size, prevUv, prevDepth, N, pc.temporal.y, pc.temporal.z, hist,
                             histAge);
  float age;
  float v = blendAo(cur, hist, histAge, weight, pc.temporal.x, age);
  storeAoTiles(p, v, age, size);
}
#else
layout(push_constant, std430) uniform Push { GpuSsaoPush pc; };  // extent: AO size, full size
#endif

const float kGoldenAngle = 2.39996323;

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(uvec2(p), pc.extent.xy))) return;
#ifdef SSAO_HALF
  ivec2 full = ivec2(pc.extent.zw);
  ivec2 src = 2 * p;
  float d = -1.0;  // stays < 0 (sky) when all four are sky or NaN
  for (int k = 0; k < 4; ++k) {
    ivec2 q = min(2 * p + ivec2(k & 1, k >> 1), full - 1);
    float dq = texelFetch(depthImage, q, 0).r;
    if (dq > d) {
      d = dq;
      src = q;
    }
  }
#else
  ivec2 full = ivec2(pc.extent.xy);
  ivec2 src = p;
  float d = texelFetch(depthImage, p, 0).r;
#endif
#ifdef SSAO_TEMPORAL
  if (!(d > 0.0)) {  // the sky: nothing occludes, nothing accumulates (as the resolve writes it)
    storeSkyTiles(p, 1.0);
#ifdef SSAO_STORE_RAW
    imageStore(aoRaw, p, vec4(1.0));
#endif
    return;
  }
#else
  if (!(d > 0.0) || !(pc.params.x > 0.0)) {
    imageStore(aoRaw, p, vec4(1.0));  // sky, or a zero radius: nothing occludes
    return;
  }
#endif
  vec2 ndc = (vec2(src) + 0.5) * camera.viewport.zw * 2.0 - 1.0;
  vec4 w = camera.invViewProj * vec4(ndc, d, 1.0);
  vec3 P = w.xyz / w.w;
  vec3 N = octDecode(texelFetch(gbuffer1, src, 0).rg);
  float tPixel = viewDistance(d);

  // Orthonormal basis around N (Duff et al. 2017, "Building an Orthonormal Basis, Revisited").
  float sgn = N.z >= 0.0 ? 1.0 : -1.0;
  float a = -1.0 / (sgn + N.z);
  float b = N.x * N.y * a;
  vec3 T = vec3(1.0 + sgn * N.x * N.x * a, sgn * b, -sgn * N.x);
  vec3 B = vec3(b, sgn + N.y * N.y * a, -N.y);

  vec2 noise = kNoise ? texelFetch(noiseTile, p & (GLOAM_SSAO_NOISE_SIZE - 1), 0).rg
                      : vec2(0.0, 0.5);
  // Temporal AO: frame k shifts every texel's rotation and start offset by the R2 sequence
  // (docs/temporal.md), so accumulated frames sample new directions at every pixel.
  // The offsets stay within the tile's [0.05, 0.95] (noiseTile()).
  if ((camera.frame.z & 1u) != 0u)
    noise = vec2(fract(noise.x + camera.sequence.x),
                 0.05 + 0.9 * fract((noise.y - 0.05) / 0.9 + camera.sequence.y));
  float rotation = noise.x * 6.28318531;
  float radius = pc.params.x, range = pc.params.y;
  // Height above the tangent plane below which a surface is P's own (float noise, normal
  // quantization): a fraction of the radius plus a relative term for depth precision.
  float bias = pc.params.z * radius + 1e-4 * tPixel;
  // A sample's height above P's tangent plane, dot(X - P, N) for the point X = h.xyz / h.w
  // rebuilt from its pixel (h = invViewProj x (ndc, depth, 1)), is dot(h, plane) / h.w with
  // plane = (N, -dot(N, P)), and dot(h, plane) = dot((ndc, depth, 1), transpose(invViewProj) x
  // plane): one product per pixel here, two dot products per step below instead of the
  // matrix product, the divide of three coordinates and the subtraction.
  // ndc = centre x 2 / size - 1 for a pixel centre in pixels, folded in here too: a step dots
  // (centre, depth, 1) with these two.
  vec4 planeClip = vec4(N, -dot(N, P)) * camera.invViewProj;
  vec4 wRow = vec4(camera.invViewProj[0][3], camera.invViewProj[1][3], camera.invViewProj[2][3],
                   camera.invViewProj[3][3]);
  vec2 toNdc = 2.0 * camera.viewport.zw;
  vec4 planeAt = vec4(planeClip.xy * toNdc, planeClip.z, planeClip.w - planeClip.x - planeClip.y);
  vec4 wAt = vec4(wRow.xy * toNdc, wRow.z, wRow.w - wRow.x - wRow.y);
  // Clip positions in pixel units: x' = (x + w) x size / 2, so x' / w is the pixel coordinate
  // (ndc x 0.5 + 0.5) x size; z and w stay.
  vec2 halfSize = 0.5 * vec2(full);
#ifndef DEPTH_BACK
  // One layer compares depths, not view distances (reversed-Z: nearer is larger), so a step
  // needs no linearization of the depth it reads: "the surface is nearer than the sample" is
  // ds > the sample's depth, and the range check's "more than `range` nearer than P" is
  // ds > dRange, the depth of view distance tPixel - range.
  float dRange = depthOfViewDistance(tPixel - range, camera.depthParams.x, camera.depthParams.y,
                                     camera.depthParams.z);
#endif
  uint occluded = 0u;
  vec4 clipP = camera.viewProj * vec4(P, 1.0);
  float stepLength = radius / float(kSteps);
  clipP.xy = (clipP.xy + clipP.w) * halfSize;
  // Ray k's azimuth is rotation + k x the golden angle: one cosine and sine per pixel, then
  // each ray turns the previous one's (cos, sin) by the golden angle (a rotation by constants),
  // where a cosine and a sine per ray are polynomials each on llvmpipe.
  vec2 azimuth = vec2(cos(rotation), sin(rotation));
  const vec2 kGoldenTurn = vec2(cos(kGoldenAngle), sin(kGoldenAngle));
  for (uint k = 0u; k < kRays; ++k) {
    // Cosine-weighted: a uniform disc point lifted onto the hemisphere (Malley's method).
    float u = (float(k) + 0.5) / float(kRays);
    float r = sqrt(u);
    vec3 dir = T * (r * azimuth.x) + B * (r * azimuth.y) + N * sqrt(max(1.0 - u, 0.0));
    azimuth = vec2(azimuth.x * kGoldenTurn.x - azimuth.y * kGoldenTurn.y,
                   azimuth.y * kGoldenTurn.x + azimuth.x * kGoldenTurn.y);
    // The projection is linear: step s, at radius x (s + offset) / steps along the ray, has
    // the clip position clipFirst + s x clipStep (no multiply and divide of its distance).
    vec4 clipDir = camera.viewProj * vec4(dir, 0.0);
    clipDir.xy = (clipDir.xy + clipDir.w) * halfSize;
    vec4 clipStep = clipDir * stepLength;
    vec4 clipFirst = clipP + clipDir * (noise.y * stepLength);
#ifndef DEPTH_BACK
    // One layer: the steps without break or continue. A CPU device runs every step of every
    // lane anyway (a break only masks lanes off, and its bookkeeping cost more than the
    // steps: the pass is 36 % cheaper in this form, docs/ssao.md, "What a step computes"), so
    // the march is straight-line code with two flags: the ray is still on screen (`alive`:
    // every step so far was in front of the camera and inside the image) and it has met an
    // occluder (`hit`). The AO is the marching form's: at the first occluder the ray stops
    // occluded, off screen it stops open, over the sky and occluders nearer than the range
    // check it goes on. In front of the camera and the near plane: clip.w > 0 and depth
    // clip.z / clip.w below 1, for both projections (perspective clip.w is the view distance,
    // orthographic 1).
    bool alive = true, hit = false;
    for (uint s = 0u; s < kSteps; ++s) {
      vec4 clip = clipFirst + clipStep * float(s);
      float invW = 1.0 / clip.w;
      vec2 q = clip.xy * invW;  // in pixels
      alive = alive && clip.w > 0.0 && clip.z < clip.w && all(greaterThanEqual(q, vec2(0.0))) &&
              all(lessThanEqual(q, vec2(full)));
      // Off screen or behind the camera the fetch reads a clamped texel; its result is unused.
      ivec2 pix = clamp(ivec2(clamp(q, vec2(0.0), vec2(full))), ivec2(0), full - 1);
#ifdef SSAO_HALF
      pix >>= 1;
      float ds = texelFetch(pyramidClosest, pix, 0).r;
      float df = texelFetch(pyramidFarthest, pix, 0).r;
      if (ds > 0.0 && df <= 1.0) {
        float tNear = viewDistance(ds);
        float tFar = viewDistance(df);
        ds = tFar - tNear < 0.05 * tNear ? 0.5 * (ds + df) : df;
      }
      vec2 centre = min(vec2(pix * 2) + 1.0, vec2(full) - 0.5);  // the 2x2 block's centre
#else
      float ds = texelFetch(depthImage, pix, 0).r;
      vec2 centre = vec2(pix) + 0.5;
#endif
      vec4 sc = vec4(centre, ds, 1.0);
      float height = dot(sc, planeAt) / dot(sc, wAt);
      bool occluder = ds > 0.0 && ds > clip.z * invW && height > bias &&
                      !(kRangeCheck && ds > dRange);
      hit = hit || (alive && occluder);
    }
    if (hit) occluded += 1u;
#else
    // Two layers, in the same straight-line form. Where the surface's back face is known
    // (strictly behind it) and the sample is nearer the camera than P, the surface is an
    // object in front of P, a solid of that thickness: the ray is occluded where its step, from
    // the previous sample to this one, spans depths within [surface, back face], here or at
    // the previous sample's pixel (a ray stepping over a thin object, on one side of it at one
    // sample and on the other at the next, does not miss it); a step wholly behind the back
    // face passes behind the object and the ray goes on. The first sample stands alone: a step
    // from P itself crossed the neighbouring flutes of the courtyard's columns. Elsewhere one
    // layer's rule stays: behind the surface is solid. The layer does not say what is hidden
    // behind a back face (behind a sphere, the floor under the next one): treating all of it
    // as free raised the courtyard's AO error (docs/ssao.md, "Second depth layer").
    float tPrev = -1.0;  // the view distance of the ray's previous sample (none at first)
    vec2 prevSolid = vec2(-1.0);  // the previous sample's pixel's [surface, back face], if known
    bool alive = true, hit = false;
    for (uint s = 0u; s < kSteps; ++s) {
      vec4 clip = clipFirst + clipStep * float(s);
      float tSample = clipViewDistance(clip);  // view distance of the sample
      float tFrom = tPrev < 0.0 ? tSample : tPrev;  // the first sample stands alone
      tPrev = tSample;
      float invW = 1.0 / clip.w;
      vec2 q = clip.xy * invW;  // in pixels
      // Behind the camera (or the near plane), or off screen: the ray stops, open.
      alive = alive && tSample > camera.depthParams.x && all(greaterThanEqual(q, vec2(0.0))) &&
              all(lessThanEqual(q, vec2(full)));
      ivec2 pix = clamp(ivec2(clamp(q, vec2(0.0), vec2(full))), ivec2(0), full - 1);
      float ds = texelFetch(depthImage, pix, 0).r;
      float db = texelFetch(depthBack, pix, 0).r;
      bool surface = ds > 0.0;  // else the sky at that pixel: open
      float tScene = viewDistance(ds);
      vec4 sc = vec4(vec2(pix) + 0.5, ds, 1.0);
      float height = dot(sc, planeAt) / dot(sc, wAt);
      bool known = db > 0.0 && db < ds && tSample < tPixel;
      vec2 solid = vec2(tScene, known ? viewDistance(db) : 0.0);
      float lo = min(tFrom, tSample), hi = max(tFrom, tSample);
      bool inside = known ? hi > solid.x && lo < solid.y : tScene < tSample;
      // The step also leaves the previous sample's pixel: a solid known there that the step's
      // depths cross occludes too.
      bool crossedPrev = prevSolid.x >= 0.0 && hi > prevSolid.x && lo < prevSolid.y;
      bool nearerThanRange = tPixel - tScene > range;
      prevSolid = surface && known && height > bias && !(kRangeCheck && nearerThanRange)
                      ? solid
                      : vec2(-1.0);
      // Range check: an occluder far in front of the pixel is another object. With the second
      // layer it still bounds an open mesh, whose "back face" may be another object.
      bool occluder = inside && height > bias && !(kRangeCheck && nearerThanRange);
      hit = hit || (alive && surface && (crossedPrev || occluder));
    }
    if (hit) occluded += 1u;
#endif
  }
  float ao = 1.0 - float(occluded) / float(kRays);
#ifdef SSAO_TEMPORAL
  if (!(pc.params.x > 0.0)) ao = 1.0;  // a zero radius: nothing occludes
#ifdef SSAO_STORE_RAW
  imageStore(aoRaw, p, vec4(ao));
#endif
  resolveAo(p, P, N, ao);
#else
  imageStore(aoRaw, p, vec4(ao));
#endif
}
