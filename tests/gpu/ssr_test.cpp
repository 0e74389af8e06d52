// ReflectionPass on a mirror floor under a box, against the Embree reflection reference:
// where the mirror ray's hit is visible on screen SSR must find it (at the right pixel),
// and where it is not SSR must not invent one. Plus the extremes: grazing and straight-down
// views, the iteration cap, border fades, and Hi-Z against the linear march.
#include <cmath>
#include <functional>

#include <glm/gtc/matrix_transform.hpp>

#include "frame/lights.h"
#include "gpu_fixture.h"
#include "reference/lighting_reference.h"
#include "reference/reflection_reference.h"
#include "surface_from_aovs.h"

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
  s.lights.push_back(gloam::test::mirrorSceneSun());
  return s;
}

Frame renderSsr(const std::shared_ptr<Context>& ctx, const Scene& s, const Camera& c, bool hiz,
                Preset preset = Preset::Balanced, uint32_t w = kW, uint32_t h = kH,
                const std::function<void(SsrSettings&)>& tweak = {}) {
  Settings st;
  st.width = w;
  st.height = h;
  applyPreset(st, preset);
  st.ssr.hiz = hiz;
  if (tweak) tweak(st.ssr);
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
  EXPECT_GT(nearBorder, 10u) << "the camera must put hits at the border (34 when written)";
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
  // report a hit there. (Here the occluder rule rejects most of these rays before the
  // facing rule is reached: SsrRejectsBackFacesWithoutTheOccluderRule isolates the latter.)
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

// The facing rule on its own: with a thickness larger than the scene, no sample is ever an
// occluder, so the only thing between a floor ray and the slab's underside (a back face: its
// normal, +Y, points along the upward ray) is the rule that a hit must face the ray (most of
// the 52 hidden-hit rays leave towards the camera and never reach the slab on screen).
// Fails when the shader's `dot(nh, R) < 0` test is removed (checked by hand: 4 of the 52
// are then reported, against a tolerance of 1).
TEST_F(GpuTest, SsrRejectsBackFacesWithoutTheOccluderRule) {
  Scene s = mirrorFloorAndBox();
  s.meshes.resize(1);
  s.draws.resize(1);
  addQuad(s, {-1.0f, 1.0f, 1.0f}, {2.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -2.0f}, 1);  // faces +Y
  const Camera c = Camera::lookAt({0.0f, 3.0f, 3.2f}, {0.0f, 0.0f, 0.0f});
  const auto thick = [](SsrSettings& r) { r.thickness = 100.0f; };
  Frame f = renderSsr(ctx, s, c, true, Preset::Quality, kW, kH, thick);
  Frame lin = renderSsr(ctx, s, c, false, Preset::Reference, kW, kH, thick);
  Settings st;
  const reference::ReflectionReference ref = reference::ReflectionTracer(s).trace(
      c, *f.find(Aov::Depth), *f.find(Aov::Normal), *f.find(Aov::Roughness), st.ssr.roughnessCutoff,
      packLights(s.lights, st.lightCutoff), {});
  size_t hidden = 0, hizHits = 0, linHits = 0;
  for (size_t i = 0; i < ref.cls.size(); ++i) {
    if (ref.cls[i] != reference::ReflectionClass::HiddenHit) continue;
    ++hidden;
    hizHits += f.reflectionHits.pixels[i * 3] >= 0.0f;
    linHits += lin.reflectionHits.pixels[i * 3] >= 0.0f;
  }
  std::printf(
      "slab underside, thickness 100: %zu hidden reference hits, reported by hi-z %zu, "
      "by linear %zu\n",
      hidden, hizHits, linHits);
  ASSERT_GT(hidden, 50u);
  EXPECT_LE(double(hizHits), 0.02 * double(hidden));
  EXPECT_LE(double(linHits), 0.02 * double(hidden));
}

// A thin bar between the camera and the box, in front of the rays that the mirror floor
// sends to the box: on screen those rays pass behind the bar, far more than `thickness`
// behind it, so the bar is an occluder and the ray stops (the true hit on the box is missed).
// With recovery (one occluder passed) the ray goes on and finds the box. Scored against the
// Embree reference on the rays whose true hit is a visible point of the box and whose screen
// path crosses the bar (found from the albedo AOV: the bar is green).
TEST_F(GpuTest, SsrStopsAtAThinOccluderAndRecoveryPassesIt) {
  Scene s = mirrorFloorAndBox();
  Material bar;
  bar.name = "bar";
  bar.baseColorFactor = {0.1f, 0.9f, 0.1f, 1.0f};
  bar.roughness = 1.0f;
  s.materials.push_back(bar);
  // A horizontal bar 4 cm high, facing the camera, between the floor reflection and the box.
  addQuad(s, {-2.0f, 0.46f, 1.6f}, {4.0f, 0.0f, 0.0f}, {0.0f, 0.04f, 0.0f}, 2);
  const Camera c = Camera::lookAt({0, 1, 4}, {0, 0.3f, 0});
  Settings st;
  const reference::ReflectionTracer tracer(s);
  for (bool hiz : {true, false}) {
    const Preset preset = hiz ? Preset::Quality : Preset::Reference;
    Frame stop = renderSsr(ctx, s, c, hiz, preset);
    Frame pass = renderSsr(ctx, s, c, hiz, preset, kW, kH, [](SsrSettings& r) { r.recover = 1; });
    const reference::ReflectionReference ref =
        tracer.trace(c, *stop.find(Aov::Depth), *stop.find(Aov::Normal), *stop.find(Aov::Roughness),
                     st.ssr.roughnessCutoff, packLights(s.lights, st.lightCutoff), {});
    const ImageData& albedo = *stop.find(Aov::Albedo);
    const auto isBar = [&](uint32_t x, uint32_t y) {
      return albedo.at(x, y, 1) > 0.5f && albedo.at(x, y, 0) < 0.3f;
    };
    size_t crossing = 0, foundStop = 0, foundPass = 0;
    for (size_t i = 0; i < ref.cls.size(); ++i) {
      if (ref.cls[i] != reference::ReflectionClass::VisibleHit) continue;
      const glm::vec2 from(float(i % kW) + 0.5f, float(i / kW) + 0.5f), to = ref.hitPixel[i];
      if (isBar(uint32_t(to.x), uint32_t(to.y))) continue;  // rays that hit the bar itself
      // The ray is behind the bar where its depth exceeds the bar's by more than the thickness.
      if (!gloam::test::rayPassesBehind(*stop.find(Aov::Depth), from, to, st.ssr.thickness, isBar))
        continue;
      ++crossing;
      const auto found = [&](const Frame& f) {
        const glm::vec2 hit(f.reflectionHits.pixels[i * 3], f.reflectionHits.pixels[i * 3 + 1]);
        return hit.x >= 0.0f && glm::length(hit - to) <= 2.0f;
      };
      foundStop += found(stop);
      foundPass += found(pass);
    }
    std::printf(
        "%s: %zu true visible hits behind the bar on screen; found without recovery %zu, "
        "with 1 %zu\n",
        hiz ? "hi-z quality" : "linear reference", crossing, foundStop, foundPass);
    ASSERT_GT(crossing, 30u);
    EXPECT_LE(double(foundStop), 0.1 * double(crossing)) << "the bar must stop the ray";
    EXPECT_GE(double(foundPass), 0.8 * double(crossing)) << "recovery must pass the bar";
  }
}

// Odd sizes: the pyramid's last row and column cover the image's last pixels (ceil halving),
// and the traversal samples a ray's last pixel at the screen edge, so Hi-Z finds the hits
// there. The box straddles the right edge (and, with the camera rolled 90 degrees, the
// bottom edge) of a 1921x1079 frame. The baseline is the linear march in one-pixel steps
// (2048 of them, to reach across 1921 px): it shares the hit logic, so any hit it finds on
// the last two columns (rows) that Hi-Z misses is a traversal or pyramid miss. Embree's
// visible hits there are reported too (the grazing hits on the box's side face land a few
// pixels from Embree's in both marches: the shared thickness test, not the pyramid).
TEST_F(GpuTest, SsrFindsHitsAlongTheLastRowAndColumnAtOddSizes) {
  constexpr uint32_t w = 1921, h = 1079;
  // Only the floor around the box is a mirror (the rest rough: no rays), so that the
  // one-pixel march over two million pixels stays affordable.
  Scene s = mirrorFloorAndBox();
  Material rough = s.materials[1];
  rough.baseColorFactor = {0.5f, 0.5f, 0.5f, 1.0f};
  s.materials.push_back(rough);
  s.meshes.erase(s.meshes.begin());
  s.draws.erase(s.draws.begin());
  for (Draw& d : s.draws) --d.mesh;
  addQuad(s, {-1.2f, 0, 2.7f}, {2.4f, 0, 0}, {0, 0, -3.4f}, 0);  // the mirror patch
  addQuad(s, {-50, 0, 50}, {100, 0, 0}, {0, 0, -47.3f}, 2);      // in front of it
  addQuad(s, {-50, 0, -0.7f}, {100, 0, 0}, {0, 0, -49.3f}, 2);   // behind it
  addQuad(s, {-50, 0, 2.7f}, {48.8f, 0, 0}, {0, 0, -3.4f}, 2);   // left
  addQuad(s, {1.2f, 0, 2.7f}, {48.8f, 0, 0}, {0, 0, -3.4f}, 2);  // right
  const Camera right = Camera::lookAt({-2.2f, 1.0f, 2.5f}, {-2.2f, 0.5f, 0.0f});
  const Camera bottom = Camera::lookAt({-0.4f, 1.0f, 2.5f}, {-0.4f, 0.5f, 0.0f}, {-1, 0, 0});
  Settings st;
  const reference::ReflectionTracer tracer(s);
  // Rays of at most 2 m (the box is within 2 m of most of the mirror patch): the sky rays end
  // sooner, which keeps the 2048-step march affordable.
  const auto shorter = [](SsrSettings& r) { r.maxDistance = 2.0f; };
  const auto onePixelSteps = [](SsrSettings& r) {
    r.maxDistance = 2.0f;
    r.steps = 2048;
  };
  for (const Camera* cam : {&right, &bottom}) {
    const bool isRight = cam == &right;
    Frame hiz = renderSsr(ctx, s, *cam, true, Preset::Quality, w, h, shorter);
    Frame lin = renderSsr(ctx, s, *cam, false, Preset::Reference, w, h, onePixelSteps);
    const reference::ReflectionReference ref =
        tracer.trace(*cam, *hiz.find(Aov::Depth), *hiz.find(Aov::Normal), *hiz.find(Aov::Roughness),
                     st.ssr.roughnessCutoff, packLights(s.lights, st.lightCutoff), {});
    const auto onEdge = [&](glm::vec2 p) {
      return p.x >= 0.0f && (isRight ? p.x >= float(w) - 2.0f : p.y >= float(h) - 2.0f);
    };
    const auto hitAt = [](const Frame& f, size_t i) {
      return glm::vec2(f.reflectionHits.pixels[i * 3], f.reflectionHits.pixels[i * 3 + 1]);
    };
    size_t linEdge = 0, hizAgrees = 0, refEdge = 0, hizFindsRef = 0, linFindsRef = 0;
    for (size_t i = 0; i < size_t(w) * h; ++i) {
      const glm::vec2 a = hitAt(hiz, i), b = hitAt(lin, i);
      if (onEdge(b)) {
        ++linEdge;
        hizAgrees += a.x >= 0.0f && glm::length(a - b) <= 2.0f;
      }
      if (ref.cls[i] == reference::ReflectionClass::VisibleHit && onEdge(ref.hitPixel[i])) {
        ++refEdge;
        hizFindsRef += a.x >= 0.0f && glm::length(a - ref.hitPixel[i]) <= 2.0f;
        linFindsRef += b.x >= 0.0f && glm::length(b - ref.hitPixel[i]) <= 2.0f;
      }
    }
    std::printf(
        "1921x1079, last two %s: the one-pixel march hits %zu, hi-z agrees on %zu; Embree "
        "sees %zu, hi-z finds %zu, the one-pixel march %zu\n",
        isRight ? "columns" : "rows", linEdge, hizAgrees, refEdge, hizFindsRef, linFindsRef);
    EXPECT_GT(linEdge, 50u);
    EXPECT_GE(double(hizAgrees) / double(std::max<size_t>(linEdge, 1)), 0.95);
  }
}

// The diffuse-only option: the same rays (same hits and weights), but each hit reflects the
// diffuse part of its lit colour. Checked against the double-precision reference's diffuse
// and full shading of the hit pixel's G-buffer surface, on a box with a strong specular lobe
// (a point light close to it).
TEST_F(GpuTest, SsrDiffuseOnlyReflectsTheDiffusePartOfTheHit) {
  Scene s = mirrorFloorAndBox();
  s.materials[1].metallic = 0.4f;
  s.materials[1].roughness = 0.55f;  // above the cutoff: the box itself reflects nothing
  Light lamp;
  lamp.type = LightType::Point;
  lamp.position = {0.4f, 1.2f, 1.4f};
  lamp.color = {1.0f, 0.9f, 0.8f};
  lamp.intensity = 6.0f;
  s.lights.push_back(lamp);
  const Camera c = Camera::lookAt({0, 1, 4}, {0, 0.3f, 0});
  Frame full = renderSsr(ctx, s, c, true, Preset::Quality);
  Frame diff = renderSsr(ctx, s, c, true, Preset::Quality, kW, kH,
                         [](SsrSettings& r) { r.diffuseOnly = true; });
  Settings st;
  const PackedLights packed = packLights(s.lights, st.lightCutoff);
  const reference::Ambient ambient{{st.ambientSky[0], st.ambientSky[1], st.ambientSky[2]},
                                   {st.ambientGround[0], st.ambientGround[1], st.ambientGround[2]}};
  const ImageData& rf = *full.find(Aov::Reflection);
  const ImageData& rd = *diff.find(Aov::Reflection);
  size_t hits = 0;
  double worstFull = 0, worstDiffuse = 0, sumSpecular = 0, sumFull = 0;
  for (size_t i = 0; i < size_t(kW) * kH; ++i) {
    ASSERT_EQ(full.reflectionHits.pixels[i * 3], diff.reflectionHits.pixels[i * 3]);
    ASSERT_EQ(rf.pixels[i * 4 + 3], rd.pixels[i * 4 + 3]) << "same rays, same weight";
    if (!(rf.pixels[i * 4 + 3] > 0.0f)) continue;
    const uint32_t x = uint32_t(full.reflectionHits.pixels[i * 3]);
    const uint32_t y = uint32_t(full.reflectionHits.pixels[i * 3 + 1]);
    const reference::Surface surf = gloam::test::surfaceFromAovs(full, c, x, y);
    const glm::dvec3 refFull = reference::shade(packed, ambient, surf, glm::dvec3(c.position()));
    const glm::dvec3 refDiffuse =
        reference::shadeDiffuse(packed, ambient, surf, glm::dvec3(c.position()));
    for (int ch = 0; ch < 3; ++ch) {
      // RGBA16F storage: 2^-11 relative, plus the hit pixel's own rounding.
      worstFull = std::max(worstFull, std::abs(rf.pixels[i * 4 + ch] - refFull[ch]) /
                                          (std::abs(refFull[ch]) + 1e-2));
      worstDiffuse = std::max(worstDiffuse, std::abs(rd.pixels[i * 4 + ch] - refDiffuse[ch]) /
                                                (std::abs(refDiffuse[ch]) + 1e-2));
      sumSpecular += refFull[ch] - refDiffuse[ch];
      sumFull += refFull[ch];
    }
    ++hits;
  }
  std::printf(
      "diffuse-only SSR: %zu hits; worst relative error full %.2e, diffuse %.2e; the "
      "specular part is %.1f %% of the reflected light\n",
      hits, worstFull, worstDiffuse, 100.0 * sumSpecular / sumFull);
  ASSERT_GT(hits, 200u);
  EXPECT_LT(worstFull, 2e-3);
  EXPECT_LT(worstDiffuse, 2e-3);
  EXPECT_GT(sumSpecular / sumFull, 0.05) << "the test needs a visible specular part";
}

TEST_F(GpuTest, OrthographicSsrFindsTheMirroredBoxWhereTheReferenceSeesIt) {
  // Parallel view rays: every pixel reflects the same view direction, the ray's near-plane
  // clip uses the view distance (clip.w is 1), and depths are linear.
  const Scene s = mirrorFloorAndBox();
  const Camera c = Camera::ortho({0, 1, 4}, {0, 0.3f, 0}, 1.2f, 0.1f, 30.0f);
  Settings st;
  const reference::ReflectionTracer tracer(s);
  for (bool hiz : {true, false}) {
    // Seen from above along parallel rays, the floor's mirror rays near the box rise under its
    // bottom face (hidden) and pass just behind its front face's lower edge: with the default
    // 0.15 thickness (15 % of the box) 38 of those count as hits on the front face (precision
    // 0.83, every one a HiddenHit at the edge). A thickness of 0.06 keeps the test about
    // the projection, not about that world-unit default (issue 15's scale-aware defaults).
    Frame f = renderSsr(ctx, s, c, hiz, hiz ? Preset::Balanced : Preset::Reference, kW, kH,
                        [](SsrSettings& r) { r.thickness = 0.06f; });
    const reference::ReflectionReference ref =
        tracer.trace(c, *f.find(Aov::Depth), *f.find(Aov::Normal), *f.find(Aov::Roughness),
                     st.ssr.roughnessCutoff, packLights(s.lights, st.lightCutoff), {});
    const Score sc = score(f, ref);
    std::printf(
        "orthographic mirror floor, %s: %zu visible reference hits, recall %.3f, "
        "precision %.3f\n",
        hiz ? "hi-z balanced" : "linear reference", sc.visible, sc.recall(), sc.precision());
    EXPECT_GT(sc.visible, 150u);
    EXPECT_GE(sc.recall(), 0.9) << (hiz ? "hi-z" : "linear");
    EXPECT_GE(sc.precision(), 0.95) << (hiz ? "hi-z" : "linear");
  }
}

TEST_F(GpuTest, DefaultSsaoAndSsrGiveTheSamePictureAtEveryScale) {
  // The mirror floor and box scaled by 0.01, 1 and 100 with its camera (a directional light
  // does not depend on the units): with the world-unit knobs scaled to the scene
  // (scaleToScene, the CLI's default), AO and reflections must agree with the unscaled frame.
  // Tolerance: float depth precision moves a few edge pixels, so 99 % of covered pixels
  // must agree within 0.02 (AO) and 2 % of the value (reflection), the means within 0.002.
  const Scene base = mirrorFloorAndBox();
  const Camera baseCam = Camera::lookAt({0, 1, 4}, {0, 0.3f, 0});
  auto renderAt = [&](float k) {
    Scene s = base;
    for (Draw& d : s.draws) d.transform = glm::scale(glm::mat4(1.0f), glm::vec3(k)) * d.transform;
    s.touchGeometry();
    Camera c = baseCam;
    c.world[3] = glm::vec4(glm::vec3(c.world[3]) * k, 1.0f);
    c.zNear *= k;
    Settings st;
    st.width = kW;
    st.height = kH;
    st.aovs = AovSet::all();
    scaleToScene(st, s.features().size);
    return Renderer(ctx, st).render(s, c);
  };
  const Frame ref = renderAt(1.0f);
  const ImageData& ao1 = *ref.find(Aov::Ao);
  const ImageData& r1 = *ref.find(Aov::Reflection);
  double reflected = 0;
  for (size_t i = 0; i < size_t(kW) * kH; ++i) reflected += r1.pixels[i * 4 + 3] > 0.0f;
  ASSERT_GT(reflected, 300.0) << "the scene must show reflections";
  for (float k : {0.01f, 100.0f}) {
    const Frame f = renderAt(k);
    const ImageData& ao = *f.find(Aov::Ao);
    const ImageData& r = *f.find(Aov::Reflection);
    size_t n = 0, aoOff = 0, rOff = 0;
    double aoSum = 0, rSum = 0;
    for (size_t i = 0; i < size_t(kW) * kH; ++i) {
      if (!(ref.find(Aov::Depth)->pixels[i] > 0.0f)) continue;
      ++n;
      const double da = std::abs(ao.pixels[i] - ao1.pixels[i]);
      aoSum += da;
      aoOff += da > 0.02;
      double dr = 0;
      for (int ch = 0; ch < 4; ++ch)
        dr = std::max(dr, double(std::abs(r.pixels[i * 4 + ch] - r1.pixels[i * 4 + ch])) /
                              (std::abs(r1.pixels[i * 4 + ch]) + 0.05));
      rSum += dr;
      rOff += dr > 0.02;
    }
    std::printf(
        "scale %g: AO mean |diff| %.2e (%zu of %zu pixels over 0.02), reflection mean "
        "rel. diff %.2e (%zu over 2 %%)\n",
        k, aoSum / n, aoOff, n, rSum / n, rOff);
    EXPECT_LT(aoSum / n, 0.002) << "scale " << k;
    EXPECT_LT(rSum / n, 0.002) << "scale " << k;
    EXPECT_LE(aoOff, n / 100) << "scale " << k;
    EXPECT_LE(rOff, n / 100) << "scale " << k;
  }
}

// The sky fallback (SsrSettings::fallback = Sky) on the mirror floor looking at the box and the
// sky beyond it: where SSR finds nothing the reflection is the ambient hemisphere in the mirror
// direction; where it hits inside the image it is exactly the hit (the sky is not added on top:
// same colour, same weight); in the border band it blends from the hit to the sky by the
// border fade; everything stays finite. The probe fallback leaves a hit without a doubt (weight
// 1) exactly as it is too.
TEST_F(GpuTest, SsrSkyFallbackFillsMissesAndNeverDoubleCountsHits) {
  Scene s = mirrorFloorAndBox();
  // The box at the left edge of the image, so some of its reflection lies in the border band.
  const Camera c = Camera::lookAt({0, 1, 4}, {1.9f, 0.3f, 0});
  auto render = [&](SsrFallback fallback, View view = View::Beauty) {
    Settings st;
    st.width = kW;
    st.height = kH;
    st.ssao.enabled = false;
    st.ssr.readHits = true;
    st.ssr.fallback = fallback;
    st.ambientSky[0] = 0.2f, st.ambientSky[1] = 0.4f, st.ambientSky[2] = 0.8f;
    st.ambientGround[0] = st.ambientGround[1] = st.ambientGround[2] = 0.05f;
    st.aovs = AovSet::of({Aov::Reflection, Aov::Depth});
    st.view = view;
    return Renderer(ctx, st).render(s, c);
  };
  const Frame off = render(SsrFallback::None), on = render(SsrFallback::Sky);
  const Frame probe = render(SsrFallback::Probe);
  const ImageData& rp = *probe.find(Aov::Reflection);
  // The fallback-weight view: the fallback's share of each reflection, grey.
  const Frame shares = render(SsrFallback::Sky, View::FallbackWeight);
  auto share = [&](size_t i) { return shares.ldrRgba8[i * 4]; };
  size_t allSky = 0, noSky = 0;
  const ImageData& ro = *off.find(Aov::Reflection);
  const ImageData& rn = *on.find(Aov::Reflection);
  const ImageData& depth = *off.find(Aov::Depth);
  const glm::dvec3 sky(0.2, 0.4, 0.8), ground(0.05);
  const glm::dvec3 eye = glm::dvec3(c.position());
  size_t misses = 0, inside = 0, band = 0, certain = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const size_t i = size_t(y) * kW + x;
      for (size_t k = 0; k < 4; ++k) ASSERT_TRUE(std::isfinite(rn.pixels[i * 4 + k]));
      if (!(depth.pixels[i] > 0.0f)) continue;
      const glm::dvec3 p = reference::worldPosition(c, kW, kH, x, y, depth.pixels[i]);
      if (p.y > 1e-3) continue;  // the box, not the mirror
      const glm::dvec3 r = glm::reflect(glm::normalize(p - eye), glm::dvec3(0, 1, 0));
      const glm::dvec3 env = glm::mix(ground, sky, std::clamp(r.y * 0.5 + 0.5, 0.0, 1.0));
      const glm::vec2 hit(off.reflectionHits.pixels[i * 3], off.reflectionHits.pixels[i * 3 + 1]);
      if (hit.x < 0.0f) {
        ++misses;
        allSky += share(i) == 255;
        EXPECT_FLOAT_EQ(ro.pixels[i * 4 + 3], 0.0f) << "no fallback: nothing";
        EXPECT_NEAR(rn.pixels[i * 4 + 3], 1.0f, 1e-6f) << x << "," << y;
        for (int k = 0; k < 3; ++k)
          EXPECT_NEAR(rn.pixels[i * 4 + k], env[k], 2e-3 * env[k] + 1e-4) << x << "," << y;
        continue;
      }
      const glm::vec2 uv = hit / glm::vec2(kW, kH);
      const float edge = std::min(std::min(uv.x, 1.0f - uv.x), std::min(uv.y, 1.0f - uv.y));
      const float t = std::clamp(edge / 0.08f, 0.0f, 1.0f);
      const float wBorder = t * t * (3.0f - 2.0f * t);
      if (!(ro.pixels[i * 4 + 3] > 0.0f)) continue;  // faded out by error or facing
      if (wBorder >= 1.0f) {
        // Inside the image the probe keeps the hit's weight but for the length fade, which
        // it blends into its own colour instead; where the ray did not run out (the weights
        // agree) it keeps the hit's colour exactly: it is not added on top of a hit.
        EXPECT_GE(rp.pixels[i * 4 + 3], ro.pixels[i * 4 + 3]) << x << "," << y;
        if (rp.pixels[i * 4 + 3] == ro.pixels[i * 4 + 3]) {
          ++certain;
          for (int k = 0; k < 3; ++k)  // an fp16 weight of 1 - 2^-11 rounds to 1
            EXPECT_NEAR(rp.pixels[i * 4 + k], ro.pixels[i * 4 + k], 2e-3 * ro.pixels[i * 4 + k]);
        }
        noSky += share(i) == 0;
        ++inside;
        for (int k = 0; k < 3; ++k) EXPECT_EQ(rn.pixels[i * 4 + k], ro.pixels[i * 4 + k]);
        EXPECT_EQ(rn.pixels[i * 4 + 3], ro.pixels[i * 4 + 3]);
      } else {
        ++band;
        // Without the fallback the border fade is in the weight; with it, in the colour.
        const float hitWeight = ro.pixels[i * 4 + 3] / wBorder;
        EXPECT_NEAR(rn.pixels[i * 4 + 3], hitWeight, 2e-3f) << x << "," << y;
        for (int k = 0; k < 3; ++k) {
          const double want = env[k] + (ro.pixels[i * 4 + k] - env[k]) * wBorder;
          EXPECT_NEAR(rn.pixels[i * 4 + k], want, 2e-3 * std::abs(want) + 2e-3) << x << "," << y;
        }
      }
    }
  EXPECT_GT(misses, 500u);
  EXPECT_GT(inside, 100u);
  EXPECT_GT(band, 0u);
  EXPECT_GT(certain, inside / 2);
  EXPECT_EQ(allSky, misses) << "the view shows 1 where the sky is all of the reflection";
  EXPECT_EQ(noSky, inside) << "and 0 where a hit inside the image is all of it";
}

