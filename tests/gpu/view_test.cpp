// Debug views (Settings::view): the GPU's visualisation of each AOV, read back as
// Frame::ldrRgba8, against the documented mapping (docs/viewer.md) applied on the CPU to the
// same frame's read-back AOV. Tolerance: 1/255 for direct values (albedo, normals, depth,
// roughness, metallic, AO, weight, lights), 2/255 for tonemapped colours (reflection,
// emissive: GPU and CPU pow/exp differ in the last bits), on every pixel.
#include <algorithm>
#include <cmath>

#include "frame/readback.h"
#include "gpu_fixture.h"
#include "shared/debug_view.h"

using namespace gloam;
using gloam::test::GpuTest;

namespace {

glm::vec3 tonemapped(glm::vec3 c, float exposure) {
  c = glm::max(c * exposure, glm::vec3(0.0f));
  const glm::vec3 t = shared::viewAces(c);
  return {readback::linearToSrgb(t.x), readback::linearToSrgb(t.y), readback::linearToSrgb(t.z)};
}

// The expected colour of pixel i in `view`, from the frame's AOVs.
glm::vec3 expected(View view, const Frame& f, size_t i, const Settings& s, const Camera& cam,
                   uint32_t localLights) {
  auto px = [&](Aov a, size_t c) { return f.find(a)->pixels[i * f.find(a)->channelCount() + c]; };
  const float depth = f.find(Aov::Depth)->pixels[i];  // linear, 0 = sky
  const bool sky = !(depth > 0.0f);
  switch (view) {
    case View::Albedo:
      return {readback::linearToSrgb(px(Aov::Albedo, 0)),
              readback::linearToSrgb(px(Aov::Albedo, 1)),
              readback::linearToSrgb(px(Aov::Albedo, 2))};
    case View::Normal:
      return sky ? glm::vec3(0.0f)
                 : glm::vec3(px(Aov::Normal, 0), px(Aov::Normal, 1), px(Aov::Normal, 2)) * 0.5f +
                       0.5f;
    case View::Depth:
      return glm::vec3(
          sky ? 0.0f
              : shared::viewDepth(depth, cam.zNear, shared::viewDepthFar(cam.zNear, cam.zFar)));
    case View::Roughness:
      return glm::vec3(px(Aov::Roughness, 0));
    case View::Metallic:
      return glm::vec3(px(Aov::Metallic, 0));
    case View::Ao:
      return glm::vec3(std::clamp(px(Aov::Ao, 0), 0.0f, 1.0f));
    case View::AoRaw:
      return glm::vec3(std::clamp(px(Aov::AoRaw, 0), 0.0f, 1.0f));
    case View::Reflection:
      return tonemapped({px(Aov::Reflection, 0), px(Aov::Reflection, 1), px(Aov::Reflection, 2)},
                        s.exposure);
    case View::ReflectionWeight:
      return glm::vec3(std::clamp(px(Aov::Reflection, 3), 0.0f, 1.0f));
    case View::Lights: {
      const uint32_t count = uint32_t(px(Aov::Lights, 0));
      const uint32_t full = std::max(1u, std::min(s.tileCapacity, localLights));
      return shared::viewLights(count, s.tileCapacity, full, f.tiles.overflowTiles > 0);
    }
    case View::Emissive:
      return tonemapped({px(Aov::Emissive, 0), px(Aov::Emissive, 1), px(Aov::Emissive, 2)},
                        s.exposure);
    default:
      return glm::vec3(0.0f);
  }
}

// The largest difference (in 1/255 steps) between the view and the CPU mapping, and where.
struct Worst {
  int diff = 0;
  size_t pixel = 0;
};
Worst compare(View view, const Frame& f, const Settings& s, const Camera& cam, uint32_t local) {
  Worst w;
  for (size_t i = 0; i < size_t(f.width) * f.height; ++i) {
    const glm::vec3 e = expected(view, f, i, s, cam, local);
    for (int c = 0; c < 3; ++c) {
      const int want = int(std::lround(std::clamp(e[c], 0.0f, 1.0f) * 255.0f));
      const int d = std::abs(int(f.ldrRgba8[i * 4 + c]) - want);
      if (d > w.diff) w = {d, i};
    }
  }
  return w;
}

uint32_t localLights(const Scene& scene) {
  return uint32_t(std::count_if(scene.lights.begin(), scene.lights.end(),
                                [](const Light& l) { return l.type != LightType::Directional; }));
}

}  // namespace

