// Shadow maps against analytic visibility: a box and a thin wall on a plane under a
// directional or spot light (the outline where the light's projection of the occluder puts
// it, within a stated number of pixels), no acne on a lit plane from 0 to 85 degrees, and the
// extremes (no shadowed light, K of N spots, a light along the view, near 1e-3 / far 1e5).
// Each shadowed pixel is found by the ratio of the shadowed to the unshadowed beauty, so the
// light's falloff and the BRDF cancel out.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "gpu_fixture.h"
#include "reference/shadow_metrics.h"
#include "reference/shadow_reference.h"
#include "scene/mesh_builders.h"

using namespace gloam;
using gloam::test::GpuTest;

namespace {

constexpr uint32_t kW = 320, kH = 180;

struct Box {
  glm::vec3 lo, hi;
};

Scene groundScene(const std::vector<Box>& boxes) {
  Scene s;
  s.name = "shadow_ground";
  Material m;
  m.metallic = 0.0f;
  m.roughness = 1.0f;
  m.baseColorFactor = glm::vec4(0.8f, 0.8f, 0.8f, 1.0f);
  s.materials.push_back(m);
  gloam::test::addQuad(s, {-12, 0, 12}, {24, 0, 0}, {0, 0, -24}, 0);  // y = 0, facing +y
  for (const Box& b : boxes) {
    Mesh mesh;
    mesh.name = "box" + std::to_string(s.meshes.size());
    scene::addBox(mesh, 0.5f * (b.lo + b.hi), 0.5f * (b.hi - b.lo));
    s.meshes.push_back(mesh);
    s.draws.push_back({uint32_t(s.meshes.size() - 1), 0, glm::mat4(1.0f)});
  }
  return s;
}

Settings shadowSettings(bool shadows, uint32_t w = kW, uint32_t h = kH) {
  Settings s;
  s.width = w, s.height = h;
  s.ssao.enabled = false;
  s.ssr.enabled = false;
  s.ambientSky[0] = s.ambientSky[1] = s.ambientSky[2] = 0.0f;
  s.ambientGround[0] = s.ambientGround[1] = s.ambientGround[2] = 0.0f;
  s.shadows.enabled = shadows;
  // The bounds in this file were measured with 3 cascades and PCF 2 (balanced before the
  // presets were chosen from the sweep, docs/shadows.md). Balanced's PCF 1 measures lower
  // MAEs here (sun 0.0006, spot 0.0010, point 0.0000) but lets 4 acne pixels of 36,023
  // through on the spot case and one stray pixel 5.8 px off the spot's analytic outline.
  s.shadows.cascades = 3;
  s.shadows.pcf = 2;
  return s;
}

// Slab test: the ray o + t d (t > eps) hits the box before tMax.
bool rayHitsBox(glm::vec3 o, glm::vec3 d, const Box& b, float tMax) {
  float t0 = 1e-4f, t1 = tMax;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12f) {
      if (o[a] < b.lo[a] || o[a] > b.hi[a]) return false;
      continue;
    }
    float ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// Per pixel: -1 not the ground plane (sky, an occluder, outside the light), 0 lit, 1 shadowed.
struct Masks {
  std::vector<int> analytic, rendered;
};

Masks shadowMasks(const std::shared_ptr<Context>& ctx, const Scene& scene, const Camera& cam,
                  const std::vector<Box>& boxes, const Light& light, const Settings& on) {
  Settings off = on;
  off.shadows.enabled = false;
  const Frame lit = Renderer(ctx, off).render(scene, cam);
  const Frame sh = Renderer(ctx, on).render(scene, cam);
  const float aspect = float(on.width) / float(on.height);
  const glm::mat4 inv = glm::inverse(cam.projection(aspect) * cam.view());
  const glm::vec3 eye(cam.world[3]);
  Masks m;
  m.analytic.assign(size_t(on.width) * on.height, -1);
  m.rendered = m.analytic;
  for (uint32_t y = 0; y < on.height; ++y)
    for (uint32_t x = 0; x < on.width; ++x) {
      const size_t i = size_t(y) * on.width + x;
      const glm::vec2 ndc((x + 0.5f) / on.width * 2.0f - 1.0f,
                          (y + 0.5f) / on.height * 2.0f - 1.0f);
      glm::vec4 far = inv * glm::vec4(ndc, 0.5f, 1.0f);
      const glm::vec3 dir = glm::normalize(glm::vec3(far) / far.w - eye);
      if (!(dir.y < 0.0f)) continue;
      const float t = -eye.y / dir.y;
      const glm::vec3 p = eye + dir * t;
      bool hidden = false;
      for (const Box& b : boxes) hidden = hidden || rayHitsBox(eye, dir, b, t * 0.9999f);
      if (hidden || std::abs(p.x) > 11.5f || std::abs(p.z) > 11.5f) continue;
      const float base = lit.beauty.pixels[i * 4 + 1];
      if (!(base > 1e-4f)) continue;  // outside a spot light's cone or range
      glm::vec3 toLight;
      float tLight = 1e30f;
      if (light.type == LightType::Directional) {
        toLight = -glm::normalize(light.direction);
      } else {
        toLight = light.position - p;
        tLight = glm::length(toLight);
        toLight /= tLight;
      }
      bool occluded = false;
      for (const Box& b : boxes) occluded = occluded || rayHitsBox(p, toLight, b, tLight);
      m.analytic[i] = occluded ? 1 : 0;
      m.rendered[i] = sh.beauty.pixels[i * 4 + 1] < 0.5f * base ? 1 : 0;
    }
  return m;
}

// The largest distance (pixels) from a pixel whose rendered visibility is wrong to the nearest
// pixel of another analytic state (the true outline, or where the occluder meets the ground
// in the image); counts the wrong pixels.
float outlineError(const Masks& m, uint32_t w, uint32_t h, uint32_t* wrong) {
  float worst = 0.0f;
  *wrong = 0;
  constexpr int kSearch = 24;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      const size_t i = size_t(y) * w + x;
      if (m.analytic[i] < 0 || m.analytic[i] == m.rendered[i]) continue;
      ++*wrong;
      float best = float(kSearch + 1);
      for (int dy = -kSearch; dy <= kSearch; ++dy)
        for (int dx = -kSearch; dx <= kSearch; ++dx) {
          const int xx = int(x) + dx, yy = int(y) + dy;
          if (xx < 0 || yy < 0 || xx >= int(w) || yy >= int(h)) continue;
          const int a = m.analytic[size_t(yy) * w + size_t(xx)];
          if (a != m.analytic[i]) best = std::min(best, std::hypot(float(dx), float(dy)));
        }
      worst = std::max(worst, best);
    }
  return worst;
}

