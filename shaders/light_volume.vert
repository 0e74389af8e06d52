#version 460
// LightVolumePass vertex stage: one screen rectangle per local light (instance = the light's
// index), bounding the projection of its range sphere: the 8 corners of the sphere's box
// projected, min/max in NDC; the whole screen when a corner lies behind the near plane (the
// camera inside or beside the sphere). Two triangles per rectangle, no vertex buffers.
// The light itself goes to the fragment stage as flat outputs: read once per vertex here, not
// once per fragment (on llvmpipe a storage-buffer load runs lane by lane, docs/benchmarks.md).
#extension GL_GOOGLE_include_directive : require
#include "shared/gpu_types.h"

layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
layout(set = 0, binding = 1, std430) readonly buffer Lights { GpuLight lights[]; };
layout(push_constant, std430) uniform Push { GpuVolumePush pc; };

layout(location = 0) flat out vec4 outPositionRange;
layout(location = 1) flat out vec4 outDirectionType;
layout(location = 2) flat out vec4 outColorIntensity;
layout(location = 3) flat out vec4 outSpot;

void main() {
  uint index = uint(gl_InstanceIndex);
  GpuLight l = lights[index];
  outPositionRange = l.positionRange;
  outDirectionType = l.directionType;
  outColorIntensity = l.colorIntensity;
  outSpot = l.spot;
  vec3 c = l.positionRange.xyz;
  float r = l.positionRange.w;
  vec2 lo = vec2(1.0), hi = vec2(-1.0);
  bool full = false;
  for (int k = 0; k < 8; ++k) {
    vec3 corner = c + r * vec3((k & 1) != 0 ? 1.0 : -1.0, (k & 2) != 0 ? 1.0 : -1.0,
                               (k & 4) != 0 ? 1.0 : -1.0);
    vec4 clip = camera.viewProj * vec4(corner, 1.0);
    if (!(clip.w > camera.depthParams.x * 0.5) && camera.depthParams.z < 0.5) {
      full = true;
    } else {
      vec2 ndc = clip.xy / clip.w;
      lo = min(lo, ndc);
      hi = max(hi, ndc);
    }
  }
  if (full || !(r > 0.0)) {
    lo = vec2(-1.0);
    hi = vec2(1.0);
    if (!(r > 0.0)) hi = lo;  // range 0 reaches nothing: an empty rectangle
  }
  lo = clamp(lo, vec2(-1.0), vec2(1.0));
  hi = clamp(hi, vec2(-1.0), vec2(1.0));
  const vec2 corners[6] = vec2[6](vec2(0, 0), vec2(1, 0), vec2(1, 1), vec2(0, 0), vec2(1, 1),
                                  vec2(0, 1));
  vec2 t = corners[gl_VertexIndex % 6];
  gl_Position = vec4(mix(lo, max(hi, lo), t), 0.0, 1.0);
}
