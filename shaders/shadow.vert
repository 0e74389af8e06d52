#version 460
// ShadowPass vertex stage: world position through one shadow map's matrix (push constants),
// depth only. Every opaque and masked draw is an occluder (no alpha test: docs/shadows.md).
#extension GL_GOOGLE_include_directive : require
#include "shared/gpu_types.h"

layout(set = 0, binding = GLOAM_BINDING_INSTANCES, std430) readonly buffer Instances {
  GpuInstance instances[];
};
layout(push_constant, std430) uniform Push { GpuShadowPush pc; };

layout(location = 0) in vec4 inPositionU;

void main() {
  vec4 world = instances[pc.instance.x].model * vec4(inPositionU.xyz, 1.0);
  gl_Position = pc.viewProj * world;
}
