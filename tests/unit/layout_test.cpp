// GPU-visible structs: C++ mirrors match the std140/std430 layouts the shaders declare.
#include <gtest/gtest.h>

#include <cstddef>

#include "shared/gpu_types.h"

using namespace gloam::shared;

TEST(Layouts, OffsetsMatchGlsl) {
  EXPECT_EQ(offsetof(GpuVertex, normalV), 16u);
  EXPECT_EQ(offsetof(GpuVertex, tangent), 32u);
  EXPECT_EQ(offsetof(GpuCamera, proj), 64u);
  EXPECT_EQ(offsetof(GpuCamera, position), 256u);
  EXPECT_EQ(offsetof(GpuCamera, depthParams), 272u);
  EXPECT_EQ(offsetof(GpuMaterial, emissive), 16u);
  EXPECT_EQ(offsetof(GpuMaterial, metallic), 32u);
  EXPECT_EQ(offsetof(GpuMaterial, alphaMode), 44u);
  EXPECT_EQ(offsetof(GpuInstance, prevModel), 64u);
  EXPECT_EQ(offsetof(GpuInstance, normalMatrix), 128u);
  EXPECT_EQ(offsetof(GpuDrawPush, materialIndex), 4u);
  EXPECT_EQ(offsetof(GpuDrawPush, lightCount), 12u);
  EXPECT_LE(sizeof(GpuDrawPush), 128u);  // lavapipe's push-constant limit
  EXPECT_LE(sizeof(GpuPreviewPush), 128u);
}