size_t count(const std::vector<int>& v, int value) {
  return size_t(std::count(v.begin(), v.end(), value));
}

Light sun(float elevationDeg) {
  Light l;
  l.type = LightType::Directional;
  const float e = glm::radians(elevationDeg);
  l.direction = glm::vec3(std::cos(e), -std::sin(e), 0.3f * std::cos(e));  // mostly towards +x
  l.intensity = 2.0f;
  return l;
}

// Above the ground, looking down at the occluders' side where their shadows fall.
Camera overhead() {
  return Camera::lookAt({1.5f, 11.0f, 7.0f}, {1.5f, 0.0f, 0.0f}, {0, 1, 0}, 0.8f, 0.05f, 0.0f);
}

// A local light's shadow outline against the analytic one: at most `bound` pixels off.
void expectLocalLightOutline(const std::shared_ptr<Context>& ctx, const std::vector<Box>& boxes,
                             const Light& light, const char* label, float bound) {
  Scene scene = groundScene(boxes);
  scene.lights = {light};
  const Masks m = shadowMasks(ctx, scene, overhead(), boxes, light, shadowSettings(true));
  uint32_t wrong = 0;
  const float err = outlineError(m, kW, kH, &wrong);
  std::printf("%s: %zu shadowed pixels (analytic), %u wrong, outline error %.1f px\n", label,
              count(m.analytic, 1), wrong, double(err));
  ASSERT_GT(count(m.analytic, 1), 50u);
  EXPECT_LE(err, bound);
}

Light spotLight() {
  Light spot;
  spot.type = LightType::Spot;
  spot.position = {-3.0f, 3.0f, 0.0f};
  spot.direction = glm::normalize(glm::vec3(1.0f, -0.8f, 0.0f));
  spot.intensity = 60.0f;
  spot.innerConeAngle = 0.6f;
  spot.outerConeAngle = 0.9f;
  spot.range = 20.0f;
  return spot;
}

