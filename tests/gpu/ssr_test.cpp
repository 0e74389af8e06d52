// ReflectionPass on a mirror floor under a box, against the Embree reflection reference:
// where the mirror ray's hit is visible on screen SSR must find it (at the right pixel),
// and where it is not SSR must not invent one. Plus the extremes: grazing and straight-down
// views, the iteration cap, border fades, and Hi-Z against the linear march.
#include <cmath>

#include "frame/lights.h"
#include "gpu_fixture.h"
#include "reference/reflection_reference.h"

using namespace gloam;
using gloam::test::addQuad;
using gloam::test::GpuTest;

namespace {

constexpr uint32_t kW = 160, kH = 90;

Scene mirrorFloorAndBox() {
  Scene s;
  s.name = "mirror";
  Material mirror;
  mirror.name = "mirror";
  mirror.metallic = 1.0f;
  mirror.roughness = 0.0f;
  Material box;
  box.name = "box";
  box.baseColorFactor = {0.9f, 0.3f, 0.1f, 1.0f};
  box.metallic = 0.0f;
  box.roughness = 1.0f;
  s.materials = {mirror, box};
  addQuad(s, {-50, 0, 50}, {100, 0, 0}, {0, 0, -100}, 0);  // floor y = 0, faces +Y
  const glm::vec3 lo(-0.5f, 0.5f, -0.5f), hi(0.5f, 1.5f, 0.5f), d = hi - lo;
  addQuad(s, {lo.x, lo.y, hi.z}, {d.x, 0, 0}, {0, d.y, 0}, 1);
  addQuad(s, {hi.x, lo.y, lo.z}, {-d.x, 0, 0}, {0, d.y, 0}, 1);
  addQuad(s, {hi.x, lo.y, hi.z}, {0, 0, -d.z}, {0, d.y, 0}, 1);
  addQuad(s, {lo.x, lo.y, lo.z}, {0, 0, d.z}, {0, d.y, 0}, 1);
  addQuad(s, {lo.x, hi.y, hi.z}, {d.x, 0, 0}, {0, 0, -d.z}, 1);
  addQuad(s, {lo.x, lo.y, lo.z}, {d.x, 0, 0}, {0, 0, d.z}, 1);
  Light sun;
  sun.type = LightType::Directional;
  sun.direction = glm::normalize(glm::vec3(-0.3f, -1.0f, -0.4f));
  sun.intensity = 2.0f;
  s.lights.push_back(sun);
  return s;
}

Frame renderSsr(const std::shared_ptr<Context>& ctx, const Scene& s, const Camera& c, bool hiz,
                Preset preset = Preset::Balanced, uint32_t w = kW, uint32_t h = kH) {
  Settings st;
  st.width = w;
  st.height = h;
  applyPreset(st, preset);
  st.ssr.hiz = hiz;
  st.ssr.readHits = true;
  st.ssao.enabled = false;
  st.aovs = AovSet::all();
  return Renderer(ctx, st).render(s, c);
}

struct Score {
  size_t visible = 0, found = 0, ssrHits = 0, trueHits = 0;
  double recall() const { return visible ? double(found) / double(visible) : 1.0; }
  double precision() const { return ssrHits ? double(trueHits) / double(ssrHits) : 1.0; }
};

Score score(const Frame& f, const reference::ReflectionReference& ref) {
  Score sc;
  const ImageData& hits = f.reflectionHits;
  for (size_t i = 0; i < ref.cls.size(); ++i) {
    const glm::vec2 hit(hits.pixels[i * 3], hits.pixels[i * 3 + 1]);
    const bool ssrHit = hit.x >= 0.0f;
    const bool visible = ref.cls[i] == reference::ReflectionClass::VisibleHit;
    const bool close = visible && glm::length(hit - ref.hitPixel[i]) <= 2.0f;
    sc.visible += visible;
    sc.found += ssrHit && close;
    sc.ssrHits += ssrHit;
    sc.trueHits += ssrHit && close;
  }
  return sc;
}

}  // namespace

TEST_F(GpuTest, SsrFindsTheMirroredBoxWhereTheReferenceSeesIt) {
  const Scene s = mirrorFloorAndBox();
  const Camera c = Camera::lookAt({0, 1, 4}, {0, 0.3f, 0});
  Settings st;
  const reference::ReflectionTracer tracer(s);
  for (bool hiz : {true, false}) {
    Frame f = renderSsr(ctx, s, c, hiz, hiz ? Preset::Balanced : Preset::Reference);
    const reference::ReflectionReference ref =
        tracer.trace(c, *f.find(Aov::Depth), *f.find(Aov::Normal), *f.find(Aov::Roughness),
                     st.ssr.roughnessCutoff, packLights(s.lights, st.lightCutoff), {});
    const Score sc = score(f, ref);
    std::printf("mirror floor, %s: %zu visible reference hits, recall %.3f, precision %.3f\n",
                hiz ? "hi-z balanced" : "linear reference", sc.visible, sc.recall(),
                sc.precision());
    EXPECT_GT(sc.visible, 200u);
    EXPECT_GE(sc.recall(), 0.9) << (hiz ? "hi-z" : "linear");
    EXPECT_GE(sc.precision(), 0.95) << (hiz ? "hi-z" : "linear");
    // Far from the box the mirror reflects only sky: weight 0 there.
    const ImageData& r = *f.find(Aov::Reflection);
    for (uint32_t x = 0; x < 20; ++x) EXPECT_EQ(r.at(x, kH - 2, 3), 0.0f);
  }
}

