// The floor kernels of `gloam bench --floor` (engine/src/bench/) compute what they say, on
// tiny images against a CPU computation of the same definition, so a kernel that drops its
// taps, its lights or a write fails here. No test looks at a time.
#include <cmath>
#include <cstring>
#include <random>

#include <glm/gtc/packing.hpp>

#include "bench/floor_bench.h"
#include "bench/floor_kernels.h"
#include "gpu_fixture.h"
#include "graph_run.h"
#include "shared/color.h"
#include "shared/octahedral.h"
#include "frame/readback.h"
#include "vk/device.h"
#include "vk/resources.h"

using namespace gloam;
using gloam::test::GpuTest;

namespace {

constexpr VkImageUsageFlags kInputUsage =
    VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
constexpr VkImageUsageFlags kOutputUsage =
    VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;

struct Host {
  std::vector<float> values;
  uint32_t w, h;
  float at(int x, int y) const {  // clamped, as the kernel fetches
    x = std::clamp(x, 0, int(w) - 1);
    y = std::clamp(y, 0, int(h) - 1);
    return values[size_t(y) * w + size_t(x)];
  }
};

Host randomImage(uint32_t w, uint32_t h, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> u(0, 64);
  Host img{std::vector<float>(size_t(w) * h), w, h};
  for (float& v : img.values) v = float(u(rng));  // small integers: sums are exact
  return img;
}

// The taps kernel's definition, written from shared/floor.h: per input the mean over its
// window of (r + g + b + a); an R32F texel reads (r, 0, 0, 1).
float tapsReference(const std::vector<std::pair<Host, floors::Gather>>& inputs, int x, int y) {
  float v = 0.0f;
  for (const auto& [img, g] : inputs) {
    const floors::TapWindow win = floors::tapWindow(g, x, y);
    float sum = 0.0f;
    for (uint32_t k = 0; k < g.taps; ++k)
      sum += img.at(win.baseX + int(k % uint32_t(win.side)) * int(g.stride),
                    win.baseY + int(k / uint32_t(win.side)) * int(g.stride)) +
             1.0f;
    v += sum / float(g.taps);
  }
  return v;
}

}  // namespace

TEST_F(GpuTest, FloorTapsKernelGathersItsWindowAndWritesBothOutputs) {
  vk::Device& device = ctx->device();
  // Input a: 13 taps 2 texels apart centred on the texel (SSAO-like); input b: a 2x2 block
  // at twice the output's resolution (pyramid-like); outputs 7x5, both written.
  const uint32_t ow = 7, oh = 5;
  const Host a = randomImage(ow, oh, 1), b = randomImage(2 * ow, 2 * oh, 2);
  const floors::Gather ga{{}, 13, 1, 2, 0}, gb{{}, 4, 2, 1, 0};
  vk::Image ia(device, {"test.floor_a", VK_FORMAT_R32_SFLOAT, a.w, a.h, 1, kInputUsage});
  vk::Image ib(device, {"test.floor_b", VK_FORMAT_R32_SFLOAT, b.w, b.h, 1, kInputUsage});
  vk::Image o0(device, {"test.floor_out0", VK_FORMAT_R32_SFLOAT, ow, oh, 1, kOutputUsage});
  vk::Image o1(device, {"test.floor_out1", VK_FORMAT_R32_SFLOAT, ow, oh, 1, kOutputUsage});
  const size_t aBytes = a.values.size() * 4, bBytes = b.values.size() * 4;
  vk::Buffer upload(device, "test.floor_upload", aBytes + bBytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                    vk::MemoryUsage::Upload);
  std::memcpy(upload.mapped(), a.values.data(), aBytes);
  std::memcpy(static_cast<char*>(upload.mapped()) + aBytes, b.values.data(), bBytes);
  const size_t outBytes = size_t(ow) * oh * 4;
  vk::Buffer readback(device, "test.floor_readback", 2 * outBytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      vk::MemoryUsage::Readback);

  graph::FrameGraph g;
  const graph::BufferRef up = g.importBuffer(upload);
  const graph::ImageRef ra = g.importImage(ia), rb = g.importImage(ib);
  test::addUpload(g, ra, up, 0);
  test::addUpload(g, rb, up, aBytes);
  const graph::ImageRef r0 = g.importImage(o0), r1 = g.importImage(o1);
  floors::Gather ia_ = ga, ib_ = gb;
  ia_.image = ra;
  ib_.image = rb;
  floors::addTaps(g, "floor/test", {ia_, ib_}, {r0}, {r1});
  const graph::BufferRef rbk = test::importReadback(g, readback);
  test::addDownload(g, r0, 0, rbk, 0);
  test::addDownload(g, r1, 0, rbk, outBytes);
  test::runGraph(device, std::move(g), "floor taps test");
  readback.invalidate();
  const float* out = static_cast<const float*>(readback.mapped());
  size_t bad = 0;
  for (uint32_t y = 0; y < oh; ++y)
    for (uint32_t x = 0; x < ow; ++x) {
      const float want = tapsReference({{a, ga}, {b, gb}}, int(x), int(y));
      const size_t i = size_t(y) * ow + x;
      bad += std::abs(out[i] - want) > 1e-4f * want ||
             std::abs(out[ow * oh + i] - want) > 1e-4f * want;
    }
  EXPECT_EQ(bad, 0u);
  // Spot values, independent of tapWindow: texel (0,0) of b's 2x2 block is b(0..1, 0..1).
  const float b00 = (b.at(0, 0) + b.at(1, 0) + b.at(0, 1) + b.at(1, 1)) / 4.0f + 1.0f;
  EXPECT_NEAR(out[0] - tapsReference({{a, ga}}, 0, 0), b00, 1e-4f);
}

