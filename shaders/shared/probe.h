// The SSR probe fallback's six faces (SsrSettings::fallback = Probe, docs/ssr.md): one
// 90-degree square view per major axis, +x, -x, +y, -y, +z, -z, array layers 0..5. The
// renderer draws each face with a camera looking along probeFaceForward with
// probeFaceUp up (frame/probe.cpp), and the SSR trace reads it back with the same basis, so
// the two agree by construction. Each texel holds the lit colour (rgb) and the distance from
// the probe to the surface seen (a; 0 where the probe sees the sky).
#ifndef GLOAM_SHARED_PROBE_H
#define GLOAM_SHARED_PROBE_H
#include "compat.h"
GLOAM_NAMESPACE_BEGIN

#define GLOAM_PROBE_FACES 6

GLOAM_FN vec3 probeFaceForward(uint face) {
  if (face == 0u) return vec3(1.0, 0.0, 0.0);
  if (face == 1u) return vec3(-1.0, 0.0, 0.0);
  if (face == 2u) return vec3(0.0, 1.0, 0.0);
  if (face == 3u) return vec3(0.0, -1.0, 0.0);
  if (face == 4u) return vec3(0.0, 0.0, 1.0);
  return vec3(0.0, 0.0, -1.0);
}

GLOAM_FN vec3 probeFaceUp(uint face) {
  if (face == 2u) return vec3(0.0, 0.0, -1.0);
  if (face == 3u) return vec3(0.0, 0.0, 1.0);
  return vec3(0.0, 1.0, 0.0);
}

// The face that direction d (not zero) leaves the probe through: its major axis.
GLOAM_FN uint probeFaceOf(vec3 d) {
  vec3 a = abs(d);
  if (a.x >= a.y && a.x >= a.z) return d.x >= 0.0 ? 0u : 1u;
  if (a.y >= a.z) return d.y >= 0.0 ? 2u : 3u;
  return d.z >= 0.0 ? 4u : 5u;
}

// Where d meets its face, in the face image's [0, 1] coordinates (u to the right, v down, row
// 0 at the top, as the face's camera renders it: right = forward x up).
GLOAM_FN vec2 probeFaceUv(vec3 d, uint face) {
  vec3 f = probeFaceForward(face);
  vec3 u = probeFaceUp(face);
  vec3 r = cross(f, u);
  float z = max(dot(d, f), 1e-20f);
  return vec2(dot(d, r) / z, -dot(d, u) / z) * 0.5f + 0.5f;
}

GLOAM_NAMESPACE_END
#endif
