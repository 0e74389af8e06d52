// GPU-visible data layouts, shared by C++ and GLSL. Every struct is std430/std140-clean
// (vec4-sized members, no vec3 followed by a scalar across a 16-byte boundary) and its
// C++ size is static_asserted below, so a layout change that would silently desync the
// two sides fails the build instead.
#ifndef GLOAM_SHARED_GPU_TYPES_H
#define GLOAM_SHARED_GPU_TYPES_H
#include "compat.h"
GLOAM_NAMESPACE_BEGIN

// Interleaved vertex, 64 bytes: position.xyz + u, normal.xyz + v, tangent (xyz, w = sign),
// TEXCOORD_1, and COLOR_0 as four 16-bit unorms (R | G << 16, B | A << 16).
GLOAM_STRUCT(GpuVertex) {
  vec4 positionU;
  vec4 normalV;
  vec4 tangent;
  vec2 uv1;
  uvec2 color;
};
GLOAM_ASSERT_SIZE(GpuVertex, 64)

// One shadow map, a tile of the shadow atlas (ShadowPass, shaders/lib/shadows.glsl).
// 4 cascades + 4 local lights x 6 cube faces (a point light takes one map per face).
#define GLOAM_MAX_SHADOW_MAPS 28
// Spot/point lights with maps at most (ShadowSettings::localLights; GpuCamera::shadowedLocal).
#define GLOAM_MAX_SHADOWED_LOCAL 4
GLOAM_STRUCT(GpuShadowMap) {
  mat4 viewProj;  // world -> the map's clip space (reversed-Z: depth 1 nearest the light)
  vec4 rect;      // xy the tile's first texel in the atlas, z its size in texels, w unused
  // x world size of one texel (orthographic) or of one texel at unit distance along the axis
  // (perspective), y 1 perspective (spot, point-light cube face) / 0 orthographic, z the cascade's far view distance
  // (directional; the last cascade's ends the shadowed range), w unused
  vec4 params;
  vec4 axis;      // xyz the map's view axis (the direction light travels), w unused
};
GLOAM_ASSERT_SIZE(GpuShadowMap, 112)

// Per-frame camera block (std140 UBO, set 0 binding 0).
GLOAM_STRUCT(GpuCamera) {
  mat4 view;
  mat4 proj;
  mat4 viewProj;
  mat4 invViewProj;
  vec4 position;      // xyz world position, w unused
  vec4 depthParams;   // x = zNear, y = zFar (<= 0: infinite), z = 1 orthographic (0 perspective)
  vec4 viewport;      // x = width, y = height, z = 1/width, w = 1/height
  vec4 ambientSky;    // rgb: hemispherical ambient from above (also the sky colour)
  vec4 ambientGround; // rgb: hemispherical ambient from below
  uvec4 lightCounts;  // x directional lights (first in the buffer), y all lights
  // Temporal reuse (docs/temporal.md): the previous frame's camera (this frame's on the first
  // frame and after a reset); frame.x the sampling sequence's index k (0 when temporal is
  // off), frame.y 1 when the history images hold the previous frame (0: first frame, reset);
  // sequence.xy the shift frame k adds (mod 1) to every noise-tile texel's two values.
  mat4 prevView;
  mat4 prevViewProj;
  vec4 prevDepthParams;  // the previous camera's depthParams (its depth linearizes with them)
  uvec4 frame;
  vec4 sequence;
  // Shadows: x normal bias (texels), y slope bias (texels), z PCF width (texels), w unused.
  // A light with a map holds its first map in GpuLight::spot.z and its count in spot.w.
  vec4 shadowParams;
  uvec4 shadowCounts;  // x maps in use, y spot/point lights with maps (GLOAM_MAX_SHADOWED_LOCAL)
  vec4 contactParams;  // contact shadows: x length, y thickness (world units)
  // The packed indices of the spot/point lights with maps (shadowCounts.y of them): tiled
  // shading evaluates them in a loop of their own, with their shadows, and its tile lists
  // without shadow lookups (shaders/shading.comp).
  uvec4 shadowedLocal;
  GpuShadowMap shadowMaps[GLOAM_MAX_SHADOW_MAPS];
};
GLOAM_ASSERT_SIZE(GpuCamera, 6 * 64 + 13 * 16 + GLOAM_MAX_SHADOW_MAPS * 112)

