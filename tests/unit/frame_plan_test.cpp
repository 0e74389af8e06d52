// planFrame is pure: passes follow from the scene's features, the settings and the device's
// limits, and nothing is planned that the frame does not need. The images the passes need
// are checked on the frame graph built from the plan, compiled without a device
// (describeFrame): what a frame allocates is what its graph declares.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "frame/frame_builder.h"
#include "gloam/error.hpp"
#include "gloam/frame_plan.hpp"
#include "test_limits.h"
#include "vk/resources.h"

using namespace gloam;
using gloam::test::hasNote;
using gloam::test::lavapipeLimits;

namespace {
SceneFeatures opaqueOnly(uint32_t lights = 4) {
  SceneFeatures f;
  f.opaqueDraws = 10;
  f.lights = lights;
  f.localLights = lights;
  return f;
}
FramePlan plan(const SceneFeatures& f, const Settings& s) {
  return planFrame(f, s, lavapipeLimits());
}
PureFrame frame(const SceneFeatures& f, const Settings& s) {
  return describeFrame(f, s, lavapipeLimits());
}
uint64_t imageBytes(const PureFrame& f) {
  uint64_t b = 0;
  for (const graph::Resource& r : f.graph.resources())
    if (r.isImage && r.lifetime == graph::Lifetime::Transient) b += graph::estimateNeeds(r, 0).size;
  return b;
}
std::vector<PassId> passesOf(LightingMode mode, uint32_t lights = 4) {
  Settings s;
  s.width = 320;
  s.height = 180;
  s.mode = mode;
  return plan(opaqueOnly(lights), s).passes;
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
  // Classic deferred: the shading pass takes the directional lights, volumes the rest.
  EXPECT_EQ(passesOf(LightingMode::Volumes),
            (std::vector<P>{P::GBuffer, P::Ssao, P::SsaoBlur, P::Shading, P::LightVolumes,
                            P::Tonemap}));
  EXPECT_EQ(passesOf(LightingMode::Volumes, 0),
            (std::vector<P>{P::GBuffer, P::Ssao, P::SsaoBlur, P::Shading, P::Tonemap}));
  Settings volumes;
  volumes.width = 320, volumes.height = 180, volumes.mode = LightingMode::Volumes;
  volumes.shadows.enabled = true;
  EXPECT_THROW(plan(opaqueOnly(4), volumes), Error) << "light volumes draw no shadow maps";
  volumes.shadows.enabled = false;
  volumes.ssr.diffuseOnly = true;
  EXPECT_THROW(plan(opaqueOnly(4), volumes), Error);
  // No point or spot light: nothing to cull, so no pyramid and no tile lists.
  EXPECT_EQ(passesOf(LightingMode::Tiled, 0),
            (std::vector<P>{P::GBuffer, P::Ssao, P::SsaoBlur, P::Shading, P::Tonemap}));
}

TEST(FramePlan, SsaoImagesOnlyWhenSsaoRuns) {
  Settings s;
  s.width = 64;
  s.height = 32;
  const PureFrame on = frame(opaqueOnly(), s);
  ASSERT_NE(on.image("frame.ao_raw"), nullptr);
  ASSERT_NE(on.image("frame.ao"), nullptr);
  EXPECT_EQ(on.image("frame.ao_raw")->image.format, VK_FORMAT_R16_SFLOAT);
  applyPreset(s, Preset::Reference);  // no blur: no blurred image, no blur pass
  const PureFrame raw = frame(opaqueOnly(), s);
  EXPECT_TRUE(raw.plan.has(PassId::Ssao));
  EXPECT_FALSE(raw.plan.has(PassId::SsaoBlur));
  EXPECT_EQ(raw.image("frame.ao"), nullptr);
  s.ssao.enabled = false;
  const PureFrame off = frame(opaqueOnly(), s);
  EXPECT_FALSE(off.plan.has(PassId::Ssao));
  EXPECT_EQ(off.image("frame.ao_raw"), nullptr);
  EXPECT_EQ(imageBytes(on) - imageBytes(off), 2u * 2 * 64 * 32);
  s.aovs = AovSet::of({Aov::Ao});
  EXPECT_THROW(plan(opaqueOnly(), s), Error);  // SSAO is off: no AO to read back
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
  s.ssao.rays = 0;
  EXPECT_THROW(validate(s, 16384), Error);
}

TEST(FramePlan, PresetSettingsCarryThePresetsKnobs) {
  // The bug this replaces: Settings::preset was a field the engine never read, so
  // Renderer(ctx, {.preset = Preset::Quality}) rendered balanced.
  const Settings q = presetSettings(Preset::Quality, 320, 180);
  Settings expected;
  expected.width = 320, expected.height = 180;
  applyPreset(expected, Preset::Quality);
  EXPECT_EQ(q.ssao.steps, expected.ssao.steps);
  EXPECT_EQ(q.ssr.maxIterations, expected.ssr.maxIterations);
  EXPECT_NE(q.ssao.steps, Settings{}.ssao.steps);
  EXPECT_TRUE(hasNote(plan(opaqueOnly(), q), "4 rays x 6 steps"));
}

TEST(FramePlan, GBufferIsSixteenBytesPerPixelWithDepth) {
  Settings s;
  s.width = 17;
  s.height = 9;
  const PureFrame f = frame(opaqueOnly(), s);
  uint64_t gbuffer = 0;
  for (const char* name : {"frame.depth", "frame.gbuffer0", "frame.gbuffer1", "frame.gbuffer2"}) {
    const graph::Resource* r = f.image(name);
    ASSERT_NE(r, nullptr) << name;
    EXPECT_EQ(r->image.width, 17u);
    EXPECT_EQ(r->image.height, 9u);
    gbuffer += graph::estimateNeeds(*r, 0).size;
  }
  EXPECT_EQ(gbuffer, 16u * 17 * 9);
  EXPECT_EQ(f.image("frame.depth")->image.format, VK_FORMAT_D32_SFLOAT);
  EXPECT_EQ(f.image("frame.hdr")->image.format, VK_FORMAT_R16G16B16A16_SFLOAT);
}

TEST(FramePlan, PyramidHasOnlyTheLevelsCullingUses) {
  Settings s;
  s.width = 1280;
  s.height = 720;
  const PureFrame f = frame(opaqueOnly(), s);
  const graph::Resource* pyr = f.image("frame.pyramid_closest");
  ASSERT_NE(pyr, nullptr);
  EXPECT_EQ(pyr->image.mips, 4u);      // 2, 4, 8, 16 px per texel: one texel per 16 px tile
  EXPECT_EQ(pyr->image.width, 1024u);  // power-of-two base >= ceil(1280 / 2)
  EXPECT_EQ(pyr->image.height, 512u);
  EXPECT_EQ(f.plan.pyramidLevels, 4u);
  s.tileSize = 32;
  EXPECT_EQ(plan(opaqueOnly(), s).pyramidLevels, 5u);
  s.width = 3;
  s.height = 2;  // the full chain is shorter than the tile: 2x1, 1x1
  EXPECT_EQ(frame(opaqueOnly(), s).image("frame.pyramid_closest")->image.mips, 2u);
}

TEST(FramePlan, ForwardModeAllocatesNoGBuffer) {
  Settings s;
  s.mode = LightingMode::Forward;
  const PureFrame f = frame(opaqueOnly(), s);
  EXPECT_EQ(f.image("frame.gbuffer0"), nullptr);
  EXPECT_EQ(f.image("frame.pyramid_closest"), nullptr);
  EXPECT_EQ(f.plan.tileBufferBytes, 0u);
  s.aovs = AovSet::of({Aov::Albedo});
  EXPECT_THROW(plan(opaqueOnly(), s), Error);
}

TEST(FramePlan, TileListsAreSizedAndBoundedByTheDevice) {
  Settings s;
  s.width = 1280;
  s.height = 720;
  // Mask culling keeps each tile's depth mask after its list: one word more per tile.
  s.culling = CullingMode::Bounds;
  EXPECT_EQ(plan(opaqueOnly(), s).tileBufferBytes, 4ull * (4 + 80 * 45 * 257));
  s.culling = CullingMode::Mask;
  EXPECT_EQ(plan(opaqueOnly(), s).tileBufferBytes, 4ull * (4 + 80 * 45 * 258));
  // 8K with 16 px tiles just fits in 128 MiB; with 8 px tiles the plan refuses, by name.
  s.width = 7680;
  s.height = 4320;
  EXPECT_NO_THROW(plan(opaqueOnly(), s));
  s.tileSize = 8;
  try {
    plan(opaqueOnly(), s);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("128 MiB"), std::string::npos) << e.what();
  }
  // The limit is the device's, not a constant: a device with 64 MiB refuses 16 px tiles too.
  s.tileSize = 16;
  DeviceLimits small = lavapipeLimits();
  small.maxStorageBufferRange = 64ull << 20;
  EXPECT_THROW(planFrame(opaqueOnly(), s, small), Error);
  s.tileSize = 12;
  EXPECT_THROW(plan(opaqueOnly(), s), Error);
  s.tileSize = 16;
  s.tileCapacity = 0;
  EXPECT_THROW(plan(opaqueOnly(), s), Error);
}