TEST_F(GpuTest, FloorBlurStagesItsWindowAndAveragesSixteenTaps) {
  // 19x13 (partial work groups at the right and bottom): raw AO in eighths 1..8 (exact in
  // R16F, never 0, so a dropped tap moves the mean by at least 1/128), depth and normals
  // random; out = the mean of the 4x4 window at offsets -2..+1 (clamped) + depth + both
  // normal channels at the centre. Tolerance 4e-3: the R16F output's rounding below 4.
  vk::Device& device = ctx->device();
  const uint32_t w = 19, h = 13, px = w * h;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> eighth(1, 8);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<uint16_t> ao(px);
  std::vector<float> aoValue(px), depth(px);
  std::vector<uint32_t> normals(px);
  for (uint32_t i = 0; i < px; ++i) {
    aoValue[i] = float(eighth(rng)) / 8.0f;
    ao[i] = uint16_t(glm::packHalf1x16(aoValue[i]));
    depth[i] = u(rng);
    normals[i] = glm::packSnorm2x16(glm::vec2(u(rng) * 2.0f - 1.0f, u(rng) * 2.0f - 1.0f));
  }
  std::vector<char> bytes(2 * px + 4 * px + 4 * px + 16);
  const size_t depthAt = (2 * px + 15) & ~size_t(15), normalsAt = depthAt + 4 * px;
  bytes.resize(normalsAt + 4 * px);
  std::memcpy(bytes.data(), ao.data(), 2 * px);
  std::memcpy(bytes.data() + depthAt, depth.data(), 4 * px);
  std::memcpy(bytes.data() + normalsAt, normals.data(), 4 * px);
  vk::Buffer upload(device, "test.floor_upload", bytes.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                    vk::MemoryUsage::Upload);
  std::memcpy(upload.mapped(), bytes.data(), bytes.size());
  vk::Image iao(device, {"test.floor_ao_raw", VK_FORMAT_R16_SFLOAT, w, h, 1, kInputUsage});
  vk::Image idepth(device, {"test.floor_depth", VK_FORMAT_R32_SFLOAT, w, h, 1, kInputUsage});
  vk::Image inormals(device, {"test.floor_normals", VK_FORMAT_R16G16_SNORM, w, h, 1, kInputUsage});
  vk::Image iout(device, {"test.floor_ao", VK_FORMAT_R16_SFLOAT, w, h, 1, kOutputUsage});
  vk::Buffer readback(device, "test.floor_readback", 2 * px, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      vk::MemoryUsage::Readback);
  graph::FrameGraph g;
  const graph::BufferRef up = g.importBuffer(upload);
  const graph::ImageRef rao = g.importImage(iao), rdepth = g.importImage(idepth),
                        rnormals = g.importImage(inormals), rout = g.importImage(iout);
  test::addUpload(g, rao, up, 0);
  test::addUpload(g, rdepth, up, depthAt);
  test::addUpload(g, rnormals, up, normalsAt);
  floors::addBlur(g, "floor/test_blur", rao, rdepth, rnormals, rout);
  test::addDownload(g, rout, 0, test::importReadback(g, readback), 0);
  test::runGraph(device, std::move(g), "floor blur test");
  readback.invalidate();
  const uint16_t* got = static_cast<const uint16_t*>(readback.mapped());
  size_t bad = 0;
  for (int y = 0; y < int(h); ++y)
    for (int x = 0; x < int(w); ++x) {
      float sum = 0.0f;
      for (int dy = -2; dy <= 1; ++dy)
        for (int dx = -2; dx <= 1; ++dx) {
          const int qx = std::clamp(x + dx, 0, int(w) - 1), qy = std::clamp(y + dy, 0, int(h) - 1);
          sum += aoValue[size_t(qy) * w + size_t(qx)];
        }
      const size_t i = size_t(y) * w + size_t(x);
      const glm::vec2 n = glm::unpackSnorm2x16(normals[i]);
      const float want = sum / 16.0f + depth[i] + n.x + n.y;
      bad += std::abs(glm::unpackHalf1x16(got[i]) - want) > 4e-3f;
    }
  EXPECT_EQ(bad, 0u);
}

