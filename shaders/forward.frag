#version 460
// ForwardPass: the conventional baseline. Every fragment of every object evaluates every
// light (O(N L R)), with the same BRDF and ambient as ShadingPass, straight into HDR.
#extension GL_GOOGLE_include_directive : require
#include "lib/lighting.glsl"
#include "shared/color.h"
#include "shared/octahedral.h"

layout(constant_id = 0) const bool kAlphaMask = false;
// Round material inputs exactly as the G-buffer stores them (8-bit sRGB base colour, 8-bit
// roughness and metallic, 16-bit octahedral normal), so the forward/deferred/tiled
// comparison measures lighting alone. A few ALU ops per fragment; the cost comparison is
// unaffected. Off, forward shades unquantized values.
layout(constant_id = 1) const bool kMatchGBuffer = true;

layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
layout(set = 0, binding = 1, std430) readonly buffer Materials { GpuMaterial materials[]; };
layout(set = 0, binding = 2, std430) readonly buffer Lights { GpuLight lights[]; };
layout(set = 1, binding = 0) uniform sampler2D baseColorTexture;
layout(push_constant, std430) uniform Push { GpuDrawPush draw; };

layout(location = 0) in vec3 inNormal;
layout(location = 1) in vec2 inUv;
layout(location = 2) in vec3 inWorld;

layout(location = 0) out vec4 outHdr;

void main() {
  GpuMaterial m = materials[draw.materialIndex];
  vec4 base = m.baseColorFactor;
  if ((m.flags & 1u) != 0u) base *= texture(baseColorTexture, inUv);
  if (kAlphaMask && base.a < m.alphaCutoff) discard;
  vec3 n = normalize(inNormal);
  if (!gl_FrontFacing) n = -n;
  vec3 baseColor = clamp(base.rgb, 0.0, 1.0);
  float metallic = clamp(m.metallic, 0.0, 1.0);
  float roughness = clamp(m.roughness, 0.0, 1.0);
  if (kMatchGBuffer) {
    baseColor = srgbDecode(round(srgbEncode(baseColor) * 255.0) / 255.0);
    metallic = round(metallic * 255.0) / 255.0;
    roughness = round(roughness * 255.0) / 255.0;
    n = octDecode(round(clamp(octEncode(n), -1.0, 1.0) * 32767.0) / 32767.0);
  }
  vec3 v = normalize(camera.position.xyz - inWorld);
  vec3 color = m.emissive.rgb;
  color += ambientEvaluate(n, baseColor, metallic, camera.ambientSky.rgb,
                           camera.ambientGround.rgb, 1.0);
  uint count = camera.lightCounts.y;
  for (uint i = 0u; i < count; ++i)
    color += evalPackedLight(lights[i], inWorld, n, v, baseColor, metallic, roughness);
  outHdr = vec4(sanitizeHdr(color), 1.0);
}
