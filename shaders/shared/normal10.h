// A unit normal in one uint: three signed 10-bit integers (x in bits 0-9, y in 10-19, z in
// 20-29), each round(n * 511). Decoding is three pairs of shifts and a scale, where the
// octahedral decode (octahedral.h) folds and normalizes: the temporal resolve tests four
// history texels' normals per pixel with it (history_geometry.comp writes them). Quantization
// moves a component by at most 1/1022, so the decoded vector's length is within 0.2 % of 1
// and its dot product with the exact normal within 0.002 of 1 (measured 0.0017,
// tests/unit/octahedral_test.cpp).
#ifndef GLOAM_SHARED_NORMAL10_H
#define GLOAM_SHARED_NORMAL10_H
#include "compat.h"
GLOAM_NAMESPACE_BEGIN

GLOAM_FN uint packNormal10(vec3 n) {
  uvec3 u = uvec3(ivec3(round(clamp(n, vec3(-1.0f), vec3(1.0f)) * 511.0f))) & uvec3(1023u);
  return u.x | (u.y << 10u) | (u.z << 20u);
}

GLOAM_FN vec3 unpackNormal10(uint u) {
  ivec3 i = ivec3(int(u << 22u), int(u << 12u), int(u << 2u)) >> ivec3(22);
  return vec3(i) * (1.0f / 511.0f);
}

GLOAM_NAMESPACE_END
#endif