TEST_F(GpuTest, FloorCullingCountsTheLightsThatReachEachTilesDepthBounds) {
  vk::Device& device = ctx->device();
  const uint32_t tx = 5, ty = 3, lights = 40;
  // Depth bounds per tile (closest, farthest), and lights in tile space with radii.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> closest(tx * ty), farthest(tx * ty);
  for (uint32_t i = 0; i < tx * ty; ++i) {
    closest[i] = 0.25f + 0.5f * u(rng);
    farthest[i] = closest[i] - 0.25f * u(rng);
  }
  std::vector<glm::vec4> spheres(lights);
  for (glm::vec4& s : spheres) s = {u(rng) * tx, u(rng) * ty, u(rng), 0.1f + 0.8f * u(rng)};
  const VkImageUsageFlags in = kInputUsage;
  vk::Image ic(device, {"test.floor_closest", VK_FORMAT_R32_SFLOAT, tx, ty, 1, in});
  vk::Image ifa(device, {"test.floor_farthest", VK_FORMAT_R32_SFLOAT, tx, ty, 1, in});
  vk::Buffer upload(device, "test.floor_upload", 8 * tx * ty, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                    vk::MemoryUsage::Upload);
  std::memcpy(upload.mapped(), closest.data(), 4 * tx * ty);
  std::memcpy(static_cast<char*>(upload.mapped()) + 4 * tx * ty, farthest.data(), 4 * tx * ty);
  vk::Buffer sphereBuffer(device, "test.floor_spheres", 16 * lights,
                          VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUsage::Upload);
  std::memcpy(sphereBuffer.mapped(), spheres.data(), 16 * lights);
  vk::Buffer readback(device, "test.floor_readback", 4 * tx * ty, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      vk::MemoryUsage::Readback);

  graph::FrameGraph g;
  const graph::BufferRef up = g.importBuffer(upload);
  const graph::ImageRef rc = g.importImage(ic), rf = g.importImage(ifa);
  test::addUpload(g, rc, up, 0);
  test::addUpload(g, rf, up, 4 * tx * ty);
  const graph::ImageRef counts = floors::addCulling(
      g, "floor/test_culling", g.importBuffer(sphereBuffer), lights, rc, rf, 0, tx, ty);
  test::addDownload(g, counts, 0, test::importReadback(g, readback), 0);
  test::runGraph(device, std::move(g), "floor culling test");
  readback.invalidate();
  const uint32_t* got = static_cast<const uint32_t*>(readback.mapped());
  uint32_t total = 0;
  for (uint32_t y = 0; y < ty; ++y)
    for (uint32_t x = 0; x < tx; ++x) {
      const uint32_t t = y * tx + x;
      const glm::vec3 lo(float(x), float(y), std::min(closest[t], farthest[t]));
      const glm::vec3 hi(float(x + 1), float(y + 1), std::max(closest[t], farthest[t]));
      uint32_t want = 0;
      for (const glm::vec4& s : spheres) {
        const glm::vec3 c(s);
        const glm::vec3 e = c - glm::clamp(c, lo, hi);
        want += glm::dot(e, e) <= s.w * s.w ? 1u : 0u;
      }
      EXPECT_EQ(got[t], want) << "tile " << x << "," << y;
      total += want;
    }
  EXPECT_GT(total, 0u);                // some lights reach some tiles...
  EXPECT_LT(total, lights * tx * ty);  // ...and some do not: the test can tell them apart
}

