#version 460
// PresentPass: the display image (RGBA8 UNORM holding sRGB-encoded values) into a host's
// target of any supported format, order and size. At the same size each pixel is its own
// texel: a UNORM target gets the encoded value as it is (bit-exact), an _SRGB target the
// decoded value, which the attachment encodes back. At another size the four nearest texels
// are decoded and blended in linear light, then written (encoded again for UNORM targets).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/gpu_types.h"
#include "shared/color.h"

layout(set = 0, binding = 0) uniform texture2D ldr;
layout(push_constant, std430) uniform Push { GpuPresentPush pc; };
layout(location = 0) out vec4 outColor;

vec3 fetchLinear(ivec2 p) {
  return srgbDecode(texelFetch(ldr, clamp(p, ivec2(0), ivec2(pc.size.xy) - 1), 0).rgb);
}

void main() {
  const bool unormTarget = pc.flags.x != 0u;
  if (pc.size.xy == pc.size.zw) {
    const vec3 e = texelFetch(ldr, ivec2(gl_FragCoord.xy), 0).rgb;
    outColor = vec4(unormTarget ? e : srgbDecode(e), 1.0);
    return;
  }
  const vec2 p = gl_FragCoord.xy * vec2(pc.size.xy) / vec2(pc.size.zw) - 0.5;
  const ivec2 i = ivec2(floor(p));
  const vec2 f = p - floor(p);
  const vec3 c = mix(mix(fetchLinear(i), fetchLinear(i + ivec2(1, 0)), f.x),
                     mix(fetchLinear(i + ivec2(0, 1)), fetchLinear(i + ivec2(1, 1)), f.x), f.y);
  outColor = vec4(unormTarget ? srgbEncode(c) : c, 1.0);
}
