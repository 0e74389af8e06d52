#version 460
// TranslucentPass: blended and transmitting surfaces lit forward over the deferred result. Each
// draw is lit by ambient (no SSAO: the depth buffer does not hold translucent surfaces) and at
// most K lights chosen on the CPU by their contribution to the draw's bounds (the restricted
// light set), and output premultiplied: (colour x alpha, alpha), blended ONE,
// ONE_MINUS_SRC_ALPHA.
//
// Transmission (KHR_materials_transmission, _volume, _ior; docs/transmission.md) is
// screen-space refraction: the share t of the dielectric's diffuse lobe that passes through
// is replaced by the lit opaque image behind the surface (RefractionPass), tinted by the base
// colour and attenuated inside the volume, x (1 - F); the share F reflects the ambient sky. A thin-walled surface (thickness 0) does not bend
// the view ray; a volume refracts it at this surface (ior) and treats the volume as a slab of
// its thickness: the ray leaves the slab at p + r x thickness / cos(theta_t), parallel to the
// view ray, and the image is read where that ray reaches the depth of the surface behind. Roughness (scaled by
// clamp(2 ior - 2, 0, 1), as the Khronos glTF Sample Viewer does, so ior 1 does not blur)
// widens the transmitted lobe to a footprint of alpha x the distance to the surface behind,
// read from the level of the blurred chain of that width in pixels. What screen space cannot
// see falls back to the pixel straight behind the surface: a refracted point off screen
// (faded over the border band SSR uses) or hidden behind something in front of the exit point.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "lib/lighting.glsl"
#include "lib/material.glsl"

layout(constant_id = 0) const uint kRefractionLevels = 0u;  // 0: transmission is not drawn

layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
#include "lib/camera.glsl"
layout(set = 0, binding = 1, std430) readonly buffer Materials { GpuMaterial materials[]; };
layout(set = 0, binding = 2, std430) readonly buffer Lights { GpuLight lights[]; };
layout(set = 0, binding = 3, std430) readonly buffer DrawLights { uint drawLights[]; };
layout(set = 0, binding = 4) uniform texture2D shadowAtlas;  // 1x1 unused without shadows
// RGB the lit opaque image, A its view distance; level k blurred over ~2^k pixels.
layout(set = 0, binding = 5) uniform texture2D refractionSource;
layout(set = 0, binding = GLOAM_BINDING_INSTANCES, std430) readonly buffer Instances {
  GpuInstance instances[];
};
layout(push_constant, std430) uniform Push { GpuDrawPush draw; };
#include "lib/shadows.glsl"

layout(location = 0) in vec3 inNormal;
layout(location = 1) in vec4 inUv;  // xy TEXCOORD_0, zw TEXCOORD_1
layout(location = 2) in vec3 inWorld;
layout(location = 3) in vec4 inTangent;
layout(location = 4) in vec4 inColor;

layout(location = 0) out vec4 outHdr;

// Bilinear read of one level at uv (texel centres at (i + 0.5) / size), clamped to the edge.
vec4 sourceBilinear(vec2 uv, int level) {
  // Vulkan's mip sizes, from level 0 (llvmpipe's textureSize at a non-constant level gave
  // sizes that made some fetches read outside the level).
  ivec2 size = max(textureSize(refractionSource, 0) >> level, ivec2(1));
  vec2 t = uv * vec2(size) - 0.5;
  ivec2 i = ivec2(floor(t));
  vec2 f = t - vec2(i);
  ivec2 hi = size - 1;
  vec4 a = texelFetch(refractionSource, clamp(i, ivec2(0), hi), level);
  vec4 b = texelFetch(refractionSource, clamp(i + ivec2(1, 0), ivec2(0), hi), level);
  vec4 c = texelFetch(refractionSource, clamp(i + ivec2(0, 1), ivec2(0), hi), level);
  vec4 d = texelFetch(refractionSource, clamp(i + ivec2(1, 1), ivec2(0), hi), level);
  return mix(mix(a, b, f.x), mix(c, d, f.x), f.y);
}

