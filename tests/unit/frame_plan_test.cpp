// planFrame is pure: passes, images and buffers follow from the scene's features and the
// settings, and nothing is planned that the frame does not need.
#include <gtest/gtest.h>

#include "gloam/error.hpp"
#include "gloam/frame_plan.hpp"

using namespace gloam;

namespace {
SceneFeatures opaqueOnly(uint32_t lights = 4) {
  SceneFeatures f;
  f.opaqueDraws = 10;
  f.lights = lights;
  f.localLights = lights;
  return f;
}
bool hasNote(const FramePlan& p, const std::string& needle) {
  for (const std::string& n : p.notes)
    if (n.find(needle) != std::string::npos) return true;
  return false;
}
std::vector<PassId> passesOf(LightingMode mode, uint32_t lights = 4) {
  Settings s;
  s.width = 320;
  s.height = 180;
  s.mode = mode;
  return planFrame(opaqueOnly(lights), s).passes;
}
}  // namespace

TEST(FramePlan, PassOrderPerMode) {
  using P = PassId;
  EXPECT_EQ(passesOf(LightingMode::Tiled),
            (std::vector<P>{P::GBuffer, P::DepthPyramid, P::LightCulling, P::Ssao, P::SsaoBlur,
                            P::Shading, P::Tonemap}));
  EXPECT_EQ(passesOf(LightingMode::Deferred),
            (std::vector<P>{P::GBuffer, P::Ssao, P::SsaoBlur, P::Shading, P::Tonemap}));
  EXPECT_EQ(passesOf(LightingMode::Forward), (std::vector<P>{P::Forward, P::Tonemap}));
  // No point or spot light: nothing to cull, so no pyramid and no tile lists.
  EXPECT_EQ(passesOf(LightingMode::Tiled, 0),
            (std::vector<P>{P::GBuffer, P::Ssao, P::SsaoBlur, P::Shading, P::Tonemap}));
}

TEST(FramePlan, SsaoImagesOnlyWhenSsaoRuns) {
  Settings s;
  s.width = 64;
  s.height = 32;
  FramePlan on = planFrame(opaqueOnly(), s);
  ASSERT_NE(on.image(ImageId::AoRaw), nullptr);
  ASSERT_NE(on.image(ImageId::Ao), nullptr);
  EXPECT_EQ(on.image(ImageId::AoRaw)->format, VK_FORMAT_R16_SFLOAT);
  applyPreset(s, Preset::Reference);  // no blur: no blurred image, no blur pass
  FramePlan raw = planFrame(opaqueOnly(), s);
  EXPECT_TRUE(raw.has(PassId::Ssao));
  EXPECT_FALSE(raw.has(PassId::SsaoBlur));
  EXPECT_EQ(raw.image(ImageId::Ao), nullptr);
  s.ssao.enabled = false;
  FramePlan off = planFrame(opaqueOnly(), s);
  EXPECT_FALSE(off.has(PassId::Ssao));
  EXPECT_EQ(off.image(ImageId::AoRaw), nullptr);
  EXPECT_EQ(on.imageBytes() - off.imageBytes(), 2u * 2 * 64 * 32);
  s.aovs = AovSet::of({Aov::Ao});
  EXPECT_THROW(planFrame(opaqueOnly(), s), Error);  // SSAO is off: no AO to read back
}

TEST(FramePlan, PresetsSetTheSsaoKnobs) {
  Settings s;
  applyPreset(s, Preset::Fast);
  EXPECT_EQ(s.ssao.rays * s.ssao.steps, 4u);
  applyPreset(s, Preset::Quality);
  EXPECT_GT(s.ssao.rays * s.ssao.steps, 12u);  // more work per pixel than balanced's 4 x 3
  EXPECT_GT(s.translucentLights, 8u);
  applyPreset(s, Preset::Reference);
  EXPECT_FALSE(s.ssao.noise);
  EXPECT_FALSE(s.ssao.blur);
  EXPECT_EQ(s.preset, Preset::Reference);
  s.ssao.rays = 0;
  EXPECT_THROW(validate(s), Error);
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
}

TEST(FramePlan, PyramidHasOnlyTheLevelsCullingUses) {
  Settings s;
  s.width = 1280;
  s.height = 720;
  FramePlan p = planFrame(opaqueOnly(), s);
  const ImagePlan* pyr = p.image(ImageId::PyramidClosest);
  ASSERT_NE(pyr, nullptr);
  EXPECT_EQ(pyr->mipLevels, 4u);  // 2, 4, 8, 16 px per texel: one texel per 16 px tile
  EXPECT_EQ(pyr->width, 1024u);   // power-of-two base >= ceil(1280 / 2)
  EXPECT_EQ(pyr->height, 512u);
  s.tileSize = 32;
  EXPECT_EQ(planFrame(opaqueOnly(), s).image(ImageId::PyramidClosest)->mipLevels, 5u);
  s.width = 3;
  s.height = 2;  // the full chain is shorter than the tile: 2x1, 1x1
  EXPECT_EQ(planFrame(opaqueOnly(), s).image(ImageId::PyramidClosest)->mipLevels, 2u);
}

TEST(FramePlan, ForwardModeAllocatesNoGBuffer) {
  Settings s;
  s.mode = LightingMode::Forward;
  FramePlan p = planFrame(opaqueOnly(), s);
  EXPECT_EQ(p.image(ImageId::GBuffer0), nullptr);
  EXPECT_EQ(p.image(ImageId::PyramidClosest), nullptr);
  EXPECT_EQ(p.tileBufferBytes, 0u);
  s.aovs = AovSet::of({Aov::Albedo});
  EXPECT_THROW(planFrame(opaqueOnly(), s), Error);
}

