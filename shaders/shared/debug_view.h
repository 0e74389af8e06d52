// Debug-view mappings (docs/viewer.md), shared by shaders/debug_view.comp and the tests'
// CPU mapping, so a test compares the GPU's view with literally the same formula applied to
// the read-back AOV.
#ifndef GLOAM_SHARED_DEBUG_VIEW_H
#define GLOAM_SHARED_DEBUG_VIEW_H
#include "compat.h"
GLOAM_NAMESPACE_BEGIN

// The values of gloam::View (engine/include/gloam/settings.hpp; static_asserted there).
#define GLOAM_VIEW_BEAUTY 0u
#define GLOAM_VIEW_ALBEDO 1u
#define GLOAM_VIEW_NORMAL 2u
#define GLOAM_VIEW_DEPTH 3u
#define GLOAM_VIEW_ROUGHNESS 4u
#define GLOAM_VIEW_METALLIC 5u
#define GLOAM_VIEW_AO 6u
#define GLOAM_VIEW_AO_RAW 7u
#define GLOAM_VIEW_REFLECTION 8u
#define GLOAM_VIEW_REFLECTION_WEIGHT 9u
#define GLOAM_VIEW_LIGHTS 10u
#define GLOAM_VIEW_EMISSIVE 11u
#define GLOAM_VIEW_HISTORY 12u
#define GLOAM_VIEW_CASCADES 13u
#define GLOAM_VIEW_SHADOW_MAP 14u
#define GLOAM_VIEW_DEPTH_BACK 15u
#define GLOAM_VIEW_FALLBACK_WEIGHT 16u

// World normal to colour: n * 0.5 + 0.5.
GLOAM_FN vec3 viewNormal(vec3 n) {
  return clamp(n * 0.5f + vec3(0.5f), vec3(0.0f), vec3(1.0f));
}

// Linear view depth t (> 0) on a log scale from zNear (1, white) to `far` (0, black).
GLOAM_FN float viewDepth(float t, float zNear, float far) {
  float v = log(max(t, zNear) / zNear) / log(far / zNear);
  return 1.0f - clamp(v, 0.0f, 1.0f);
}

// The far end of the depth log scale: the far plane, or 1000 zNear for an infinite one (a
// scene a few hundred near-plane distances deep then spans most of the grey range).
GLOAM_FN float viewDepthFar(float zNear, float zFar) {
  return zFar > 0.0f ? zFar : zNear * 1000.0f;
}

// Heat map for t in [0, 1]: black (0) -> blue -> cyan -> green -> yellow -> red (1),
// piecewise linear through those five stops after black.
GLOAM_FN vec3 heatRamp(float t) {
  t = clamp(t, 0.0f, 1.0f);
  if (t <= 0.0f) return vec3(0.0f);
  if (t < 0.25f) return mix(vec3(0.0f, 0.0f, 0.5f), vec3(0.0f, 0.0f, 1.0f), t / 0.25f);
  if (t < 0.5f) return mix(vec3(0.0f, 0.0f, 1.0f), vec3(0.0f, 1.0f, 1.0f), (t - 0.25f) / 0.25f);
  if (t < 0.75f) return mix(vec3(0.0f, 1.0f, 1.0f), vec3(1.0f, 1.0f, 0.0f), (t - 0.5f) / 0.25f);
  return mix(vec3(1.0f, 1.0f, 0.0f), vec3(1.0f, 0.0f, 0.0f), (t - 0.75f) / 0.25f);
}

// Overflowing tiles (their list is full and some tile dropped lights) are magenta.
#define GLOAM_VIEW_OVERFLOW_COLOR vec3(1.0f, 0.0f, 1.0f)

// Lights listed in a tile, as a colour: heat ramp of count / fullScale, magenta on overflow.
GLOAM_FN vec3 viewLights(uint count, uint capacity, uint fullScale, bool anyOverflow) {
  if (anyOverflow && count >= capacity) return GLOAM_VIEW_OVERFLOW_COLOR;
  return heatRamp(float(count) / float(max(fullScale, 1u)));
}

// The ACES filmic fit of shaders/tonemap.comp (Narkowicz 2015), for HDR colours in a view.
GLOAM_FN vec3 viewAces(vec3 x) {
  return clamp(x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f), vec3(0.0f), vec3(1.0f));
}