Light pointLight() {
  Light point;
  point.position = {-3.0f, 3.0f, 0.0f};
  point.intensity = 60.0f;
  point.range = 20.0f;
  return point;
}

}  // namespace

// The box's shadow outline is where the analytic projection puts it, from steep to grazing
// light. Bound: 2 px at 20 degrees and above, 4 px at 10 degrees (the normal offset moves a
// grazing outline by about its offset / tan(elevation)). Measured with the default biases:
// 1, 1, 1.4 and 2.8 px at 60, 35, 20 and 10 degrees.
TEST_F(GpuTest, BoxShadowOutlineMatchesTheAnalyticProjection) {
  const std::vector<Box> boxes = {{{-3.0f, 0.0f, -0.5f}, {-2.0f, 1.0f, 0.5f}}};
  Scene scene = groundScene(boxes);
  const Camera cam = overhead();
  for (const float elevation : {60.0f, 35.0f, 20.0f, 10.0f}) {
    SCOPED_TRACE("elevation " + std::to_string(elevation));
    scene.lights = {sun(elevation)};
    const Masks m = shadowMasks(ctx, scene, cam, boxes, scene.lights[0], shadowSettings(true));
    uint32_t wrong = 0;
    const float err = outlineError(m, kW, kH, &wrong);
    std::printf(
        "elevation %4.0f: %zu shadowed pixels (analytic), %u wrong, outline error %.1f px\n",
        double(elevation), count(m.analytic, 1), wrong, double(err));
    ASSERT_GT(count(m.analytic, 1), 50u);  // the shadow is in view
    EXPECT_LE(err, elevation >= 20.0f ? 2.0f : 4.0f);
  }
}

// A spot light's shadow of a box (its map is perspective), and a point light's cube of maps
// from the same place, in all directions (a second box on the far side).
TEST_F(GpuTest, SpotShadowOutlineMatchesTheAnalyticProjection) {
  expectLocalLightOutline(ctx, {{{-1.0f, 0.0f, -0.5f}, {0.0f, 1.0f, 0.5f}}}, spotLight(), "spot",
                          2.0f);
}

TEST_F(GpuTest, PointShadowOutlineMatchesTheAnalyticProjection) {
  expectLocalLightOutline(
      ctx, {{{-1.0f, 0.0f, -0.5f}, {0.0f, 1.0f, 0.5f}}, {{-5.5f, 0.0f, 1.0f}, {-4.5f, 0.6f, 2.0f}}},
      pointLight(), "point", 2.0f);
}

// The frame's shadow AOV against the Embree visibility of the lights it shadowed (traced
// from the frame's own depth and normals); `shadowed` gets the reference's shadowed pixels.
reference::ShadowError shadowAgainstReference(const Scene& scene, const Camera& cam,
                                              const Settings& st, const Frame& f,
                                              size_t* shadowed) {
  PackedLights packed = packLights(scene.lights, st.lightCutoff);
  reference::markShadowedLights(packed, scene.lights, f.stats.shadowedLights);
  const reference::ShadowVisibility ref =
      reference::ShadowTracer(scene).image(cam, *f.find(Aov::Depth), *f.find(Aov::Normal), packed);
  *shadowed = 0;
  for (size_t i = 0; i < ref.measured.size(); ++i)
    *shadowed += ref.measured[i] && ref.visibility.pixels[i] < 0.5f;
  return reference::shadowError(*f.find(Aov::Shadow), ref);
}

