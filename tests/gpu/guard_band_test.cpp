// The guard band (Settings::guardBand, docs/ssao.md "Guard band"): the G-buffer to SSR run
// over an image enlarged by M pixels on each side, with the projection widened so the view is
// its exact centre; the outputs are the W x H crop. Checked against the ray-traced AO (Embree)
// on a wall with a box just outside the view, against the same frame without a band (the
// crop's geometry), and at the extremes (band 0, 25 % of the view, odd sizes, 1x1).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include <glm/gtc/matrix_transform.hpp>

#include "frame/lights.h"
#include "gpu_fixture.h"
#include "reference/culling_metrics.h"
#include "reference/reflection_reference.h"
#include "reference/ao_metrics.h"
#include "reference/ao_reference.h"

using namespace gloam;
using gloam::test::addBox;
using gloam::test::addQuad;
using gloam::test::GpuTest;

namespace {

constexpr uint32_t kW = 160, kH = 90;

Scene grey() {
  Scene s;
  s.name = "guard_band_test";
  s.materials.push_back(gloam::test::diffuse({0.8f, 0.8f, 0.8f, 1.0f}));
  return s;
}

// A wall at z = -5 filling the view of a camera at the origin looking down -Z, and a box
// standing 1 unit out of it whose left face is 0.05 units right of the view's right edge:
// off screen, but within the AO radius (0.5) of the wall's rightmost ~8 columns.
Scene boxOutsideTheView(const Camera& c) {
  Scene s = grey();
  addQuad(s, {-40, -40, -5}, {80, 0, 0}, {0, 80, 0}, 0);
  const float edge = 5.0f * std::tan(0.5f * c.yfov) * float(kW) / float(kH);
  addBox(s, {edge + 0.05f, -40.0f, -5.0f}, {edge + 3.0f, 40.0f, -4.0f});
  return s;
}

Settings aoSettings(uint32_t band, uint32_t w = kW, uint32_t h = kH) {
  Settings st;
  st.width = w;
  st.height = h;
  applyPreset(st, Preset::Quality);
  st.ssao.radius = st.ssao.range = 0.5f;
  st.guardBand = band;
  st.aovs = AovSet::all();
  return st;
}

// Mean |AO - reference| over the view's rightmost `cols` columns (the box's side).
double rightStripMae(const ImageData& ao, const ImageData& ref, uint32_t cols) {
  double sum = 0;
  for (uint32_t y = 0; y < ao.height; ++y)
    for (uint32_t x = ao.width - cols; x < ao.width; ++x)
      sum += std::abs(double(ao.at(x, y, 0)) - ref.at(x, y, 0));
  return sum / double(cols * ao.height);
}

bool hasNote(const Stats& st, const std::string& needle) {
  return std::any_of(st.notes.begin(), st.notes.end(),
                     [&](const std::string& n) { return n.find(needle) != std::string::npos; });
}

void expectFinite(const Frame& f, const std::string& what) {
  ASSERT_EQ(f.ldrRgba8.size(), size_t(f.width) * f.height * 4) << what;
  for (float v : f.beauty.pixels) ASSERT_TRUE(std::isfinite(v)) << what;
  for (const auto& [aov, img] : f.aovs) {
    ASSERT_EQ(img.width, f.width) << what << " " << toString(aov);
    ASSERT_EQ(img.height, f.height) << what << " " << toString(aov);
    for (float v : img.pixels) ASSERT_TRUE(std::isfinite(v)) << what << " " << toString(aov);
  }
}

}  // namespace

