#version 460
// GBufferPass fragment stage: writes the compact G-buffer (docs/gbuffer.md) and emissive
// into the HDR target. Alpha-masked materials discard below their cutoff.
#extension GL_GOOGLE_include_directive : require
#include "lib/material.glsl"
#include "shared/color.h"
#include "shared/octahedral.h"

layout(constant_id = 0) const bool kAlphaMask = false;

layout(set = 0, binding = 1, std430) readonly buffer Materials { GpuMaterial materials[]; };
layout(push_constant, std430) uniform Push { GpuDrawPush draw; };

layout(location = 0) in vec3 inNormal;
layout(location = 1) in vec4 inUv;  // xy TEXCOORD_0, zw TEXCOORD_1
layout(location = 3) in vec4 inTangent;
layout(location = 4) in vec4 inColor;
#ifdef VELOCITY
layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
layout(location = 5) in vec4 inPrevClip;
layout(location = 6) in float inPrevDistance;
#endif

// Formats of the compact layout; the high-precision one (Settings::gbuffer) holds the same
// values in RGBA16_UNORM / RG32F / RGBA16_UNORM (docs/gbuffer.md), with this same shader.
layout(location = 0) out vec4 outGBuffer0;  // RGBA8_UNORM: sRGB-encoded base colour, a: material AO
layout(location = 1) out vec2 outGBuffer1;  // RG16_SNORM: octahedral world normal
layout(location = 2) out vec4 outGBuffer2;  // RGBA8_UNORM: roughness, metallic, flags, unused
layout(location = 3) out vec4 outHdr;       // RGBA16F/32F: emissive
#ifdef VELOCITY
// RGBA16F: xy this pixel's UV minus its UV in the previous frame, z its previous view distance.
layout(location = 4) out vec4 outVelocity;
#endif

void main() {
  GpuMaterial m = materials[draw.materialIndex];  // the texture slots' fields
  // The factors from the push constants (the same values): only the textured pipelines
  // still load fields from the materials buffer.
  m.baseColorFactor = draw.baseColorFactor;
  m.emissive.rgb = draw.emissive.rgb;
  m.transmission.x = draw.emissive.a;
  m.metallic = draw.metallic;
  m.roughness = draw.roughness;
  m.alphaCutoff = draw.alphaCutoff;
  m.flags = draw.flags;
  SurfaceSample s = sampleMaterial(m, inUv.xy, inUv.zw, inColor, inNormal, inTangent, gl_FrontFacing);
  if (kAlphaMask && s.baseColor.a < m.alphaCutoff) discard;
  // The pow-free encode (shared/color.h: within 7e-5, so a byte differs from the exact
  // encode's by one for 0.3 % of values); the exact one cost the pass 1-4 ms at 1280x720 on
  // lavapipe (docs/gbuffer.md).
  outGBuffer0 = vec4(srgbEncodeFast(s.baseColor.rgb), clamp(s.occlusion, 0.0, 1.0));
  outGBuffer1 = octEncode(s.normal);
  outGBuffer2 = vec4(clamp(s.roughness, 0.0, 1.0), clamp(s.metallic, 0.0, 1.0), 0.0, 0.0);
  outHdr = vec4(s.emissive, 1.0);
#ifdef VELOCITY
  vec2 prevUv = inPrevClip.xy / inPrevClip.w * 0.5 + 0.5;
  outVelocity = vec4(gl_FragCoord.xy * camera.viewport.zw - prevUv, inPrevDistance, 0.0);
#endif
}