// The `shadow` AOV against the ray-traced visibility (reference::ShadowTracer, one shadow ray
// per shadowed light per pixel from the frame's own depth and normals) on the box on the
// plane, under the sun, a spot and a point light (balanced: 1024^2 maps, PCF 2). Bound: MAE
// <= 0.005 over the pixels a shadowed light reaches, wrong pixels (|engine - ref| > 0.5) at
// most 6 % of the reference's shadowed pixels, none of them acne. Measured: MAE 0.0009,
// 0.0013, 0.0001 and 22, 0, 0 wrong pixels (all at edges) of 742, 547, 818 shadowed. The AOV
// is 1 on the sky.
TEST_F(GpuTest, ShadowAovMatchesTheRayTracedReference) {
  const std::vector<Box> boxes = {{{-1.0f, 0.0f, -0.5f}, {0.0f, 1.0f, 0.5f}},
                                  {{-5.5f, 0.0f, 1.0f}, {-4.5f, 0.6f, 2.0f}}};
  Scene scene = groundScene(boxes);
  const Camera cam = overhead();
  const std::pair<const char*, Light> cases[] = {
      {"sun", sun(35.0f)}, {"spot", spotLight()}, {"point", pointLight()}};
  for (const auto& [label, light] : cases) {
    SCOPED_TRACE(label);
    scene.lights = {light};
    Settings st = shadowSettings(true);
    st.aovs = AovSet::of({Aov::Beauty, Aov::Shadow, Aov::Depth, Aov::Normal});
    const Frame f = Renderer(ctx, st).render(scene, cam);
    ASSERT_NE(f.find(Aov::Shadow), nullptr);
    ASSERT_EQ(f.stats.shadowedLights, std::vector<uint32_t>{0});
    size_t shadowed = 0;
    const reference::ShadowError e = shadowAgainstReference(scene, cam, st, f, &shadowed);
    std::printf(
        "%s: %zu measured, %zu shadowed (reference); MAE %.4f, wrong %.4f (peter-panning "
        "%.4f, edge %.4f, acne %.4f, missed %.4f)\n",
        label, e.pixels, shadowed, e.mae, e.wrong, e.peterPanning, e.edge, e.acne, e.missed);
    ASSERT_GT(e.pixels, size_t(kW) * kH / 4);
    ASSERT_GT(shadowed, 200u);
    EXPECT_LE(e.mae, 0.005);
    EXPECT_LE(e.wrong * double(e.pixels), 0.06 * double(shadowed));
    EXPECT_EQ(e.acne, 0.0);
    const ImageData& depth = *f.find(Aov::Depth);
    for (size_t i = 0; i < depth.pixels.size(); ++i)
      if (!(depth.pixels[i] > 0.0f)) {
        ASSERT_EQ(f.find(Aov::Shadow)->pixels[i], 1.0f);
      }
  }
}

// On a shared glTF scene: LightsPunctualLamp (five point lights; the brightest gets a cube),
// then the same lamp with that light made a spot aimed at the model (no shared scene has a
// spot light). The AOV against the Embree reference of the same shadowed light, 320x180.
// Bound: MAE <= 0.02, at most 1.2 % of the measured pixels wrong, at most 0.1 % acne.
// Measured: MAE 0.0134, 0.69 % wrong (of 2335 pixels, 32 shadowed; mostly peter-panning at
// the base's small overhangs), acne 0. The lamp's glass shade transmits (docs/transmission.md)
// and casts no shadow, in the engine and the reference alike: with it opaque there were 128
// shadowed pixels. Without the reference's shadow-terminator origin its own lines along the
// stem's terminator made the MAE 0.024.
TEST_F(GpuTest, SharedSceneShadowsMatchTheRayTracedReference) {
  const std::string file =
      gloam::test::sharedDir() + "/assets/gltf/LightsPunctualLamp/glTF/LightsPunctualLamp.gltf";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no shared scene " << file;
  Scene lamp = Scene::loadGltf(file);
  const Camera cam = lamp.cameras.empty() ? lamp.defaultCamera() : lamp.cameras[0];
  for (const bool spot : {false, true}) {
    SCOPED_TRACE(spot ? "spot" : "point");
    Scene scene = lamp;
    Settings st = shadowSettings(true);
    st.aovs = AovSet::of({Aov::Beauty, Aov::Shadow, Aov::Depth, Aov::Normal});
    if (spot) {
      // The light the point run shadowed, made a spot cone aimed at the model's centre.
      const uint32_t k = Renderer(ctx, st).render(scene, cam).stats.shadowedLights.at(0);
      const Bounds b = scene.bounds();
      Light& l = scene.lights[k];
      l.type = LightType::Spot;
      l.direction = glm::normalize(0.5f * (b.min + b.max) - l.position);
      l.innerConeAngle = 0.4f;
      l.outerConeAngle = 0.8f;
    }
    const Frame f = Renderer(ctx, st).render(scene, cam);
    ASSERT_EQ(f.stats.shadowedLights.size(), 1u);
    size_t shadowed = 0;
    const reference::ShadowError e = shadowAgainstReference(scene, cam, st, f, &shadowed);
    std::printf(
        "lamp, %s light %u: %zu measured, %zu shadowed; MAE %.4f, wrong %.4f "
        "(peter-panning %.4f, edge %.4f, acne %.4f, missed %.4f)\n",
        spot ? "spot" : "point", f.stats.shadowedLights[0], e.pixels, shadowed, e.mae, e.wrong,
        e.peterPanning, e.edge, e.acne, e.missed);
    ASSERT_GT(e.pixels, 500u);
    ASSERT_GT(shadowed, 20u);
    EXPECT_LE(e.mae, 0.02);
    EXPECT_LE(e.wrong, 0.012);
    EXPECT_LE(e.acne, 0.001);
  }
}