TEST_F(GpuTest, FloorBenchRunsEveryFloorOfARealFrame) {
  // The floors of a small balanced frame: one per timed pass that has a floor, each run
  // `repeats` times, under validation (the fixture fails on any message).
  Scene scene = Scene::demo("courtyard");
  Settings s;
  s.width = 64, s.height = 36;
  applyPreset(s, Preset::Balanced);
  Renderer renderer(ctx, s);
  const Frame frame = renderer.render(scene, scene.cameras.at(0));
  floors::FloorFrame f{s, renderer.plan(), 3.0, uint32_t(scene.lights.size())};
  floors::FloorBench bench(ctx->device(), f);
  std::vector<std::string> expected;
  for (const PassTiming& t : frame.stats.passes)
    if (floors::noFloorReason(t.name).empty()) expected.push_back(t.name);
  std::vector<std::string> have;
  for (const floors::Floor& fl : bench.floors()) {
    have.push_back(fl.pass);
    EXPECT_GT(fl.bytes, 0u) << fl.pass;
    EXPECT_FALSE(fl.definition.empty()) << fl.pass;
  }
  EXPECT_EQ(have, expected);
  const auto runs = bench.run(2);
  for (const std::string& p : expected) {
    ASSERT_TRUE(runs.count(p)) << p;
    EXPECT_EQ(runs.at(p).size(), 2u) << p;
  }
  // The bandwidth copy records and completes under validation too (its figure is not checked).
  floors::FloorBench::measureBandwidth(ctx->device(), 1 << 20);
}

