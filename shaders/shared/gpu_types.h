// GPU-visible data layouts, shared by C++ and GLSL. Every struct is std430/std140-clean
// (vec4-sized members, no vec3 followed by a scalar across a 16-byte boundary) and its
// C++ size is static_asserted below, so a layout change that would silently desync the
// two sides fails the build instead.
#ifndef GLOAM_SHARED_GPU_TYPES_H
#define GLOAM_SHARED_GPU_TYPES_H
#include "compat.h"
GLOAM_NAMESPACE_BEGIN

// Interleaved vertex, 48 bytes: position.xyz + u, normal.xyz + v, tangent (xyz, w = sign).
GLOAM_STRUCT(GpuVertex) {
  vec4 positionU;
  vec4 normalV;
  vec4 tangent;
};
GLOAM_ASSERT_SIZE(GpuVertex, 48)

// Per-frame camera block (std140 UBO, set 0 binding 0).
GLOAM_STRUCT(GpuCamera) {
  mat4 view;
  mat4 proj;
  mat4 viewProj;
  mat4 invViewProj;
  vec4 position;      // xyz world position, w unused
  vec4 depthParams;   // x = zNear, y = zFar (<= 0: infinite), zw = reversed-Z terms A, B
  vec4 viewport;      // x = width, y = height, z = 1/width, w = 1/height
};
GLOAM_ASSERT_SIZE(GpuCamera, 4 * 64 + 3 * 16)

// Material as the G-buffer shader sees it (std430 SSBO, set 0 binding 1).
#define GLOAM_ALPHA_OPAQUE 0u
#define GLOAM_ALPHA_MASK 1u
#define GLOAM_ALPHA_BLEND 2u
GLOAM_STRUCT(GpuMaterial) {
  vec4 baseColorFactor;
  vec4 emissive;        // rgb = emissive factor * strength, a unused
  float metallic;
  float roughness;
  float alphaCutoff;
  uint alphaMode;
  uint flags;           // bit 0: has base colour texture
  uint pad0;
  uint pad1;
  uint pad2;
};
GLOAM_ASSERT_SIZE(GpuMaterial, 64)

// Per-draw push constants for the G-buffer pass: 128 bytes, lavapipe's limit.
GLOAM_STRUCT(GpuDrawPush) {
  mat4 model;
  vec4 normalMatrix[3];  // rows of the inverse-transpose of model's upper 3x3
  uint materialIndex;
  uint pad0;
  uint pad1;
  uint pad2;
};
GLOAM_ASSERT_SIZE(GpuDrawPush, 128)

// Placeholder shading (until the Lighting issue lands): albedo x one directional light.
GLOAM_STRUCT(GpuPreviewPush) {
  vec4 lightDirection;   // xyz: direction the light travels (world), w unused
  vec4 lightColor;       // rgb: colour * intensity
  vec4 ambient;          // rgb: constant ambient
  uvec4 extent;          // xy: image size
};
GLOAM_ASSERT_SIZE(GpuPreviewPush, 64)

#define GLOAM_PREVIEW_GROUP 8

GLOAM_NAMESPACE_END
#endif
