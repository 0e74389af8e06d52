// The sweep's Pareto front (samples/gloam/pareto.h) and the plans of the two knobs the atlas
// added: half-resolution SSAO and the high-precision G-buffer.
#include <gtest/gtest.h>

#include "frame/frame_builder.h"
#include "gloam/error.hpp"
#include "gloam/frame_plan.hpp"
#include "pareto.h"
#include "test_limits.h"

using namespace gloam;
using gloam::cli::ParetoPoint;
using gloam::test::lavapipeLimits;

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
  EXPECT_FALSE(planFrame(opaque(0), s, lavapipeLimits()).has(PassId::DepthPyramid));
  s.ssao.resolution = SsaoResolution::Half;
  const PureFrame p = describeFrame(opaque(0), s, lavapipeLimits());
  ASSERT_TRUE(p.plan.has(PassId::DepthPyramid));
  EXPECT_EQ(p.image("frame.pyramid_closest")->image.mips, 1u);
  EXPECT_EQ(p.image("frame.ao_raw")->image.width, 9u);  // ceil: the pyramid's mip 0
  EXPECT_EQ(p.image("frame.ao_raw")->image.height, 5u);
  EXPECT_EQ(p.image("frame.ao")->image.width, 17u);
  EXPECT_EQ(p.image("frame.ao")->image.height, 9u);
  s.ssao.blur = false;  // the blur is the upsample
  EXPECT_THROW(planFrame(opaque(0), s, lavapipeLimits()), Error);
}

TEST(FramePlan, HighPrecisionGBufferIsTwentyEightBytesPerPixel) {
  Settings s;
  s.width = 17;
  s.height = 9;
  s.gbuffer = GBufferPrecision::High;
  const PureFrame p = describeFrame(opaque(4), s, lavapipeLimits());
  uint64_t bytes = 0;
  for (const char* name : {"frame.depth", "frame.gbuffer0", "frame.gbuffer1", "frame.gbuffer2"})
    bytes += graph::estimateNeeds(*p.image(name), 0).size;
  EXPECT_EQ(bytes, 28u * 17 * 9);
  EXPECT_EQ(p.image("frame.gbuffer1")->image.format, VK_FORMAT_R32G32_SFLOAT);
  EXPECT_EQ(p.image("frame.gbuffer0")->image.format, VK_FORMAT_R16G16B16A16_UNORM);
}
