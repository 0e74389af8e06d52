// Shadow-map lookups shared by the shading and translucent passes (docs/shadows.md). The
// including shader declares the camera block (`camera`, GpuCamera) and the atlas
// (`uniform texture2D shadowAtlas`, unless GLOAM_SHADOW_CASCADES_ONLY) first.
//
// Convention: reversed-Z in every map (1 nearest the light, cleared to 0, rasterized with
// GREATER); a receiver is lit by a tap when its depth is >= the stored depth. Bias is applied
// to the receiver in world units, scaled by its map's texel size: a normal offset and a
// slope-scaled offset towards the light (tan of the angle to the light), both over the
// PCF footprint's half width.
#ifndef GLOAM_LIB_SHADOWS_GLSL
#define GLOAM_LIB_SHADOWS_GLSL
#include "shared/gpu_types.h"
#include "shared/shadow_cascade.h"

// The cascade of the directional light's maps (first .. first + count - 1) whose slice of the
// view holds `pos`, by view distance (shared/shadow_cascade.h); count: beyond the last.
uint shadowCascadeOf(vec3 pos, uint first, uint count) {
  float t = -(camera.view * vec4(pos, 1.0)).z;
  vec4 splits = vec4(0.0);
  for (uint k = 0u; k < min(count, 4u); ++k) splits[k] = camera.shadowMaps[first + k].params.z;
  return shadowCascadeIndex(t, splits, min(count, 4u));
}

// GLOAM_SHADOW_CASCADES_ONLY: the cascade choice alone, for a shader that binds no atlas
// (the cascades debug view).
#ifndef GLOAM_SHADOW_CASCADES_ONLY
// Box-filtered PCF of width camera.shadowParams.z texels around `ndc` in map `m`: every
// texel the box overlaps, weighted by the overlap ((width + 1)^2 taps at most), clamped to
// the map's tile so no neighbouring map bleeds in.
float shadowFilter(GpuShadowMap m, vec3 ndc) {
  vec2 uv = ndc.xy * 0.5 + 0.5;
  if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0)))) return 1.0;
  float size = m.rect.z;
  float k = camera.shadowParams.z;
  vec2 t = m.rect.xy + uv * size - 0.5;  // texel-centre coordinates in the atlas
  vec2 lo = t - 0.5 * k, hi = t + 0.5 * k;
  ivec2 i0 = ivec2(floor(lo + 0.5)), i1 = ivec2(floor(hi + 0.5));
  ivec2 tmin = ivec2(m.rect.xy), tmax = tmin + ivec2(size) - 1;
  float lit = 0.0;
  for (int y = i0.y; y <= i1.y; ++y) {
    float wy = max(0.0, min(hi.y, float(y) + 0.5) - max(lo.y, float(y) - 0.5));
    for (int x = i0.x; x <= i1.x; ++x) {
      float wx = max(0.0, min(hi.x, float(x) + 0.5) - max(lo.x, float(x) - 0.5));
      float stored = texelFetch(shadowAtlas, clamp(ivec2(x, y), tmin, tmax), 0).r;
      lit += ndc.z >= stored ? wx * wy : 0.0;
    }
  }
  return lit / (k * k);
}

// The fraction of light L reaching `pos` (normal n) past its shadow map; 1 for a light
// without one, outside its maps, or beyond the last cascade.
float shadowVisibility(GpuLight L, vec3 pos, vec3 n) {
  uint count = uint(L.spot.w + 0.5);
  if (count == 0u) return 1.0;
  uint first = uint(L.spot.z + 0.5);
  bool directional = L.directionType.w > 1.5;
  uint index = first;
  if (directional) {
    // The cascade whose slice of the view holds this point (by view distance).
    uint k = shadowCascadeOf(pos, first, count);
    if (k == count) return 1.0;
    index = first + k;
  } else if (count == 6u) {
    // A point light's cube: the face of the major axis of the light-to-point direction.
    vec3 d = pos - L.positionRange.xyz;
    vec3 ad = abs(d);
    uint face = ad.x >= ad.y && ad.x >= ad.z ? (d.x >= 0.0 ? 0u : 1u)
                : ad.y >= ad.z              ? (d.y >= 0.0 ? 2u : 3u)
                                            : (d.z >= 0.0 ? 4u : 5u);
    index = first + face;
  }
  GpuShadowMap m = camera.shadowMaps[index];
  vec3 l = directional ? -L.directionType.xyz : normalize(L.positionRange.xyz - pos);
  float texel = m.params.x;
  if (m.params.y > 0.5) texel *= max(dot(pos - L.positionRange.xyz, m.axis.xyz), 0.0);
  float NoL = clamp(dot(n, l), 0.0, 1.0);
  if (!(NoL > 0.0)) return 1.0;  // facing away: the BRDF gives no light to shadow
  float tanTheta = min(sqrt(max(1.0 - NoL * NoL, 0.0)) / NoL, 10.0);
  float halfWidth = 0.5 * (camera.shadowParams.z + 1.0);
  vec3 p = pos + texel * halfWidth *
                     (n * camera.shadowParams.x + l * (camera.shadowParams.y * tanTheta));
  vec4 clip = m.viewProj * vec4(p, 1.0);
  if (!(clip.w > 0.0)) return 1.0;
  vec3 ndc = clip.xyz / clip.w;
  if (!(ndc.z >= 0.0 && ndc.z <= 1.0)) return 1.0;
  return shadowFilter(m, ndc);
}
#endif  // GLOAM_SHADOW_CASCADES_ONLY
#endif