// Trilinear: between the two levels around `lod`.
vec3 sourceColor(vec2 uv, float lod) {
  float l = clamp(lod, 0.0, float(kRefractionLevels - 1u));
  int l0 = int(floor(l));
  int l1 = min(l0 + 1, int(kRefractionLevels) - 1);
  return mix(sourceBilinear(uv, l0).rgb, sourceBilinear(uv, l1).rgb, l - float(l0));
}

float sourceDistance(vec2 uv) {
  ivec2 size = textureSize(refractionSource, 0);
  return texelFetch(refractionSource, clamp(ivec2(uv * vec2(size)), ivec2(0), size - 1), 0).a;
}

vec2 toUv(vec4 clip) {
  return clip.xy / clip.w * 0.5 + 0.5;
}

// The level whose blur matches a lobe of GGX alpha `a` spreading over the distance from the
// exit point to the surface behind it.
float footprintLod(float a, float exitDistance, float behindDistance) {
  float gap = max(behindDistance - exitDistance, 0.0);
  float focal = 0.5 * camera.viewport.y * abs(camera.proj[1][1]);  // pixels per unit at distance 1
  float pixels = a * gap * focal / (cameraOrtho() ? 1.0 : max(behindDistance, 1e-6));
  return log2(max(2.0 * pixels, 1.0));
}

// Radiance arriving through the surface at inWorld along the view ray (before tint), and the
// path length inside the volume.
vec3 transmitted(GpuMaterial m, vec3 n, vec3 v, float roughness, out float inside) {
  float ior = max(m.transmission.y, 1.0);
  // The draw's scale along the normal: thickness is in mesh units.
  mat4 model = instances[draw.instance].model;
  float scale = pow(abs(determinant(mat3(model))), 1.0 / 3.0);
  float thickness = max(m.transmission.z, 0.0) * scale;
  vec3 dir = -v;
  vec3 exitP = inWorld;
  inside = 0.0;
  if (thickness > 0.0) {
    vec3 r = refract(dir, n, 1.0 / ior);
    float cosT = max(-dot(r, n), 0.05);
    inside = thickness / cosT;
    exitP = inWorld + r * inside;
  }
  vec4 clipSelf = camera.viewProj * vec4(inWorld, 1.0);
  vec4 clipExit = camera.viewProj * vec4(exitP, 1.0);
  vec2 uvSelf = gl_FragCoord.xy * camera.viewport.zw;
  float exitDistance = clipViewDistance(clipExit);
  float selfDistance = clipViewDistance(clipSelf);
  // The ray leaves the slab parallel to the view ray: follow it from the exit point to the
  // view distance of the surface behind (read where the exit point projects), and read the
  // image where that point projects (one step of a screen-space march; projecting the exit
  // point itself overstates the shift by the ratio of the two distances).
  vec2 uvExit = uvSelf + (toUv(clipExit) - toUv(clipSelf));
  if (thickness > 0.0) {
    vec3 forward = -vec3(camera.view[0][2], camera.view[1][2], camera.view[2][2]);
    float along = dot(dir, forward);
    float behindExit = sourceDistance(clamp(uvExit, vec2(0.0), vec2(1.0)));
    float s = behindExit < GLOAM_HDR_MAX && along > 1e-3
                  ? max(behindExit - exitDistance, 0.0) / along
                  : 0.0;
    vec4 clipFar = camera.viewProj * vec4(exitP + dir * s, 1.0);
    if (clipFar.w > 0.0) uvExit = uvSelf + (toUv(clipFar) - toUv(clipSelf));
  }
  // Screen border (the band SSR fades over) and occlusion: a point behind the image edge, or
  // a surface in front of the exit point at its pixel, is not what the ray reaches.
  vec2 border = min(uvExit, 1.0 - uvExit);
  float w = clipExit.w > 0.0 ? smoothstep(0.0, 0.08, min(border.x, border.y)) : 0.0;
  float behind = sourceDistance(uvExit);
  if (w > 0.0 && behind < exitDistance * (1.0 - 2e-3)) w = 0.0;
  float behindSelf = sourceDistance(uvSelf);
  float a = roughness * roughness * clamp(2.0 * ior - 2.0, 0.0, 1.0);
  vec3 straight = sourceColor(uvSelf, footprintLod(a, selfDistance, behindSelf));
  if (!(w > 0.0)) return straight;
  vec3 refracted = sourceColor(uvExit, footprintLod(a, exitDistance, behind));
  return mix(straight, refracted, w);
}

