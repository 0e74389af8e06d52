// GLSL-only: the pixel list that reflections/classify writes (shaders/ssr_classify.comp) for
// the passes that run over the reflective pixels only, by an indirect dispatch of 64-invocation
// groups: each invocation strides through the list by the dispatched total.
//   for (uint i = listFirst(); i < listCount; i += listStride()) work(listedPixel(i));
#ifndef GLOAM_LIB_PIXEL_LIST_GLSL
#define GLOAM_LIB_PIXEL_LIST_GLSL
layout(set = 0, binding = 15, std430) readonly buffer PixelList { uint listCount; uint listPixels[]; };

uint listFirst() { return gl_WorkGroupID.x * 64u + gl_LocalInvocationIndex; }
uint listStride() { return gl_NumWorkGroups.x * 64u; }
ivec2 listedPixel(uint i) {
  uint packed = listPixels[i];
  return ivec2(packed & 0xFFFFu, packed >> 16u);
}
#endif
