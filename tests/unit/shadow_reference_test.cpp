// The shadow reference (engine/src/reference/shadow_reference.h) and the shadow metrics
// (shadow_metrics.h) without a device: a hand-built engine/reference pair whose every wrong
// pixel's class is known, which packed lights get marked shadowed, and shadow rays against a
// quad hovering over a point (blocked, unblocked, the blocker's distance, a light that stops
// short of the blocker, the lit reference shadowed only for the marked light).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "gloam/error.hpp"
#include "reference/lighting_reference.h"
#include "reference/shadow_metrics.h"
#include "reference/shadow_reference.h"

using namespace gloam;
using namespace gloam::reference;

namespace {

// 16 x 8: lit (1) left of x = 8, shadowed (0) from x = 8; column 15 unmeasured. The blocker is
// 3 pixel footprints away in rows 0-1 (a contact), 50 elsewhere.
ShadowVisibility handBuilt() {
  ShadowVisibility r;
  r.width = 16, r.height = 8;
  r.visibility.width = 16, r.visibility.height = 8, r.visibility.channels = {"Y"};
  r.visibility.pixels.assign(128, 1.0f);
  r.measured.assign(128, 1);
  r.occluderPixels.assign(128, std::numeric_limits<float>::infinity());
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) {
      const size_t i = size_t(y) * 16 + x;
      if (x == 15) r.measured[i] = 0;
      if (x >= 8) {
        r.visibility.pixels[i] = 0.0f;
        r.occluderPixels[i] = y < 2 ? 3.0f : 50.0f;
      }
    }
  return r;
}

}  // namespace

// Every wrong pixel lands in the class docs/shadows.md defines, in its order: peter-panning
// (even beside an edge), edge, acne, missed; an error of 0.4 is not wrong but counts in the
// MAE; a NaN is visibility 0; unmeasured pixels count nowhere.
TEST(ShadowMetrics, HandBuiltCaseIsClassifiedAsDefined) {
  const ShadowVisibility ref = handBuilt();
  ImageData engine = ref.visibility;
  auto at = [&](int x, int y) -> float& { return engine.pixels[size_t(y) * 16 + x]; };
  at(12, 0) = 1.0f;  // lit where shadowed, blocker 3 px away: peter-panning
  at(9, 0) = 1.0f;   // the same within 2 px of the edge: still peter-panning
  at(9, 5) = 1.0f;   // lit where shadowed, blocker far, beside the edge: edge
  at(6, 5) = 0.0f;   // shadowed where lit, beside the edge: edge
  at(2, 3) = 0.0f;   // shadowed where lit, away from the edge: acne
  at(3, 7) = std::numeric_limits<float>::quiet_NaN();  // read as 0: acne
  at(13, 6) = 0.8f;  // lit where shadowed, far from contacts and edges: missed
  at(12, 4) = 0.4f;  // not wrong (0.4 <= 0.5)
  at(15, 3) = 0.0f;  // unmeasured
  const ShadowError e = shadowError(engine, ref);
  EXPECT_EQ(e.pixels, 120u);
  EXPECT_DOUBLE_EQ(e.peterPanning, 2.0 / 120.0);
  EXPECT_DOUBLE_EQ(e.edge, 2.0 / 120.0);
  EXPECT_DOUBLE_EQ(e.acne, 2.0 / 120.0);
  EXPECT_DOUBLE_EQ(e.missed, 1.0 / 120.0);
  EXPECT_DOUBLE_EQ(e.wrong, 7.0 / 120.0);
  EXPECT_NEAR(e.mae, (6.0 + 0.8 + 0.4) / 120.0, 1e-7);
  // The same engine image as the reference: nothing wrong.
  const ShadowError none = shadowError(ref.visibility, ref);
  EXPECT_EQ(none.mae, 0.0);
  EXPECT_EQ(none.wrong, 0.0);
  // Without the band (only the edge pixels themselves, x = 7 and 8), (6, 5) is acne and (9, 5)
  // missed.
  ShadowMetricParams p;
  p.edgePixels = 0;
  const ShadowError noBand = shadowError(engine, ref, p);
  EXPECT_DOUBLE_EQ(noBand.edge, 0.0);
  EXPECT_DOUBLE_EQ(noBand.acne, 3.0 / 120.0);
  EXPECT_DOUBLE_EQ(noBand.missed, 2.0 / 120.0);
  // Mismatched sizes are an error that names both.
  ImageData small = engine;
  small.width = 8;
  EXPECT_THROW(shadowError(small, ref), Error);
}