// The test: a box just outside the view occludes the wall inside it. Without a band
// SSAO cannot see the box (its border check drops the rays that leave the image) and the wall
// stays open; with one the box is in the enlarged depth buffer. The bound, 0.05, is the MAE
// quality SSAO reaches against the same reference at a crease it sees whole
// (SsaoCornerIsDarkerAtTheCreaseAndNearTheRayTracedReference); without the band the error
// must be at least three times that.
TEST_F(GpuTest, GuardBandLetsSsaoSeeABoxJustOutsideTheView) {
  const Camera c;  // at the origin, looking down -Z
  const Scene s = boxOutsideTheView(c);
  const reference::AoReference tracer(s);
  constexpr uint32_t kStrip = 6;  // columns: the box face is 0.05 + 6 x 0.057 < 0.5 away
  double mae[3] = {};
  const uint32_t bands[3] = {0, 16, kW / 4};
  for (int i = 0; i < 3; ++i) {
    const Frame f = Renderer(ctx, aoSettings(bands[i])).render(s, c);
    ASSERT_EQ(f.width, kW);
    ASSERT_EQ(f.height, kH);
    const ImageData& depth = *f.find(Aov::Depth);
    for (float d : depth.pixels) ASSERT_GT(d, 0.0f) << "the wall must fill the view";
    const ImageData ref = tracer.aoImage(c, depth, *f.find(Aov::Normal), 0.5f, 512);
    // The reference sees the box: the strip is well below open (its MAE against 1).
    ImageData open = ref;
    std::fill(open.pixels.begin(), open.pixels.end(), 1.0f);
    ASSERT_GT(rightStripMae(open, ref, kStrip), 0.2) << "the box must occlude the strip";
    mae[i] = rightStripMae(*f.find(Aov::Ao), ref, kStrip);
    const reference::AoError e = reference::aoError(*f.find(Aov::Ao), ref, depth);
    std::printf("guard band %3u px: right-strip AO MAE %.4f, border MAE %.4f, overall %.4f\n",
                bands[i], mae[i], e.borderMae, e.mae);
    if (bands[i] > 0) {
      EXPECT_TRUE(hasNote(f.stats, "guard band: ")) << bands[i];
    }
  }
  EXPECT_GT(mae[0], 0.15) << "without the band the box must be missed";
  EXPECT_LT(mae[1], 0.05);
  EXPECT_LT(mae[2], 0.05);
}

// The view is the exact centre of the enlarged image: what the G-buffer stores per pixel is
// the same with and without a band (rasterized through a different but equivalent
// projection, so an edge pixel may flip; none does on this scene, whose edges are off screen).
TEST_F(GpuTest, GuardBandCropIsTheViewItself) {
  Scene s = Scene::demo("courtyard", DemoOptions{8, 1});
  const Camera c = s.cameras.at(0);
  const Frame a = Renderer(ctx, aoSettings(0)).render(s, c);
  Settings banded = aoSettings(24);
  banded.readTileLists = true;
  const Frame b = Renderer(ctx, banded).render(s, c);
  // Culling over the enlarged grid still lists every light that reaches a view pixel
  // (against brute force over every light; the grid starts 24 px before the view).
  EXPECT_EQ(b.tiles.guardBand, 24u);
  const reference::CullingMetrics cull = reference::cullingMetrics(
      c, *b.find(Aov::Depth), b.tiles, packLights(s.lights, banded.lightCutoff), true);
  EXPECT_GT(cull.pixels, 0u);
  EXPECT_EQ(cull.falseNegatives, 0u);
  const ImageData& da = *a.find(Aov::Depth);
  const ImageData& db = *b.find(Aov::Depth);
  ASSERT_EQ(da.pixels.size(), db.pixels.size());
  size_t differ = 0;
  for (size_t i = 0; i < da.pixels.size(); ++i) {
    const float x = da.pixels[i], y = db.pixels[i];
    if (!(std::abs(x - y) <= 1e-4f * std::max(std::abs(x), 1.0f))) ++differ;
  }
  // Silhouette pixels whose centre lies within float rounding of an edge may flip.
  EXPECT_LE(differ, da.pixels.size() / 200) << differ << " of " << da.pixels.size();
  const ImageData& na = *a.find(Aov::Albedo);
  const ImageData& nb = *b.find(Aov::Albedo);
  size_t albedoDiffer = 0;
  for (size_t i = 0; i < na.pixels.size(); ++i) albedoDiffer += na.pixels[i] != nb.pixels[i];
  EXPECT_LE(albedoDiffer, na.pixels.size() / 200);
  EXPECT_GT(b.stats.guardBandBytes, 0u);
  EXPECT_EQ(a.stats.guardBandBytes, 0u);
}

