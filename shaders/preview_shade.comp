#version 460
// PreviewShadePass: a placeholder until the Lighting issue's ShadingPass lands, named as
// such everywhere: hdr = emissive + albedo * (ambient + sun * max(N.L, 0)). Metallic,
// roughness and the scene's point/spot lights are ignored on purpose.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/gpu_types.h"
#include "shared/octahedral.h"

layout(local_size_x = GLOAM_PREVIEW_GROUP, local_size_y = GLOAM_PREVIEW_GROUP) in;

layout(set = 0, binding = 0) uniform texture2D depthImage;
layout(set = 0, binding = 1) uniform texture2D gbuffer0;
layout(set = 0, binding = 2) uniform texture2D gbuffer1;
#ifdef HDR32
layout(set = 0, binding = 3, rgba32f) uniform image2D hdr;
#else
layout(set = 0, binding = 3, rgba16f) uniform image2D hdr;
#endif
layout(push_constant, std430) uniform Push { GpuPreviewPush pc; };

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(uvec2(p), pc.extent.xy))) return;
  float depth = texelFetch(depthImage, p, 0).r;
  if (depth <= 0.0) {
    // Reversed-Z clear value: nothing drawn here. A flat sky colour, no light.
    imageStore(hdr, p, vec4(pc.ambient.rgb, 1.0));
    return;
  }
  vec3 albedo = texelFetch(gbuffer0, p, 0).rgb;
  vec3 n = octDecode(texelFetch(gbuffer1, p, 0).rg);
  vec3 emissive = imageLoad(hdr, p).rgb;
  float ndotl = max(dot(n, -pc.lightDirection.xyz), 0.0);
  vec3 color = emissive + albedo * (pc.ambient.rgb + pc.lightColor.rgb * ndotl);
  // Keep Inf/NaN from leaving the pass, and stay within fp16 range.
  color = clamp(color, vec3(0.0), vec3(65000.0));
  if (any(isnan(color))) color = vec3(0.0);
  imageStore(hdr, p, vec4(color, 1.0));
}