TEST(FramePlan, DeviceLimitsAreTheOnesGiven) {
  Settings s;
  s.width = 8192;
  s.height = 64;
  DeviceLimits l = lavapipeLimits();
  EXPECT_NO_THROW(planFrame(opaqueOnly(), s, l));
  l.maxImageDimension2D = 4096;  // the Vulkan minimum
  EXPECT_THROW(planFrame(opaqueOnly(), s, l), Error);
  l = lavapipeLimits();
  l.maxComputeWorkGroupCount[0] = 512;  // 8192 / 8 = 1024 groups
  EXPECT_THROW(planFrame(opaqueOnly(), s, l), Error);
  l = lavapipeLimits();
  l.maxColorAttachments = 2;  // the G-buffer writes four
  EXPECT_THROW(planFrame(opaqueOnly(), s, l), Error);
}

namespace {
// Default settings at 1280x720 (tiled, 16 px tiles: 80 x 45 of them).
Settings settings720p() {
  Settings s;
  s.width = 1280;
  s.height = 720;
  return s;
}
}  // namespace

TEST(FramePlan, EmptyTilesShadeApartWhereTheDeviceDispatchesAndViewsTheirLists) {
  // Settings::tileClasses: tiled shading in two indirect dispatches over listed tiles, each
  // class's tiles in y (maxComputeWorkGroupCount[1]) and the list (8 words, then 2 per tile)
  // read as texels. Past either limit the one dispatch over every pixel stays, with a note.
  const SceneFeatures f = test::glossyFeatures();
  Settings s = settings720p();
  DeviceLimits l = lavapipeLimits();
  const FramePlan classes = planFrame(f, s, l);
  ASSERT_TRUE(classes.tiledShading);
  EXPECT_TRUE(classes.shadingTileClasses);
  const std::string planned = "shading: tiles listing no light shade without the light loop "
                              "(shading/classify, then two indirect dispatches)";
  EXPECT_NE(std::find(classes.notes.begin(), classes.notes.end(), planned), classes.notes.end());
  const uint32_t tiles = 80 * 45;  // 16 px tiles
  s.tileClasses = false;
  const FramePlan off = planFrame(f, s, l);
  EXPECT_FALSE(off.shadingTileClasses);
  EXPECT_EQ(off.passes, classes.passes);
  s.tileClasses = true;
  l.maxComputeWorkGroupCount[1] = tiles;  // exactly: still classes
  EXPECT_TRUE(planFrame(f, s, l).shadingTileClasses);
  l.maxComputeWorkGroupCount[1] = tiles - 1;
  const FramePlan groups = planFrame(f, s, l);
  EXPECT_FALSE(groups.shadingTileClasses);
  const std::string groupNote = "shading: every tile runs the light loop (" +
                                std::to_string(tiles) + " tiles exceed this device's " +
                                std::to_string(tiles - 1) + " work groups per dispatch in y)";
  EXPECT_NE(std::find(groups.notes.begin(), groups.notes.end(), groupNote), groups.notes.end());
  l = lavapipeLimits();
  // The tile lists (4 + 3600 x 257 words) need far more texels than the classes' 8 + 7200: a
  // device whose views hold the lists holds the classes too, so only the classes' limit is
  // tested here, with the lists read from storage buffers.
  l.maxTexelBufferElements = 8 + 2 * tiles;
  EXPECT_TRUE(planFrame(f, s, l).shadingTileClasses);
  l.maxTexelBufferElements = 8 + 2 * tiles - 1;
  const FramePlan texels = planFrame(f, s, l);
  EXPECT_FALSE(texels.shadingTileClasses);
  const std::string texelNote = "shading: every tile runs the light loop (the tile classes' " +
                                std::to_string(8 + 2 * tiles) + " words exceed this device's " +
                                std::to_string(8 + 2 * tiles - 1) + " texel-buffer elements)";
  EXPECT_NE(std::find(texels.notes.begin(), texels.notes.end(), texelNote), texels.notes.end());
  // Untiled shading has no tiles to sort.
  s.mode = LightingMode::Deferred;
  EXPECT_FALSE(planFrame(f, s, lavapipeLimits()).shadingTileClasses);
}