// Band 0 is no band at all, and a band that no pass needs is dropped with a note: the frames
// are bit-identical to the default's.
TEST_F(GpuTest, GuardBandZeroOrDroppedChangesNothing) {
  Scene s = Scene::demo("courtyard", DemoOptions{8, 1});
  const Camera c = s.cameras.at(0);
  Settings off = aoSettings(0, 96, 54);
  off.ssao.enabled = false;
  off.ssr.enabled = false;
  Settings dropped = off;
  dropped.guardBand = 24;
  const Frame a = Renderer(ctx, off).render(s, c);
  const Frame b = Renderer(ctx, dropped).render(s, c);
  EXPECT_TRUE(hasNote(b.stats, "guard band dropped: neither SSAO nor SSR"));
  EXPECT_EQ(a.ldrRgba8, b.ldrRgba8);
  EXPECT_EQ(a.beauty.pixels, b.beauty.pixels);
  EXPECT_EQ(b.stats.guardBandBytes, 0u);
}

// Temporal reuse with a band: the history covers the enlarged image, so a strafing camera's
// pixels that enter the view from the band bring their history, and the crop's interior is
// what it is without the band (the noise tile lines up: the band is a multiple of 4). Along 10
// frames of a strafe over the box just outside the view (by frame 10 the accumulated AO has
// converged past the blur it drops, shrinkAge 8):
// - the interior (the view less 24 px on each side) agrees with the unbanded run;
// - the right strip (the box's side) is within the single-frame test's bound (0.05) of the
//   ray-traced AO with the band, and not without it;
// - every history AOV and the AO stay finite, the crop W x H.
TEST_F(GpuTest, GuardBandWithTemporalReuseKeepsHistoryInTheBand) {
  Camera c;  // at the origin, looking down -Z
  const Scene s = boxOutsideTheView(c);
  const reference::AoReference tracer(s);
  constexpr int kFrames = 10;
  auto run = [&](uint32_t band) {
    Settings st = aoSettings(band);
    st.temporal.ao = true;
    Renderer r(ctx, st);
    Frame f;
    for (int k = 0; k < kFrames; ++k) {
      Camera ck = c;
      ck.world = glm::translate(glm::mat4(1.0f), glm::vec3(-0.01f * float(k), 0.0f, 0.0f));
      f = r.render(s, ck);
      c = ck;
    }
    return f;
  };
  const Camera start = c;
  const Frame off = run(0);
  c = start;
  const Frame on = run(16);
  expectFinite(on, "band 16 with temporal");
  EXPECT_TRUE(hasNote(on.stats, "guard band: 16 px"));
  const ImageData& aoOff = *off.find(Aov::Ao);
  const ImageData& aoOn = *on.find(Aov::Ao);
  double interior = 0;
  size_t n = 0;
  for (uint32_t y = 24; y < kH - 24; ++y)
    for (uint32_t x = 24; x < kW - 24; ++x, ++n)
      interior += std::abs(double(aoOn.at(x, y, 0)) - aoOff.at(x, y, 0));
  interior /= double(n);
  const ImageData ref =
      tracer.aoImage(c, *on.find(Aov::Depth), *on.find(Aov::Normal), 0.5f, 512);
  const double stripOff = rightStripMae(aoOff, ref, 6), stripOn = rightStripMae(aoOn, ref, 6);
  std::printf("temporal, %d frames: interior |band - none| %.5f, right strip MAE %.4f -> %.4f\n",
              kFrames, interior, stripOff, stripOn);
  // Measured: interior 0 (bit-identical), strip 0.170 -> 0.030. (At frame 6 the band's strip
  // was 0.053: the raw AO had lost most of its blur and not yet gained the frames.)
  EXPECT_LT(interior, 2e-3);
  EXPECT_GT(stripOff, 0.15);
  EXPECT_LT(stripOn, 0.05);
}

