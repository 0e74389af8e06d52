#version 460
// Floor kernel of the shading pass: decode the G-buffer bytes the real pass reads (depth,
// sRGB base colour, octahedral normal, roughness/metallic, AO: one fetch each), then kLights
// light evaluations with a trivial BRDF (Lambert with the range window, no GGX, no
// shadows, no tile lists), added to the HDR target it reads and writes like the real pass.
// kLights is the real frame's mean lights per tile (every light in the deferred mode).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/color.h"
#include "shared/floor.h"
#include "shared/octahedral.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(constant_id = 0) const int kLights = 1;
// Two RGBA32F texels per light: position (xyz, in the kernel's [-1,1]^2 x depth space) +
// range, colour. A uniform texel buffer, as the real pass reads its lights (a storage-buffer
// load would run lane by lane on llvmpipe and raise the floor).
layout(set = 0, binding = 0) uniform textureBuffer lights;
layout(set = 0, binding = 1) uniform texture2D depthImage;
layout(set = 0, binding = 2) uniform texture2D gbuffer0;
layout(set = 0, binding = 3) uniform texture2D gbuffer1;
layout(set = 0, binding = 4) uniform texture2D gbuffer2;
layout(set = 0, binding = 5) uniform texture2D aoImage;
#ifdef HDR32
layout(set = 0, binding = 6, rgba32f) uniform image2D hdr;
#else
layout(set = 0, binding = 6, rgba16f) uniform image2D hdr;
#endif
layout(push_constant, std430) uniform Push { GpuFloorPush pc; };

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(uvec2(p), pc.extent.xy))) return;
  float d = texelFetch(depthImage, p, 0).r;
  vec3 albedo = srgbDecode(texelFetch(gbuffer0, p, 0).rgb);
  vec3 n = octDecode(texelFetch(gbuffer1, p, 0).rg);
  vec2 rm = texelFetch(gbuffer2, p, 0).rg;
  float ao = texelFetch(aoImage, p, 0).r;
  vec3 P = vec3((vec2(p) + 0.5) / vec2(pc.extent.xy) * 2.0 - 1.0, d);
  vec3 c = imageLoad(hdr, p).rgb + albedo * (0.03 * ao);
  vec3 diffuse = albedo * (1.0 - rm.g) * (1.0 - 0.5 * rm.r);
  for (int i = 0; i < kLights; ++i) {
    vec4 lp = texelFetch(lights, 2 * i);
    vec3 L = lp.xyz - P;
    float d2 = max(dot(L, L), 1e-4);
    float window = clamp(1.0 - d2 / (lp.w * lp.w), 0.0, 1.0);
    c += texelFetch(lights, 2 * i + 1).rgb * diffuse * (max(dot(n, L), 0.0) * inversesqrt(d2) * window / d2);
  }
  imageStore(hdr, p, vec4(c, 1.0));
}