TEST(FramePlan, ShadingReadsTexelBuffersOnlyWhereTheDevicesViewsHoldTheLists) {
  // Texel-buffer views hold at most maxTexelBufferElements texels: 5 a light, one per word of
  // the tile lists. Past that the shading pass reads storage buffers instead, and says so.
  const SceneFeatures f = test::glossyFeatures();
  Settings s = settings720p();
  DeviceLimits l = lavapipeLimits();
  const FramePlan texel = planFrame(f, s, l);
  ASSERT_TRUE(texel.tiledShading);
  EXPECT_TRUE(texel.texelLightReads);
  const uint64_t words = texel.tileBufferBytes / 4;
  l.maxTexelBufferElements = uint32_t(words);  // exactly the lists: still texels
  EXPECT_TRUE(planFrame(f, s, l).texelLightReads);
  l.maxTexelBufferElements = uint32_t(words - 1);
  const FramePlan storage = planFrame(f, s, l);
  EXPECT_FALSE(storage.texelLightReads);
  EXPECT_EQ(storage.passes, texel.passes);
  const std::string note = "shading reads lights and tile lists as storage buffers: " +
                           std::to_string(words) + " texels of tile lists exceed this device's " +
                           std::to_string(words - 1) + " texel-buffer elements";
  EXPECT_NE(std::find(storage.notes.begin(), storage.notes.end(), note), storage.notes.end());
  // Untiled: only the lights count (5 texels each).
  s.mode = LightingMode::Deferred;
  l.maxTexelBufferElements = 5 * f.lights;
  EXPECT_TRUE(planFrame(f, s, l).texelLightReads);
  l.maxTexelBufferElements = 5 * f.lights - 1;
  const FramePlan lights = planFrame(f, s, l);
  EXPECT_FALSE(lights.texelLightReads);
  const std::string lightNote = "shading reads lights and tile lists as storage buffers: " +
                                std::to_string(5 * f.lights) + " texels of lights exceed this " +
                                "device's " + std::to_string(5 * f.lights - 1) +
                                " texel-buffer elements";
  EXPECT_NE(std::find(lights.notes.begin(), lights.notes.end(), lightNote), lights.notes.end());
}