TEST_F(GpuTest, EveryDebugViewMatchesItsDocumentedMapping) {
  Scene scene = Scene::demo("courtyard");
  const Camera cam = scene.cameras.at(0);
  Settings s;
  s.width = 96;
  s.height = 54;
  s.aovs = AovSet::all();
  Renderer r(ctx, s);
  const Frame beauty = r.render(scene, cam);
  for (uint32_t v = 1; v < uint32_t(View::Count); ++v) {
    if (View(v) == View::History) continue;  // needs temporal reuse: tests/gpu/temporal_test.cpp
    if (View(v) == View::Cascades || View(v) == View::ShadowMap)
      continue;  // need shadow maps: tests/gpu/shadow_view_test.cpp
    if (View(v) == View::DepthBack) continue;  // needs depth layers 2: depth_layers_test.cpp
    if (View(v) == View::FallbackWeight) continue;  // needs an SSR fallback: ssr_test.cpp
    s.view = View(v);
    r.setSettings(s);
    const Frame f = r.render(scene, cam);
    SCOPED_TRACE(std::string(toString(s.view)));
    ASSERT_EQ(f.ldrRgba8.size(), size_t(s.width) * s.height * 4);
    EXPECT_TRUE(r.plan().has(PassId::View));
    EXPECT_FALSE(r.plan().has(PassId::Tonemap));
    // The rest of the frame is unchanged: the HDR beauty is the beauty view's.
    EXPECT_EQ(f.beauty.pixels, beauty.beauty.pixels);
    EXPECT_NE(f.ldrRgba8, beauty.ldrRgba8) << "the view shows the beauty";
    const bool tonemappedView = s.view == View::Reflection || s.view == View::Emissive;
    const Worst w = compare(s.view, f, s, cam, localLights(scene));
    EXPECT_LE(w.diff, tonemappedView ? 2 : 1)
        << "at pixel (" << w.pixel % s.width << ", " << w.pixel / s.width << ")";
    // The comparison can tell views apart: the normal view is not the albedo mapping.
    if (s.view == View::Normal) {
      EXPECT_GT(compare(View::Albedo, f, s, cam, 0).diff, 32);
    }
  }
}

TEST_F(GpuTest, LightsViewMarksOverflowingTilesMagenta) {
  Scene scene = Scene::demo("courtyard");
  const Camera cam = scene.cameras.at(0);
  Settings s;
  s.width = 96;
  s.height = 54;
  s.tileCapacity = 2;  // the demo's 64 lights overflow most tiles
  s.aovs = AovSet::of({Aov::Lights, Aov::Depth});
  s.view = View::Lights;
  Renderer r(ctx, s);
  const Frame f = r.render(scene, cam);
  ASSERT_GT(f.tiles.overflowTiles, 0u);
  size_t magenta = 0;
  for (size_t i = 0; i < f.ldrRgba8.size(); i += 4)
    magenta += f.ldrRgba8[i] == 255 && f.ldrRgba8[i + 1] == 0 && f.ldrRgba8[i + 2] == 255;
  EXPECT_GT(magenta, 0u);
  EXPECT_LE(compare(View::Lights, f, s, cam, localLights(scene)).diff, 1);
}

TEST_F(GpuTest, LastStatsAfterRenderReportsTheFramesPasses) {
  Scene scene = Scene::demo("courtyard", {8, 1});
  Settings s;
  s.width = 64;
  s.height = 36;
  s.view = View::Normal;
  Renderer r(ctx, s);
  EXPECT_TRUE(r.lastStats().passes.empty());  // no frame yet
  const Frame f = r.render(scene, scene.cameras.at(0));
  const Stats st = r.lastStats();
  ASSERT_EQ(st.passes.size(), f.stats.passes.size());
  ASSERT_GE(st.passes.size(), 2u);
  // The view is the last pass; render()'s read-back copies are timed too.
  EXPECT_EQ(st.passes.back().name, "debug_view");
  EXPECT_TRUE(std::any_of(st.passes.begin(), st.passes.end(),
                          [](const PassTiming& t) { return t.name == "readback"; }));
  EXPECT_EQ(st.plannedPasses, f.stats.plannedPasses);
  EXPECT_EQ(st.bytesAllocated, f.stats.bytesAllocated);
  EXPECT_EQ(st.frameMs, f.stats.frameMs);  // the same frame's stats (times are never compared)
}

TEST_F(GpuTest, RawAoViewAtHalfResolutionShowsEveryPixel) {
  // The half-resolution raw AO is half size each way: the view must read it at half the
  // pixel coordinates, as the read-back AOV does (nearest). Read at full-resolution
  // coordinates it showed zeros (black) in its right and bottom halves.
  Scene scene = Scene::demo("courtyard");
  const Camera cam = scene.cameras.at(0);
  Settings s;
  s.width = 96;
  s.height = 54;
  s.aovs = AovSet::of({Aov::AoRaw, Aov::Depth});
  s.ssao.resolution = SsaoResolution::Half;
  s.view = View::AoRaw;
  Renderer r(ctx, s);
  const Frame f = r.render(scene, cam);
  const Worst w = compare(View::AoRaw, f, s, cam, 0);
  EXPECT_LE(w.diff, 1) << "at pixel (" << w.pixel % s.width << ", " << w.pixel / s.width << ")";
  size_t blackRight = 0, right = 0;
  for (uint32_t y = 0; y < s.height; ++y)
    for (uint32_t x = s.width / 2 + 1; x < s.width; ++x, ++right)
      blackRight += f.ldrRgba8[(size_t(y) * s.width + x) * 4] == 0;
  EXPECT_LT(blackRight, right / 4) << "the right half of the view is black";
}