// Extremes: 25 % of the view, odd sizes and bands, 1x1, half-resolution SSAO (band rounded up
// to even) and SSR: every output W x H and finite, validation clean (the fixture). An absurd
// band is an error naming it, not a crash.
TEST_F(GpuTest, GuardBandExtremesStayFiniteAndCropped) {
  Scene s = Scene::demo("courtyard", DemoOptions{8, 1});
  const Camera c = s.cameras.at(0);
  struct Case {
    uint32_t w, h, band;
    bool half;
  };
  for (const Case k : {Case{160, 90, 40, false}, Case{33, 19, 7, false}, Case{17, 9, 5, true},
                       Case{1, 1, 1, false}, Case{1, 1, 3, true}, Case{64, 36, 0, true}}) {
    Settings st = aoSettings(k.band, k.w, k.h);
    st.ssao.resolution = k.half ? SsaoResolution::Half : SsaoResolution::Full;
    st.aovs = AovSet::all();
    const Frame f = Renderer(ctx, st).render(s, c);
    const std::string what = std::to_string(k.w) + "x" + std::to_string(k.h) + " band " +
                             std::to_string(k.band) + (k.half ? " half" : "");
    ASSERT_EQ(f.width, k.w) << what;
    ASSERT_EQ(f.height, k.h) << what;
    expectFinite(f, what);
    for (float v : f.find(Aov::Ao)->pixels) ASSERT_TRUE(v >= 0.0f && v <= 1.0f) << what;
  }
  // Shadow maps: the cascades fit the widened view, band included.
  Settings shadowed = aoSettings(16, 64, 36);
  shadowed.shadows.enabled = true;
  expectFinite(Renderer(ctx, shadowed).render(s, c), "shadows band 16");
  Settings absurd = aoSettings(20000);
  EXPECT_THROW(Renderer(ctx, absurd).render(s, c), Error);
  absurd.guardBand = 0xFFFFFFFFu;  // 2 M + W would wrap in 32 bits
  EXPECT_THROW(Renderer(ctx, absurd).render(s, c), Error);
}