TEST(FramePlan, LightLoopsLongerThanTheDevicesLoopLimitAreRefused) {
  // llvmpipe ends a shader invocation's loops after 65535 iterations in all: a pixel that
  // loops over more lights would skip the rest silently, so the plan refuses it by name.
  auto message = [](const SceneFeatures& f, const Settings& s, const DeviceLimits& l) {
    try {
      planFrame(f, s, l);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const DeviceLimits l = lavapipeLimits();
  Settings deferred;
  deferred.mode = LightingMode::Deferred;
  Settings forward;
  forward.mode = LightingMode::Forward;
  Settings tiled;  // the default mode: culled lists of at most tileCapacity lights
  ASSERT_EQ(tiled.mode, LightingMode::Tiled);
  const std::string m = message(opaqueOnly(70000), deferred, l);
  EXPECT_NE(m.find("70000 light evaluations per pixel in the deferred mode"), std::string::npos)
      << m;
  EXPECT_NE(m.find("65535 loop iterations"), std::string::npos) << m;
  EXPECT_NE(message(opaqueOnly(70000), forward, l), "");
  EXPECT_EQ(message(opaqueOnly(64000), deferred, l), "");  // 64000 + the reserve of 1024 fit
  EXPECT_EQ(message(opaqueOnly(70000), tiled, l), "");     // 256 per tile
  Settings wide = tiled;
  wide.tileCapacity = 65536;
  EXPECT_NE(message(opaqueOnly(70000), wide, l).find("smaller tile capacity"), std::string::npos);
  SceneFeatures suns = opaqueOnly(0);
  suns.lights = suns.directionalLights = 70000;
  EXPECT_NE(message(suns, tiled, l), "");  // directional lights are never culled
  DeviceLimits gpu = l;
  gpu.maxShaderLoopIterations = 0;  // no such limit
  EXPECT_EQ(message(opaqueOnly(70000), deferred, gpu), "");
}

TEST(FramePlan, AccuracySettingUsesRgba32fHdr) {
  Settings s;
  s.hdr32 = true;
  s.width = 64, s.height = 32;
  EXPECT_EQ(frame(opaqueOnly(), s).image("frame.hdr")->image.format, VK_FORMAT_R32G32B32A32_SFLOAT);
}

TEST(FramePlan, TranslucentPassOnlyForBlendMaterials) {
  SceneFeatures f = opaqueOnly();
  f.maskDraws = 1;
  EXPECT_FALSE(plan(f, Settings{}).has(PassId::Translucent));
  f.blendDraws = 2;
  FramePlan p = plan(f, Settings{});
  ASSERT_TRUE(p.has(PassId::Translucent));
  EXPECT_EQ(p.passes[p.passes.size() - 2], PassId::Translucent);  // after shading, before tonemap
  EXPECT_EQ(p.skippedDraws, 0u);
  EXPECT_TRUE(hasNote(p, "2 BLEND draws: translucent pass, at most 8 lights"));
  EXPECT_TRUE(hasNote(p, "alpha-mask variant built"));
  Settings forward;
  forward.mode = LightingMode::Forward;
  EXPECT_TRUE(plan(f, forward).has(PassId::Translucent));
  Settings tooMany;
  tooMany.translucentLights = 5000;
  EXPECT_THROW(plan(f, tooMany), Error);
}

TEST(FramePlan, UnproducibleAovIsAnErrorUnlessAllWasAsked) {
  Settings s;
  s.aovs = AovSet::of({Aov::Beauty, Aov::Reflection});
  try {
    plan(opaqueOnly(), s);
    FAIL() << "expected gloam::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'reflection'"), std::string::npos) << e.what();
  }
  s.aovs = AovSet::all();
  FramePlan p = plan(opaqueOnly(), s);
  EXPECT_TRUE(p.aovs.has(Aov::Albedo));
  EXPECT_TRUE(p.aovs.has(Aov::Lights));
  // Nothing emits in opaqueOnly(): "all" leaves the (all 0) emissive layer out, as reflection.
  EXPECT_FALSE(p.aovs.has(Aov::Emissive));
  EXPECT_TRUE(hasNote(p, "AOV 'emissive' omitted"));
  SceneFeatures glowing = opaqueOnly();
  glowing.emissive = true;
  EXPECT_TRUE(plan(glowing, s).aovs.has(Aov::Emissive));
  EXPECT_TRUE(p.aovs.has(Aov::Ao));
  EXPECT_TRUE(p.aovs.has(Aov::AoRaw));
  EXPECT_FALSE(p.aovs.has(Aov::Reflection));
  EXPECT_TRUE(hasNote(p, "AOV 'reflection' omitted"));
  s.mode = LightingMode::Deferred;
  s.aovs = AovSet::of({Aov::Lights});
  EXPECT_THROW(plan(opaqueOnly(), s), Error);
}

