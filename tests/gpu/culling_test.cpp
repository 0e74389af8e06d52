// Tiled light culling against brute force, and tiled shading against the double-precision
// CPU reference (engine/src/reference/). The culling claim is strict: a light that reaches
// a pixel is always in that pixel's tile list (zero false negatives); the false-positive
// rate (listed lights that reach no pixel of the tile) is reported.
#include <algorithm>
#include <bit>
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

// The courtyard without its own lights, lit by `count` seeded random lights placed around
// `camera` (its first camera if none).
Scene litCourtyard(uint32_t count, uint32_t seed, float minRange, float maxRange,
                   const Camera* camera = nullptr) {
  Scene scene = Scene::demo("courtyard", DemoOptions{0, 1});
  scene.lights =
      randomLights(count, seed, minRange, maxRange, camera ? *camera : scene.cameras.at(0));
  return scene;
}

// The largest difference between two images of one size, relative to each pixel's value
// (+1e-6, so that black pixels compare absolutely).
double worstRelativeDifference(const ImageData& a, const ImageData& b) {
  EXPECT_EQ(a.pixels.size(), b.pixels.size());
  double worst = 0.0;
  for (size_t i = 0; i < std::min(a.pixels.size(), b.pixels.size()); ++i) {
    const double x = a.pixels[i], y = b.pixels[i];
    worst = std::max(worst, std::abs(x - y) / (std::max(std::abs(x), std::abs(y)) + 1e-6));
  }
  return worst;
}

struct CullResult {
  size_t falseNegatives = 0, listed = 0, falsePositives = 0, reachingPairs = 0;
};

CullResult checkCulling(const std::shared_ptr<Context>& ctx, uint32_t lightCount, uint32_t w,
                        uint32_t h, float minRange, float maxRange, uint32_t tileSize,
                        uint32_t capacity = 4096, const Camera* camera = nullptr,
                        CullingMode mode = CullingMode::Bounds) {
  Scene scene = litCourtyard(lightCount, lightCount + tileSize, minRange, maxRange, camera);
  const Camera cam = camera ? *camera : scene.cameras.at(0);
  Settings st;
  st.width = w;
  st.height = h;
  st.tileSize = tileSize;
  st.tileCapacity = capacity;
  st.culling = mode;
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
      "culling %-6s %6u lights %ux%u tile %2u: %zu reaching light-pixel pairs, %zu false "
      "negatives, %zu of %zu listed light-tile pairs reach no pixel (%.1f%% false "
      "positives)\n",
      std::string(toString(mode)).c_str(), lightCount, w, h, tileSize, r.reachingPairs,
      r.falseNegatives, r.falsePositives, r.listed,
      r.listed ? 100.0 * double(r.falsePositives) / double(r.listed) : 0.0);
  return r;
}

}  // namespace

// Every culling mode over the same matrix: light counts, tile sizes, the 65536-light case.
class CullingModeTest : public GpuTest, public ::testing::WithParamInterface<CullingMode> {};

TEST_P(CullingModeTest, HasNoFalseNegatives) {
  const CullingMode mode = GetParam();
  for (uint32_t n : {1u, 64u, 4096u}) {
    CullResult r = checkCulling(ctx, n, 96, 54, 0.2f, 6.0f, 16, 4096, nullptr, mode);
    EXPECT_EQ(r.falseNegatives, 0u) << n << " lights";
    EXPECT_GT(r.reachingPairs, 0u);
  }
  // 65536 small lights (2-20 cm) at a small size with 8 px tiles keeps every list within
  // capacity and the brute force cheap.
  CullResult big = checkCulling(ctx, 65536, 64, 36, 0.02f, 0.2f, 8, 16384, nullptr, mode);
  EXPECT_EQ(big.falseNegatives, 0u);
  for (uint32_t tile : {8u, 32u})
    EXPECT_EQ(checkCulling(ctx, 256, 96, 54, 0.2f, 6.0f, tile, 4096, nullptr, mode).falseNegatives,
              0u);
}

