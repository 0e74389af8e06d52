// Tiled light culling against brute force, and tiled shading against the double-precision
// CPU reference (engine/src/reference/). The culling claim is strict: a light that reaches
// a pixel is always in that pixel's tile list (zero false negatives); the false-positive
// rate (listed lights that reach no pixel of the tile) is reported.
#include <cmath>
#include <random>
#include <set>

#include "frame/lights.h"
#include "gpu_fixture.h"
#include "reference/lighting_reference.h"
#include "surface_from_aovs.h"

using namespace gloam;
using gloam::test::GpuTest;

namespace {

std::vector<Light> randomLights(uint32_t count, uint32_t seed, float minRange, float maxRange,
                                const Camera& cam) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<Light> lights;
  for (uint32_t i = 0; i < count; ++i) {
    Light l;
    l.type = (i % 2) ? LightType::Spot : LightType::Point;
    l.position = {u(rng) * 24.0f - 12.0f, u(rng) * 6.0f - 0.5f, u(rng) * 24.0f - 12.0f};
    l.range = minRange * std::pow(maxRange / minRange, u(rng));
    l.intensity = 1.0f + 10.0f * u(rng);
    l.color = {u(rng), u(rng), u(rng)};
    glm::vec3 d(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f);
    l.direction = glm::length(d) > 1e-3f ? glm::normalize(d) : glm::vec3(0, -1, 0);
    l.outerConeAngle = 0.09f + u(rng) * 1.45f;  // 5 to 88 degrees
    l.innerConeAngle = l.outerConeAngle * u(rng) * 0.9f;
    lights.push_back(l);
  }
  // The cases that break naive culling: a light around the camera, lights behind it, and
  // lights on depth discontinuities (column and arch silhouettes seen from the camera).
  Light around;
  around.position = cam.position();
  around.range = 3.0f;
  lights.push_back(around);
  const glm::vec3 back = glm::vec3(cam.world[2]);  // the camera looks down -Z: +Z is behind
  for (float dist : {0.5f, 2.0f, 6.0f}) {
    Light behind;
    behind.position = cam.position() + back * dist;
    behind.range = dist * 1.5f;
    lights.push_back(behind);
  }
  for (glm::vec3 p : {glm::vec3(-7.0f, 2.0f, -7.0f), glm::vec3(-3.0f, 3.0f, -7.5f),
                      glm::vec3(1.5f, 1.0f, -7.0f)}) {
    Light edge;
    edge.position = p;
    edge.range = 1.2f;
    lights.push_back(edge);
  }
  return lights;
}

struct CullResult {
  size_t falseNegatives = 0, listed = 0, falsePositives = 0, reachingPairs = 0;
};

CullResult checkCulling(const std::shared_ptr<Context>& ctx, uint32_t lightCount, uint32_t w,
                        uint32_t h, float minRange, float maxRange, uint32_t tileSize,
                        uint32_t capacity = 4096, const Camera* camera = nullptr) {
  Scene scene = Scene::demo("courtyard", DemoOptions{0, 1});
  const Camera cam = camera ? *camera : scene.cameras.at(0);
  scene.lights = randomLights(lightCount, lightCount + tileSize, minRange, maxRange, cam);
  Settings st;
  st.width = w;
  st.height = h;
  st.tileSize = tileSize;
  st.tileCapacity = capacity;
  st.readTileLists = true;
  st.aovs = AovSet::of({Aov::Depth});
  Frame f = Renderer(ctx, st).render(scene, cam);
  EXPECT_EQ(f.tiles.overflowTiles, 0u) << "capacity too small for this test";
  const PackedLights packed = packLights(scene.lights, st.lightCutoff);
  const ImageData& depth = *f.find(Aov::Depth);
  const TileLists& t = f.tiles;
  CullResult r;
  std::vector<std::set<uint32_t>> reachedPerTile(size_t(t.tilesX) * t.tilesY);
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      const float d = depth.at(x, y, 0);
      if (!(d > 0.0f)) continue;
      const glm::dvec3 p = reference::worldPosition(cam, w, h, x, y, d);
      const size_t tile = size_t(y / tileSize) * t.tilesX + x / tileSize;
      const uint32_t* list = t.indices.data() + tile * t.capacity;
      const std::set<uint32_t> listed(list, list + t.counts[tile]);
      for (uint32_t li : reference::lightsReaching(packed, p)) {
        ++r.reachingPairs;
        reachedPerTile[tile].insert(li);
        if (!listed.count(li)) {
          if (r.falseNegatives < 5)
            ADD_FAILURE() << "light " << li << " reaches pixel (" << x << ", " << y
                          << ") but is not in tile " << tile << "'s list";
          ++r.falseNegatives;
        }
      }
    }
  }
  for (size_t tile = 0; tile < reachedPerTile.size(); ++tile) {
    r.listed += t.counts[tile];
    for (uint32_t i = 0; i < t.counts[tile]; ++i)
      r.falsePositives += !reachedPerTile[tile].count(t.indices[tile * t.capacity + i]);
  }
  std::printf(
      "culling %6u lights %ux%u tile %2u: %zu reaching light-pixel pairs, %zu false "
      "negatives, %zu of %zu listed light-tile pairs reach no pixel (%.1f%% false "
      "positives)\n",
      lightCount, w, h, tileSize, r.reachingPairs, r.falseNegatives, r.falsePositives, r.listed,
      r.listed ? 100.0 * double(r.falsePositives) / double(r.listed) : 0.0);
  return r;
}

}  // namespace