TEST(FramePlan, InvalidSizesThrow) {
  Settings s;
  s.width = 0;
  EXPECT_THROW(plan(opaqueOnly(), s), Error);
  s.width = 100000;
  s.height = 100000;
  EXPECT_THROW(plan(opaqueOnly(), s), Error);
  s.width = 1;
  s.height = 1;
  EXPECT_NO_THROW(plan(opaqueOnly(), s));
  s.width = lavapipeLimits().maxImageDimension2D;
  s.height = 2;
  EXPECT_NO_THROW(plan(opaqueOnly(), s));
}

TEST(FramePlan, ReflectionsOnlyForSmoothSurfacesAndWithTheFullPyramid) {
  Settings s;
  s.width = 1921;
  s.height = 1079;
  SceneFeatures rough = opaqueOnly(0);
  rough.minRoughness = 0.8f;
  const PureFrame none = frame(rough, s);
  EXPECT_FALSE(none.plan.has(PassId::Reflections));
  EXPECT_EQ(none.image("frame.reflection"), nullptr);
  EXPECT_EQ(none.image("frame.pyramid_closest"), nullptr);  // no culling, no SSR: no pyramid
  SceneFeatures smooth = rough;
  smooth.minRoughness = 0.1f;
  EXPECT_EQ(frame(smooth, s).image("frame.pyramid_closest")->image.mips, 11u);  // 961x540 .. 1x1
  s.ssr.fullResPyramid = true;
  const PureFrame p = frame(smooth, s);
  ASSERT_TRUE(p.plan.has(PassId::Reflections));
  ASSERT_TRUE(p.plan.has(PassId::Composite));
  ASSERT_TRUE(p.plan.has(PassId::DepthPyramid));
  EXPECT_FALSE(p.plan.has(PassId::LightCulling));                // no local lights
  // The pyramid is 961x540 .. 1x1 (11 levels); the Hi-Z march's closest chain has the
  // full-resolution copy of the depth below it (2048x2048 base, 12 mips), the farthest not.
  EXPECT_TRUE(p.plan.pyramidFullRes);
  EXPECT_EQ(p.plan.pyramidLevels, 11u);
  EXPECT_EQ(p.image("frame.pyramid_closest")->image.mips, 12u);
  EXPECT_EQ(p.image("frame.pyramid_closest")->image.width, 2048u);
  EXPECT_EQ(p.image("frame.pyramid_farthest")->image.mips, 11u);
  EXPECT_EQ(p.image("frame.pyramid_farthest")->image.width, 1024u);
  EXPECT_EQ(p.image("frame.reflection")->image.format, VK_FORMAT_R16G16B16A16_SFLOAT);
  // The linear march reads the depth buffer alone: no full-resolution copy for it.
  s.ssr.hiz = false;
  const PureFrame linear = frame(smooth, s);
  EXPECT_FALSE(linear.plan.pyramidFullRes);
  EXPECT_EQ(linear.image("frame.pyramid_closest")->image.mips, 11u);
  s.ssr.hiz = true;
  // A device whose images cannot hold the copy: the march reads the depth buffer at level 0.
  DeviceLimits narrow = lavapipeLimits();
  narrow.maxImageDimension2D = 2047;
  const PureFrame fallback = describeFrame(smooth, s, narrow);
  EXPECT_FALSE(fallback.plan.pyramidFullRes);
  EXPECT_EQ(fallback.image("frame.pyramid_closest")->image.mips, 11u);
  EXPECT_TRUE(fallback.plan.has(PassId::Reflections));
  s.ssr.enabled = false;
  EXPECT_FALSE(plan(smooth, s).has(PassId::Reflections));
  s.ssr.enabled = true;
  s.mode = LightingMode::Forward;
  EXPECT_FALSE(plan(smooth, s).has(PassId::Reflections));
}

