// GLSL-only: a glTF metallic-roughness material as the raster passes sample it (set 1:
// base colour, metallic-roughness, normal, occlusion, emissive; TEXCOORD_0). Shared by
// GBufferPass and ForwardPass so both see the same surface.
#ifndef GLOAM_LIB_MATERIAL_GLSL
#define GLOAM_LIB_MATERIAL_GLSL
#include "shared/gpu_types.h"

layout(set = 1, binding = 0) uniform sampler2D baseColorTexture;
layout(set = 1, binding = 1) uniform sampler2D metallicRoughnessTexture;
layout(set = 1, binding = 2) uniform sampler2D normalTexture;
layout(set = 1, binding = 3) uniform sampler2D occlusionTexture;
layout(set = 1, binding = 4) uniform sampler2D emissiveTexture;

struct SurfaceSample {
  vec4 baseColor;  // linear, alpha in a
  float metallic;
  float roughness;
  vec3 normal;     // world space, unit, facing the viewer for double-sided back faces
  float occlusion; // material AO (glTF occlusion texture), 1 without one
  vec3 emissive;
};

SurfaceSample sampleMaterial(GpuMaterial m, vec2 uv, vec3 normal, vec4 tangent, bool frontFacing) {
  SurfaceSample s;
  s.baseColor = m.baseColorFactor;
  if ((m.flags & GLOAM_MATERIAL_BASE_COLOR_TEXTURE) != 0u) s.baseColor *= texture(baseColorTexture, uv);
  s.metallic = m.metallic;
  s.roughness = m.roughness;
  if ((m.flags & GLOAM_MATERIAL_METALLIC_ROUGHNESS_TEXTURE) != 0u) {
    vec4 mr = texture(metallicRoughnessTexture, uv);
    s.roughness *= mr.g;
    s.metallic *= mr.b;
  }
  vec3 n = normalize(normal);
  if ((m.flags & GLOAM_MATERIAL_NORMAL_TEXTURE) != 0u && dot(tangent.xyz, tangent.xyz) > 0.0) {
    // Tangent space: T along +U, B = sign * cross(N, T) (glTF's convention).
    vec3 t = normalize(tangent.xyz - n * dot(n, tangent.xyz));
    vec3 b = cross(n, t) * (tangent.w < 0.0 ? -1.0 : 1.0);
    vec3 tn = texture(normalTexture, uv).xyz * 2.0 - 1.0;
    tn.xy *= m.normalScale;
    vec3 mapped = t * tn.x + b * tn.y + n * tn.z;
    if (dot(mapped, mapped) > 1e-12) n = normalize(mapped);
  }
  if (!frontFacing) n = -n;
  s.normal = n;
  s.occlusion = 1.0;
  if ((m.flags & GLOAM_MATERIAL_OCCLUSION_TEXTURE) != 0u)
    s.occlusion = mix(1.0, texture(occlusionTexture, uv).r, m.occlusionStrength);
  s.emissive = m.emissive.rgb;
  if ((m.flags & GLOAM_MATERIAL_EMISSIVE_TEXTURE) != 0u) s.emissive *= texture(emissiveTexture, uv).rgb;
  return s;
}
#endif
