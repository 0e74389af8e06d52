#version 460
// GBufferPass fragment stage: writes the compact G-buffer (docs/gbuffer.md) and emissive
// into the HDR target. Alpha-masked materials discard below their cutoff.
#extension GL_GOOGLE_include_directive : require
#include "shared/gpu_types.h"
#include "shared/color.h"
#include "shared/octahedral.h"

layout(constant_id = 0) const bool kAlphaMask = false;

layout(set = 0, binding = 1, std430) readonly buffer Materials { GpuMaterial materials[]; };
layout(set = 1, binding = 0) uniform sampler2D baseColorTexture;
layout(push_constant, std430) uniform Push { GpuDrawPush draw; };

layout(location = 0) in vec3 inNormal;
layout(location = 1) in vec2 inUv;

layout(location = 0) out vec4 outGBuffer0;  // RGBA8_UNORM: sRGB-encoded base colour, a: material AO
layout(location = 1) out vec2 outGBuffer1;  // RG16_SNORM: octahedral world normal
layout(location = 2) out vec4 outGBuffer2;  // RGBA8_UNORM: roughness, metallic, flags, unused
layout(location = 3) out vec4 outHdr;       // RGBA16F/32F: emissive

void main() {
  GpuMaterial m = materials[draw.materialIndex];
  vec4 base = m.baseColorFactor;
  if ((m.flags & 1u) != 0u) base *= texture(baseColorTexture, inUv);
  if (kAlphaMask && base.a < m.alphaCutoff) discard;
  vec3 n = normalize(inNormal);
  // Double-sided materials (culling off) shade their back faces with the flipped normal.
  if (!gl_FrontFacing) n = -n;
  outGBuffer0 = vec4(srgbEncode(base.rgb), 1.0);
  outGBuffer1 = octEncode(n);
  outGBuffer2 = vec4(clamp(m.roughness, 0.0, 1.0), clamp(m.metallic, 0.0, 1.0), 0.0, 0.0);
  outHdr = vec4(m.emissive.rgb, 1.0);
}
