// The shadow debug views (docs/viewer.md, docs/shadows.md) against the CPU: the cascades view
// against the cascade the shared selection (shared/shadow_cascade.h, what the shading calls)
// picks from the read-back depth and the frame's split distances, and the shadow-map view
// against the read-back atlas through the shared letterbox mapping (shared/debug_view.h).
#include <algorithm>
#include <array>
#include <cmath>

#include "frame/readback.h"
#include "gpu_fixture.h"
#include "scene/mesh_builders.h"
#include "shared/debug_view.h"
#include "shared/shadow_cascade.h"

using namespace gloam;
using gloam::test::GpuTest;

namespace {

// Shadows with 4 cascades of 256^2 over 160x90.
Settings sunShadows(View view) {
  Settings s;
  s.width = 160;
  s.height = 90;
  s.shadows.enabled = true;
  s.shadows.cascades = 4;
  s.shadows.mapSize = 256;
  s.view = view;
  return s;
}

// A box on a 24 x 24 plane under a sun 40 degrees up, seen from 2 units above the plane
// looking down at 27 degrees: view distances from 2.4 at the bottom to 16 at the far edge, so
// the frame spans three of four cascades.
Scene boxOnPlane() {
  Scene s;
  s.name = "box_on_plane";
  Material m;
  m.roughness = 1.0f;
  m.baseColorFactor = glm::vec4(0.7f, 0.6f, 0.5f, 1.0f);
  s.materials.push_back(m);
  gloam::test::addQuad(s, {-12, 0, 12}, {24, 0, 0}, {0, 0, -24}, 0);
  Mesh box;
  box.name = "box";
  scene::addBox(box, {0.5f, 0.5f, -1.0f}, {0.5f, 0.5f, 0.5f});
  s.meshes.push_back(box);
  s.draws.push_back({uint32_t(s.meshes.size() - 1), 0, glm::mat4(1.0f)});
  Light sun;
  sun.type = LightType::Directional;
  const float e = glm::radians(40.0f);
  sun.direction = glm::vec3(std::cos(e), -std::sin(e), 0.3f * std::cos(e));
  sun.intensity = 2.0f;
  s.lights.push_back(sun);
  s.cameras.push_back(Camera::lookAt({0.0f, 2.0f, 4.0f}, {0.0f, 0.0f, 0.0f}));
  return s;
}

int channelDiff(const Frame& f, size_t i, glm::vec3 want) {
  int worst = 0;
  for (int c = 0; c < 3; ++c) {
    const int w = int(std::lround(std::clamp(want[c], 0.0f, 1.0f) * 255.0f));
    worst = std::max(worst, std::abs(int(f.ldrRgba8[i * 4 + c]) - w));
  }
  return worst;
}

}  // namespace

TEST_F(GpuTest, CascadesViewShowsTheShadingsCascadeChoice) {
  // (From the courtyard's camera the nearest surface lies in the third cascade of four.)
  Scene scene = boxOnPlane();
  const Camera cam = scene.cameras.at(0);
  Settings s = sunShadows(View::Cascades);
  s.aovs = AovSet::of({Aov::Albedo, Aov::Depth});
  Renderer r(ctx, s);
  const Frame f = r.render(scene, cam);
  ASSERT_TRUE(r.plan().has(PassId::View));
  ASSERT_EQ(f.stats.shadowCascadeSplits.size(), 4u);
  const std::vector<float>& sp = f.stats.shadowCascadeSplits;
  const glm::vec4 splits(sp[0], sp[1], sp[2], sp[3]);
  const ImageData& depth = *f.find(Aov::Depth);
  const ImageData& albedo = *f.find(Aov::Albedo);
  std::array<size_t, 6> perCascade{};  // 0..3, 4 beyond the last, 5 sky
  size_t nearSplit = 0, wrong = 0;
  int worst = 0;
  for (size_t i = 0; i < size_t(s.width) * s.height; ++i) {
    const float t = depth.pixels[i];  // linear view depth, 0 = sky
    glm::vec3 a;
    for (int c = 0; c < 3; ++c)
      a[c] = readback::linearToSrgb(albedo.pixels[i * albedo.channelCount() + c]);
    if (!(t > 0.0f)) {
      ++perCascade[5];
      EXPECT_EQ(channelDiff(f, i, glm::vec3(0.0f)), 0) << "sky pixel " << i << " is not black";
      continue;
    }
    const uint32_t k = shared::shadowCascadeIndex(t, splits, 4);
    ++perCascade[k];
    const int d = channelDiff(f, i, shared::viewCascades(k, 4, a));
    // The GPU measures the view distance through the inverse view-projection and the view
    // matrix, the CPU reads it linearized from depth: within 1e-3 of a split either side's
    // tint is the right answer.
    bool ambiguous = false;
    for (int j = 0; j < 4; ++j) ambiguous |= std::abs(t - sp[j]) <= 1e-3f * sp[j];
    if (ambiguous) {
      ++nearSplit;
      const uint32_t lo = k > 0 ? k - 1 : k, hi = std::min(k + 1, 4u);
      const int alt = std::min(channelDiff(f, i, shared::viewCascades(lo, 4, a)),
                               channelDiff(f, i, shared::viewCascades(hi, 4, a)));
      if (std::min(d, alt) > 1) ++wrong;
      continue;
    }
    worst = std::max(worst, d);
    if (d > 1) ++wrong;
  }
  EXPECT_EQ(wrong, 0u) << "pixels whose tint is not the CPU's cascade (worst " << worst << ")";
  EXPECT_LE(worst, 1);
  EXPECT_LT(nearSplit, size_t(s.width) * s.height / 100);
  // A view that shows one cascade everywhere would pass the comparison on a scene that has one:
  // this view must hold at least three cascades with 1 % of the image each.
  size_t shown = 0;
  for (int k = 0; k < 4; ++k) shown += perCascade[k] > size_t(s.width) * s.height / 100;
  EXPECT_GE(shown, 3u) << sp[0] << " " << sp[1] << " " << sp[2] << " " << sp[3] << ": "
                       << perCascade[0] << " " << perCascade[1] << " " << perCascade[2] << " "
                       << perCascade[3];
}