TEST_F(GpuTest, CullingHasNoFalseNegatives) {
  for (uint32_t n : {1u, 64u, 4096u}) {
    CullResult r = checkCulling(ctx, n, 96, 54, 0.2f, 6.0f, 16);
    EXPECT_EQ(r.falseNegatives, 0u) << n << " lights";
    EXPECT_GT(r.reachingPairs, 0u);
  }
  // 65536 small lights (2-20 cm) at a small size with 8 px tiles keeps every list within
  // capacity and the brute force cheap.
  CullResult big = checkCulling(ctx, 65536, 64, 36, 0.02f, 0.2f, 8, 16384);
  EXPECT_EQ(big.falseNegatives, 0u);
  for (uint32_t tile : {8u, 32u})
    EXPECT_EQ(checkCulling(ctx, 256, 96, 54, 0.2f, 6.0f, tile).falseNegatives, 0u);
}

TEST_F(GpuTest, OrthographicCullingHasNoFalseNegatives) {
  // Parallel view rays: a tile's volume is a box, not a frustum slice.
  const Camera top = Camera::ortho({2, 14, 6}, {0, 0, 0}, 9.0f, 1.0f, 40.0f);
  for (uint32_t n : {64u, 4096u}) {
    CullResult r = checkCulling(ctx, n, 96, 54, 0.2f, 6.0f, 16, 4096, &top);
    EXPECT_EQ(r.falseNegatives, 0u) << n << " lights";
    EXPECT_GT(r.reachingPairs, 0u);
  }
}

TEST_F(GpuTest, TiledShadingMatchesTheCpuReference) {
  Scene scene = Scene::demo("courtyard");
  // Opaque surfaces only: translucent panes are blended over the shaded result.
  std::erase_if(scene.draws, [&](const Draw& d) {
    return scene.materials[d.material].alphaMode == AlphaMode::Blend;
  });
  scene.touchGeometry();
  const Camera cam = scene.cameras.at(0);
  const uint32_t w = 160, h = 90;
  Settings st;
  st.width = w;
  st.height = h;
  st.aovs = AovSet::all();
  st.hdr32 = true;         // compare the lighting maths, not fp16 storage
  st.ssr.enabled = false;  // reflections are added after shading
  Frame f = Renderer(ctx, st).render(scene, cam);
  const PackedLights packed = packLights(scene.lights, st.lightCutoff);
  reference::Ambient ambient{{st.ambientSky[0], st.ambientSky[1], st.ambientSky[2]},
                             {st.ambientGround[0], st.ambientGround[1], st.ambientGround[2]}};
  std::mt19937 rng(7);
  std::uniform_int_distribution<uint32_t> ux(0, w - 1), uy(0, h - 1);
  double worst = 0.0;
  int checked = 0;
  for (int tries = 0; checked < 400 && tries < 4000; ++tries) {
    const uint32_t x = ux(rng), y = uy(rng);
    const float d = f.find(Aov::Depth)->at(x, y, 0);
    if (!(d > 0.0f)) continue;
    const reference::Surface s = gloam::test::surfaceFromAovs(f, cam, x, y);
    // The AO input is the frame's own (blurred) SSAO: the reference checks the lighting.
    const double ao = f.find(Aov::Ao)->at(x, y, 0);
    const glm::dvec3 ref = reference::shade(packed, ambient, s, glm::dvec3(cam.position()), ao);
    for (int c = 0; c < 3; ++c) {
      const double gpu = f.beauty.at(x, y, c);
      const double err = std::abs(gpu - ref[c]) / (std::abs(ref[c]) + 1e-3);
      worst = std::max(worst, err);
      // Same formulas in float vs double; measured worst 1.2e-5 on lavapipe.
      EXPECT_LT(err, 1e-4) << "pixel (" << x << ", " << y << ") channel " << c << ": gpu " << gpu
                           << " reference " << ref[c];
    }
    ++checked;
  }
  EXPECT_EQ(checked, 400);
  std::printf(
      "tiled shading vs double-precision reference: %d pixels, worst relative error "
      "%.3g\n",
      checked, worst);
}
