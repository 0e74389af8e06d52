#version 460
// LightVolumePass fragment stage: one local light's outgoing radiance at this pixel's
// G-buffer surface, with the one BRDF (the same evaluation as ShadingPass), added to the HDR
// target (blend ONE, ONE). Pixels the light cannot reach - sky, or farther from it than its
// range - are discarded: the depth bound of classic deferred light volumes.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "lib/lighting.glsl"
#include "shared/color.h"
#include "shared/octahedral.h"

layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
#include "lib/camera.glsl"
layout(set = 0, binding = 2) uniform texture2D depthImage;
layout(set = 0, binding = 3) uniform texture2D gbuffer0;
layout(set = 0, binding = 4) uniform texture2D gbuffer1;
layout(set = 0, binding = 5) uniform texture2D gbuffer2;

// The light (light_volume.vert passes its packed fields, flat).
layout(location = 0) flat in vec4 inPositionRange;
layout(location = 1) flat in vec4 inDirectionType;
layout(location = 2) flat in vec4 inColorIntensity;
layout(location = 3) flat in vec4 inSpot;
layout(location = 0) out vec4 outHdr;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  float d = texelFetch(depthImage, p, 0).r;
  if (!(d > 0.0)) discard;
  vec2 ndc = (vec2(p) + 0.5) * camera.viewport.zw * 2.0 - 1.0;
  vec4 w = camera.invViewProj * vec4(ndc, d, 1.0);
  vec3 pos = w.xyz / w.w;
  GpuLight light;
  light.positionRange = inPositionRange;
  light.directionType = inDirectionType;
  light.colorIntensity = inColorIntensity;
  light.spot = inSpot;
  light.cullSphere = vec4(0.0);  // not read
  vec3 toLight = light.positionRange.xyz - pos;
  if (!(dot(toLight, toLight) < light.positionRange.w * light.positionRange.w)) discard;
  vec3 baseColor = srgbDecode(texelFetch(gbuffer0, p, 0).rgb);
  vec3 n = octDecode(texelFetch(gbuffer1, p, 0).rg);
  vec2 rm = texelFetch(gbuffer2, p, 0).rg;
  // Every volume is a point or spot light (directional ones light the shading pass).
  BrdfLobes lobes = evalPackedLocalLobes(light, pos, n, toViewer(pos), baseColor, rm.y, rm.x);
  outHdr = vec4(sanitizeHdr(lobes.diffuse + lobes.specular), 0.0);
}
