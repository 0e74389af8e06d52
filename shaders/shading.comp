#version 460
// ShadingPass: deferred lighting in compute. Tiled mode loops over the pixel's tile list
// (LightCullingPass); deferred mode loops over every light (the untiled baseline).
// hdr holds emissive on entry (written by GBufferPass) and the lit colour on exit.
// kWriteDiffuse (SSR's diffuse-only option): `diffuse` also gets the view-independent part
// of the lit colour: emissive, the ambient's diffuse part and every light's diffuse lobe.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "lib/lighting.glsl"
#include "shared/depth.h"
#include "shared/color.h"
#include "shared/octahedral.h"

layout(constant_id = 0) const uint kTileSize = 16;
layout(constant_id = 1) const bool kTiled = true;
layout(constant_id = 2) const bool kWriteDiffuse = false;
layout(constant_id = 3) const uint kContactSteps = 0;  // contact shadows (0: off)
layout(constant_id = 4) const bool kWriteShadow = false;  // the `shadow` AOV
// Shadow maps exist (ShadowPass ran). Without them the lookup is compiled out: llvmpipe runs
// both sides of a branch it cannot prove uniform, so a per-light `no map: return 1` still paid
// for the whole PCF lookup (2.4x the shading pass with one light, docs/benchmarks.md).
layout(constant_id = 5) const bool kShadows = true;
// Lights and tile lists read as uniform texel buffers (bindings 13, 14: views of the buffers
// at 1 and 2), else as storage buffers. On llvmpipe a storage-buffer load runs lane by lane
// behind a branch per lane (exec mask, bounds), while a texel fetch is one gather: the
// texel reads took 27-45 % off the courtyard's shading at 1280x720 (docs/lighting.md). The
// storage path is kept for devices whose maxTexelBufferElements cannot hold the lists
// (planFrame's FramePlan::texelLightReads).
layout(constant_id = 6) const bool kTexelReads = true;
// Tile classes (FramePlan::shadingTileClasses, shaders/shading_classify.comp): 0 every pixel
// (an 8x8 group per 8x8 pixels); 1 the tiles whose list holds a light, 2 the tiles whose list
// is empty, each an indirect dispatch of (8x8 groups per tile, listed tiles). Class 2 has no
// tile loop: llvmpipe runs a loop's body at least once per SIMD row, so an empty list still
// cost one light evaluation per pixel (docs/lighting.md, "Empty tiles").
layout(constant_id = 7) const uint kTileClass = 0u;
// Directional lights exist: without them their loop is compiled out (for the same reason).
layout(constant_id = 8) const bool kDirectional = true;
// Tiled with shadows where spot/point lights may have maps (ShadingPass::Settings::
// shadowedLocal): the tile lists skip the lights with maps and run no shadow lookup; a loop
// over GpuCamera::shadowedLocal (camera.shadowCounts.y lights) evaluates those with their
// shadows. Every tile light paid for a shadow lookup before (the map's matrices gathered by a
// per-lane index, the PCF loop), which tripled the pass (docs/shadows.md).
layout(constant_id = 9) const bool kShadowedLocal = false;
layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
#include "lib/camera.glsl"
layout(set = 0, binding = 1, std430) readonly buffer Lights { GpuLight lights[]; };
layout(set = 0, binding = 2, std430) readonly buffer Tiles { uint header[GLOAM_TILE_HEADER_UINTS]; uint data[]; };
layout(set = 0, binding = 3) uniform texture2D depthImage;
layout(set = 0, binding = 4) uniform texture2D gbuffer0;
layout(set = 0, binding = 5) uniform texture2D gbuffer1;
layout(set = 0, binding = 6) uniform texture2D gbuffer2;
layout(set = 0, binding = 7) uniform texture2D aoImage;
#ifdef HDR32
layout(set = 0, binding = 8, rgba32f) uniform image2D hdr;
#else
layout(set = 0, binding = 8, rgba16f) uniform image2D hdr;
#endif
layout(set = 0, binding = 9, rgba16f) uniform writeonly image2D diffuse;
layout(set = 0, binding = 10) uniform texture2D shadowAtlas;  // 1x1 unused without shadows
layout(set = 0, binding = 11) uniform texture2D noiseTile;
// The `shadow` AOV (kWriteShadow): the shadowed lights' visibility, weighted by each one's
// unshadowed irradiance (lightShadowWeight); 1 where no shadowed light reaches.
layout(set = 0, binding = 12, r16f) uniform writeonly image2D shadowOut;
layout(set = 0, binding = 13) uniform textureBuffer lightTexels;  // 5 RGBA32F texels a light
layout(set = 0, binding = 14) uniform utextureBuffer listTexels;  // the Tiles buffer's words
// The tile classes' buffer (kTileClass > 0; else any uint buffer): dispatch arguments, then
// the listed tiles, x | y << 16 (the lit ones, then from word 8 + tiles the empty ones).
layout(set = 0, binding = 15) uniform utextureBuffer classTexels;