TEST_F(GpuTest, SsrAtGrazingAndStraightDownViewsStaysFiniteAndCapped) {
  const Scene s = mirrorFloorAndBox();
  const Camera grazing = Camera::lookAt({0, 0.02f, 6}, {0, 0.02f, -6});
  const Camera down = Camera::lookAt({0.2f, 5, 0.2f}, {0.2f, 0, 0.2f}, {0, 0, -1});
  for (const Camera& c : {grazing, down}) {
    for (bool hiz : {true, false}) {
      Frame f = renderSsr(ctx, s, c, hiz, Preset::Fast);
      for (float v : f.find(Aov::Reflection)->pixels) ASSERT_TRUE(std::isfinite(v));
      for (float v : f.beauty.pixels) ASSERT_TRUE(std::isfinite(v));
      const uint32_t cap = hiz ? 32u : 16u;
      float most = 0.0f;
      for (size_t i = 0; i < size_t(kW) * kH; ++i)
        most = std::max(most, f.reflectionHits.pixels[i * 3 + 2]);
      EXPECT_LE(most, float(cap)) << "iteration cap";
    }
  }
}

TEST_F(GpuTest, SsrFadesNearTheScreenBorder) {
  const Scene s = mirrorFloorAndBox();
  // The box near the top edge: its reflection lands near the border for some pixels.
  const Camera c = Camera::lookAt({0, 1.2f, 3}, {0, -0.2f, -0.5f});
  Frame f = renderSsr(ctx, s, c, true);
  const ImageData& hits = f.reflectionHits;
  const ImageData& r = *f.find(Aov::Reflection);
  size_t nearBorder = 0;
  for (size_t i = 0; i < size_t(kW) * kH; ++i) {
    const float x = hits.pixels[i * 3], y = hits.pixels[i * 3 + 1];
    if (x < 0.0f) continue;
    const float edge = std::min({x, y, float(kW) - x, float(kH) - y});
    if (edge < 1.5f) {
      ++nearBorder;
      EXPECT_LT(r.pixels[i * 4 + 3], 0.3f) << "a hit at the screen edge must fade out";
    }
  }
  std::printf("hits within 1.5 px of the border: %zu\n", nearBorder);
}

TEST_F(GpuTest, HiZAndLinearAgreeOnTheMirrorFloor) {
  const Scene s = mirrorFloorAndBox();
  const Camera c = Camera::lookAt({0, 1, 4}, {0, 0.3f, 0});
  Frame hiz = renderSsr(ctx, s, c, true, Preset::Quality);
  Frame lin = renderSsr(ctx, s, c, false, Preset::Reference);
  size_t both = 0, agree = 0, either = 0;
  for (size_t i = 0; i < size_t(kW) * kH; ++i) {
    const glm::vec2 a(hiz.reflectionHits.pixels[i * 3], hiz.reflectionHits.pixels[i * 3 + 1]);
    const glm::vec2 b(lin.reflectionHits.pixels[i * 3], lin.reflectionHits.pixels[i * 3 + 1]);
    either += a.x >= 0 || b.x >= 0;
    if (a.x < 0 || b.x < 0) continue;
    ++both;
    agree += glm::length(a - b) <= 2.0f;
  }
  std::printf("hi-z vs linear: %zu rays hit in either, %zu in both, %zu agree within 2 px\n",
              either, both, agree);
  ASSERT_GT(both, 100u);
  EXPECT_GE(double(agree) / double(both), 0.95);
  EXPECT_GE(double(both) / double(either), 0.9);
}

TEST_F(GpuTest, SsrReportsNoHitWhereTheTrueHitIsHidden) {
  // A horizontal slab above a mirror floor, seen from above: floor rays hit its underside,
  // which the screen never shows (the reference classes those hits hidden). SSR must not
  // report a hit there. (Disabling the shader's back-face test alone does not make this
  // fail: the depth test already rejects these rays. A case that isolates the facing rule
  // is still to be written.)
  Scene s = mirrorFloorAndBox();
  s.meshes.resize(1);
  s.draws.resize(1);
  addQuad(s, {-1.0f, 1.0f, 1.0f}, {2.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -2.0f}, 1);  // faces +Y
  const Camera c = Camera::lookAt({0.0f, 3.0f, 3.2f}, {0.0f, 0.0f, 0.0f});
  Frame f = renderSsr(ctx, s, c, true, Preset::Quality);
  Settings st;
  const reference::ReflectionReference ref = reference::ReflectionTracer(s).trace(
      c, *f.find(Aov::Depth), *f.find(Aov::Normal), *f.find(Aov::Roughness), st.ssr.roughnessCutoff,
      packLights(s.lights, st.lightCutoff), {});
  size_t hidden = 0, falseHits = 0;
  for (size_t i = 0; i < ref.cls.size(); ++i) {
    if (ref.cls[i] != reference::ReflectionClass::HiddenHit) continue;
    ++hidden;
    falseHits += f.reflectionHits.pixels[i * 3] >= 0.0f;
  }
  std::printf("slab underside: %zu hidden reference hits, %zu reported by SSR\n", hidden,
              falseHits);
  ASSERT_GT(hidden, 50u);
  EXPECT_LE(double(falseHits), 0.02 * double(hidden));
}