TEST_F(GpuTest, FloorShadingDecodesTheGBufferAndAddsEveryLight) {
  // 6x4 pixels of random G-buffer bytes, 5 lights, the RGBA32F variant (no half-float
  // rounding in the comparison), against the kernel's definition evaluated with the shared
  // decode functions.
  vk::Device& device = ctx->device();
  const uint32_t w = 6, h = 4, n = 5, px = w * h;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> depth(px), ao(px);
  std::vector<uint32_t> g0(px), g1(px), g2(px);
  std::vector<glm::vec4> hdr(px), lights(2 * n);
  auto byte = [&] { return uint32_t(u(rng) * 255.0f); };
  for (uint32_t i = 0; i < px; ++i) {
    depth[i] = u(rng);
    ao[i] = u(rng);
    g0[i] = byte() | byte() << 8 | byte() << 16 | 255u << 24;
    const glm::vec2 oct =
        shared::octEncode(glm::normalize(glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, 1.0f)));
    g1[i] = glm::packSnorm2x16(oct);
    g2[i] = byte() | byte() << 8;
    hdr[i] = {u(rng), u(rng), u(rng), 1.0f};
  }
  for (uint32_t l = 0; l < n; ++l) {
    lights[2 * l] = {u(rng) * 2.0f - 1.0f, u(rng) * 2.0f - 1.0f, 1.0f + u(rng), 1.5f + u(rng)};
    lights[2 * l + 1] = {u(rng), u(rng), u(rng), 0.0f};
  }
  std::vector<uint16_t> aoHalf(px);
  for (uint32_t i = 0; i < px; ++i) aoHalf[i] = uint16_t(glm::packHalf1x16(ao[i]));
  std::vector<char> bytes;
  std::vector<size_t> offsets;
  auto append = [&](const void* p, size_t size) {
    offsets.push_back(bytes.size());
    bytes.insert(bytes.end(), static_cast<const char*>(p), static_cast<const char*>(p) + size);
    bytes.resize((bytes.size() + 15) & ~size_t(15));
  };
  append(depth.data(), 4 * px);
  append(g0.data(), 4 * px);
  append(g1.data(), 4 * px);
  append(g2.data(), 4 * px);
  append(aoHalf.data(), 2 * px);
  append(hdr.data(), 16 * px);
  vk::Buffer upload(device, "test.floor_upload", bytes.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                    vk::MemoryUsage::Upload);
  std::memcpy(upload.mapped(), bytes.data(), bytes.size());
  vk::Buffer lightBuffer(device, "test.floor_lights", 16 * lights.size(),
                         VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, vk::MemoryUsage::Upload);
  std::memcpy(lightBuffer.mapped(), lights.data(), 16 * lights.size());
  vk::Buffer readback(device, "test.floor_readback", 16 * px, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      vk::MemoryUsage::Readback);
  const VkFormat formats[] = {VK_FORMAT_R32_SFLOAT,   VK_FORMAT_R8G8B8A8_UNORM,
                              VK_FORMAT_R16G16_SNORM, VK_FORMAT_R8G8B8A8_UNORM,
                              VK_FORMAT_R16_SFLOAT,   VK_FORMAT_R32G32B32A32_SFLOAT};
  std::vector<vk::Image> images;
  for (uint32_t i = 0; i < 6; ++i)
    images.emplace_back(device,
                        vk::ImageDesc{"test.floor_in" + std::to_string(i), formats[i], w, h, 1,
                                      i == 5 ? kInputUsage | kOutputUsage : kInputUsage});

  graph::FrameGraph g;
  const graph::BufferRef up = g.importBuffer(upload);
  std::vector<graph::ImageRef> refs;
  for (uint32_t i = 0; i < 6; ++i) {
    refs.push_back(g.importImage(images[i]));
    test::addUpload(g, refs[i], up, offsets[i]);
  }
  floors::addShading(
      g, "floor/test_shading",
      {g.importBuffer(lightBuffer), refs[0], refs[1], refs[2], refs[3], refs[4], refs[5]}, n);
  test::addDownload(g, refs[5], 0, test::importReadback(g, readback), 0);
  test::runGraph(device, std::move(g), "floor shading test");
  readback.invalidate();
  const glm::vec4* got = static_cast<const glm::vec4*>(readback.mapped());
  size_t bad = 0;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      const uint32_t i = y * w + x;
      const glm::vec4 c0 = glm::unpackUnorm4x8(g0[i]), c2 = glm::unpackUnorm4x8(g2[i]);
      const glm::vec3 albedo = shared::srgbDecode(glm::vec3(c0));
      const glm::vec3 nrm = shared::octDecode(glm::unpackSnorm2x16(g1[i]));
      const glm::vec3 P((glm::vec2(x, y) + 0.5f) / glm::vec2(w, h) * 2.0f - 1.0f, depth[i]);
      glm::vec3 c = glm::vec3(hdr[i]) + albedo * (0.03f * glm::unpackHalf1x16(aoHalf[i]));
      const glm::vec3 diffuse = albedo * (1.0f - c2.g) * (1.0f - 0.5f * c2.r);
      for (uint32_t l = 0; l < n; ++l) {
        const glm::vec3 L = glm::vec3(lights[2 * l]) - P;
        const float d2 = std::max(glm::dot(L, L), 1e-4f);
        const float window =
            glm::clamp(1.0f - d2 / (lights[2 * l].w * lights[2 * l].w), 0.0f, 1.0f);
        c += glm::vec3(lights[2 * l + 1]) * diffuse *
             (std::max(glm::dot(nrm, L), 0.0f) / std::sqrt(d2) * window / d2);
      }
      const glm::vec3 diff = glm::abs(glm::vec3(got[i]) - c);
      bad += glm::any(glm::greaterThan(diff, 1e-4f + 1e-3f * glm::abs(c)));
      // The lights made a difference the comparison can see.
      EXPECT_GT(glm::length(c - glm::vec3(hdr[i])), 0.0f);
    }
  EXPECT_EQ(bad, 0u);
}

