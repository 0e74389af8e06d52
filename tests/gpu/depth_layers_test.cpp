// The second depth layer (Settings::depthLayers = 2, DepthBackPass): against the Embree
// references, on a thin column in front of a wall (SSAO: no dark halo on the wall beside the
// column's silhouette) and a thin bar in front of a box (SSR: rays that pass behind the bar on
// screen go on and find the box). Each test also renders one layer, which must fail the same
// bound, so the bound can fail. Plus the layer's own contents (through its debug view) and the
// extremes.
#include <cmath>
#include "gloam/exr.hpp"

#include "frame/lights.h"
#include "gpu_fixture.h"
#include "reference/ao_metrics.h"
#include "reference/ao_reference.h"
#include "reference/reflection_reference.h"

using namespace gloam;
using gloam::test::addBox;
using gloam::test::addQuad;
using gloam::test::diffuse;
using gloam::test::GpuTest;

namespace {

constexpr uint32_t kW = 160, kH = 90;

// A wall at z = -3 facing the camera and a 15 cm wide, 10 cm deep column 30 cm in front of
// it: its front is within the AO range (0.5) of the wall, so with one layer the column darkens
// the wall beside it as if it reached back to the wall; the ray-traced AO there is only
// lightly occluded (the column is thin and 30 cm away).
Scene columnBeforeWall() {
  Scene s;
  s.name = "column";
  s.materials = {diffuse({0.8f, 0.8f, 0.8f, 1.0f})};
  addQuad(s, {-20, -20, -3}, {40, 0, 0}, {0, 40, 0}, 0);
  addBox(s, {-0.075f, -20.0f, -2.7f}, {0.075f, 20.0f, -2.6f}, 0);
  return s;
}
Camera columnCamera() {
  return Camera::lookAt({0.0f, 0.0f, -1.0f}, {0.0f, 0.0f, -3.0f});
}

Frame renderColumn(const std::shared_ptr<Context>& ctx, const Scene& s, uint32_t layers,
                   View view = View::Beauty) {
  Settings st;
  st.width = kW;
  st.height = kH;
  applyPreset(st, Preset::Quality);
  st.ssao.radius = st.ssao.range = 0.5f;
  st.ssr.enabled = false;
  st.depthLayers = layers;
  st.view = view;
  st.aovs = AovSet::all();
  return Renderer(ctx, st).render(s, columnCamera());
}

struct ColumnError {
  double halo = 0, band = 0, overall = 0;
  size_t bandPixels = 0;
};

// haloMae (ao_metrics: within 2 px of a depth discontinuity), and the MAE over the wall's
// pixels within the AO radius on screen (26 px at the wall's distance) of the column.
ColumnError columnError(const Frame& f, const ImageData& ref) {
  const ImageData& ao = *f.find(Aov::Ao);
  const ImageData& depth = *f.find(Aov::Depth);
  const reference::AoError e = reference::aoError(ao, ref, depth);
  ColumnError c;
  c.halo = e.haloMae;
  c.overall = e.mae;
  double sum = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      if (!(depth.at(x, y, 0) > 1.9f)) continue;  // the wall at 2 (the column's front: 1.6)
      bool near = false;
      for (int dx = -26; dx <= 26 && !near; ++dx) {
        const int nx = int(x) + dx;
        near = nx >= 0 && nx < int(kW) && depth.at(uint32_t(nx), y, 0) < 1.9f;
      }
      if (!near) continue;
      sum += std::abs(ao.at(x, y, 0) - ref.at(x, y, 0));
      ++c.bandPixels;
    }
  c.band = c.bandPixels ? sum / double(c.bandPixels) : 0.0;
  return c;
}

}  // namespace

// Bounds: with two layers the wall's AO beside the column is within 0.05 MAE of the
// ray-traced reference (256 rays) in the band and in the halo (measured 0.030 and 0.028); one
// layer is measured at 0.091 and 0.121 (the dark halo), so each bound fails without the layer.
TEST_F(GpuTest, TwoDepthLayersRemoveTheHaloOfAThinColumnOnTheWallBehindIt) {
  const Scene s = columnBeforeWall();
  const Frame one = renderColumn(ctx, s, 1);
  const Frame two = renderColumn(ctx, s, 2);
  // The G-buffer is the same: only the AO changes.
  EXPECT_EQ(one.find(Aov::Depth)->pixels, two.find(Aov::Depth)->pixels);
  const ImageData ref = reference::AoReference(s).aoImage(columnCamera(), *one.find(Aov::Depth),
                                                          *one.find(Aov::Normal), 0.5f, 256);
  const ColumnError e1 = columnError(one, ref), e2 = columnError(two, ref);
  // The three AO images, for looking at (docs/ssao.md, "Second depth layer").
  ImageData a1 = *one.find(Aov::Ao), a2 = *two.find(Aov::Ao);
  a1.layer = "ao_one_layer";
  a2.layer = "ao_two_layers";
  writeExr(test::outputPath("depth_layers_column.exr"), {&a1, &a2, &ref});
  std::printf(
      "column: AO MAE vs ray-traced, one layer / two: halo %.4f / %.4f, band (%zu px) %.4f / "
      "%.4f, overall %.4f / %.4f\n",
      e1.halo, e2.halo, e1.bandPixels, e1.band, e2.band, e1.overall, e2.overall);
  ASSERT_GT(e1.bandPixels, 500u);
  EXPECT_LE(e2.band, 0.05);
  EXPECT_LE(e2.halo, 0.05);
  EXPECT_GT(e1.band, 0.05) << "one layer must show the halo, or the bound cannot fail";
  EXPECT_GT(e1.halo, 0.05) << "one layer must show the halo, or the bound cannot fail";
  EXPECT_LT(e2.overall, e1.overall);
}