// Shadow maps are planned only when shadows are on, a light casts them (a directional light,
// or spot lights with K > 0) and there are surfaces to receive them.
TEST(FramePlan, ShadowMapsOnlyForShadowedLightsOnSurfaces) {
  Settings s;
  s.width = 320, s.height = 180;
  SceneFeatures f = opaqueOnly(4);
  f.directionalLights = 1, f.spotLights = 2;
  EXPECT_FALSE(plan(f, s).has(PassId::Shadows));  // off by default
  s.shadows.enabled = true;
  s.shadows.cascades = 3;
  FramePlan p = plan(f, s);
  EXPECT_TRUE(p.has(PassId::Shadows));
  EXPECT_EQ(p.shadowCascades, s.shadows.cascades);
  EXPECT_EQ(p.shadowLocalLights, 1u);  // K = 1 by default
  EXPECT_EQ(p.shadowMapsPerLocal, 6u);  // 2 of the 4 local lights are points: a cube
  EXPECT_EQ(p.shadowMaps, s.shadows.cascades + 6);
  // 9 maps: a 4 x 3 grid of tiles.
  EXPECT_EQ(frame(f, s).image("frame.shadow_atlas")->image.width, 4 * s.shadows.mapSize);
  EXPECT_EQ(frame(f, s).image("frame.shadow_atlas")->image.height, 3 * s.shadows.mapSize);
  // 0 shadowed lights: no light, or K = 0 without a directional light.
  EXPECT_FALSE(plan(opaqueOnly(0), s).has(PassId::Shadows));
  SceneFeatures spots = opaqueOnly(4);
  spots.spotLights = 2;
  s.shadows.localLights = 0;
  EXPECT_FALSE(plan(spots, s).has(PassId::Shadows));
  // No surface to receive them.
  SceneFeatures empty = f;
  empty.opaqueDraws = empty.maskDraws = 0;
  EXPECT_FALSE(plan(empty, s).has(PassId::Shadows));
  // The forward mode has none, and says so.
  s.mode = LightingMode::Forward;
  const FramePlan fwd = plan(f, s);
  EXPECT_FALSE(fwd.has(PassId::Shadows));
  EXPECT_TRUE(std::any_of(fwd.notes.begin(), fwd.notes.end(), [](const std::string& n) {
    return n.find("shadows: not in the forward mode") != std::string::npos;
  }));
}

