// Octahedral unit-vector encoding (Cigolle et al., "A Survey of Efficient Representations
// for Independent Unit Vectors", JCGT 2014): project onto the octahedron |x|+|y|+|z| = 1,
// unfold the lower hemisphere over the diagonals. Result in [-1, 1]^2, stored RG16_SNORM.
#ifndef GLOAM_SHARED_OCTAHEDRAL_H
#define GLOAM_SHARED_OCTAHEDRAL_H
#include "compat.h"
GLOAM_NAMESPACE_BEGIN

// Sign that maps 0 to +1, so the folds at x = 0 or y = 0 stay continuous.
GLOAM_FN vec2 octSignNotZero(vec2 v) {
  return vec2(v.x >= 0.0 ? 1.0 : -1.0, v.y >= 0.0 ? 1.0 : -1.0);
}

GLOAM_FN vec2 octEncode(vec3 n) {
  float l1 = abs(n.x) + abs(n.y) + abs(n.z);
  // A zero, infinite or NaN normal would otherwise propagate NaN into the G-buffer.
  if (!(l1 > 0.0 && l1 < 3.0e38)) return vec2(0.0, 0.0);
  vec2 p = vec2(n.x, n.y) * (1.0f / l1);
  if (n.z < 0.0) {
    p = (vec2(1.0, 1.0) - abs(vec2(p.y, p.x))) * octSignNotZero(p);
  }
  return p;
}

// The direction an octahedral code stands for, not yet normalised (its length is between
// 1 / sqrt(3) and 1): octDecode without the normalisation, for callers that need only angles.
GLOAM_FN vec3 octUnfold(vec2 e) {
  vec3 v = vec3(e.x, e.y, 1.0f - abs(e.x) - abs(e.y));
  if (v.z < 0.0) {
    vec2 folded = (vec2(1.0, 1.0) - abs(vec2(v.y, v.x))) * octSignNotZero(vec2(v.x, v.y));
    v.x = folded.x;
    v.y = folded.y;
  }
  return v;
}

GLOAM_FN vec3 octDecode(vec2 e) {
  return normalize(octUnfold(e));
}

GLOAM_NAMESPACE_END
#endif