namespace {

// The mirror floor under a box of ssr_test.cpp, with a closed bar 4 cm high and 4 cm deep
// between the camera and the box: on screen the rays the floor sends to the box pass behind
// the bar, far more than `thickness` behind its front face.
Scene mirrorFloorBoxAndBar() {
  Scene s;
  s.name = "mirror_bar";
  s.materials = {gloam::test::mirrorMaterial(), diffuse({0.9f, 0.3f, 0.1f, 1.0f}),
                 diffuse({0.1f, 0.9f, 0.1f, 1.0f})};
  addQuad(s, {-50, 0, 50}, {100, 0, 0}, {0, 0, -100}, 0);  // floor y = 0, faces +Y
  addBox(s, {-0.5f, 0.5f, -0.5f}, {0.5f, 1.5f, 0.5f}, 1);
  addBox(s, {-2.0f, 0.46f, 1.56f}, {2.0f, 0.50f, 1.60f}, 2);  // the bar, green
  s.lights.push_back(gloam::test::mirrorSceneSun());
  return s;
}

Frame renderMirror(const std::shared_ptr<Context>& ctx, const Scene& s, const Camera& c,
                   uint32_t layers, bool hiz) {
  Settings st;
  st.width = kW;
  st.height = kH;
  applyPreset(st, hiz ? Preset::Quality : Preset::Reference);
  st.ssr.hiz = hiz;
  st.ssr.readHits = true;
  st.ssao.enabled = false;
  st.depthLayers = layers;
  st.aovs = AovSet::all();
  return Renderer(ctx, st).render(s, c);
}

}  // namespace

// Scored against the Embree reflection reference on the rays whose true hit is a visible
// point of the box and whose screen path crosses the bar more than `thickness` behind it (as
// in SsrStopsAtAThinOccluderAndRecoveryPassesIt). Bounds, from that test: one layer finds at
// most 10 % of them (the bar stops the ray), two layers at least 80 % (what recovery finds),
// for both Hi-Z and the linear reference; and no more false hits over the image than one layer.
TEST_F(GpuTest, TwoDepthLayersLetAReflectionRayPassBehindAThinBar) {
  const Scene s = mirrorFloorBoxAndBar();
  const Camera c = Camera::lookAt({0, 1, 4}, {0, 0.3f, 0});
  const Settings defaults;
  const reference::ReflectionTracer tracer(s);
  for (bool hiz : {true, false}) {
    const Frame one = renderMirror(ctx, s, c, 1, hiz);
    const Frame two = renderMirror(ctx, s, c, 2, hiz);
    const ImageData& depth = *one.find(Aov::Depth);
    const reference::ReflectionReference ref =
        tracer.trace(c, depth, *one.find(Aov::Normal), *one.find(Aov::Roughness),
                     defaults.ssr.roughnessCutoff, packLights(s.lights, defaults.lightCutoff), {});
    const ImageData& albedo = *one.find(Aov::Albedo);
    const auto isBar = [&](uint32_t x, uint32_t y) {
      return albedo.at(x, y, 1) > 0.5f && albedo.at(x, y, 0) < 0.3f;
    };
    const auto foundAt = [](const Frame& f, size_t i, glm::vec2 to) {
      const glm::vec2 hit(f.reflectionHits.pixels[i * 3], f.reflectionHits.pixels[i * 3 + 1]);
      return hit.x >= 0.0f && glm::length(hit - to) <= 2.0f;
    };
    size_t crossing = 0, found1 = 0, found2 = 0, false1 = 0, false2 = 0;
    for (size_t i = 0; i < ref.cls.size(); ++i) {
      const bool visible = ref.cls[i] == reference::ReflectionClass::VisibleHit;
      // A false hit: SSR reports one where the reference's is hidden or elsewhere.
      const auto isFalse = [&](const Frame& f) {
        const glm::vec2 h(f.reflectionHits.pixels[i * 3], f.reflectionHits.pixels[i * 3 + 1]);
        return h.x >= 0.0f && !(visible && glm::length(h - ref.hitPixel[i]) <= 2.0f);
      };
      false1 += isFalse(one);
      false2 += isFalse(two);
      if (!visible) continue;
      const glm::vec2 from(float(i % kW) + 0.5f, float(i / kW) + 0.5f), to = ref.hitPixel[i];
      if (isBar(uint32_t(to.x), uint32_t(to.y))) continue;  // rays that hit the bar itself
      if (!gloam::test::rayPassesBehind(depth, from, to, defaults.ssr.thickness, isBar)) continue;
      ++crossing;
      found1 += foundAt(one, i, to);
      found2 += foundAt(two, i, to);
    }
    std::printf(
        "%s: %zu true visible hits behind the bar on screen; found with one layer %zu, with "
        "two %zu; false hits over the image, one layer %zu, two %zu\n",
        hiz ? "hi-z quality" : "linear reference", crossing, found1, found2, false1, false2);
    ASSERT_GT(crossing, 30u);
    EXPECT_LE(double(found1), 0.1 * double(crossing)) << "one layer: the bar must stop the ray";
    EXPECT_GE(double(found2), 0.8 * double(crossing)) << "two layers: the ray passes the bar";
    // The layer adds no false hit. (Both keep some: the true hit of the rays just below the
    // bar is its underside, hidden from the camera; SSR takes its front face.)
    EXPECT_LE(false2, false1);
  }
}