GpuLight loadLight(uint i) {
  if (!kTexelReads) return lights[i];
  GpuLight L;
  const int t = int(5u * i);
  L.positionRange = texelFetch(lightTexels, t);
  L.directionType = texelFetch(lightTexels, t + 1);
  L.colorIntensity = texelFetch(lightTexels, t + 2);
  L.spot = texelFetch(lightTexels, t + 3);
  L.cullSphere = texelFetch(lightTexels, t + 4);
  return L;
}

// data[i] of the Tiles buffer (after its header).
uint listWord(uint i) {
  return kTexelReads ? texelFetch(listTexels, int(GLOAM_TILE_HEADER_UINTS + i)).r : data[i];
}
#include "lib/shadows.glsl"

// Screen-space contact shadow: march from pos towards the light (l, at most `maxT` away)
// through the depth buffer, kContactSteps steps over camera.contactParams.x, the start jittered
// by the 4x4 noise tile. A step that lands behind the depth buffer by less than the thickness
// (contactParams.y) is occluded; one that leaves the image stops the march (lit), like SSAO
// and SSR at the border.
float contactShadow(vec3 pos, vec3 l, float maxT, ivec2 p, float NoV) {
  float len = min(camera.contactParams.x, maxT);
  float jitter = texelFetch(noiseTile, p & 3, 0).g;  // the SSAO tile's offsets, 0.05..0.95
  float t0 = viewDistance(texelFetch(depthImage, p, 0).r);
  for (uint i = 0u; i < kContactSteps; ++i) {
    vec3 q = pos + l * (len * (float(i) + jitter) / float(kContactSteps));
    vec4 clip = camera.viewProj * vec4(q, 1.0);
    if (!(clip.w > 0.0)) break;
    vec3 ndc = clip.xyz / clip.w;
    if (any(greaterThan(abs(ndc.xy), vec2(1.0)))) break;
    ivec2 size = textureSize(depthImage, 0);
    ivec2 s = clamp(ivec2((ndc.xy * 0.5 + 0.5) * vec2(size)), ivec2(0), size - 1);
    float d = texelFetch(depthImage, s, 0).r;
    if (!(d > 0.0)) continue;  // sky
    float tq = clipViewDistance(clip), ts = viewDistance(d);
    // Behind the depth buffer by more than a margin (depth precision, and the receiver's own
    // depth change across one pixel at its slope to the view) and by less than the thickness.
    float pixel = (cameraOrtho() ? 1.0 : t0) * 2.0 / (abs(camera.proj[1][1]) * float(size.y));
    float slope = min(sqrt(max(1.0 - NoV * NoV, 0.0)) / max(NoV, 1e-3), 20.0);
    float margin = max(2e-3 * t0, 1.5 * pixel * slope);
    if (tq > ts + margin && tq - ts < camera.contactParams.y) return 0.0;
  }
  return 1.0;
}
layout(push_constant, std430) uniform Push { GpuShadingPush pc; };

vec3 color;       // the lit colour, accumulated
vec3 diffuseSum;  // its diffuse part (kWriteDiffuse)
float shadowWeight, shadowLit;  // kWriteShadow: sum of the weights, and of weight x visibility

// How addLight treats shadows: look up the light's maps (if it has any), or none (a light
// known to have none), or skip a light that has maps (its own loop adds it).
const uint kShadowLookup = 0u, kNoShadow = 1u, kSkipShadowed = 2u;

// `directional` and `shadowMode` are constants at each call (the directional loop, the local
// lights' tile list, the shadowed lights' loop), so the other paths are compiled out.
void addLight(GpuLight light, bool directional, uint shadowMode, vec3 pos, vec3 n, vec3 v,
              vec3 baseColor, vec2 rm, ivec2 p) {
  BrdfLobes lobes = directional ? evalPackedDirectionalLobes(light, n, v, baseColor, rm.y, rm.x)
                                : evalPackedLocalLobes(light, pos, n, v, baseColor, rm.y, rm.x);
  const bool lookup = kShadows && shadowMode == kShadowLookup;
  float visible = lookup ? shadowVisibility(light, pos, n) : 1.0;
  if (shadowMode == kSkipShadowed && light.spot.w > 0.5) visible = 0.0;
  if (lookup && kContactSteps > 0u && light.spot.w > 0.5 && visible > 0.0 &&
      any(greaterThan(lobes.diffuse + lobes.specular, vec3(0.0)))) {
    vec3 toLight = light.positionRange.xyz - pos;
    vec3 l = directional ? -light.directionType.xyz : normalize(toLight);
    visible *= contactShadow(pos, l, directional ? 1e30 : length(toLight), p,
                             clamp(dot(n, v), 0.0, 1.0));
  }
  color += (lobes.diffuse + lobes.specular) * visible;
  if (kWriteDiffuse) diffuseSum += lobes.diffuse * visible;
  if (lookup && kWriteShadow && light.spot.w > 0.5) {
    float wt = lightShadowWeight(pos, n, light.positionRange.xyz, light.directionType.xyz,
                                 light.directionType.w, light.colorIntensity.rgb,
                                 light.positionRange.w, light.spot.x, light.spot.y);
    if (wt > 0.0 && !isinf(wt)) {
      shadowWeight += wt;
      shadowLit += wt * visible;
    }
  }
}