namespace {

// A mirror floor (y = 0) and a wide orange box standing on it, its front face (z = 0.5)
// towards a camera 46 degrees down: the box is above the image's top edge and its mirror image
// on the floor is in view, so the floor's mirror rays hit the front face, which the camera
// sees, just off screen.
Scene mirrorUnderABoxAboveTheView() {
  Scene s;
  s.name = "guard_band_mirror";
  s.materials = {gloam::test::mirrorMaterial(), gloam::test::diffuse({0.9f, 0.3f, 0.1f, 1.0f})};
  addQuad(s, {-50, 0, 50}, {100, 0, 0}, {0, 0, -100}, 0);
  addBox(s, {-3.0f, 0.0f, -0.5f}, {3.0f, 0.9f, 0.5f}, 1);  // its bottom face lies on the floor
  s.lights.push_back(gloam::test::mirrorSceneSun());
  return s;
}


// SSR: mirror rays whose true hit is just outside the view. Without the band they leave the
// image and fade out; with it they hit the box in the band. Scored as the bench scores its
// off-screen case (docs/ssr.md): the share of those pixels whose reflected colour is within
// 10 % of the Embree reference's (per channel, of its brightest channel, at least 0.1).
// The share of the mirror pixels whose Embree-traced ray lands off screen that SSR reflects
// within 10 % (the bench's criterion), with `tweak` applied to the settings; `count` gets how
// many such pixels there are.
double offScreenShare(const std::shared_ptr<Context>& ctx, const Scene& s, const Camera& c,
                      const std::function<void(Settings&)>& tweak, size_t* count) {
  const reference::ReflectionTracer tracer(s);
  Settings st;
  st.width = kW;
  st.height = kH;
  st.ssao.enabled = false;
  for (int k = 0; k < 3; ++k) st.ambientSky[k] = st.ambientGround[k] = 0.0f;  // as traced
  st.aovs = AovSet::of({Aov::Reflection, Aov::Depth, Aov::Normal, Aov::Roughness});
  tweak(st);
  const Frame f = Renderer(ctx, st).render(s, c);
  const reference::ReflectionReference ref =
      tracer.trace(c, *f.find(Aov::Depth), *f.find(Aov::Normal), *f.find(Aov::Roughness),
                   st.ssr.roughnessCutoff, packLights(s.lights, st.lightCutoff), {});
  const ImageData& refl = *f.find(Aov::Reflection);
  size_t n = 0, within = 0;
  for (size_t i = 0; i < ref.cls.size(); ++i) {
    for (size_t k = 0; k < 4; ++k) EXPECT_TRUE(std::isfinite(refl.pixels[i * 4 + k]));
    if (ref.cls[i] != reference::ReflectionClass::HiddenHit || !ref.offScreen[i]) continue;
    ++n;
    const bool kept = refl.pixels[i * 4 + 3] > 0.0f;
    double top = 0.1, worst = 0.0;
    for (size_t k = 0; k < 3; ++k) top = std::max(top, double(ref.color.pixels[i * 3 + k]));
    for (size_t k = 0; k < 3; ++k)
      worst = std::max(worst, std::abs((kept ? double(refl.pixels[i * 4 + k]) : 0.0) -
                                       ref.color.pixels[i * 3 + k]));
    within += worst <= 0.1 * top;
  }
  *count = n;
  return n ? double(within) / double(n) : 0.0;
}

Camera cameraOverTheMirror() {
  const float pitch = glm::radians(46.0f);
  const glm::vec3 eye(0, 1, 3);
  return Camera::lookAt(eye, eye + glm::vec3(0, -std::sin(pitch), -std::cos(pitch)));
}

}  // namespace

TEST_F(GpuTest, GuardBandLetsSsrHitABoxJustOutsideTheView) {
  const Scene s = mirrorUnderABoxAboveTheView();
  const Camera c = cameraOverTheMirror();
  double share[3] = {};
  size_t offScreen = 0;
  const uint32_t bands[3] = {0, 16, kW / 4};
  for (int b = 0; b < 3; ++b) {
    size_t n = 0;
    share[b] = offScreenShare(ctx, s, c, [&](Settings& st) { st.guardBand = bands[b]; }, &n);
    if (b == 0) offScreen = n;
    EXPECT_EQ(n, offScreen) << "the view and its reference are the same at every band";
    std::printf("guard band %3u px: %zu off-screen mirror pixels, %.3f within 10 %%\n", bands[b],
                n, share[b]);
  }
  ASSERT_GT(offScreen, 200u) << "the box must be just off screen in many mirror rays";
  // Measured: 0.000 without, 0.276 at 16 px, 0.759 at 40 px (the front face reaches ~57 px
  // above the top edge, past the band; the border fade at the band's edge takes the rest).
  EXPECT_LT(share[0], 0.05) << "without the band the box is never found";
  EXPECT_GT(share[1], 0.15);
  EXPECT_GT(share[2], 0.5);
  EXPECT_GT(share[2], share[1]);
}

// The probe fallback (SsrSettings::fallback = Probe, docs/ssr.md) on the same case: the probe,
// rendered from the camera, sees the box above the view, so the mirror rays that leave the
// image find it by marching the probe's distances; the sky fallback finds nothing there.
TEST_F(GpuTest, SsrProbeFallbackFindsABoxJustOutsideTheView) {
  const Scene s = mirrorUnderABoxAboveTheView();
  const Camera c = cameraOverTheMirror();
  const SsrFallback modes[3] = {SsrFallback::None, SsrFallback::Sky, SsrFallback::Probe};
  double share[3] = {};
  for (int m = 0; m < 3; ++m) {
    size_t n = 0;
    share[m] = offScreenShare(ctx, s, c, [&](Settings& st) { st.ssr.fallback = modes[m]; }, &n);
    ASSERT_GT(n, 200u);
    std::printf("fallback %s: %zu off-screen mirror pixels, %.3f within 10 %%\n",
                std::string(toString(modes[m])).c_str(), n, share[m]);
  }
  EXPECT_LT(share[0], 0.05);
  EXPECT_LT(share[1], 0.05) << "the sky is not the box";
  EXPECT_GT(share[2], 0.8);
}

