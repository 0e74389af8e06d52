// Texture minification (issue 20): a glossy metal plane with a fine bumpy normal map, viewed
// head-on from increasing distances (0.5 to 32: about 1 to 80 texels per pixel), against the minification reference (mip 0 only at 4x
// the size, box-filtered down: gloam/minification.hpp). The direct light's energy should not
// depend on how many texels a pixel covers: with specular anti-aliasing (Toksvig) it stays
// within kBound of the reference at every distance; without it the averaged mip normals
// flatten and the bumps' highlights are lost as the distance grows.
#include <cmath>
#include <cstdio>

#include "gpu_fixture.h"

using namespace gloam;
using gloam::test::GpuTest;

namespace {

constexpr uint32_t kW = 160, kH = 90, kK = 4;
constexpr uint32_t kTexels = 64;
constexpr float kTile = 0.25f;  // world size of one texture repeat
constexpr float kYfov = 0.8f;
constexpr double kBound = 0.03;

// Bumps: every texel's normal tilted by Gaussian slopes (standard deviation kSlope per axis,
// Box-Muller from a hash of the texel), the microsurface Toksvig's model assumes.
constexpr float kSlope = 0.2f;
Texture bumps() {
  Texture t;
  t.name = "bumps";
  t.width = t.height = kTexels;
  t.srgb = false;
  t.rgba.resize(kTexels * kTexels * 4);
  uint32_t state = 12345u;
  const auto uniform = [&state] {
    state = state * 1664525u + 1013904223u;
    return (float(state >> 8) + 0.5f) / 16777216.0f;
  };
  for (uint32_t i = 0; i < kTexels * kTexels; ++i) {
    const float r = std::sqrt(-2.0f * std::log(uniform())), phi = 6.2831853f * uniform();
    const glm::vec3 n =
        glm::normalize(glm::vec3(kSlope * r * std::cos(phi), kSlope * r * std::sin(phi), 1.0f));
    uint8_t* p = &t.rgba[i * 4];
    for (int c = 0; c < 3; ++c) p[c] = uint8_t(std::lround((n[c] * 0.5f + 0.5f) * 255.0f));
    p[3] = 255;
  }
  t.range = measureRange(t);
  return t;
}

// The plane z = -d filling the view, its UVs repeating every kTile world units, lit by one
// directional light 60 degrees off the view axis (a flat mirror would show its highlight
// outside the view).
// Glossy metal with the bumps as its normal map (texture 0).
Material bumpyMetal() {
  Material m;
  m.name = "bumpy_metal";
  m.baseColorFactor = glm::vec4(0.9f, 0.9f, 0.9f, 1.0f);
  m.metallic = 1.0f;
  m.roughness = 0.25f;
  m.normalTexture = 0;
  return m;
}

Scene plane(float d) {
  const Material m = bumpyMetal();
  const float hy = d * std::tan(kYfov / 2.0f) * 1.05f, hx = hy * float(kW) / float(kH);
  Scene s = gloam::test::quadScene(-hx, hx, -hy, hy, -d, m);
  for (Vertex& v : s.meshes[0].vertices) v.uv *= glm::vec2(2.0f * hx, 2.0f * hy) / kTile;
  s.textures.push_back(bumps());
  Light l;
  l.type = LightType::Directional;
  l.direction = glm::normalize(glm::vec3(std::sin(1.05f), 0.0f, -std::cos(1.05f)));
  l.intensity = 3.0f;
  s.lights.push_back(l);
  return s;
}

Settings settings(SpecularAa aa) {
  Settings s;
  s.width = kW;
  s.height = kH;
  s.ssao.enabled = false;
  s.ssr.enabled = false;
  for (int c = 0; c < 3; ++c) s.ambientSky[c] = s.ambientGround[c] = 0.0f;  // direct light only
  s.hdr32 = true;
  s.textures.specularAa = aa;
  return s;
}

Camera camera() {
  Camera c;
  c.yfov = kYfov;
  c.zNear = 0.05f;
  return c;
}

}  // namespace