// No acne: a plane with nothing above it is lit everywhere, for light from its normal to 85
// degrees off it; every ground pixel keeps at least 99 % of its unshadowed value. With the
// values this file's bounds were measured with (3 cascades, PCF 2) and with balanced's
// (2 cascades, PCF 1).
TEST_F(GpuTest, NoShadowAcneOnALitPlaneUpTo85Degrees) {
  Scene scene = groundScene({});
  const Camera cam = Camera::lookAt({0.0f, 3.0f, 9.0f}, {0.0f, 0.0f, -2.0f});
  for (const bool balanced : {false, true}) {
    SCOPED_TRACE(balanced ? "balanced (PCF 1, 2 cascades)" : "PCF 2, 3 cascades");
    const auto withShadows = [&](bool shadows) {
      Settings st = shadowSettings(shadows);
      if (balanced) st.shadows.pcf = 1, st.shadows.cascades = 2;
      return st;
    };
    for (const float fromNormal : {0.0f, 30.0f, 60.0f, 75.0f, 85.0f}) {
      SCOPED_TRACE("angle " + std::to_string(fromNormal));
      scene.lights = {sun(90.0f - fromNormal)};
      const Masks m = shadowMasks(ctx, scene, cam, {}, scene.lights[0], withShadows(true));
      EXPECT_EQ(count(m.rendered, 1), 0u);
      ASSERT_GT(count(m.rendered, 0), size_t(kW) * kH / 4);
    }
    // The stricter 99 % bound on the same frames, with and without contact shadows.
    for (const float fromNormal : {0.0f, 60.0f, 85.0f, -1.0f, -60.0f, -85.0f}) {
      scene.lights = {sun(90.0f - std::abs(fromNormal))};
      Settings on = withShadows(true), off = withShadows(false);
      if (fromNormal < 0.0f) on.shadows.contactSteps = 8;
      const Frame a = Renderer(ctx, on).render(scene, cam);
      const Frame b = Renderer(ctx, off).render(scene, cam);
      size_t dark = 0;
      for (size_t i = 0; i < a.beauty.pixels.size(); i += 4)
        dark += a.beauty.pixels[i + 1] < 0.99f * b.beauty.pixels[i + 1];
      EXPECT_EQ(dark, 0u) << "angle " << fromNormal;
    }
  }
}

// No light leaks through a 2 cm wall: the ground behind it is dark away from the outline.
TEST_F(GpuTest, NoLightLeakThroughAThinWall) {
  const std::vector<Box> boxes = {{{-0.01f, 0.0f, -3.0f}, {0.01f, 2.0f, 3.0f}}};
  Scene scene = groundScene(boxes);
  scene.lights = {sun(40.0f)};
  const Masks m = shadowMasks(ctx, scene, overhead(), boxes, scene.lights[0], shadowSettings(true));
  uint32_t wrong = 0;
  const float err = outlineError(m, kW, kH, &wrong);
  std::printf("thin wall: %zu shadowed pixels (analytic), %u wrong, outline error %.1f px\n",
              count(m.analytic, 1), wrong, double(err));
  ASSERT_GT(count(m.analytic, 1), 500u);
  EXPECT_LE(err, 2.0f);
}