// ShadowPass (push constants): the map's matrix and the draw's placement.
GLOAM_STRUCT(GpuShadowPush) {
  mat4 viewProj;
  uvec4 instance;  // x index into the instances buffer
};
GLOAM_ASSERT_SIZE(GpuShadowPush, 80)

// Material as the G-buffer shader sees it (std430 SSBO, set 0 binding 1).
#define GLOAM_ALPHA_OPAQUE 0u
#define GLOAM_ALPHA_MASK 1u
#define GLOAM_ALPHA_BLEND 2u
#define GLOAM_TEXTURE_SLOTS 6
GLOAM_STRUCT(GpuMaterial) {
  vec4 baseColorFactor;
  vec4 emissive;        // rgb = emissive factor * strength, a unused
  float metallic;
  float roughness;
  float alphaCutoff;
  uint alphaMode;
  uint flags;              // GLOAM_MATERIAL_*_TEXTURE bits: which texture slots are used
  float normalScale;       // glTF normalTexture.scale
  float occlusionStrength; // glTF occlusionTexture.strength
  uint pad0;
  // KHR_materials_transmission / _ior / _volume (docs/transmission.md): x transmission
  // factor, y ior, z thickness (mesh units), w attenuation distance (0: none); attenuation.rgb
  // the colour light inside turns to after that distance.
  vec4 transmission;
  vec4 attenuation;
  // Per texture slot s (gloam::TextureSlot order): rows 2s and 2s + 1 of its 2x3 UV matrix
  // (KHR_texture_transform: offset + rotation x scale); [2s].w = the UV set (0 or 1).
  vec4 uvTransform[2 * GLOAM_TEXTURE_SLOTS];
};
#define GLOAM_MATERIAL_BASE_COLOR_TEXTURE 1u
#define GLOAM_MATERIAL_METALLIC_ROUGHNESS_TEXTURE 2u
#define GLOAM_MATERIAL_NORMAL_TEXTURE 4u
#define GLOAM_MATERIAL_OCCLUSION_TEXTURE 8u
#define GLOAM_MATERIAL_EMISSIVE_TEXTURE 16u
// The normal texture's alpha holds each mip's mean normal length (TextureSettings::specularAa).
#define GLOAM_MATERIAL_NORMAL_LENGTH 32u
#define GLOAM_MATERIAL_TRANSMISSION_TEXTURE 64u
// Not a texture: roughness widened from the shading normal's screen-space derivatives
// (TextureSettings::specularAa geometric).
#define GLOAM_MATERIAL_GEOMETRIC_AA 128u
GLOAM_ASSERT_SIZE(GpuMaterial, 96 + 32 * GLOAM_TEXTURE_SLOTS)

// One draw's placement (std430, set 0 binding GLOAM_BINDING_INSTANCES of the raster passes),
// indexed by the draw's position in Scene::draws. prevModel is the transform of the previous
// world step (the frame before the draw last moved), for motion vectors.
#define GLOAM_BINDING_INSTANCES 7
GLOAM_STRUCT(GpuInstance) {
  mat4 model;
  mat4 prevModel;
  vec4 normalMatrix[3];  // rows of the inverse-transpose of model's upper 3x3
};
GLOAM_ASSERT_SIZE(GpuInstance, 176)

// Per-draw push constants of the raster passes.
GLOAM_STRUCT(GpuDrawPush) {
  uint instance;         // index into the instances buffer
  uint materialIndex;
  uint lightListOffset;  // TranslucentPass: first index of this draw's lights in its list
  uint lightCount;       // TranslucentPass: how many (the restricted light set)
  // The draw's material factors, as in its GpuMaterial: the G-buffer's fragments read them
  // here, not from the materials buffer (on llvmpipe a storage-buffer load runs lane by lane
  // per fragment, a push constant is one scalar load; docs/gbuffer.md).
  vec4 baseColorFactor;
  vec4 emissive;  // rgb emissive, a the transmission factor
  float metallic;
  float roughness;
  float alphaCutoff;
  uint flags;
};
GLOAM_ASSERT_SIZE(GpuDrawPush, 64)

// Placeholder shading (until the Lighting issue lands): albedo x one directional light.
GLOAM_STRUCT(GpuPreviewPush) {
  vec4 lightDirection;   // xyz: direction the light travels (world), w unused
  vec4 lightColor;       // rgb: colour * intensity
  vec4 ambient;          // rgb: constant ambient
  uvec4 extent;          // xy: image size
};
GLOAM_ASSERT_SIZE(GpuPreviewPush, 64)