// The shadow AOV: an R16F image written by the shading pass, planned only when asked for and
// shadow maps are planned; asked for by name without maps it is an error that says why, and
// "all" leaves it out with a note.
TEST(FramePlan, ShadowAovOnlyWhenAskedForWithShadowMaps) {
  Settings s;
  s.width = 320, s.height = 180;
  SceneFeatures f = opaqueOnly(4);
  f.directionalLights = 1;
  s.shadows.enabled = true;
  EXPECT_FALSE(plan(f, s).aovs.has(Aov::Shadow));
  EXPECT_EQ(frame(f, s).image("frame.shadow"), nullptr);
  s.aovs = AovSet::of({Aov::Beauty, Aov::Shadow});
  EXPECT_TRUE(plan(f, s).aovs.has(Aov::Shadow));
  const PureFrame withShadow = frame(f, s);  // kept: the image lives in its graph
  const auto* img = withShadow.image("frame.shadow");
  ASSERT_NE(img, nullptr);
  EXPECT_EQ(img->image.format, VK_FORMAT_R16_SFLOAT);
  EXPECT_EQ(img->image.width, 320u);
  EXPECT_EQ(parseAov("shadow"), Aov::Shadow);
  EXPECT_EQ(toString(Aov::Shadow), "shadow");
  s.shadows.enabled = false;
  try {
    plan(f, s);
    ADD_FAILURE() << "the shadow AOV without shadow maps must be an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("AOV 'shadow' cannot be produced: no shadow maps"),
              std::string::npos)
        << e.what();
  }
  s.aovs = AovSet::all();
  const FramePlan all = plan(f, s);
  EXPECT_FALSE(all.aovs.has(Aov::Shadow));
  EXPECT_TRUE(std::any_of(all.notes.begin(), all.notes.end(), [](const std::string& n) {
    return n.find("AOV 'shadow' omitted") != std::string::npos;
  }));
}

TEST(FramePlan, ShadowSettingsOutOfRangeAreErrors) {
  for (auto edit : std::vector<void (*)(Settings&)>{
           [](Settings& s) { s.shadows.mapSize = 1000; }, [](Settings& s) { s.shadows.cascades = 5; },
           [](Settings& s) { s.shadows.pcf = 0; }, [](Settings& s) { s.shadows.localLights = 9; },
           [](Settings& s) { s.shadows.normalBias = -1.0f; },
           [](Settings& s) { s.shadows.distance = std::nanf(""); }}) {
    Settings s;
    edit(s);
    EXPECT_THROW(validate(s, 16384), Error);
  }
}