TEST_F(GpuTest, SpecularAaKeepsBumpyHighlightsEnergyAtDistance) {
  Renderer off(ctx, settings(SpecularAa::Off));
  Renderer on(ctx, settings(SpecularAa::Toksvig));
  Renderer ref(ctx, minificationReferenceSettings(settings(SpecularAa::Off), kK));
  double worstOn = 0.0, lastOff = 1.0;
  for (float d : {0.5f, 2.0f, 8.0f, 32.0f}) {
    const Scene s = plane(d);
    const ImageData reference = boxDownsample(ref.render(s, camera()).beauty, kK);
    const MinificationError eOff = compareToReference(off.render(s, camera()).beauty, reference);
    const MinificationError eOn = compareToReference(on.render(s, camera()).beauty, reference);
    std::printf("distance %5.1f: energy ratio off %.4f on %.4f; relative RMSE off %.4f on %.4f\n",
                d, eOff.energyRatio, eOn.energyRatio, eOff.relativeRmse, eOn.relativeRmse);
    EXPECT_NEAR(eOn.energyRatio, 1.0, kBound) << "distance " << d;
    worstOn = std::max(worstOn, std::abs(eOn.energyRatio - 1.0));
    lastOff = eOff.energyRatio;
  }
  // Without it the farthest plane's highlights are mostly gone: the test can tell.
  EXPECT_LT(lastOff, 1.0 - 3.0 * kBound);
  EXPECT_LT(worstOn, std::abs(lastOff - 1.0));
}

// Camera::jitter moves the image by whole or fractional pixels without moving the scene:
// a shift of one pixel (2 / width in clip units) renders column x where the unshifted image
// had column x - 1, to float precision (the shading reconstructs the same world positions
// through the jittered matrices). The supersampled reference's strata rely on it.
TEST_F(GpuTest, CameraJitterOfOnePixelShiftsTheImageByOneColumn) {
  Renderer r(ctx, settings(SpecularAa::Toksvig));
  const Scene s = plane(2.0f);
  const ImageData base = r.render(s, camera()).beauty;
  Camera shifted = camera();
  shifted.jitter = glm::vec2(2.0f / float(kW), 0.0f);
  const ImageData moved = r.render(s, shifted).beauty;
  double worst = 0.0, mean = 0.0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 1; x < kW; ++x)
      for (uint32_t c = 0; c < 3; ++c) {
        const double a = base.at(x - 1, y, c), b = moved.at(x, y, c);
        worst = std::max(worst, std::abs(a - b) / std::max(std::abs(a), 1e-3));
        mean += a;
      }
  EXPECT_GT(mean, 0.0);
  EXPECT_LT(worst, 1e-3) << "a one-pixel jitter should move the image by exactly one column";
  // And it did move: the unshifted columns differ (the bumps vary from texel to texel).
  double moving = 0.0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 1; x < kW; ++x) moving += std::abs(base.at(x, y, 1) - moved.at(x, y, 1));
  EXPECT_GT(moving, 1e-3 * mean);
}

