// The sweep's Pareto front (samples/gloam/pareto.h) and the plans of the two knobs the atlas
// added: half-resolution SSAO and the high-precision G-buffer.
#include <gtest/gtest.h>

#include "gloam/error.hpp"
#include "gloam/frame_plan.hpp"
#include "pareto.h"

using namespace gloam;
using gloam::cli::ParetoPoint;

TEST(Pareto, FrontKeepsOnlyUndominatedPoints) {
  // (cost, error): b dominates d; a, b, c trade off; e ties b on cost with more error.
  const std::vector<ParetoPoint> p = {{1, 10}, {2, 5}, {4, 1}, {3, 6}, {2, 7}};
  const std::vector<bool> front = cli::paretoFront(p);
  EXPECT_EQ(front, (std::vector<bool>{true, true, true, false, false}));
  const std::vector<double> m = cli::frontMargins(p);
  EXPECT_DOUBLE_EQ(m[0], 0.0);
  EXPECT_DOUBLE_EQ(m[1], 0.0);
  EXPECT_DOUBLE_EQ(m[3], 1.0 / 6.0);  // b is 33 % cheaper and 17 % more accurate than d
  EXPECT_DOUBLE_EQ(m[4], 0.0);        // only beaten on error, not on both
}

TEST(Pareto, EqualPointsAreBothOnTheFront) {
  const std::vector<ParetoPoint> p = {{2, 3}, {2, 3}};
  EXPECT_EQ(cli::paretoFront(p), (std::vector<bool>{true, true}));
}

namespace {
SceneFeatures opaque(uint32_t localLights) {
  SceneFeatures f;
  f.opaqueDraws = 3;
  f.lights = localLights;
  f.localLights = localLights;
  f.minRoughness = 1.0f;  // nothing reflects
  return f;
}
}  // namespace

TEST(FramePlan, HalfResolutionSsaoPlansAHalfSizeRawImageAndThePyramid) {
  Settings s;
  s.width = 17;
  s.height = 9;
  s.mode = LightingMode::Deferred;  // no culling, no SSR: the pyramid is for SSAO alone
  EXPECT_FALSE(planFrame(opaque(0), s).has(PassId::DepthPyramid));
  s.ssao.resolution = SsaoResolution::Half;
  const FramePlan p = planFrame(opaque(0), s);
  ASSERT_TRUE(p.has(PassId::DepthPyramid));
  EXPECT_EQ(p.image(ImageId::PyramidClosest)->mipLevels, 1u);
  EXPECT_EQ(p.image(ImageId::AoRaw)->width, 9u);  // ceil: the pyramid's mip 0
  EXPECT_EQ(p.image(ImageId::AoRaw)->height, 5u);
  EXPECT_EQ(p.image(ImageId::Ao)->width, 17u);
  EXPECT_EQ(p.image(ImageId::Ao)->height, 9u);
  s.ssao.blur = false;  // the blur is the upsample
  EXPECT_THROW(planFrame(opaque(0), s), Error);
}

TEST(FramePlan, HighPrecisionGBufferIsTwentyEightBytesPerPixel) {
  Settings s;
  s.width = 17;
  s.height = 9;
  s.gbuffer = GBufferPrecision::High;
  const FramePlan p = planFrame(opaque(4), s);
  uint64_t bytes = 0;
  for (ImageId id : {ImageId::Depth, ImageId::GBuffer0, ImageId::GBuffer1, ImageId::GBuffer2})
    bytes += p.image(id)->bytes();
  EXPECT_EQ(bytes, 28u * 17 * 9);
  EXPECT_EQ(p.image(ImageId::GBuffer1)->format, VK_FORMAT_R32G32_SFLOAT);
  EXPECT_EQ(p.image(ImageId::GBuffer0)->format, VK_FORMAT_R16G16B16A16_UNORM);
}
