#version 460
// CompositePass: hdr += reflection x Fresnel x weight. Fresnel is Schlick's, with F0 from
// metalness and base colour (glTF: mix(0.04, baseColor, metallic)) at the view angle.
#extension GL_GOOGLE_include_directive : require
#ifdef SSR_COMPACT_HDR32  // the listed pixels only, into an RGBA32F target
#define SSR_COMPACT 1
#define HDR32 1
#endif
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/color.h"
#include "shared/gpu_types.h"
#include "shared/octahedral.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
#include "lib/camera.glsl"
layout(set = 0, binding = 1) uniform texture2D depthImage;
layout(set = 0, binding = 2) uniform texture2D gbuffer0;
layout(set = 0, binding = 3) uniform texture2D gbuffer1;
layout(set = 0, binding = 4) uniform texture2D gbuffer2;
layout(set = 0, binding = 5) uniform texture2D reflection;
#ifdef HDR32
layout(set = 0, binding = 6, rgba32f) uniform image2D hdr;
#else
layout(set = 0, binding = 6, rgba16f) uniform image2D hdr;
#endif
layout(push_constant, std430) uniform Push { GpuSsrPush pc; };

void compositePixel(ivec2 p) {
  if (any(greaterThanEqual(uvec2(p), pc.extent.xy))) return;
  vec4 r = texelFetch(reflection, p, 0);
  if (!(r.a > 0.0)) return;
  float d = texelFetch(depthImage, p, 0).r;
  vec2 ndc = (vec2(p) + 0.5) * camera.viewport.zw * 2.0 - 1.0;
  vec4 w = camera.invViewProj * vec4(ndc, d, 1.0);
  vec3 P = w.xyz / w.w;
  vec3 N = octDecode(texelFetch(gbuffer1, p, 0).rg);
  vec3 V = toViewer(P);
  vec3 base = srgbDecode(texelFetch(gbuffer0, p, 0).rgb);
  float metallic = texelFetch(gbuffer2, p, 0).g;
  vec3 f0 = mix(vec3(0.04), base, metallic);
  float m = clamp(1.0 - max(dot(N, V), 0.0), 0.0, 1.0);
  float m2 = m * m;
  vec3 F = f0 + (1.0 - f0) * (m2 * m2 * m);
  vec4 c = imageLoad(hdr, p);
  vec3 sum = c.rgb + r.rgb * F * r.a;
  imageStore(hdr, p, vec4(clamp(sum, vec3(0.0), vec3(GLOAM_HDR_MAX)), c.a));
}

#ifdef SSR_COMPACT
// Only the pixels the compacted trace listed (ssr_classify.comp): every other pixel's
// reflection is the cleared 0, which adds nothing.
#include "lib/pixel_list.glsl"
void main() {
  for (uint i = listFirst(); i < listCount; i += listStride()) compositePixel(listedPixel(i));
}
#else
void main() { compositePixel(ivec2(gl_GlobalInvocationID.xy)); }
#endif
