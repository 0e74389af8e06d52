// The cascades' fit (frame/shadows.cpp) without a device: texel snapping keeps the map's
// texel grid fixed in the world as the camera moves, every point of the shadowed view range
// falls inside its cascade's map (no gaps at transitions), and the K most important spot
// lights get the spot maps.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "frame/shadows.h"

using namespace gloam;

namespace {

Bounds groundBounds() {
  Bounds b;
  b.extend({-20.0f, 0.0f, -20.0f});
  b.extend({20.0f, 3.0f, 20.0f});
  return b;
}

FramePlan shadowPlan(uint32_t cascades, uint32_t spots) {
  FramePlan p;
  p.shadowCascades = cascades;
  p.shadowLocalLights = spots;
  p.shadowMapsPerLocal = 1;
  p.shadowMaps = cascades + spots;
  return p;
}

std::vector<Light> sunOnly() {
  Light l;
  l.type = LightType::Directional;
  l.direction = glm::normalize(glm::vec3(-0.4f, -1.0f, -0.3f));
  return {l};
}

glm::vec3 project(const shared::GpuShadowMap& m, glm::vec3 p) {
  const glm::vec4 c = m.viewProj * glm::vec4(p, 1.0f);
  return glm::vec3(c) / c.w;
}

}  // namespace

// A camera moving 1 cm: a fixed world point lands on the same fraction of a texel in every
// cascade (the edge it casts does not shimmer), within 1e-3 texel.
TEST(ShadowPlan, TexelSnappingKeepsTheGridFixedUnderCameraMotion) {
  ShadowSettings s;
  const std::vector<Light> lights = sunOnly();
  const glm::vec3 probe(1.3f, 0.2f, -2.7f);
  const Camera a = Camera::lookAt({0.0f, 4.0f, 10.0f}, {0.0f, 0.0f, 0.0f});
  Camera b = a;
  b.world[3] += glm::vec4(0.01f, 0.0f, 0.0f, 0.0f);
  PackedLights pa = packLights(lights, 0.01f), pb = pa;
  const ShadowSetup sa = planShadows(pa, lights, a, 16.0f / 9.0f, groundBounds(), s, shadowPlan(3, 0));
  const ShadowSetup sb = planShadows(pb, lights, b, 16.0f / 9.0f, groundBounds(), s, shadowPlan(3, 0));
  ASSERT_EQ(sa.count, 3u);
  for (uint32_t k = 0; k < 3; ++k) {
    ASSERT_FLOAT_EQ(sa.maps[k].params.x, sb.maps[k].params.x) << "cascade " << k;
    const glm::vec2 ta = (glm::vec2(project(sa.maps[k], probe)) * 0.5f + 0.5f) * float(s.mapSize);
    const glm::vec2 tb = (glm::vec2(project(sb.maps[k], probe)) * 0.5f + 0.5f) * float(s.mapSize);
    const glm::vec2 shift = tb - ta;
    EXPECT_NEAR(shift.x, std::round(shift.x), 1e-3f) << "cascade " << k;
    EXPECT_NEAR(shift.y, std::round(shift.y), 1e-3f) << "cascade " << k;
  }
  EXPECT_FLOAT_EQ(pa.lights[0].spot.w, 3.0f);
}

// Every point of the view frustum up to the shadowed range lies inside the map of the cascade
// its view distance selects (x, y and depth in [0, 1]): no gap between cascades.
TEST(ShadowPlan, CascadesCoverTheViewWithoutGaps) {
  ShadowSettings s;
  const std::vector<Light> lights = sunOnly();
  const float aspect = 16.0f / 9.0f;
  for (const Camera& cam : {Camera::lookAt({0.0f, 4.0f, 10.0f}, {0.0f, 0.0f, 0.0f}),
                            Camera::lookAt({5.0f, 1.0f, 5.0f}, {-10.0f, 0.5f, -3.0f}, {0, 1, 0},
                                           1.2f, 1e-3f, 1e5f)}) {
    for (uint32_t cascades = 1; cascades <= 4; ++cascades) {
      PackedLights packed = packLights(lights, 0.01f);
      const ShadowSetup setup =
          planShadows(packed, lights, cam, aspect, groundBounds(), s, shadowPlan(cascades, 0));
      std::mt19937 rng(7);
      std::uniform_real_distribution<float> u(-1.0f, 1.0f), t01(0.0f, 1.0f);
      const glm::vec3 pos(cam.world[3]);
      const glm::vec3 right(cam.world[0]), up(cam.world[1]), fwd = -glm::vec3(cam.world[2]);
      const float zFar = setup.splits.back();
      for (int i = 0; i < 2000; ++i) {
        const float t = cam.zNear + (zFar - cam.zNear) * t01(rng);
        const float hh = t * std::tan(0.5f * cam.yfov), hw = hh * aspect;
        const glm::vec3 p = pos + fwd * t + right * (hw * u(rng)) + up * (hh * u(rng));
        if (p.y < 0.0f || p.y > 3.0f || std::abs(p.x) > 20.0f || std::abs(p.z) > 20.0f) continue;
        uint32_t k = 0;
        while (k < cascades && t > setup.maps[k].params.z) ++k;
        ASSERT_LT(k, cascades);
        const glm::vec3 ndc = project(setup.maps[k], p);
        ASSERT_LE(std::abs(ndc.x), 1.0f) << "cascade " << k << " at distance " << t;
        ASSERT_LE(std::abs(ndc.y), 1.0f) << "cascade " << k << " at distance " << t;
        ASSERT_GE(ndc.z, 0.0f);
        ASSERT_LE(ndc.z, 1.0f);
      }
    }
  }
}

