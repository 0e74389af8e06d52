// Reversed-Z depth conventions (DESIGN.md §2): view space looks down -Z, depth 1 at the
// near plane and 0 at the far plane (or at infinity), compare GREATER, cleared to 0.
// For a finite far plane f and near n, the projected depth of a point at view distance
// t = -z_view is  d = n (f - t) / (t (f - n)),  and its inverse  t = n f / (d (f - n) + n).
// With f = infinity (zFar <= 0 here) these reduce to d = n / t and t = n / d.
#ifndef GLOAM_SHARED_DEPTH_H
#define GLOAM_SHARED_DEPTH_H
#include "compat.h"
GLOAM_NAMESPACE_BEGIN

// View distance (positive, along -Z) from a reversed-Z depth value.
// zFar <= 0 means an infinite far plane. Depth 0 (cleared / sky) maps to zFar or +inf-safe
// large value rather than a division by zero.
GLOAM_FN float linearizeReversedZ(float d, float zNear, float zFar) {
  if (zFar <= 0.0) {
    return zNear / max(d, 1e-30f);
  }
  return (zNear * zFar) / max(d * (zFar - zNear) + zNear, 1e-30f);
}

// Orthographic reversed-Z (Camera::orthographic, finite far plane): the projected depth of a
// point at view distance t is d = (f - t) / (f - n), linear in t, and its inverse
// t = f - d (f - n).
GLOAM_FN float linearizeOrthoZ(float d, float zNear, float zFar) {
  return zFar - d * (zFar - zNear);
}

// Either projection: `ortho` > 0.5 is orthographic (GpuCamera::depthParams.z).
GLOAM_FN float linearizeDepth(float d, float zNear, float zFar, float ortho) {
  return ortho > 0.5 ? linearizeOrthoZ(d, zNear, zFar) : linearizeReversedZ(d, zNear, zFar);
}

// The inverse of linearizeDepth: the reversed-Z depth of view distance t (nearer is larger,
// for both projections). A perspective distance at or behind the eye (t <= 0) has no depth:
// it gives 3.0e38, above every depth, so the test "depth > depthOfViewDistance(t)" (a
// surface nearer than t) fails for it.
GLOAM_FN float depthOfViewDistance(float t, float zNear, float zFar, float ortho) {
  if (ortho > 0.5) return (zFar - t) / (zFar - zNear);
  if (!(t > 0.0)) return 3.0e38f;
  if (zFar <= 0.0) return zNear / t;
  return zNear * (zFar - t) / (t * (zFar - zNear));
}
// The two projection-matrix terms that produce reversed-Z: with t = -z_view,
// clip.w = t and clip.z = A t + B, so d = A + B / t.
// Finite: A = -n / (f - n), B = n f / (f - n); infinite: A = 0, B = n.
GLOAM_FN vec2 reversedZTerms(float zNear, float zFar) {
  if (zFar <= 0.0) return vec2(0.0, zNear);
  return vec2(-zNear / (zFar - zNear), zNear * zFar / (zFar - zNear));
}

GLOAM_NAMESPACE_END
#endif