// Contact shadows find the contact a coarse map misses: a 4 cm slab under a 64-texel map has
// fewer wrong pixels with an 8-step march than without, and never more than 2 px off.
TEST_F(GpuTest, ContactShadowsAddTheContactACoarseMapMisses) {
  const std::vector<Box> boxes = {{{-2.0f, 0.0f, -1.0f}, {0.0f, 0.04f, 1.0f}}};
  Scene scene = groundScene(boxes);
  scene.lights = {sun(25.0f)};
  const Camera cam = Camera::lookAt({0.5f, 3.0f, 3.0f}, {0.5f, 0.0f, 0.0f});
  Settings st = shadowSettings(true);
  st.shadows.mapSize = 64;
  st.shadows.cascades = 1;
  uint32_t wrongMaps = 0, wrongContact = 0;
  const Masks a = shadowMasks(ctx, scene, cam, boxes, scene.lights[0], st);
  const float errMaps = outlineError(a, kW, kH, &wrongMaps);
  st.shadows.contactSteps = 8;
  st.shadows.contactLength = 0.3f;
  st.shadows.contactThickness = 0.1f;
  const Masks b = shadowMasks(ctx, scene, cam, boxes, scene.lights[0], st);
  const float errContact = outlineError(b, kW, kH, &wrongContact);
  std::printf(
      "contact: %zu shadowed pixels, wrong %u (maps only, %.1f px) -> %u (contact, %.1f px)\n",
      count(a.analytic, 1), wrongMaps, double(errMaps), wrongContact, double(errContact));
  ASSERT_GT(count(a.analytic, 1), 100u);
  EXPECT_LT(wrongContact, wrongMaps);
}

// Extremes: shadows asked for but no light casts them (no pass, the same image); K of N spot
// lights (the notes say which); a light along the view with near 1e-3 / far 1e5: no NaN.
TEST_F(GpuTest, ShadowExtremes) {
  const std::vector<Box> boxes = {{{-1.0f, 0.0f, -1.0f}, {1.0f, 1.0f, 1.0f}}};
  Scene scene = groundScene(boxes);
  Light point;
  point.position = {2.0f, 3.0f, 0.0f};
  point.intensity = 30.0f;
  scene.lights = {point};
  const Camera cam = overhead();
  {
    Settings st = shadowSettings(true, 160, 90);
    st.shadows.localLights = 0;  // the point light may not have a map
    Renderer on(ctx, st);
    const Frame a = on.render(scene, cam);
    EXPECT_FALSE(on.plan().has(PassId::Shadows));
    const Frame b = Renderer(ctx, shadowSettings(false, 160, 90)).render(scene, cam);
    EXPECT_EQ(a.beauty.pixels, b.beauty.pixels);
  }
  {
    for (int i = 0; i < 3; ++i) {
      Light s;
      s.type = LightType::Spot;
      s.position = {-4.0f + 4.0f * i, 4.0f, 2.0f};
      s.direction = {0.0f, -1.0f, 0.0f};
      s.intensity = 20.0f * float(i + 1);
      scene.lights.push_back(s);
    }
    Settings st = shadowSettings(true, 160, 90);
    st.shadows.localLights = 2;
    Renderer r(ctx, st);
    const Frame f = r.render(scene, cam);
    EXPECT_EQ(r.plan().shadowLocalLights, 2u);
    size_t spotNotes = 0;
    for (const std::string& n : f.stats.notes) spotNotes += n.find("(spot,") != std::string::npos;
    EXPECT_EQ(spotNotes, 2u);
    for (float v : f.beauty.pixels) ASSERT_TRUE(std::isfinite(v));
  }
  {
    // Looking straight along the light, through near 1e-3 and far 1e5.
    scene.lights = {sun(90.0f)};
    scene.lights[0].direction = {0.0f, -1.0f, 0.0f};
    const Camera down =
        Camera::lookAt({0.0f, 20.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0, 0, -1}, 0.8f, 1e-3f, 1e5f);
    Settings st = shadowSettings(true, 160, 90);
    st.shadows.cascades = 4;
    const Frame f = Renderer(ctx, st).render(scene, down);
    size_t lit = 0;
    for (size_t i = 0; i < f.beauty.pixels.size(); ++i) {
      ASSERT_TRUE(std::isfinite(f.beauty.pixels[i]));
      lit += i % 4 == 1 && f.beauty.pixels[i] > 0.01f;
    }
    EXPECT_GT(lit, 0u);
  }
}