// K of N spot lights: the most important to the view get the maps.
TEST(ShadowPlan, TheMostImportantSpotLightsGetMaps) {
  std::vector<Light> lights;
  for (int i = 0; i < 4; ++i) {
    Light l;
    l.type = LightType::Spot;
    l.position = {float(i) * 3.0f, 3.0f, 0.0f};
    l.direction = {0.0f, -1.0f, 0.0f};
    l.intensity = i == 2 ? 100.0f : i == 0 ? 50.0f : 1.0f;
    l.range = 10.0f;
    lights.push_back(l);
  }
  PackedLights packed = packLights(lights, 0.01f);
  const Camera cam = Camera::lookAt({4.0f, 5.0f, 8.0f}, {4.0f, 0.0f, 0.0f});
  ShadowSettings s;
  s.localLights = 2;
  const ShadowSetup setup =
      planShadows(packed, lights, cam, 16.0f / 9.0f, groundBounds(), s, shadowPlan(0, 2));
  EXPECT_EQ(setup.count, 2u);
  EXPECT_EQ(packed.lights[2].spot.w, 1.0f);
  EXPECT_EQ(packed.lights[0].spot.w, 1.0f);
  EXPECT_EQ(packed.lights[1].spot.w, 0.0f);
  EXPECT_EQ(packed.lights[3].spot.w, 0.0f);
  EXPECT_EQ(packed.lights[2].spot.z, 0.0f);  // the first map
}

// The cascades start where the drawn boxes enter the view: a camera 2 units above a wide
// flat ground box, pitched 30 degrees down, first sees the ground along its frustum's lower
// plane, at view distance (along the forward axis) h / sin(pitch + yfov / 2) x cos(yfov / 2)
// (every ray of that plane has the same forward component per unit drop). A box behind the
// camera is not in view; without the boxes the cascades start at the near plane, as before.
TEST(ShadowPlan, CascadesStartAtTheNearestDrawnSurfaceInView) {
  const float yfov = 0.8f, aspect = 16.0f / 9.0f, pitch = 0.5235988f, h = 2.0f;
  const glm::vec3 eye(0.0f, h, 0.0f);
  const glm::vec3 fwd(0.0f, -std::sin(pitch), -std::cos(pitch));
  const Camera cam = Camera::lookAt(eye, eye + fwd, {0, 1, 0}, yfov, 0.05f, 0.0f);
  Bounds ground;
  ground.extend({-100.0f, 0.0f, -100.0f});
  ground.extend({100.0f, 0.0f, 100.0f});
  const float angle = pitch + yfov / 2.0f;
  const float expected = h / std::sin(angle) * std::cos(yfov / 2.0f);
  const float t = nearestVisibleDistance({ground}, cam, aspect, 0.05f, 500.0f);
  EXPECT_NEAR(t, expected, 1e-3f * expected);
  Bounds behind;
  behind.extend({-1.0f, 0.0f, 5.0f});
  behind.extend({1.0f, 1.0f, 6.0f});
  EXPECT_FLOAT_EQ(nearestVisibleDistance({behind}, cam, aspect, 0.05f, 500.0f), 500.0f);

  ShadowSettings s;
  const std::vector<Light> lights = sunOnly();
  PackedLights pa = packLights(lights, 0.01f), pb = pa;
  const std::vector<Bounds> boxes{ground};
  const ShadowSetup fitted = planShadows(pa, lights, cam, aspect, ground, s, shadowPlan(3, 0), &boxes);
  const ShadowSetup plain = planShadows(pb, lights, cam, aspect, ground, s, shadowPlan(3, 0));
  ASSERT_EQ(fitted.splits.size(), 3u);
  // Same far end; the first split moves out (its start is t quantized to 1/8 octave).
  EXPECT_FLOAT_EQ(fitted.splits.back(), plain.splits.back());
  const float start = std::exp2(std::floor(std::log2(t) * 8.0f) / 8.0f);
  EXPECT_LE(start, t);
  EXPECT_GT(start, t * 0.917f);
  const std::vector<float> expectSplits = cascadeSplits(start, plain.splits.back(), 3);
  for (size_t k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(fitted.splits[k], expectSplits[k]);
  EXPECT_GT(fitted.splits[0], 1.5f * plain.splits[0]);
}
