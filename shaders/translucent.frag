#version 460
// TranslucentPass: blended surfaces lit forward over the deferred result. Each draw is lit
// by ambient (no SSAO: the depth buffer does not hold translucent surfaces) and at most K
// lights chosen on the CPU by their contribution to the draw's bounds (the restricted light
// set), and output premultiplied: (colour x alpha, alpha), blended ONE, ONE_MINUS_SRC_ALPHA.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "lib/lighting.glsl"
#include "lib/material.glsl"

layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
#include "lib/camera.glsl"
layout(set = 0, binding = 1, std430) readonly buffer Materials { GpuMaterial materials[]; };
layout(set = 0, binding = 2, std430) readonly buffer Lights { GpuLight lights[]; };
layout(set = 0, binding = 3, std430) readonly buffer DrawLights { uint drawLights[]; };
layout(set = 0, binding = 4) uniform texture2D shadowAtlas;  // 1x1 unused without shadows
layout(push_constant, std430) uniform Push { GpuDrawPush draw; };
#include "lib/shadows.glsl"

layout(location = 0) in vec3 inNormal;
layout(location = 1) in vec4 inUv;  // xy TEXCOORD_0, zw TEXCOORD_1
layout(location = 2) in vec3 inWorld;
layout(location = 3) in vec4 inTangent;
layout(location = 4) in vec4 inColor;

layout(location = 0) out vec4 outHdr;

void main() {
  GpuMaterial m = materials[draw.materialIndex];
  SurfaceSample s = sampleMaterial(m, inUv.xy, inUv.zw, inColor, inNormal, inTangent, gl_FrontFacing);
  vec3 baseColor = clamp(s.baseColor.rgb, 0.0, 1.0);
  float alpha = clamp(s.baseColor.a, 0.0, 1.0);
  float metallic = clamp(s.metallic, 0.0, 1.0);
  float roughness = clamp(s.roughness, 0.0, 1.0);
  vec3 v = toViewer(inWorld);
  vec3 color = ambientEvaluate(s.normal, baseColor, metallic, camera.ambientSky.rgb,
                               camera.ambientGround.rgb, s.occlusion);
  for (uint i = 0u; i < draw.lightCount; ++i) {
    GpuLight light = lights[drawLights[draw.lightListOffset + i]];
    color += evalPackedLight(light, inWorld, s.normal, v, baseColor, metallic, roughness) *
             shadowVisibility(light, inWorld, s.normal);
  }
  // Emission is not covered by alpha (glTF: emissive adds light regardless of opacity).
  outHdr = vec4(sanitizeHdr(color * alpha + s.emissive), alpha);
}