// Motion vectors (the velocity AOV, asked for by name) of a moving draw are in the view's UV
// units with a band as without one: the G-buffer writes the enlarged image's, the read-back
// rescales them.
TEST_F(GpuTest, GuardBandVelocityIsInTheViewsUnits) {
  auto frame = [&](uint32_t band) {
    Scene s = grey();
    addQuad(s, {-40, -40, -5}, {80, 0, 0}, {0, 80, 0}, 0);
    addBox(s, {-0.5f, -0.5f, -3.5f}, {0.5f, 0.5f, -2.5f});
    Settings st = aoSettings(band);
    st.aovs = AovSet::of({Aov::Velocity, Aov::Depth});
    Renderer r(ctx, st);
    const Camera c;
    r.render(s, c);
    for (size_t i = 1; i < s.draws.size(); ++i)  // the box moves 0.2 right
      s.draws[i].transform = glm::translate(glm::mat4(1.0f), glm::vec3(0.2f, 0, 0)) *
                             s.draws[i].transform;
    return r.render(s, c);
  };
  const Frame a = frame(0), b = frame(20);
  const ImageData& va = *a.find(Aov::Velocity);
  const ImageData& vb = *b.find(Aov::Velocity);
  double worst = 0, largest = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      if (std::abs(a.find(Aov::Depth)->at(x, y, 0) - b.find(Aov::Depth)->at(x, y, 0)) > 1e-3f)
        continue;  // a silhouette pixel that flipped
      const glm::vec2 pa(va.at(x, y, 0) * kW, va.at(x, y, 1) * kH);
      const glm::vec2 pb(vb.at(x, y, 0) * kW, vb.at(x, y, 1) * kH);
      worst = std::max(worst, double(glm::length(pa - pb)));
      largest = std::max(largest, double(glm::length(pa)));
    }
  EXPECT_GT(largest, 3.0) << "the box must move by pixels";
  EXPECT_LT(worst, 0.01) << "pixels";
}

// Light culling and light volumes over the enlarged image: with a band, tiled and volumes
// shading give what deferred shading (every light at every pixel) gives, the bound of
// LightVolumesRenderWhatDeferredShadingDoes (1e-4 relative per channel).
TEST_F(GpuTest, GuardBandLightingModesAgree) {
  DemoOptions o;
  o.lights = 96;
  const Scene s = Scene::demo("lights", o);
  const Camera cam = s.cameras.at(0);
  auto render = [&](LightingMode mode) {
    Settings st;
    st.width = 160;
    st.height = 90;
    st.mode = mode;
    st.hdr32 = true;
    st.guardBand = 16;
    return Renderer(ctx, st).render(s, cam);
  };
  const Frame def = render(LightingMode::Deferred);
  ASSERT_EQ(def.stats.plannedPasses.front(), "gbuffer");
  for (LightingMode mode : {LightingMode::Tiled, LightingMode::Volumes}) {
    const Frame f = render(mode);
    EXPECT_TRUE(hasNote(f.stats, "guard band: 16 px")) << toString(mode);
    double worst = 0.0;
    for (size_t i = 0; i < f.beauty.pixels.size(); ++i) {
      if (i % 4 == 3) continue;
      const double a = f.beauty.pixels[i], b = def.beauty.pixels[i];
      worst = std::max(worst, std::abs(a - b) / std::max(std::abs(b), 1e-2));
    }
    std::printf("guard band 16, %s vs deferred: worst relative %.2e\n",
                std::string(toString(mode)).c_str(), worst);
    EXPECT_LT(worst, 1e-4) << toString(mode);
  }
}