// The compacted trace (SsrSettings::compact: reflections/classify lists the pixels below the
// roughness cutoff, the trace runs over the list by an indirect dispatch) gives exactly the
// per-pixel dispatch's hits, iterations, reflections and beauty, Hi-Z and linear, on the
// mirror floor and on the courtyard; and a view with nothing to reflect (an empty list, a
// dispatch of zero groups) stays validation-clean.
TEST_F(GpuTest, SsrCompactionTracesTheSamePixelsWithTheSameResults) {
  const Scene courtyard = Scene::demo("courtyard");
  const Camera courtyardCamera = courtyard.cameras.at(0);
  const std::pair<const Scene*, Camera> cases[] = {
      {nullptr, Camera::lookAt({0, 1, 4}, {0, 0.3f, 0})}, {&courtyard, courtyardCamera}};
  const Scene mirror = mirrorFloorAndBox();
  for (const auto& [scene, cam] : cases) {
    for (const bool hiz : {true, false}) {
      SCOPED_TRACE(std::string(scene ? "courtyard" : "mirror floor") + (hiz ? ", hi-z" : ", linear"));
      const Scene& s = scene ? *scene : mirror;
      const Frame off = renderSsr(ctx, s, cam, hiz, Preset::Balanced, 161, 91,
                                  [](SsrSettings& r) { r.compact = false; });
      const Frame on = renderSsr(ctx, s, cam, hiz, Preset::Balanced, 161, 91);
      size_t traced = 0;
      for (size_t i = 0; i < off.reflectionHits.pixels.size(); i += 3)
        traced += off.reflectionHits.pixels[i + 2] > 0.0f;
      std::printf("%zu pixels marched\n", traced);
      EXPECT_GT(traced, 100u);
      EXPECT_EQ(on.reflectionHits.pixels, off.reflectionHits.pixels);
      EXPECT_EQ(on.find(Aov::Reflection)->pixels, off.find(Aov::Reflection)->pixels);
      EXPECT_EQ(on.beauty.pixels, off.beauty.pixels);
    }
  }
  // Looking up at the sky: the mirror is in the scene (reflections are planned) but no pixel
  // is listed.
  const Frame sky = renderSsr(ctx, mirror, Camera::lookAt({0, 1, 4}, {0, 30, 4.1f}), true);
  for (float v : sky.find(Aov::Reflection)->pixels) ASSERT_EQ(v, 0.0f);
}