void main() {
  GpuMaterial m = materials[draw.materialIndex];
  SurfaceSample s = sampleMaterial(m, inUv.xy, inUv.zw, inColor, inNormal, inTangent, gl_FrontFacing);
  vec3 baseColor = clamp(s.baseColor.rgb, 0.0, 1.0);
  float alpha = m.alphaMode == GLOAM_ALPHA_BLEND ? clamp(s.baseColor.a, 0.0, 1.0) : 1.0;
  float metallic = clamp(s.metallic, 0.0, 1.0);
  float roughness = clamp(s.roughness, 0.0, 1.0);
  // Only the dielectric part transmits (glTF: the metal lobe is opaque).
  float t = kRefractionLevels > 0u ? clamp(s.transmission, 0.0, 1.0) * (1.0 - metallic) : 0.0;
  vec3 v = toViewer(inWorld);
  vec3 ambientAll = ambientEvaluate(s.normal, baseColor, metallic, camera.ambientSky.rgb,
                                    camera.ambientGround.rgb, s.occlusion);
  vec3 diffuse = ambientDiffuse(s.normal, baseColor, metallic, camera.ambientSky.rgb,
                                camera.ambientGround.rgb, s.occlusion);
  vec3 specular = ambientAll - diffuse;
  for (uint i = 0u; i < draw.lightCount; ++i) {
    GpuLight light = lights[drawLights[draw.lightListOffset + i]];
    BrdfLobes lobes = evalPackedLightLobes(light, inWorld, s.normal, v, baseColor, metallic,
                                           roughness);
    float visible = shadowVisibility(light, inWorld, s.normal);
    diffuse += lobes.diffuse * visible;
    specular += lobes.specular * visible;
  }
  vec3 color = specular + diffuse * (1.0 - t);
  if (t > 0.0) {
    // What enters is what the specular reflection leaves (Schlick at the view angle, F0 of
    // the dielectric lobe), tinted by the base colour, and attenuated inside the volume
    // (Beer-Lambert: attenuationColor after attenuationDistance).
    float inside;
    vec3 behind = transmitted(m, s.normal, v, roughness, inside);
    vec3 f = brdfFresnelSchlick(clamp(dot(s.normal, v), 0.0, 1.0), vec3(0.04));
    vec3 tint = baseColor;
    if (m.transmission.w > 0.0 && inside > 0.0)
      tint *= pow(max(m.attenuation.rgb, vec3(1e-6)), vec3(inside / m.transmission.w));
    color += t * (vec3(1.0) - f) * tint * behind;
    // What the surface reflects instead: the hemispherical ambient in the mirror direction,
    // x F (the ambient model folds a dielectric's specular into its diffuse, which the
    // transmitted share no longer has).
    vec3 mirror = reflect(-v, s.normal);
    vec3 env = mix(camera.ambientGround.rgb, camera.ambientSky.rgb,
                   clamp(mirror.y * 0.5 + 0.5, 0.0, 1.0));
    color += t * f * env * s.occlusion;
  }
  // Emission is not covered by alpha (glTF: emissive adds light regardless of opacity).
  outHdr = vec4(sanitizeHdr(color * alpha + s.emissive), alpha);
}
