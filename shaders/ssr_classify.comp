#version 460
// SsrPass, reflections/classify: lists the pixels the trace marches, so that it runs over
// full work groups of them (an indirect dispatch) instead of over every pixel: FidelityFX
// SSSR's structure of classification, then tracing a compacted list. A pixel is listed by the
// trace's own first two tests (roughness below the cutoff, then depth not the sky), so the
// compacted trace gives the same hits. Each 8x8 group appends its pixels in one block
// (one global atomic per group), in invocation order, so the list keeps the groups' locality.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/gpu_types.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform texture2D depthImage;
layout(set = 0, binding = 1) uniform texture2D gbuffer2;
// count, then x | y << 16 per listed pixel (GLOAM_SSR_LIST_*; cleared to 0 before this pass).
layout(set = 0, binding = 2, std430) buffer List { uint count; uint pixels[]; };
// vkCmdDispatchIndirect's x, y, z (cleared to 0, 1, 1).
layout(set = 0, binding = 3, std430) buffer Args { uint groups[3]; };
layout(push_constant, std430) uniform Push { GpuSsrPush pc; };

shared uint localCount;
shared uint localBase;

void main() {
  if (gl_LocalInvocationIndex == 0u) localCount = 0u;
  barrier();
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  bool listed = false;
  if (all(lessThan(p, ivec2(pc.extent.xy)))) {
    float roughness = texelFetch(gbuffer2, p, 0).r;
    float d = texelFetch(depthImage, p, 0).r;
    listed = !(roughness >= pc.params.z) && d > 0.0;  // the trace's tests, NaN included
  }
  uint slot = 0u;
  if (listed) slot = atomicAdd(localCount, 1u);
  barrier();
  if (gl_LocalInvocationIndex == 0u && localCount > 0u) {
    localBase = atomicAdd(count, localCount);
    // Groups of 64 over the list, capped: the trace loops over the list with a stride of the
    // groups dispatched, so any count fits the device's work-group limits.
    atomicMax(groups[0], min((localBase + localCount + 63u) / 64u, GLOAM_LIST_MAX_GROUPS));
  }
  barrier();
  if (listed) pixels[localBase + slot] = uint(p.x) | (uint(p.y) << 16u);
}
