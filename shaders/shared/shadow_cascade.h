// Which cascade of the directional light's cascaded shadow map a point samples, shared by the
// shading (shaders/lib/shadows.glsl), the cascades debug view (shaders/debug_view.comp) and
// the tests' CPU check, so the view cannot show another choice than the one the shading makes.
#ifndef GLOAM_SHARED_SHADOW_CASCADE_H
#define GLOAM_SHARED_SHADOW_CASCADE_H
#include "compat.h"
GLOAM_NAMESPACE_BEGIN

// The cascade whose slice of the view holds a point at view distance t: the first k with
// t <= splits[k] (each cascade's far view distance, GpuShadowMap::params.z, nearest first),
// or `count` when t lies beyond the last cascade. count is 0..4.
GLOAM_FN uint shadowCascadeIndex(float t, vec4 splits, uint count) {
  uint k = 0u;
  while (k < count && t > splits[k]) ++k;
  return k;
}

GLOAM_NAMESPACE_END
#endif