#define GLOAM_PREVIEW_GROUP 8
#define GLOAM_HDR_MAX 65000.0

// LightVolumePass (push constants): x the first local light (the directional count), y the
// lights drawn, zw the image size.
GLOAM_STRUCT(GpuVolumePush) {
  uvec4 lights;
};
GLOAM_ASSERT_SIZE(GpuVolumePush, 16)

// PresentPass (push constants): the display image into a host's target.
GLOAM_STRUCT(GpuPresentPush) {
  uvec4 size;   // xy source size, zw target size
  uvec4 flags;  // x = 1: the target is UNORM (write sRGB-encoded values), 0: _SRGB (linear)
};
GLOAM_ASSERT_SIZE(GpuPresentPush, 32)

// ShadingPass (push constants); ambient and light counts come from GpuCamera.
GLOAM_STRUCT(GpuShadingPush) {
  uvec4 extent;        // xy image size, zw tile grid size
  uvec4 lights;        // x directional count, y total count, z tile capacity, w unused
};
GLOAM_ASSERT_SIZE(GpuShadingPush, 32)

// Light culling (push constants).
GLOAM_STRUCT(GpuCullPush) {
  uvec4 extent;        // xy image size, zw tile grid size
  uvec4 lights;        // x directional count, y total count, z tile capacity, w pyramid level
  uvec4 pyramid;       // xy size of that pyramid level, z 1 if the level covers the whole image
};
GLOAM_ASSERT_SIZE(GpuCullPush, 48)

// Depth pyramid reduction (push constants).
GLOAM_STRUCT(GpuPyramidPush) {
  uvec4 src;           // xy source size, z source mip level, w 1 if the source is the depth buffer
  uvec4 dst;           // xy destination size
};
GLOAM_ASSERT_SIZE(GpuPyramidPush, 32)

// Tonemapping (push constants). Curve: ACES filmic fit (Narkowicz 2015).
GLOAM_STRUCT(GpuTonemapPush) {
  vec4 params;         // x exposure (linear multiplier), yzw unused
  uvec4 extent;
};
GLOAM_ASSERT_SIZE(GpuTonemapPush, 32)

// DebugViewPass (push constants): one AOV visualised into the LDR image (docs/viewer.md).
GLOAM_STRUCT(GpuViewPush) {
  uvec4 extent;  // xy image size, z view (GLOAM_VIEW_*, = gloam::View), w flags (GLOAM_VIEW_*_BIT)
  uvec4 tiles;   // x tile size, y tiles per row, z tile capacity, w heat-map full scale (lights;
                 // history: frames); cascades and shadow-map views: x map size, w the
                 // directional light's cascades
  vec4 params;   // x exposure, y zNear, z zFar (<= 0: infinite), w far end of the depth log scale
};
GLOAM_ASSERT_SIZE(GpuViewPush, 48)
#define GLOAM_VIEW_TILES_BIT 1u  // tile lists are bound (tiled mode with local lights)
#define GLOAM_VIEW_ORTHO_BIT 2u  // orthographic camera (depth linear in view distance)
#define GLOAM_VIEW_AGE_RED_BIT 4u  // history view: the age is in R (SSR's age image), else G

// SsaoPass and SsaoBlurPass (push constants). Knobs that change the loop structure (rays,
// steps, noise, range check) are specialization constants instead.
GLOAM_STRUCT(GpuSsaoPush) {
  vec4 params;   // x radius (world units), y range threshold (world units), z bias, w unused
  uvec4 extent;  // xy image size
};
GLOAM_ASSERT_SIZE(GpuSsaoPush, 32)
// SsaoPass with the temporal AO resolve fused in (ssao.comp's SSAO_TEMPORAL): GpuSsaoPush's
// fields, then GpuTemporalPush's params.
GLOAM_STRUCT(GpuSsaoTemporalPush) {
  vec4 params;    // as GpuSsaoPush
  uvec4 extent;   // xy image size
  vec4 temporal;  // x max history (frames), y relative depth tolerance, z normal cosine
};
GLOAM_ASSERT_SIZE(GpuSsaoTemporalPush, 48)
#define GLOAM_SSAO_NOISE_SIZE 4
// The passes over a list (SSR's compacted trace, SsrSettings::compact, and the AO blur over
// the tiles with young history, TemporalSettings::blurTiles): at most this many groups are
// dispatched; each strides through its list by the groups' total.
#define GLOAM_LIST_MAX_GROUPS 4096u