// The lit colour and the AOVs of pixel p.
void store(ivec2 p, vec3 c) {
  imageStore(hdr, p, vec4(sanitizeHdr(c), 1.0));
  if (kWriteDiffuse) imageStore(diffuse, p, vec4(sanitizeHdr(diffuseSum), 1.0));
  if (kWriteShadow) {
    float vis = shadowWeight > 0.0 ? shadowLit / shadowWeight : 1.0;
    imageStore(shadowOut, p, vec4(isnan(vis) ? 1.0 : clamp(vis, 0.0, 1.0)));
  }
}

// The pixel of this invocation: its global ID, or, over listed tiles, the tile of slot
// gl_WorkGroupID.y and the 8x8 block gl_WorkGroupID.x of it.
ivec2 pixel() {
  if (kTileClass == 0u) return ivec2(gl_GlobalInvocationID.xy);
  const uint tiles = pc.extent.z * pc.extent.w;
  const uint slot = kTileClass == 1u ? gl_WorkGroupID.y : tiles + gl_WorkGroupID.y;
  const uint packed = texelFetch(classTexels, int(GLOAM_TILE_CLASS_HEADER_UINTS + slot)).r;
  const uint blocks = kTileSize / 8u;
  const uvec2 block = uvec2(gl_WorkGroupID.x % blocks, gl_WorkGroupID.x / blocks);
  return ivec2(uvec2(packed & 0xFFFFu, packed >> 16u) * kTileSize + block * 8u +
               gl_LocalInvocationID.xy);
}

// The lit colour of the surface at pixel p, depth d > 0, into color (and diffuseSum and the
// shadow weights).
void shadeSurface(ivec2 p, float d) {
  vec4 gb0 = texelFetch(gbuffer0, p, 0);
  vec3 baseColor = srgbDecode(gb0.rgb);
  vec3 n = octDecode(texelFetch(gbuffer1, p, 0).rg);
  vec2 rm = texelFetch(gbuffer2, p, 0).rg;
  // Ambient occlusion: SSAO (or 1) times the material's own occlusion texture.
  float ao = texelFetch(aoImage, min(p, textureSize(aoImage, 0) - 1), 0).r * gb0.a;
  // World position from depth: the pixel centre through the inverse view-projection.
  vec2 ndc = (vec2(p) + 0.5) * camera.viewport.zw * 2.0 - 1.0;
  vec4 w = camera.invViewProj * vec4(ndc, d, 1.0);
  vec3 pos = w.xyz / w.w;
  vec3 v = toViewer(pos);

  vec3 emissive = imageLoad(hdr, p).rgb;
  color = emissive;
  color += ambientEvaluate(n, baseColor, rm.y, camera.ambientSky.rgb, camera.ambientGround.rgb, ao);
  if (kWriteDiffuse)
    diffuseSum = emissive + ambientDiffuse(n, baseColor, rm.y, camera.ambientSky.rgb,
                                           camera.ambientGround.rgb, ao);
  if (kDirectional)
    for (uint i = 0u; i < pc.lights.x; ++i)
      addLight(loadLight(i), true, kShadowLookup, pos, n, v, baseColor, rm, p);
  if (kTiled) {
    // The empty tiles' pipeline (kTileClass 2) evaluates no local light.
    if (kTileClass != 2u) {
      uvec2 tile = uvec2(p) / kTileSize;
      uint tileIndex = tile.y * pc.extent.z + tile.x;
      uint tiles = pc.extent.z * pc.extent.w;
      uint count = listWord(tileIndex);
      uint base = tiles + tileIndex * pc.lights.z;
      // Without kShadowedLocal no spot or point light has a map (only directional ones may).
      const uint mode = kShadowedLocal ? kSkipShadowed : kNoShadow;
      for (uint i = 0u; i < count; ++i)
        addLight(loadLight(listWord(base + i)), false, mode, pos, n, v, baseColor, rm, p);
      if (kShadowedLocal)
        for (uint i = 0u; i < camera.shadowCounts.y; ++i)
          addLight(loadLight(camera.shadowedLocal[i]), false, kShadowLookup, pos, n, v, baseColor,
                   rm, p);
    }
  } else {
    for (uint i = pc.lights.x; i < pc.lights.y; ++i)
      addLight(loadLight(i), false, kShadowLookup, pos, n, v, baseColor, rm, p);
  }
}

void main() {
  ivec2 p = pixel();
  if (any(greaterThanEqual(uvec2(p), pc.extent.xy))) return;
  float d = texelFetch(depthImage, p, 0).r;
  shadowWeight = 0.0;
  shadowLit = 0.0;
  if (d > 0.0) {
    shadeSurface(p, d);
  } else {
    // The sky (or a NaN depth): the ambient's sky colour, shadow visibility 1. One store
    // below for both sides: a CPU device runs both, and the sky's own stores cost 1 ms of the
    // pass at 1280x720 (docs/lighting.md, "Empty tiles").
    color = camera.ambientSky.rgb;
    diffuseSum = camera.ambientSky.rgb;
  }
  store(p, color);
}
