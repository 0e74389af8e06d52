#version 460
// DebugViewPass: one AOV, visualised into the RGBA8 LDR image in place of the tonemap
// (Settings::view). Mappings in shaders/shared/debug_view.h, documented in docs/viewer.md.
// `source` is the image the view reads (a G-buffer image, AO, reflection or the emissive
// copy, or the shadow atlas); `depth` masks the sky; the tile lists feed the lights heat map;
// the camera block gives the cascades view the shading's cascade choice (lib/shadows.glsl).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/gpu_types.h"
#include "shared/color.h"
#include "shared/debug_view.h"
#include "shared/depth.h"
#include "shared/octahedral.h"
#include "shared/shadow_cascade.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform texture2D source;
layout(set = 0, binding = 1) uniform texture2D depth;
layout(set = 0, binding = 2, std430) readonly buffer Tiles { uint data[]; };
layout(set = 0, binding = 3, rgba8) uniform writeonly image2D ldr;
layout(set = 0, binding = 4, std140) uniform CameraBlock { GpuCamera camera; };
layout(push_constant, std430) uniform Push { GpuViewPush pc; };
#define GLOAM_SHADOW_CASCADES_ONLY
#include "lib/shadows.glsl"

vec3 tonemapped(vec3 c) {
  c = max(c * pc.params.x, vec3(0.0));
  if (any(isnan(c))) c = vec3(0.0);
  return srgbEncode(viewAces(c));
}

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(uvec2(p), pc.extent.xy))) return;
  const uint view = pc.extent.z;
  // (The shadow-map view binds a 1x1 image as depth: it has no sky.)
  const float d = texelFetch(depth, min(p, textureSize(depth, 0) - 1), 0).r;
  const bool sky = !(d > 0.0);
  // A source smaller than the view (the half-resolution raw AO) is read at half the pixel
  // coordinates, nearest, as its read-back AOV is upsampled.
  const ivec2 size = textureSize(source, 0);
  const ivec2 sp = size.x < int(pc.extent.x) || size.y < int(pc.extent.y) ? min(p / 2, size - 1) : p;
  const vec4 s = texelFetch(source, sp, 0);
  vec3 c = vec3(0.0);
  if (view == GLOAM_VIEW_ALBEDO) {
    c = s.rgb;  // stored sRGB-coded: already a display value
  } else if (view == GLOAM_VIEW_NORMAL) {
    c = sky ? vec3(0.0) : viewNormal(octDecode(max(s.xy, vec2(-1.0))));
  } else if (view == GLOAM_VIEW_DEPTH) {
    c = sky ? vec3(0.0) : vec3(viewDepth(linearizeDepth(d, pc.params.y, pc.params.z,
                                                       (pc.extent.w & GLOAM_VIEW_ORTHO_BIT) != 0u ? 1.0 : 0.0),
                                        pc.params.y,
                                         pc.params.w));
  } else if (view == GLOAM_VIEW_DEPTH_BACK) {
    // `source` is the second depth layer: the depth view's mapping of its depth; blue where it
    // equals the first layer (a double-sided surface: thickness unknown), black where no back
    // face lies behind the visible surface (and the sky).
    const float db = s.r;
    const bool ortho = (pc.extent.w & GLOAM_VIEW_ORTHO_BIT) != 0u;
    if (!sky && db > 0.0)
      c = db >= d ? vec3(0.0, 0.0, 0.6)
                  : vec3(viewDepth(linearizeDepth(db, pc.params.y, pc.params.z, ortho ? 1.0 : 0.0),
                                   pc.params.y, pc.params.w));
  } else if (view == GLOAM_VIEW_ROUGHNESS) {
    c = vec3(s.r);
  } else if (view == GLOAM_VIEW_METALLIC) {
    c = vec3(s.g);
  } else if (view == GLOAM_VIEW_AO || view == GLOAM_VIEW_AO_RAW) {
    c = vec3(clamp(s.r, 0.0, 1.0));
  } else if (view == GLOAM_VIEW_REFLECTION || view == GLOAM_VIEW_EMISSIVE) {
    c = tonemapped(s.rgb);
  } else if (view == GLOAM_VIEW_REFLECTION_WEIGHT) {
    c = vec3(clamp(s.a, 0.0, 1.0));
  } else if (view == GLOAM_VIEW_FALLBACK_WEIGHT) {
    c = vec3(clamp(s.a, 0.0, 1.0));  // `source` is the trace's hits image: w the fallback's share
  } else if (view == GLOAM_VIEW_HISTORY) {
    // Age in frames on the heat ramp, full scale = maxHistory (tiles.w): dark blue where the
    // history was rejected this frame (age 1), red where it is full.
    const float age = (pc.extent.w & GLOAM_VIEW_AGE_RED_BIT) != 0u ? s.r : s.g;
    c = sky ? vec3(0.0) : heatRamp(age / float(max(pc.tiles.w, 1u)));
  } else if (view == GLOAM_VIEW_CASCADES) {
    // The cascade the shading samples for this pixel: the same position (the pixel centre
    // through the inverse view-projection, as shading.comp rebuilds it) and the same choice.
    // tiles.w: the directional light's cascades; none while no map is in use.
    if (!sky) {
      const uint count = min(pc.tiles.w, camera.shadowCounts.x);
      const vec2 ndc = (vec2(p) + 0.5) * camera.viewport.zw * 2.0 - 1.0;
      const vec4 w = camera.invViewProj * vec4(ndc, d, 1.0);
      c = viewCascades(shadowCascadeOf(w.xyz / w.w, 0u, count), count, s.rgb);
    }
  } else if (view == GLOAM_VIEW_SHADOW_MAP) {
    // `source` is the atlas: letterboxed into the view, nearest texel, grey from the stored
    // depth (tiles.x the map size, tiles.w the cascades, the atlas's first maps).
    const uvec3 t = viewShadowMapTexel(uvec2(p), pc.extent.x, pc.extent.y, uint(size.x), uint(size.y));
    c = t.z != 0u ? viewShadowDepth(texelFetch(source, ivec2(t.xy), 0).r,
                                    viewShadowTileIsPerspective(t.xy, pc.tiles.x, pc.tiles.w))
                  : viewLetterbox();
  } else if (view == GLOAM_VIEW_LIGHTS) {
    uint count = 0u;
    bool overflow = false;
    if ((pc.extent.w & GLOAM_VIEW_TILES_BIT) != 0u) {
      const uvec2 tile = uvec2(p) / pc.tiles.x;
      count = data[GLOAM_TILE_HEADER_UINTS + tile.y * pc.tiles.y + tile.x];
      overflow = data[0] != 0u;  // header[0]: tiles that overflowed this frame
    }
    c = viewLights(count, pc.tiles.z, pc.tiles.w, overflow);
  }
  imageStore(ldr, p, vec4(c, 1.0));
}