// TemporalPass (push constants): AO or SSR history resolve (docs/temporal.md).
GLOAM_STRUCT(GpuTemporalPush) {
  vec4 params;   // x max history (frames), y relative depth tolerance, z normal cosine tolerance,
                 // w the SSR roughness cutoff (the SSR resolve)
  uvec4 extent;  // xy image size
};
GLOAM_ASSERT_SIZE(GpuTemporalPush, 32)
// The sampling sequence (docs/temporal.md): frame k shifts each noise texel's (rotation,
// offset) by k x (a1, a2) mod 1, the R2 sequence's constants (Roberts 2018: 1/g and 1/g^2,
// g the plastic number), so the shifts of any run of frames cover the unit square evenly.
#define GLOAM_TEMPORAL_A1 0.7548776662466927
#define GLOAM_TEMPORAL_A2 0.5698402909980532

// ReflectionPass and CompositePass (push constants).
GLOAM_STRUCT(GpuSsrPush) {
  vec4 params;   // x max ray length (world), y thickness (world), z roughness cutoff, w unused
  uvec4 extent;  // xy image size, z pyramid mips, w unused
  // The probe fallback (SsrSettings::fallback): xyz its world position, w how far a ray
  // marches through it at most (the diagonal of the drawn bounds and the probe); the box of
  // those bounds (xyz of each; w unused), which a ray that leaves it never meets again.
  vec4 probe;
  vec4 probeBoxMin;
  vec4 probeBoxMax;
};
GLOAM_ASSERT_SIZE(GpuSsrPush, 80)

// Per-tile light lists: a header, then counts[tiles], then indices[tiles * capacity].
#define GLOAM_TILE_HEADER_UINTS 4
// The shading pass's tile classes (shaders/shading_classify.comp): two indirect dispatches'
// arguments (x, y, z, pad each), then a word per tile and class (lit tiles, then empty).
#define GLOAM_TILE_CLASS_HEADER_UINTS 8
// Invocations per tile's culling work group in the mask and boxes modes (bounds runs one
// invocation per tile, shaders/light_culling.comp). 32, not 64: llvmpipe runs every SIMD row of a
// group through each of the pass's three barriers and its one-lane tile setup, so fewer rows
// per tile cost less; at 1280x720 the courtyard's culling took 3.3 ms at 32, 4.0 at 16 and
// 4.7 at 64, the 1024-light demo's 21.2 / 20.3 / 22.8 ms (bounds), 61 / 64 / 79 ms (boxes).
#define GLOAM_CULL_GROUP 32
// The bounds mode tests a tile's lights in one invocation's loop while the frame has at most
// this many local lights, and with a work group per tile above it: llvmpipe ends every loop
// of a shader invocation after 65535 iterations in all (Mesa's LP_MAX_TGSI_LOOP_ITERATIONS,
// one counter shared by every loop), which a serial loop over 65536 lights reached, silently
// dropping the lights after it (tests/gpu/culling_test.cpp caught it).
#define GLOAM_CULL_SERIAL_MAX_LIGHTS 32768u

// A punctual light, packed for the GPU (engine/src/frame/lights.cpp). Directional lights
// come first in the buffer; the rest are culled per tile by their bounding sphere.
#define GLOAM_LIGHT_POINT 0.0
#define GLOAM_LIGHT_SPOT 1.0
#define GLOAM_LIGHT_DIRECTIONAL 2.0
GLOAM_STRUCT(GpuLight) {
  vec4 positionRange;   // xyz world position, w effective range (> 0; derived if none given)
  vec4 directionType;   // xyz unit direction the light travels, w type (GLOAM_LIGHT_*)
  vec4 colorIntensity;  // rgb colour x intensity (candela; lux for directional), w unused
  vec4 spot;            // x cone scale, y cone offset (KHR_lights_punctual), z first shadow
                        // map, w shadow maps (0: unshadowed; frame/shadows.cpp)
  vec4 cullSphere;      // xyz world centre, w radius: bounds every point the light reaches
};
GLOAM_ASSERT_SIZE(GpuLight, 80)

GLOAM_NAMESPACE_END
#endif