TEST_P(CullingModeTest, OrthographicHasNoFalseNegatives) {
  // Parallel view rays: a tile's volume is a box, not a frustum slice.
  const Camera top = Camera::ortho({2, 14, 6}, {0, 0, 0}, 9.0f, 1.0f, 40.0f);
  for (uint32_t n : {64u, 4096u}) {
    CullResult r = checkCulling(ctx, n, 96, 54, 0.2f, 6.0f, 16, 4096, &top, GetParam());
    EXPECT_EQ(r.falseNegatives, 0u) << n << " lights";
    EXPECT_GT(r.reachingPairs, 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, CullingModeTest,
                         ::testing::Values(CullingMode::Bounds, CullingMode::Mask,
                                           CullingMode::Boxes),
                         [](const ::testing::TestParamInfo<CullingMode>& i) {
                           return std::string(toString(i.param));
                         });

TEST_F(GpuTest, DeferredShadingRefusesMoreLightsThanLavapipesLoopLimit) {
  // The device's own limits: on llvmpipe every loop of a shader invocation stops after 65535
  // iterations in all, so a deferred pixel looping over 70000 lights would skip the last
  // ones; the renderer says so instead of drawing it. Tiled shading loops over each tile's
  // list (at most its capacity) and renders the same scene.
  const bool llvmpipe = ctx->driverInfo().find("llvmpipe") != std::string::npos ||
                        ctx->deviceName().find("llvmpipe") != std::string::npos;
  if (!llvmpipe) GTEST_SKIP() << "no loop limit on " << ctx->deviceName();
  EXPECT_EQ(ctx->limits().maxShaderLoopIterations, 65535u);
  const Scene scene = litCourtyard(70000, 5, 0.02f, 0.2f);
  const Camera cam = scene.cameras.at(0);
  Settings st;
  st.width = 64;
  st.height = 36;
  st.mode = LightingMode::Deferred;
  try {
    Renderer(ctx, st).render(scene, cam);
    ADD_FAILURE() << "70000 lights in the deferred mode rendered on llvmpipe";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("loop iterations"), std::string::npos) << e.what();
  }
  st.mode = LightingMode::Tiled;
  st.readTileLists = true;
  const Frame f = Renderer(ctx, st).render(scene, cam);
  // Above GLOAM_CULL_SERIAL_MAX_LIGHTS the culling takes a work group per tile; its lists
  // hold lights (the count of the fullest tile is what it wanted, before the capacity).
  size_t listed = 0;
  for (uint32_t n : f.tiles.counts) listed += n;
  EXPECT_GT(listed, 0u);
  EXPECT_GT(f.tiles.maxWanted, 0u);
  EXPECT_LE(*std::max_element(f.tiles.counts.begin(), f.tiles.counts.end()), f.tiles.capacity);
}

TEST_F(GpuTest, TighterCullingListsASubsetOfBoundsAndTheSameImage) {
  // The mask and the boxes only remove lights from the bounds mode's lists, and only lights
  // that reach no pixel of the tile, so the lit image is the same up to the order the lights
  // are summed in.
  const Scene scene = litCourtyard(256, 11, 0.2f, 6.0f);
  const Camera cam = scene.cameras.at(0);
  Settings st;
  st.width = 96;
  st.height = 54;
  st.tileCapacity = 1024;
  st.hdr32 = true;
  st.readTileLists = true;
  st.aovs = AovSet::of({Aov::Depth});
  st.culling = CullingMode::Bounds;
  const Frame bounds = Renderer(ctx, st).render(scene, cam);
  // One invocation per tile tests the lights in turn: each bounds list is in light order
  // (so shading sums a pixel's lights in the same order on every device), without repeats.
  size_t listed = 0;
  for (size_t tile = 0; tile < bounds.tiles.counts.size(); ++tile) {
    const uint32_t* b = bounds.tiles.indices.data() + tile * bounds.tiles.capacity;
    for (uint32_t i = 1; i < bounds.tiles.counts[tile]; ++i)
      EXPECT_LT(b[i - 1], b[i]) << "tile " << tile << " entry " << i;
    listed += bounds.tiles.counts[tile];
  }
  EXPECT_GT(listed, bounds.tiles.counts.size()) << "too few lists to show an order";
  for (CullingMode mode : {CullingMode::Mask, CullingMode::Boxes}) {
    SCOPED_TRACE(std::string(toString(mode)));
    st.culling = mode;
    const Frame mask = Renderer(ctx, st).render(scene, cam);
    ASSERT_EQ(bounds.tiles.counts.size(), mask.tiles.counts.size());
    size_t droppedPairs = 0;
    for (size_t tile = 0; tile < mask.tiles.counts.size(); ++tile) {
      const uint32_t* b = bounds.tiles.indices.data() + tile * bounds.tiles.capacity;
      const uint32_t* m = mask.tiles.indices.data() + tile * mask.tiles.capacity;
      const std::set<uint32_t> listedByBounds(b, b + bounds.tiles.counts[tile]);
      for (uint32_t i = 0; i < mask.tiles.counts[tile]; ++i)
        EXPECT_TRUE(listedByBounds.count(m[i])) << "tile " << tile << " light " << m[i];
      droppedPairs += bounds.tiles.counts[tile] - mask.tiles.counts[tile];
    }
    EXPECT_GT(droppedPairs, 0u) << "nothing dropped: the comparison proves nothing";
    // Tolerance: float sums of up to a few hundred terms in another order, relative 1e-5 of the
    // pixel's value (measured worst: printed below).
    const double worst = worstRelativeDifference(bounds.beauty, mask.beauty);
    EXPECT_LT(worst, 1e-5);
    std::printf("%s vs bounds: %zu light-tile pairs dropped, worst relative difference %.3g\n",
                std::string(toString(mode)).c_str(), droppedPairs, worst);
  }
}

TEST_F(GpuTest, ShadingReadsTheSameLightsAsTexelsAsFromStorageBuffers) {
  // The shading pass reads lights and tile lists through texel-buffer views where the device
  // holds them (FramePlan::texelLightReads), else as storage buffers: a renderer told that
  // views hold 16 texels takes the storage path. Both must light every pixel alike, tiled
  // (the lists) and deferred (every light), spot and point lights and the sun.
  const Scene scene = litCourtyard(96, 17, 0.5f, 6.0f);
  const Camera cam = scene.cameras.at(0);
  for (LightingMode mode : {LightingMode::Tiled, LightingMode::Deferred}) {
    SCOPED_TRACE(std::string(toString(mode)));
    Settings st;
    st.width = 160;
    st.height = 90;
    st.hdr32 = true;
    st.mode = mode;
    st.aovs = AovSet::of({Aov::Depth});
    Renderer texelRenderer(ctx, st);
    const Frame texel = texelRenderer.render(scene, cam);
    RendererOptions small;
    small.maxTexelBufferElements = 16;
    Renderer storageRenderer(ctx, st, small);
    const Frame storage = storageRenderer.render(scene, cam);
    EXPECT_TRUE(texelRenderer.plan().texelLightReads);
    EXPECT_FALSE(storageRenderer.plan().texelLightReads);
    // Tolerance: the same sums compiled from other loads (LLVM may fuse other multiply-adds),
    // relative 1e-5 of the pixel's value; lit pixels must exist for the check to mean much.
    double lit = 0.0;
    for (float v : texel.beauty.pixels) lit += v;
    EXPECT_GT(lit, 0.0);
    const double worst = worstRelativeDifference(texel.beauty, storage.beauty);
    EXPECT_LT(worst, 1e-5);
    std::printf("%s: texel vs storage reads, worst relative difference %.3g\n",
                std::string(toString(mode)).c_str(), worst);
  }
}

TEST_F(GpuTest, EmptyTilesShadeWithoutTheLightLoopAsWithIt) {
  // FramePlan::shadingTileClasses: the tiles that list a light and those whose list is empty
  // are listed (shading/classify) and shaded by two indirect dispatches, the second without
  // the light loop. Every pixel must come out as from the one dispatch over every pixel
  // (Settings::tileClasses off): a tile listed in the wrong class, or a pixel of a tile that
  // neither dispatch reaches, would show here. Small lights leave most tiles empty; each
  // tile size maps its 8x8 groups differently; the diffuse-only SSR image is written by both
  // dispatches too.
  const Scene scene = litCourtyard(12, 23, 0.4f, 1.5f);
  const Camera cam = scene.cameras.at(0);
  for (uint32_t tileSize : {8u, 16u, 32u}) {
    SCOPED_TRACE("tile size " + std::to_string(tileSize));
    Settings st;
    st.width = 168;  // not a multiple of any tile size: edge tiles cover the border
    st.height = 90;
    st.tileSize = tileSize;
    st.hdr32 = tileSize == 32;
    st.ssr.diffuseOnly = true;
    st.readTileLists = true;
    st.aovs = AovSet::of({Aov::Depth, Aov::Reflection});
    Renderer classed(ctx, st);
    const Frame a = classed.render(scene, cam);
    Settings one = st;
    one.tileClasses = false;
    Renderer single(ctx, one);
    const Frame b = single.render(scene, cam);
    ASSERT_TRUE(classed.plan().shadingTileClasses);
    ASSERT_FALSE(single.plan().shadingTileClasses);
    // Both classes must be there, among the tiles that hold geometry: count the tiles of
    // each class with a covered pixel (depth > 0).
    const TileLists& t = a.tiles;
    const ImageData* depth = a.find(Aov::Depth);
    ASSERT_NE(depth, nullptr);
    std::vector<bool> covered(size_t(t.tilesX) * t.tilesY, false);
    for (uint32_t y = 0; y < st.height; ++y)
      for (uint32_t x = 0; x < st.width; ++x)
        if (depth->pixels[size_t(y) * st.width + x] > 0.0f)
          covered[(y / tileSize) * t.tilesX + x / tileSize] = true;
    size_t lit = 0, empty = 0;
    for (size_t i = 0; i < covered.size(); ++i)
      if (covered[i]) (t.counts[i] > 0 ? lit : empty) += 1;
    EXPECT_GT(lit, 0u);
    EXPECT_GT(empty, 0u);
    // Tolerance: the same arithmetic compiled into other pipelines (measured on lavapipe:
    // bit-identical), relative 1e-6 of each pixel's value.
    const double worst = worstRelativeDifference(a.beauty, b.beauty);
    EXPECT_LT(worst, 1e-6);
    const double worstReflection =
        worstRelativeDifference(*a.find(Aov::Reflection), *b.find(Aov::Reflection));
    EXPECT_LT(worstReflection, 1e-6);
    std::printf("tile size %u: %zu lit and %zu empty covered tiles, worst relative difference "
                "%.3g (beauty), %.3g (reflection)\n",
                tileSize, lit, empty, worst, worstReflection);
  }
}

TEST_F(GpuTest, MaskCullingBinsEveryPixelLikeTheCpu) {
  // The 32-bin depth mask of each tile against the same binning on the CPU, from the depth
  // AOV: bounds the tile's covered pixels' view depths, widened as the shader widens them
  // (x (1 -/+ 1e-4)), 32 equal bins between. A pixel clearly inside a bin must have set its
  // bit; every bit set must be explained by a pixel at most rounding away from that bin. The
  // margin covers the AOV's depth decode against the shader's (relative 1e-5).
  const Scene scene = litCourtyard(16, 5, 0.2f, 6.0f);
  const Camera cam = scene.cameras.at(0);
  Settings st;
  st.width = 96;
  st.height = 54;
  st.culling = CullingMode::Mask;
  st.readTileLists = true;
  st.aovs = AovSet::of({Aov::Depth});
  for (uint32_t tileSize : {8u, 16u, 32u}) {
    st.tileSize = tileSize;
    const Frame f = Renderer(ctx, st).render(scene, cam);
    const ImageData& depth = *f.find(Aov::Depth);
    const TileLists& t = f.tiles;
    ASSERT_EQ(t.masks.size(), size_t(t.tilesX) * t.tilesY);
    size_t gappy = 0, checkedPixels = 0;
    for (uint32_t ty = 0; ty < t.tilesY; ++ty) {
      for (uint32_t tx = 0; tx < t.tilesX; ++tx) {
        const uint32_t gpu = t.masks[size_t(ty) * t.tilesX + tx];
        std::vector<double> ts;
        for (uint32_t y = ty * tileSize; y < std::min(st.height, (ty + 1) * tileSize); ++y)
          for (uint32_t x = tx * tileSize; x < std::min(st.width, (tx + 1) * tileSize); ++x)
            if (depth.at(x, y, 0) > 0.0f) ts.push_back(depth.at(x, y, 0));
        SCOPED_TRACE("tile size " + std::to_string(tileSize) + " tile (" + std::to_string(tx) +
                     ", " + std::to_string(ty) + ")");
        if (ts.empty()) {
          EXPECT_EQ(gpu, 0u);
          continue;
        }
        const double lo = *std::min_element(ts.begin(), ts.end()) * (1.0 - 1e-4);
        const double hi = *std::max_element(ts.begin(), ts.end()) * (1.0 + 1e-4);
        const double scale = 32.0 / (hi - lo);
        const double margin = 0.01 + scale * 1e-5 * hi;
        uint32_t explained = 0;
        for (double v : ts) {
          const double bin = (v - lo) * scale;
          const int b0 = std::clamp(int(std::floor(bin - margin)), 0, 31);
          const int b1 = std::clamp(int(std::floor(bin + margin)), 0, 31);
          for (int b = b0; b <= b1; ++b) explained |= 1u << b;
          if (b0 == b1) {
            EXPECT_TRUE(gpu & (1u << b0)) << "pixel depth " << v << " bin " << b0;
            ++checkedPixels;
          }
        }
        EXPECT_EQ(gpu & ~explained, 0u) << "bits no pixel sets: " << (gpu & ~explained);
        const int first = std::countr_zero(gpu), last = 31 - std::countl_zero(gpu);
        gappy += std::popcount(gpu) < last - first + 1;
      }
    }
    // Silhouettes (columns against the far wall) leave empty bins between their depths.
    EXPECT_GT(gappy, 0u) << "no tile with an empty bin between two surfaces";
    EXPECT_GT(checkedPixels, size_t(st.width) * st.height / 2);
    std::printf("mask: tile %u, %zu tiles with empty bins inside their range\n", tileSize, gappy);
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