// Geometric specular AA (Tokuyoshi and Kaplanyan 2019): roughness widened by the shading
// normal's screen-space change, alpha'^2 = alpha^2 + min(2 sigma^2 |dn/dx|^2, 0.18) with
// sigma^2 = 1 / (2 pi). A quad whose vertex normals fan out along x (n = normalize(s X, 0, 1)
// at world X) gets the widening the formula gives for the normal's change between adjacent
// pixel centres; the same quad with a constant normal keeps its roughness.
TEST_F(GpuTest, GeometricSpecularAaWidensRoughnessByTheNormalsScreenSpaceChange) {
  constexpr float kZ = 5.0f, kRough = 0.05f, kFan = 1.0f;
  Material m;
  m.name = "fan";
  m.metallic = 1.0f;
  m.roughness = kRough;
  Settings st = settings(SpecularAa::Geometric);
  st.aovs = AovSet::of({Aov::Beauty, Aov::Roughness});
  Scene flat = gloam::test::quadScene(-3.0f, 3.0f, -2.0f, 2.0f, -kZ, m);
  Scene fan = gloam::test::quadScene(-3.0f, 3.0f, -2.0f, 2.0f, -kZ, m);
  for (Vertex& v : fan.meshes[0].vertices)
    v.normal = glm::normalize(glm::vec3(kFan * v.position.x, 0.0f, 1.0f));
  const ImageData flatRough = *Renderer(ctx, st).render(flat, camera()).find(Aov::Roughness);
  const ImageData fanRough = *Renderer(ctx, st).render(fan, camera()).find(Aov::Roughness);
  const double halfW = kZ * std::tan(kYfov / 2.0) * double(kW) / double(kH);
  const auto worldX = [&](double px) { return (2.0 * (px + 0.5) / kW - 1.0) * halfW; };
  const auto normal = [&](double X) { return glm::normalize(glm::dvec3(kFan * X, 0.0, 1.0)); };
  for (uint32_t x : {40u, 60u, 80u, 100u, 120u}) {
    const uint32_t y = kH / 2, x0 = x & ~1u;  // a 2x2 quad's pair: fine or coarse derivative
    const glm::dvec3 dn = normal(worldX(x0 + 1)) - normal(worldX(x0));
    const double kernel = std::min(2.0 * 0.15915494 * glm::dot(dn, dn), 0.18);
    const double a = double(kRough) * kRough;
    const double expected = std::sqrt(std::sqrt(std::min(a * a + kernel, 1.0)));
    EXPECT_NEAR(flatRough.at(x, y, 0), kRough, 1.0 / 255.0) << "x " << x;
    EXPECT_NEAR(fanRough.at(x, y, 0), expected, 1.5 / 255.0) << "x " << x;
    EXPECT_GT(expected, kRough + 4.0 / 255.0) << "the case must widen visibly";
  }
}

// The same bumpy metal seen at a grazing angle (the view 75 degrees from the normal, the light
// at the mirror direction's azimuth, 60 degrees up), where Smith masking-shadowing is strongest:
// the widened roughness serves the distribution and the masking term alike, and keeps the
// energy there too. Widening the distribution alone (masking at the material's own roughness,
// a second roughness in the G-buffer's spare alpha) overshot here by 15-16 % (docs/gltf.md), so
// this test fails for that rule.
TEST_F(GpuTest, SpecularAaAtGrazingViewsKeepsTheEnergyOfTheAveragedNormals) {
  Renderer on(ctx, settings(SpecularAa::Toksvig));
  Renderer ref(ctx, minificationReferenceSettings(settings(SpecularAa::Off), kK));
  const Material m = bumpyMetal();
  constexpr float kView = 1.309f;  // 75 degrees
  for (float d : {2.0f, 8.0f}) {
    const float half = 8.0f * d;
    Scene s = gloam::test::quadScene(-half, half, -half, half, 0.0f, m);
    for (Vertex& v : s.meshes[0].vertices) v.uv *= glm::vec2(2.0f * half) / kTile;
    s.textures.push_back(bumps());
    Light l;
    l.type = LightType::Directional;
    l.direction = -glm::normalize(glm::vec3(0.0f, std::sin(1.05f), std::cos(1.05f)));
    l.intensity = 3.0f;
    s.lights.push_back(l);
    const Camera c = Camera::lookAt(glm::vec3(0.0f, -d * std::sin(kView), d * std::cos(kView)),
                                    glm::vec3(0.0f), glm::vec3(0, 0, 1), kYfov);
    const ImageData reference = boxDownsample(ref.render(s, c).beauty, kK);
    const MinificationError e = compareToReference(on.render(s, c).beauty, reference);
    std::printf("grazing, distance %4.1f: energy ratio %.4f, relative RMSE %.4f\n", d,
                e.energyRatio, e.relativeRmse);
    EXPECT_NEAR(e.energyRatio, 1.0, kBound) << "distance " << d;
  }
}
