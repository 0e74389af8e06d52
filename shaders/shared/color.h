// The sRGB transfer functions (IEC 61966-2-1), for GLSL and C++. The G-buffer stores base
// colour sRGB-encoded in an RGBA8_UNORM image and the shaders encode/decode with these,
// instead of an _SRGB format: llvmpipe's built-in sRGB decode on texel fetch differs from
// the formula by up to 0.7 % at mid greys and 2.5 % near black (measured, docs/gbuffer.md),
// which the CPU reference would otherwise have to absorb.
#ifndef GLOAM_SHARED_COLOR_H
#define GLOAM_SHARED_COLOR_H
#include "compat.h"
GLOAM_NAMESPACE_BEGIN

GLOAM_FN float srgbEncode1(float c) {
  c = clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? c * 12.92f : 1.055f * pow(c, 1.0f / 2.4f) - 0.055f;
}

GLOAM_FN float srgbDecode1(float c) {
  return c <= 0.04045f ? c / 12.92f : pow((c + 0.055f) / 1.055f, 2.4f);
}

GLOAM_FN vec3 srgbEncode(vec3 c) {
  return vec3(srgbEncode1(c.x), srgbEncode1(c.y), srgbEncode1(c.z));
}

GLOAM_FN vec3 srgbDecode(vec3 c) {
  return vec3(srgbDecode1(c.x), srgbDecode1(c.y), srgbDecode1(c.z));
}

GLOAM_NAMESPACE_END
#endif