TEST_F(GpuTest, ShadowMapViewShowsTheAtlasLetterboxed) {
  // The sun's 4 cascades and one point light's cube: 10 maps, orthographic and perspective.
  Scene scene = Scene::demo("courtyard", {4, 1});
  const Camera cam = scene.cameras.at(0);
  Settings s = sunShadows(View::ShadowMap);
  s.shadows.readAtlas = true;
  Renderer r(ctx, s);
  const Frame f = r.render(scene, cam);
  const ImageData& atlas = f.shadowAtlas;
  ASSERT_EQ(r.plan().shadowMaps, 10u);
  ASSERT_EQ(atlas.width, 4u * 256);  // 4 maps a row, 3 rows
  ASSERT_EQ(atlas.height, 3u * 256);
  size_t drawn = 0;
  for (float d : atlas.pixels) drawn += d > 0.0f;
  ASSERT_GT(drawn, atlas.pixels.size() / 8) << "the atlas is mostly empty";
  size_t inside = 0, bars = 0;
  int worst = 0;
  float lo = 1.0f, hi = 0.0f;
  size_t litPerspective = 0;  // shown texels of the cube faces that are not black
  for (uint32_t y = 0; y < s.height; ++y) {
    for (uint32_t x = 0; x < s.width; ++x) {
      const size_t i = size_t(y) * s.width + x;
      const glm::uvec3 t =
          shared::viewShadowMapTexel({x, y}, s.width, s.height, atlas.width, atlas.height);
      if (t.z == 0) {
        ++bars;
        worst = std::max(worst, channelDiff(f, i, shared::viewLetterbox()));
        continue;
      }
      ++inside;
      const float d = atlas.pixels[size_t(t.y) * atlas.width + t.x];
      lo = std::min(lo, d), hi = std::max(hi, d);
      const bool persp = shared::viewShadowTileIsPerspective({t.x, t.y}, 256, 4);
      EXPECT_EQ(persp, t.y >= 256u) << "tile of texel " << t.x << ", " << t.y;
      const glm::vec3 want = shared::viewShadowDepth(d, persp);
      litPerspective += persp && want.x >= 2.0f / 255.0f;
      worst = std::max(worst, channelDiff(f, i, want));
    }
  }
  EXPECT_LE(worst, 1);
  // 1024x768 into 160x90: the full height, 120 columns, 20 columns of bars left and right.
  EXPECT_EQ(inside, 120u * 90);
  EXPECT_EQ(bars, 40u * 90);
  EXPECT_GT(hi - lo, 0.05f) << "the shown depths do not vary";
  EXPECT_GT(litPerspective, 100u) << "the cube faces show nothing";
}

TEST_F(GpuTest, ShadowViewsWithoutTheirMapsAreErrorsThatSayWhy) {
  Scene scene = Scene::demo("courtyard", {4, 1});
  Settings s = sunShadows(View::Cascades);
  s.shadows.enabled = false;
  EXPECT_THROW(Renderer(ctx, s).render(scene, scene.cameras.at(0)), Error);
  s.view = View::ShadowMap;
  EXPECT_THROW(Renderer(ctx, s).render(scene, scene.cameras.at(0)), Error);
}