// Light::shadow (glTF extras {"gloam_shadow": true | false}): a light marked Always takes a
// map before a more important unmarked one, Never never gets one, and a scene whose every
// light is Never plans no shadow pass at all.
TEST_F(GpuTest, ShadowMarksChooseWhichLightsGetMaps) {
  Scene scene = groundScene({{{0, 0, 0}, {1, 1, 1}}});
  Light bright, dim, sun, moon;
  bright.type = dim.type = LightType::Spot;
  bright.position = {1, 6, 1};
  dim.position = {-2, 6, 1};
  bright.direction = dim.direction = {0, -1, 0};
  bright.intensity = 400.0f;
  dim.intensity = 20.0f;
  bright.outerConeAngle = dim.outerConeAngle = 0.8f;
  sun.type = moon.type = LightType::Directional;
  sun.direction = glm::normalize(glm::vec3(0.3f, -1.0f, 0.2f));
  moon.direction = glm::normalize(glm::vec3(-0.3f, -1.0f, 0.1f));
  sun.intensity = 3.0f;
  moon.intensity = 0.5f;
  scene.lights = {bright, dim, sun, moon};  // scene indices 0..3
  Settings st = shadowSettings(true, 160, 90);
  st.shadows.localLights = 1;
  const auto shadowed = [&](const Scene& s) {
    std::vector<uint32_t> v = Renderer(ctx, st).render(s, overhead()).stats.shadowedLights;
    std::sort(v.begin(), v.end());
    return v;
  };
  // Unmarked: the brighter spot and the brighter directional light.
  EXPECT_EQ(shadowed(scene), (std::vector<uint32_t>{0, 2}));
  // Marked: the dim spot and the moon take the maps; the bright spot is never shadowed.
  Scene marked = scene;
  marked.lights[1].shadow = marked.lights[3].shadow = Light::Shadow::Always;
  EXPECT_EQ(shadowed(marked), (std::vector<uint32_t>{1, 3}));
  marked.lights[1].shadow = Light::Shadow::Auto;
  marked.lights[0].shadow = marked.lights[2].shadow = Light::Shadow::Never;
  EXPECT_EQ(shadowed(marked), (std::vector<uint32_t>{1, 3}));
  // Every light Never: no maps, no shadow pass.
  for (Light& l : marked.lights) l.shadow = Light::Shadow::Never;
  const Frame none = Renderer(ctx, st).render(marked, overhead());
  EXPECT_TRUE(none.stats.shadowedLights.empty());
  bool planned = false;
  for (const std::string& p : none.stats.plannedPasses) planned |= p.rfind("shadows", 0) == 0;
  EXPECT_FALSE(planned) << "a frame whose lights cast no shadow should not build the pass";
}

// An alpha-masked caster casts only its opaque texels: a grille (a double-sided quad 1.5 above
// the plane, its texture four stripes of alpha 1 and four of alpha 0, cutoff 0.5) under the
// sun. The shadow AOV against the Embree visibility, whose rays alpha-test the same texels.
// Bound: MAE <= 0.005 over the pixels the sun reaches and wrong pixels at most 6 % of the
// reference's shadowed pixels (the stripes' edges), as ShadowAovMatchesTheRayTracedReference.
// Measured: MAE 0.0015, 23 wrong of 964 shadowed. With the grille cast as opaque (the shadow
// pass before its alpha-tested pipeline): MAE 0.0140 and 784 wrong, the open stripes' shadows.
TEST_F(GpuTest, MaskedCasterCastsOnlyItsOpaqueTexels) {
  Scene scene = groundScene({});
  Material grille;
  grille.metallic = 0.0f;
  grille.roughness = 1.0f;
  grille.alphaMode = AlphaMode::Mask;
  grille.alphaCutoff = 0.5f;
  grille.doubleSided = true;
  grille.baseColorTexture = 0;
  scene.materials.push_back(grille);
  Texture t;
  t.name = "stripes";
  t.width = 8;
  t.height = 1;
  t.magNearest = true;
  for (uint32_t x = 0; x < t.width; ++x)
    t.rgba.insert(t.rgba.end(), {200, 200, 200, uint8_t(x % 2 ? 0 : 255)});
  t.range.min[3] = 0;
  t.range.max[3] = 255;
  scene.textures.push_back(t);
  gloam::test::addQuad(scene, {-2.5f, 1.5f, 1.5f}, {3.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -3.0f}, 1);
  scene.lights = {sun(60.0f)};
  const Camera cam = overhead();
  Settings st = shadowSettings(true);
  st.aovs = AovSet::of({Aov::Beauty, Aov::Shadow, Aov::Depth, Aov::Normal});
  const Frame f = Renderer(ctx, st).render(scene, cam);
  ASSERT_NE(f.find(Aov::Shadow), nullptr);
  size_t shadowed = 0;
  const reference::ShadowError e = shadowAgainstReference(scene, cam, st, f, &shadowed);
  // The same grille solid: how many pixels its full shadow covers in the reference.
  Scene solid = scene;
  solid.materials[1].alphaMode = AlphaMode::Opaque;
  const Frame fs = Renderer(ctx, st).render(solid, cam);
  size_t solidShadowed = 0;
  shadowAgainstReference(solid, cam, st, fs, &solidShadowed);
  std::printf("masked grille: %zu measured, %zu shadowed (reference; %zu for a solid grille); "
              "MAE %.4f, wrong %.4f (edge %.4f, missed %.4f)\n",
              e.pixels, shadowed, solidShadowed, e.mae, e.wrong, e.edge, e.missed);
  ASSERT_GT(shadowed, 300u);
  ASSERT_GT(solidShadowed, shadowed * 5 / 4);  // the open stripes matter
  EXPECT_LE(e.mae, 0.005);
  EXPECT_LE(e.wrong * double(e.pixels), 0.06 * double(shadowed));
}