// One fetch per Hi-Z iteration (SsrSettings::fullResPyramid: the closest chain's mip 0 is a
// copy of the depth buffer, and the pyramid's levels sit one mip up) traces exactly what the
// march over the depth buffer and the half-size chain traces: the same hits, iterations,
// reflections and beauty, compacted and per-pixel, on the mirror floor and the courtyard at
// an odd size. On the courtyard the culling (16 px tiles, local lights) and half-resolution
// SSAO read the shifted chain from its second mip: their AO and beauty must not move either.
TEST_F(GpuTest, SsrFullResolutionPyramidTracesWhatTheDepthBufferTraces) {
  const Scene courtyard = Scene::demo("courtyard");
  const Scene mirror = mirrorFloorAndBox();
  const std::pair<const Scene*, Camera> cases[] = {
      {&mirror, Camera::lookAt({0, 1, 4}, {0, 0.3f, 0})},
      {&courtyard, courtyard.cameras.at(0)}};
  for (const auto& [scene, cam] : cases) {
    for (const bool compact : {true, false}) {
      SCOPED_TRACE(std::string(scene == &courtyard ? "courtyard" : "mirror floor") +
                   (compact ? ", compacted" : ", per pixel"));
      auto render = [&](bool fullRes) {
        Settings st;
        st.width = 161;
        st.height = 91;
        applyPreset(st, Preset::Balanced);
        st.ssr.compact = compact;
        st.ssr.fullResPyramid = fullRes;
        st.ssr.readHits = true;
        st.ssao.resolution = SsaoResolution::Half;
        st.aovs = AovSet::all();
        Renderer r(ctx, st);
        Frame f = r.render(*scene, cam);
        EXPECT_EQ(r.plan().pyramidFullRes, fullRes);
        return f;
      };
      const Frame off = render(false);
      const Frame on = render(true);
      size_t traced = 0, hit = 0;
      for (size_t i = 0; i < off.reflectionHits.pixels.size(); i += 3) {
        traced += off.reflectionHits.pixels[i + 2] > 0.0f;
        hit += off.reflectionHits.pixels[i] >= 0.0f;
      }
      std::printf("%zu pixels marched, %zu hits\n", traced, hit);
      EXPECT_GT(traced, 100u);
      EXPECT_GT(hit, 50u);
      EXPECT_EQ(on.reflectionHits.pixels, off.reflectionHits.pixels);
      EXPECT_EQ(on.find(Aov::Reflection)->pixels, off.find(Aov::Reflection)->pixels);
      EXPECT_EQ(on.find(Aov::Ao)->pixels, off.find(Aov::Ao)->pixels);
      EXPECT_EQ(on.beauty.pixels, off.beauty.pixels);
    }
  }
}

