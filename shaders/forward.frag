#version 460
// ForwardPass: the conventional baseline. Every fragment of every object evaluates every
// light (O(N L R)), with the same BRDF and ambient as ShadingPass, straight into HDR.
#extension GL_GOOGLE_include_directive : require
#include "lib/lighting.glsl"
#include "lib/material.glsl"
#include "shared/color.h"
#include "shared/octahedral.h"

layout(constant_id = 0) const bool kAlphaMask = false;
// Round material inputs exactly as the G-buffer stores them (8-bit sRGB base colour, 8-bit
// roughness and metallic, 16-bit octahedral normal), so the forward/deferred/tiled
// comparison measures lighting alone. A few ALU ops per fragment; the cost comparison is
// unaffected. Off, forward shades unquantized values.
layout(constant_id = 1) const bool kMatchGBuffer = true;

layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
#include "lib/camera.glsl"
layout(set = 0, binding = 1, std430) readonly buffer Materials { GpuMaterial materials[]; };
layout(set = 0, binding = 2, std430) readonly buffer Lights { GpuLight lights[]; };
layout(push_constant, std430) uniform Push { GpuDrawPush draw; };

layout(location = 0) in vec3 inNormal;
layout(location = 1) in vec4 inUv;  // xy TEXCOORD_0, zw TEXCOORD_1
layout(location = 2) in vec3 inWorld;
layout(location = 3) in vec4 inTangent;
layout(location = 4) in vec4 inColor;

layout(location = 0) out vec4 outHdr;

void main() {
  GpuMaterial m = materials[draw.materialIndex];
  SurfaceSample sf = sampleMaterial(m, inUv.xy, inUv.zw, inColor, inNormal, inTangent, gl_FrontFacing);
  if (kAlphaMask && sf.baseColor.a < m.alphaCutoff) discard;
  vec3 n = sf.normal;
  vec3 baseColor = clamp(sf.baseColor.rgb, 0.0, 1.0);
  float metallic = clamp(sf.metallic, 0.0, 1.0);
  float roughness = clamp(sf.roughness, 0.0, 1.0);
  float occlusion = clamp(sf.occlusion, 0.0, 1.0);
  if (kMatchGBuffer) {
    baseColor = srgbDecode(round(srgbEncodeFast(baseColor) * 255.0) / 255.0);  // as gbuffer.frag
    metallic = round(metallic * 255.0) / 255.0;
    roughness = round(roughness * 255.0) / 255.0;
    occlusion = round(occlusion * 255.0) / 255.0;
    n = octDecode(round(clamp(octEncode(n), -1.0, 1.0) * 32767.0) / 32767.0);
  }
  vec3 v = toViewer(inWorld);
  vec3 color = sf.emissive;
  color += ambientEvaluate(n, baseColor, metallic, camera.ambientSky.rgb,
                           camera.ambientGround.rgb, occlusion);
  uint count = camera.lightCounts.y;
  for (uint i = 0u; i < count; ++i)
    color += evalPackedLight(lights[i], inWorld, n, v, baseColor, metallic, roughness);
  outHdr = vec4(sanitizeHdr(color), 1.0);
}