TEST(FloorBench, LightEvaluationsPerPixelCountTheTileListsOfCoveredPixelsOnly) {
  // 4x2 pixels, tiles of 2: tile 0 lists 3 lights, tile 1 lists 5; pixel (3,1) is sky. Every
  // covered pixel also evaluates the 1 directional light.
  Frame f;
  ImageData depth;
  depth.width = 4, depth.height = 2, depth.channels = {"Z"};
  depth.pixels = {1, 1, 1, 1, 1, 1, 1, 0};
  f.aovs[Aov::Depth] = depth;
  f.tiles.tileSize = 2, f.tiles.tilesX = 2, f.tiles.tilesY = 1;
  f.tiles.counts = {3, 5};
  EXPECT_DOUBLE_EQ(floors::lightEvaluationsPerPixel(f, true, 9, 1), (4 * 4 + 3 * 6) / 8.0);
  EXPECT_DOUBLE_EQ(floors::lightEvaluationsPerPixel(f, false, 9, 1), 7 * 10 / 8.0);
  f.aovs.clear();
  EXPECT_LT(floors::lightEvaluationsPerPixel(f, true, 9, 1), 0.0);
}

// The G-buffer's raster floor draws what the G-buffer pass draws: the same draws, triangles
// and culling through the frame's camera give the same depth. On the `lights` demo (no
// alpha-tested draw, whose discards the floor does not make) at 96x54 every pixel's coverage
// matches and its view distance agrees within 1e-4 relative (the floor multiplies one
// clip-from-object matrix, the real pass the model and then the view-projection).
TEST_F(GpuTest, FloorRasterDrawsTheGBufferPassesDepth) {
  Scene scene = Scene::demo("lights");
  const Camera cam = scene.cameras.at(0);
  Settings s;
  s.width = 96, s.height = 54;
  applyPreset(s, Preset::Balanced);
  s.aovs = AovSet::of({Aov::Depth});
  const Frame frame = Renderer(ctx, s).render(scene, cam);
  const ImageData& want = *frame.find(Aov::Depth);

  const floors::RasterGeometry geo =
      floors::rasterGeometry(scene, cam.projection(96.0f / 54.0f) * cam.view());
  ASSERT_GT(geo.draws.size(), 1u);
  vk::Device& d = ctx->device();
  vk::Buffer vb = vk::uploadBuffer(d, "test.raster_vertices", geo.positions.data(),
                                   geo.positions.size() * 16, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  vk::Buffer ib = vk::uploadBuffer(d, "test.raster_indices", geo.indices.data(),
                                   geo.indices.size() * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
  vk::Buffer readback(d, "test.raster_depth", 96 * 54 * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      vk::MemoryUsage::Readback);
  graph::FrameGraph g;
  const graph::ImageRef depth = floors::addGBufferRaster(
      g, "floor/gbuffer", 96, 54, VK_FORMAT_R16G16B16A16_SFLOAT, vb, ib, geo.draws);
  test::addDownload(g, depth, 0, test::importReadback(g, readback), 0);
  test::runGraph(d, std::move(g), "raster floor test");
  readback.invalidate();
  const ImageData got = readback::depth(static_cast<const float*>(readback.mapped()), 96, 54,
                                        cam.zNear, cam.zFar, cam.orthographic);
  size_t covered = 0, coverage = 0, far = 0;
  for (size_t i = 0; i < want.pixels.size(); ++i) {
    const float a = want.pixels[i], b = got.pixels[i];
    covered += a > 0.0f;
    coverage += (a > 0.0f) != (b > 0.0f);
    far += a > 0.0f && b > 0.0f && std::abs(a - b) > 1e-4f * a;
  }
  EXPECT_GT(covered, want.pixels.size() / 2);
  EXPECT_EQ(coverage, 0u);
  EXPECT_EQ(far, 0u);
}
