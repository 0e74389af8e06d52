#version 460
// GBufferPass, ForwardPass and TranslucentPass vertex stage: world-space position, normal and
// tangent, both UV sets and the vertex colour for the fragment stage.
#extension GL_GOOGLE_include_directive : require
#include "shared/gpu_types.h"

layout(set = 0, binding = 0, std140) uniform CameraBlock { GpuCamera camera; };
layout(set = 0, binding = GLOAM_BINDING_INSTANCES, std430) readonly buffer Instances {
  GpuInstance instances[];
};
layout(push_constant, std430) uniform Push { GpuDrawPush draw; };

layout(location = 0) in vec4 inPositionU;
layout(location = 1) in vec4 inNormalV;
layout(location = 2) in vec4 inTangent;
layout(location = 3) in vec2 inUv1;
layout(location = 4) in vec4 inColor;  // RGBA16 unorm

layout(location = 0) out vec3 outNormal;
layout(location = 1) out vec4 outUv;     // xy TEXCOORD_0, zw TEXCOORD_1
layout(location = 2) out vec3 outWorld;  // read by the forward and translucent passes
layout(location = 3) out vec4 outTangent;  // world-space tangent, w = handedness
layout(location = 4) out vec4 outColor;
// Motion vectors (GBufferPass with a velocity target, docs/temporal.md): the vertex through the
// previous frame's camera and the draw's previous transform, and its view distance there.
layout(location = 5) out vec4 outPrevClip;
layout(location = 6) out float outPrevDistance;

void main() {
  GpuInstance inst = instances[draw.instance];
  vec4 world = inst.model * vec4(inPositionU.xyz, 1.0);
  mat3 normalMatrix = transpose(mat3(inst.normalMatrix[0].xyz, inst.normalMatrix[1].xyz,
                                     inst.normalMatrix[2].xyz));
  outNormal = normalMatrix * inNormalV.xyz;
  outUv = vec4(inPositionU.w, inNormalV.w, inUv1);
  outWorld = world.xyz;
  outTangent = vec4(mat3(inst.model) * inTangent.xyz, inTangent.w);
  outColor = inColor;
  gl_Position = camera.viewProj * world;
  vec4 prevWorld = inst.prevModel * vec4(inPositionU.xyz, 1.0);
  outPrevClip = camera.prevViewProj * prevWorld;
  outPrevDistance = -(camera.prevView * prevWorld).z;
}