// Packed order is directional first: the scene's lights 0 (point) and 2 (spot) are packed 1
// and 2; an index past the scene is an error.
TEST(ShadowReference, MarksExactlyTheShadowedLights) {
  std::vector<Light> lights(3);
  lights[0].type = LightType::Point;
  lights[1].type = LightType::Directional;
  lights[2].type = LightType::Spot;
  PackedLights packed = packLights(lights, 0.01f);
  markShadowedLights(packed, lights, {0, 2});
  EXPECT_EQ(packed.lights[0].spot.w, 0.0f);  // the directional light
  EXPECT_EQ(packed.lights[1].spot.w, 1.0f);
  EXPECT_EQ(packed.lights[2].spot.w, 1.0f);
  markShadowedLights(packed, lights, {});
  for (const shared::GpuLight& l : packed.lights) EXPECT_EQ(l.spot.w, 0.0f);
  EXPECT_THROW(markShadowedLights(packed, lights, {3}), Error);
}

// A 2 x 2 quad at y = 1 over the origin: the sun straight above is blocked at distance 1, a
// sun from the side is not, a point light below the quad is not, one above it is; the lit
// reference loses exactly the marked light's lobes.
TEST(ShadowReference, ShadowRaysSeeTheBlocker) {
  Scene s;
  s.name = "hover";
  Material m;
  s.materials.push_back(m);
  Mesh q;
  q.name = "quad";
  for (glm::vec3 p :
       {glm::vec3(-1, 1, -1), glm::vec3(1, 1, -1), glm::vec3(1, 1, 1), glm::vec3(-1, 1, 1)}) {
    Vertex v;
    v.position = p;
    v.normal = {0, -1, 0};
    q.vertices.push_back(v);
  }
  q.indices = {0, 1, 2, 0, 2, 3};
  s.meshes.push_back(q);
  s.draws.push_back({0, 0, glm::mat4(1.0f)});
  const ShadowTracer tracer(s);
  std::vector<Light> lights(3);
  lights[0].type = LightType::Directional;
  lights[0].direction = {0, -1, 0};
  lights[1].type = LightType::Directional;
  lights[1].direction = glm::normalize(glm::vec3(1, -0.2f, 0));
  lights[2].type = LightType::Point;
  lights[2].position = {0, 0.5f, 0};
  lights[2].intensity = 10.0f;
  PackedLights packed = packLights(lights, 0.01f);
  const glm::dvec3 p(0.0), n(0, 1, 0);
  double hit = 0.0;
  EXPECT_EQ(tracer.visibility(packed.lights[0], p, n, 5.0, &hit), 0.0);
  EXPECT_NEAR(hit, 1.0, 1e-3);
  EXPECT_EQ(tracer.visibility(packed.lights[1], p, n, 5.0, &hit), 1.0);
  EXPECT_TRUE(std::isinf(hit));
  EXPECT_EQ(tracer.visibility(packed.lights[2], p, n, 5.0), 1.0);  // stops short of the quad
  packed.lights[2].positionRange = glm::vec4(0, 3, 0, packed.lights[2].positionRange.w);
  EXPECT_EQ(tracer.visibility(packed.lights[2], p, n, 5.0), 0.0);
  // shade() with per-light visibility: the blocked sun's lobes go, the other's stay.
  Surface surf;
  surf.normal = n;
  const glm::dvec3 eye(0, 5, 5);
  PackedLights sunOnly;
  sunOnly.lights = {packed.lights[1]};
  sunOnly.directionalCount = 1;
  PackedLights two;
  two.lights = {packed.lights[0], packed.lights[1]};
  two.directionalCount = 2;
  const glm::dvec3 shadowed = shade(two, {}, surf, eye, 1.0, {0.0, 1.0});
  const glm::dvec3 expect = shade(sunOnly, {}, surf, eye, 1.0);
  EXPECT_NEAR(shadowed.x, expect.x, 1e-12);
  EXPECT_GT(shade(two, {}, surf, eye, 1.0).x, expect.x);
}