// Curved mirrors: a grid of chrome and diffuse spheres before a wall, reflecting each other.
// A ray leaving a sphere skims its neighbours: it passes close behind the centre depths of
// pixels whose surface it crosses only further on, and, past the first surface it crosses,
// it meets others with smaller depth errors. The hit is the first crossing, where the ray
// meets that pixel's tangent plane (ssr.comp). Thickness 0.05 (a tenth of a radius).
// Measured: hi-z balanced recall 0.780, precision 0.973; the linear reference 0.845 / 0.975.
// The rule it replaced (the smallest depth error anywhere along the ray, no plane test) gave
// 0.773 / 0.947 and 0.707 / 0.810, and fails here.
TEST_F(GpuTest, SsrHitsOnCurvedSurfacesLieWhereTheReferenceSeesThem) {
  Scene s;
  s.name = "spheres";
  s.materials = {gloam::test::mirrorMaterial(), gloam::test::diffuse({0.8f, 0.4f, 0.2f, 1.0f}),
                 gloam::test::diffuse({0.3f, 0.6f, 0.9f, 1.0f})};
  for (int y = -1; y <= 1; ++y)
    for (int x = -2; x <= 2; ++x)
      gloam::test::addSphere(s, {1.05f * float(x), 1.05f * float(y), 0.0f}, 0.5f,
                             (x + y) & 1 ? 0u : 1u);
  addQuad(s, {-50, -50, -1.0f}, {100, 0, 0}, {0, 100, 0}, 2);  // a wall behind, faces +Z
  s.lights.push_back(gloam::test::mirrorSceneSun());
  const Camera c = Camera::lookAt({0.4f, 0.3f, 5.0f}, {0.0f, 0.0f, 0.0f});
  Settings st;
  const reference::ReflectionTracer tracer(s);
  for (bool hiz : {true, false}) {
    Frame f = renderSsr(ctx, s, c, hiz, hiz ? Preset::Balanced : Preset::Reference, 320, 180,
                        [](SsrSettings& r) { r.thickness = 0.05f; });
    const reference::ReflectionReference ref =
        tracer.trace(c, *f.find(Aov::Depth), *f.find(Aov::Normal), *f.find(Aov::Roughness),
                     st.ssr.roughnessCutoff, packLights(s.lights, st.lightCutoff), {});
    const Score sc = score(f, ref);
    std::printf("chrome spheres, %s: %zu visible reference hits, %zu SSR hits, recall %.3f, "
                "precision %.3f\n",
                hiz ? "hi-z balanced" : "linear reference", sc.visible, sc.ssrHits, sc.recall(),
                sc.precision());
    EXPECT_GT(sc.visible, 2000u);
    EXPECT_GE(sc.precision(), 0.96) << (hiz ? "hi-z" : "linear");
    EXPECT_GE(sc.recall(), hiz ? 0.75 : 0.8) << (hiz ? "hi-z" : "linear");
  }
}