// Cascades view: the tint of cascade k (0..3) of the directional light's shadow map, red,
// green, blue, yellow; k >= 4 (beyond the last cascade) is neutral white, so those pixels
// show the plain grey of their albedo.
GLOAM_FN vec3 viewCascadeTint(uint k) {
  if (k == 0u) return vec3(1.0f, 0.25f, 0.25f);
  if (k == 1u) return vec3(0.25f, 1.0f, 0.25f);
  if (k == 2u) return vec3(0.3f, 0.45f, 1.0f);
  if (k == 3u) return vec3(1.0f, 0.9f, 0.2f);
  return vec3(1.0f);
}

// The cascades view's colour: the tint over the Rec. 709 luminance of the stored (sRGB-coded)
// albedo, lifted so dark materials still show their cascade. `cascade` is
// shadowCascadeIndex()'s answer, `count` the cascades (cascade == count: beyond the last).
GLOAM_FN vec3 viewCascades(uint cascade, uint count, vec3 albedoSrgb) {
  const float lum = dot(clamp(albedoSrgb, vec3(0.0f), vec3(1.0f)), vec3(0.2126f, 0.7152f, 0.0722f));
  return viewCascadeTint(cascade < count ? cascade : 4u) * (0.25f + 0.75f * lum);
}

// Shadow-map view: the atlas (atlasW x atlasH texels) letterboxed into the view (viewW x
// viewH pixels), as large as fits with its aspect kept and centred. Integer arithmetic, so
// the shader and the CPU pick the same texel: returns xy the atlas texel that pixel p shows
// (nearest), z 1 inside the atlas, 0 in the letterbox bars.
GLOAM_FN uvec3 viewShadowMapTexel(uvec2 p, uint viewW, uint viewH, uint atlasW, uint atlasH) {
  // Shown size: the full width when the atlas is relatively wider than the view, else the
  // full height (sizes are at most 16384, so every product stays below 2^28).
  uint shownW = viewW, shownH = viewH;
  if (viewW * atlasH <= viewH * atlasW) {
    shownH = max((viewW * atlasH) / atlasW, 1u);
  } else {
    shownW = max((viewH * atlasW) / atlasH, 1u);
  }
  const uint x0 = (viewW - shownW) / 2u, y0 = (viewH - shownH) / 2u;
  if (p.x < x0 || p.y < y0 || p.x >= x0 + shownW || p.y >= y0 + shownH) return uvec3(0u);
  return uvec3(((p.x - x0) * atlasW) / shownW, ((p.y - y0) * atlasH) / shownH, 1u);
}

// The shadow-map view's letterbox bars: dark blue, apart from every depth grey.
GLOAM_FN vec3 viewLetterbox() {
  return vec3(0.0f, 0.0f, 0.25f);
}

// A stored shadow-map depth (reversed-Z: 1 nearest the light, 0 cleared / nothing drawn) as
// grey. Orthographic maps (the cascades) store depth linear along the light: grey = depth.
// Perspective maps (spot, cube faces) store d = n (f - z) / (z (f - n)) with near n = range /
// 1000 and far f = range, about n / z: grey = 1 + log10(d) / 3, the log of the distance over
// the map's 1000:1 span (white at its near plane, black at its range), like the depth view.
GLOAM_FN vec3 viewShadowDepth(float d, bool perspective) {
  if (!perspective) return vec3(clamp(d, 0.0f, 1.0f));
  if (!(d > 0.0f)) return vec3(0.0f);
  return vec3(clamp(1.0f + log(d) / log(1000.0f), 0.0f, 1.0f));
}

// Whether atlas texel (x, y) lies in a perspective map: maps are mapSize^2 tiles, 4 a row, the
// directional light's `cascades` first, every later map a spot map or cube face.
GLOAM_FN bool viewShadowTileIsPerspective(uvec2 texel, uint mapSize, uint cascades) {
  const uint tile = (texel.y / max(mapSize, 1u)) * 4u + texel.x / max(mapSize, 1u);
  return tile >= cascades;
}

GLOAM_NAMESPACE_END
#endif
