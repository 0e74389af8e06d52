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
Scene plane(float d) {
  Material m;
  m.name = "bumpy_metal";
  m.baseColorFactor = glm::vec4(0.9f, 0.9f, 0.9f, 1.0f);
  m.metallic = 1.0f;
  m.roughness = 0.25f;
  m.normalTexture = 0;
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