// Tiled shading with spot and point lights that have maps (ShadingPass::Settings::
// shadowedLocal): the tile lists skip those lights and run no shadow lookup, and a loop over
// GpuCamera::shadowedLocal adds them with their shadows. The deferred mode still looks up
// every light's maps in one loop over all lights, so it is the reference here: beauty and the
// shadow AOV must agree, with four local lights shadowed (the most the settings allow: spot
// and point, a cube each), the sun's cascades and contact shadows. A tile list that still
// added a shadowed light, or a shadowed light left out, would show (both are bright).
// Tolerance: the same terms summed in another order, relative 1e-5 for the beauty (HDR32);
// one fp16 step at 1 (2^-11) for the R16F shadow AOV (measured: 3.4e-7 and one step).
TEST_F(GpuTest, TiledShadowedLightsShadeAsEveryLightsLookup) {
  const Scene scene = Scene::demo("courtyard", DemoOptions{});  // the sun and 64 point lights
  const Camera cam = scene.cameras.at(0);
  Settings st;
  st.width = 160, st.height = 90;
  st.hdr32 = true;
  st.ssr.enabled = false;
  st.shadows.enabled = true;
  st.shadows.localLights = 4;
  st.shadows.contactSteps = 4;
  st.aovs = AovSet::of({Aov::Beauty, Aov::Shadow});
  Renderer tiledRenderer(ctx, st);
  const Frame tiled = tiledRenderer.render(scene, cam);
  Settings deferred = st;
  deferred.mode = LightingMode::Deferred;
  const Frame reference = Renderer(ctx, deferred).render(scene, cam);
  ASSERT_EQ(tiled.stats.shadowedLights.size(), 5u);  // the sun and four local lights
  ASSERT_TRUE(tiledRenderer.plan().tiledShading);
  double worst = 0.0, worstShadow = 0.0;
  size_t shadowedPixels = 0;
  for (size_t i = 0; i < tiled.beauty.pixels.size(); ++i) {
    const double a = tiled.beauty.pixels[i], b = reference.beauty.pixels[i];
    worst = std::max(worst, std::abs(a - b) / (std::abs(b) + 1e-6));
  }
  const ImageData& sa = *tiled.find(Aov::Shadow);
  const ImageData& sb = *reference.find(Aov::Shadow);
  for (size_t i = 0; i < sa.pixels.size(); ++i) {
    worstShadow = std::max(worstShadow, double(std::abs(sa.pixels[i] - sb.pixels[i])));
    if (sb.pixels[i] < 0.5f) ++shadowedPixels;
  }
  EXPECT_GT(shadowedPixels, 100u);  // the maps shadow something, or the check means little
  EXPECT_LT(worst, 1e-5);
  EXPECT_LE(worstShadow, 1.0 / 2048.0);
  std::printf("tiled vs deferred with 5 shadowed lights: worst relative difference %.3g "
              "(beauty), %.3g (shadow AOV), %zu pixels in shadow\n",
              worst, worstShadow, shadowedPixels);
}