// The layer itself, through its debug view (docs/viewer.md): on the column it is the depth
// view's mapping of the column's back face (farther, so darker than the depth view there, at
// 95 % of its pixels: near its edges the back face is a side face, a grey level away); the
// wall, a single quad, has no back face behind it (black); a double-sided quad is its own
// second layer (blue: thickness unknown).
TEST_F(GpuTest, TheSecondLayerHoldsTheNearestBackFaceBehindEachPixel) {
  Scene s = columnBeforeWall();
  Material two = diffuse({0.5f, 0.5f, 0.5f, 1.0f});
  two.doubleSided = true;
  s.materials.push_back(two);
  addQuad(s, {0.5f, -0.3f, -2.5f}, {0.3f, 0, 0}, {0, 0.3f, 0}, 1);  // right of the column
  const Frame depthView = renderColumn(ctx, s, 2, View::Depth);
  const Frame backView = renderColumn(ctx, s, 2, View::DepthBack);
  const ImageData& depth = *backView.find(Aov::Depth);
  size_t column = 0, darker = 0, wall = 0, black = 0, quad = 0, blue = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const size_t i = (size_t(y) * kW + x) * 4;
      const uint8_t* b = &backView.ldrRgba8[i];
      const uint8_t* d = &depthView.ldrRgba8[i];
      const float z = depth.at(x, y, 0);
      if (std::abs(z - 1.5f) < 0.01f) {  // the double-sided quad, facing the camera
        ++quad;
        blue += b[0] == 0 && b[1] == 0 && b[2] > 100;
      } else if (z > 1.55f && z < 1.65f) {  // the column's front face (1.6)
        ++column;
        darker += b[2] < d[2] && b[0] == b[2] && b[2] > 0;
      } else if (z > 1.99f) {
        ++wall;
        black += b[0] == 0 && b[1] == 0 && b[2] == 0;
      }
    }
  std::printf("column %zu px (%zu darker), wall %zu px (%zu black), quad %zu px (%zu blue)\n",
              column, darker, wall, black, quad, blue);
  ASSERT_GT(column, 500u);
  ASSERT_GT(wall, 2000u);
  ASSERT_GT(quad, 50u);
  // Near the column's edges the back face is its side, within a grey level of the front.
  EXPECT_GE(double(darker), 0.95 * double(column));
  EXPECT_EQ(black, wall);
  EXPECT_EQ(blue, quad);
}

// 1x1, 2x1 and odd sizes with SSAO and SSR on the second layer: finite AO in [0, 1] and finite
// reflections (validation, which fails any GPU test, stays clean).
TEST_F(GpuTest, TwoDepthLayersStayFiniteAtTinyAndOddSizes) {
  const Scene s = mirrorFloorBoxAndBar();
  const Camera c = Camera::lookAt({0, 1, 4}, {0, 0.3f, 0});
  for (auto [w, h] : {std::pair{1u, 1u}, {2u, 1u}, {17u, 9u}, {33u, 19u}}) {
    Settings st;
    st.width = w;
    st.height = h;
    st.depthLayers = 2;
    st.aovs = AovSet::all();
    Renderer r(ctx, st);
    const Frame f = r.render(s, c);
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    EXPECT_TRUE(r.plan().has(PassId::DepthBack));
    for (float v : f.find(Aov::Ao)->pixels) {
      EXPECT_TRUE(v >= 0.0f && v <= 1.0f) << v;
    }
    for (float v : f.find(Aov::Reflection)->pixels) EXPECT_TRUE(std::isfinite(v));
    for (float v : f.beauty.pixels) EXPECT_TRUE(std::isfinite(v));
  }
}
