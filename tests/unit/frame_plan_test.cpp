// planFrame is pure: passes and images follow from the scene's features and the settings.
#include <gtest/gtest.h>

#include "gloam/error.hpp"
#include "gloam/frame_plan.hpp"

using namespace gloam;

namespace {
SceneFeatures opaqueOnly() {
  SceneFeatures f;
  f.opaqueDraws = 10;
  f.lights = 4;
  return f;
}
bool hasNote(const FramePlan& p, const std::string& needle) {
  for (const std::string& n : p.notes)
    if (n.find(needle) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST(FramePlan, OpaqueSceneRunsGBufferThenPreview) {
  Settings s;
  s.width = 320;
  s.height = 180;
  FramePlan p = planFrame(opaqueOnly(), s);
  ASSERT_EQ(p.passes.size(), 2u);
  EXPECT_EQ(p.passes[0], PassId::GBuffer);
  EXPECT_EQ(p.passes[1], PassId::PreviewShade);
  EXPECT_EQ(p.skippedDraws, 0u);
  EXPECT_TRUE(hasNote(p, "alpha-mask G-buffer variant not built"));
  EXPECT_TRUE(hasNote(p, "placeholder"));
}

TEST(FramePlan, GBufferIsSixteenBytesPerPixelWithDepth) {
  Settings s;
  s.width = 17;
  s.height = 9;
  FramePlan p = planFrame(opaqueOnly(), s);
  uint64_t gbuffer = 0;
  for (ImageId id : {ImageId::Depth, ImageId::GBuffer0, ImageId::GBuffer1, ImageId::GBuffer2}) {
    ASSERT_NE(p.image(id), nullptr);
    EXPECT_EQ(p.image(id)->width, 17u);
    EXPECT_EQ(p.image(id)->height, 9u);
    gbuffer += p.image(id)->bytes();
  }
  EXPECT_EQ(gbuffer, 16u * 17 * 9);
  EXPECT_EQ(p.image(ImageId::Depth)->format, VK_FORMAT_D32_SFLOAT);
  EXPECT_EQ(p.image(ImageId::Hdr)->format, VK_FORMAT_R16G16B16A16_SFLOAT);
  EXPECT_EQ(p.imageBytes(), (16u + 8u) * 17 * 9);
}

TEST(FramePlan, AccuracySettingUsesRgba32fHdr) {
  Settings s;
  s.hdr32 = true;
  FramePlan p = planFrame(opaqueOnly(), s);
  EXPECT_EQ(p.image(ImageId::Hdr)->format, VK_FORMAT_R32G32B32A32_SFLOAT);
  EXPECT_EQ(p.image(ImageId::Hdr)->bytesPerPixel, 16u);
}

TEST(FramePlan, BlendDrawsAreReportedNotDroppedSilently) {
  SceneFeatures f = opaqueOnly();
  f.blendDraws = 2;
  f.maskDraws = 1;
  FramePlan p = planFrame(f, Settings{});
  EXPECT_EQ(p.skippedDraws, 2u);
  EXPECT_TRUE(hasNote(p, "2 BLEND draws not rendered"));
  EXPECT_TRUE(hasNote(p, "alpha-mask variant built"));
}

TEST(FramePlan, UnproducibleAovIsAnErrorUnlessAllWasAsked) {
  Settings s;
  s.aovs = AovSet::of({Aov::Beauty, Aov::Ao});
  try {
    planFrame(opaqueOnly(), s);
    FAIL() << "expected gloam::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'ao'"), std::string::npos) << e.what();
  }
  s.aovs = AovSet::all();
  FramePlan p = planFrame(opaqueOnly(), s);
  EXPECT_TRUE(p.aovs.has(Aov::Albedo));
  EXPECT_TRUE(p.aovs.has(Aov::Depth));
  EXPECT_TRUE(p.aovs.has(Aov::Emissive));
  EXPECT_FALSE(p.aovs.has(Aov::Ao));
  EXPECT_FALSE(p.aovs.has(Aov::Reflection));
  EXPECT_TRUE(hasNote(p, "AOV 'ao' omitted"));
}

TEST(FramePlan, InvalidSizesThrow) {
  Settings s;
  s.width = 0;
  EXPECT_THROW(planFrame(opaqueOnly(), s), Error);
  s.width = 100000;
  s.height = 100000;
  EXPECT_THROW(planFrame(opaqueOnly(), s), Error);
  s.width = 1;
  s.height = 1;
  EXPECT_NO_THROW(planFrame(opaqueOnly(), s));
  s.width = kMaxImageDimension;
  s.height = 2;
  EXPECT_NO_THROW(planFrame(opaqueOnly(), s));
}