TEST(FramePlan, TileListsAreSizedAndBounded) {
  Settings s;
  s.width = 1280;
  s.height = 720;
  FramePlan p = planFrame(opaqueOnly(), s);
  EXPECT_EQ(p.tileBufferBytes, 4ull * (4 + 80 * 45 * 257));
  // 8K with 16 px tiles just fits in 128 MiB; with 8 px tiles the plan refuses, by name.
  s.width = 7680;
  s.height = 4320;
  EXPECT_NO_THROW(planFrame(opaqueOnly(), s));
  s.tileSize = 8;
  try {
    planFrame(opaqueOnly(), s);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("128 MiB"), std::string::npos) << e.what();
  }
  s.tileSize = 12;
  EXPECT_THROW(planFrame(opaqueOnly(), s), Error);
  s.tileSize = 16;
  s.tileCapacity = 0;
  EXPECT_THROW(planFrame(opaqueOnly(), s), Error);
}

TEST(FramePlan, AccuracySettingUsesRgba32fHdr) {
  Settings s;
  s.hdr32 = true;
  FramePlan p = planFrame(opaqueOnly(), s);
  EXPECT_EQ(p.image(ImageId::Hdr)->format, VK_FORMAT_R32G32B32A32_SFLOAT);
  EXPECT_EQ(p.image(ImageId::Hdr)->bytesPerPixel, 16u);
}

TEST(FramePlan, TranslucentPassOnlyForBlendMaterials) {
  SceneFeatures f = opaqueOnly();
  f.maskDraws = 1;
  EXPECT_FALSE(planFrame(f, Settings{}).has(PassId::Translucent));
  f.blendDraws = 2;
  FramePlan p = planFrame(f, Settings{});
  ASSERT_TRUE(p.has(PassId::Translucent));
  EXPECT_EQ(p.passes[p.passes.size() - 2], PassId::Translucent);  // after shading, before tonemap
  EXPECT_EQ(p.skippedDraws, 0u);
  EXPECT_TRUE(hasNote(p, "2 BLEND draws: translucent pass, at most 8 lights"));
  EXPECT_TRUE(hasNote(p, "alpha-mask variant built"));
  Settings forward;
  forward.mode = LightingMode::Forward;
  EXPECT_TRUE(planFrame(f, forward).has(PassId::Translucent));
  Settings tooMany;
  tooMany.translucentLights = 5000;
  EXPECT_THROW(planFrame(f, tooMany), Error);
}

TEST(FramePlan, UnproducibleAovIsAnErrorUnlessAllWasAsked) {
  Settings s;
  s.aovs = AovSet::of({Aov::Beauty, Aov::Reflection});
  try {
    planFrame(opaqueOnly(), s);
    FAIL() << "expected gloam::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'reflection'"), std::string::npos) << e.what();
  }
  s.aovs = AovSet::all();
  FramePlan p = planFrame(opaqueOnly(), s);
  EXPECT_TRUE(p.aovs.has(Aov::Albedo));
  EXPECT_TRUE(p.aovs.has(Aov::Lights));
  EXPECT_TRUE(p.aovs.has(Aov::Emissive));
  EXPECT_TRUE(p.aovs.has(Aov::Ao));
  EXPECT_TRUE(p.aovs.has(Aov::AoRaw));
  EXPECT_FALSE(p.aovs.has(Aov::Reflection));
  EXPECT_TRUE(hasNote(p, "AOV 'reflection' omitted"));
  s.mode = LightingMode::Deferred;
  s.aovs = AovSet::of({Aov::Lights});
  EXPECT_THROW(planFrame(opaqueOnly(), s), Error);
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

TEST(FramePlan, ReflectionsOnlyForSmoothSurfacesAndWithTheFullPyramid) {
  Settings s;
  s.width = 1921;
  s.height = 1079;
  SceneFeatures rough = opaqueOnly(0);
  rough.minRoughness = 0.8f;
  FramePlan none = planFrame(rough, s);
  EXPECT_FALSE(none.has(PassId::Reflections));
  EXPECT_EQ(none.image(ImageId::Reflection), nullptr);
  EXPECT_EQ(none.image(ImageId::PyramidClosest), nullptr);  // no culling, no SSR: no pyramid
  SceneFeatures smooth = rough;
  smooth.minRoughness = 0.1f;
  FramePlan p = planFrame(smooth, s);
  ASSERT_TRUE(p.has(PassId::Reflections));
  ASSERT_TRUE(p.has(PassId::Composite));
  ASSERT_TRUE(p.has(PassId::DepthPyramid));
  EXPECT_FALSE(p.has(PassId::LightCulling));  // no local lights
  EXPECT_EQ(p.image(ImageId::PyramidClosest)->mipLevels, 11u);  // 961x540 .. 1x1
  EXPECT_EQ(p.image(ImageId::Reflection)->format, VK_FORMAT_R16G16B16A16_SFLOAT);
  s.ssr.enabled = false;
  EXPECT_FALSE(planFrame(smooth, s).has(PassId::Reflections));
  s.ssr.enabled = true;
  s.mode = LightingMode::Forward;
  EXPECT_FALSE(planFrame(smooth, s).has(PassId::Reflections));
}
