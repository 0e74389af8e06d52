// The two precision knobs of the atlas (docs/tradeoffs.md), against the full-precision path:
// half-resolution SSAO (docs/ssao.md) and the high-precision G-buffer (docs/gbuffer.md).
#include <algorithm>
#include <cmath>

#include "frame/readback.h"
#include "gpu_fixture.h"
#include "reference/ao_reference.h"

using namespace gloam;
using gloam::test::addQuad;
using gloam::test::GpuTest;

namespace {

constexpr uint32_t kW = 160, kH = 90;

Scene grey() {
  Scene s;
  s.name = "precision_knobs_test";
  Material m;
  m.baseColorFactor = {0.8f, 0.8f, 0.8f, 1.0f};
  m.metallic = 0.0f;
  s.materials.push_back(m);
  return s;
}

Frame render(const std::shared_ptr<Context>& ctx, const Scene& s, const Camera& c, Preset p,
             SsaoResolution r, GBufferPrecision g = GBufferPrecision::Compact, uint32_t w = kW,
             uint32_t h = kH) {
  Settings st;
  st.width = w;
  st.height = h;
  applyPreset(st, p);
  st.ssao.resolution = r;
  st.gbuffer = g;
  st.aovs = AovSet::all();
  return Renderer(ctx, st).render(s, c);
}

// A floor, a wall and a box on the floor: creases, contacts and silhouettes.
Scene cornerWithBox() {
  Scene s = grey();
  addQuad(s, {-10, 0, 10}, {20, 0, 0}, {0, 0, -20}, 0);  // floor y = 0
  addQuad(s, {-10, 0, -3}, {20, 0, 0}, {0, 10, 0}, 0);   // wall z = -3
  const glm::vec3 lo(-0.6f, 0.0f, -1.2f), hi(0.6f, 1.0f, -0.2f), d = hi - lo;
  addQuad(s, {lo.x, lo.y, hi.z}, {d.x, 0, 0}, {0, d.y, 0}, 0);
  addQuad(s, {hi.x, lo.y, hi.z}, {0, 0, -d.z}, {0, d.y, 0}, 0);
  addQuad(s, {lo.x, lo.y, lo.z}, {0, 0, d.z}, {0, d.y, 0}, 0);
  addQuad(s, {lo.x, hi.y, hi.z}, {d.x, 0, 0}, {0, 0, -d.z}, 0);
  return s;
}

double mae(const ImageData& a, const ImageData& b, const ImageData& depth) {
  double e = 0;
  size_t n = 0;
  for (size_t i = 0; i < depth.pixels.size(); ++i)
    if (depth.pixels[i] > 0.0f) {
      e += std::abs(double(a.pixels[i]) - b.pixels[i]);
      ++n;
    }
  return n ? e / double(n) : 0.0;
}

}  // namespace

// The half-size texel's depth is rebuilt at its block's centre from the mean of the closest
// and farthest depth; with the closest alone a receding floor occluded itself (AO 0.6).
TEST_F(GpuTest, HalfResolutionSsaoIsOneOnFlatAndTiltedPlanes) {
  Scene flat = grey();
  addQuad(flat, {-20, -20, -5}, {40, 0, 0}, {0, 40, 0}, 0);
  Scene tilted = grey();
  addQuad(tilted, {-20, -3, 10}, {40, 0, 0}, {0, 0, -60}, 0);
  Camera c;
  c.zNear = 0.05f;
  for (Preset p : {Preset::Fast, Preset::Balanced, Preset::Quality}) {
    Frame f = render(ctx, flat, c, p, SsaoResolution::Half);
    float lo = 1.0f;
    for (float v : f.find(Aov::Ao)->pixels) lo = std::min(lo, v);
    EXPECT_GE(lo, 0.999f) << toString(p) << ": a flat plane self-occludes at half resolution";
    Frame g = render(ctx, tilted, Camera::lookAt({0, 0, 0}, {0, -3, -5}), p, SsaoResolution::Half);
    const ImageData& depth = *g.find(Aov::Depth);
    double low = 1.0;
    for (size_t i = 0; i < depth.pixels.size(); ++i)
      if (depth.pixels[i] > 0.0f) low = std::min(low, double(g.find(Aov::Ao)->pixels[i]));
    EXPECT_GE(low, 0.98) << toString(p) << ": tilted floor at half resolution";
  }
}

// Against the full-resolution path and the ray-traced reference on creases, a contact and
// silhouettes. Tolerances: half-resolution MAE vs ray-traced at most 0.02 above full
// resolution's; MAE between the two paths at most 0.03; fewer than 5 % of the silhouette
// pixels (a depth step over 5 % in the 4x4 around) more than 0.2 from full resolution
// (the depth-aware upsample must not smear AO across an edge).
TEST_F(GpuTest, HalfResolutionSsaoTracksFullResolutionAndTheReference) {
  const Scene s = cornerWithBox();
  const Camera c = Camera::lookAt({0, 1.5f, 2.0f}, {0, 0.3f, -3.0f});
  const Frame full = render(ctx, s, c, Preset::Quality, SsaoResolution::Full);
  const Frame half = render(ctx, s, c, Preset::Quality, SsaoResolution::Half);
  const ImageData& depth = *full.find(Aov::Depth);
  const ImageData ref =
      reference::AoReference(s).aoImage(c, depth, *full.find(Aov::Normal), 0.5f, 256);
  const double fullErr = mae(*full.find(Aov::Ao), ref, depth);
  const double halfErr = mae(*half.find(Aov::Ao), ref, depth);
  const double between = mae(*full.find(Aov::Ao), *half.find(Aov::Ao), depth);
  size_t edges = 0, off = 0;
  for (uint32_t y = 2; y + 2 < kH; ++y)
    for (uint32_t x = 2; x + 2 < kW; ++x) {
      const float dc = depth.at(x, y, 0);
      if (!(dc > 0.0f)) continue;
      bool edge = false;
      for (int dy = -2; dy <= 1; ++dy)
        for (int dx = -2; dx <= 1; ++dx)
          edge |= std::abs(depth.at(x + dx, y + dy, 0) - dc) > 0.05f * dc;
      if (!edge) continue;
      ++edges;
      off += std::abs(half.find(Aov::Ao)->at(x, y, 0) - full.find(Aov::Ao)->at(x, y, 0)) > 0.2f;
    }
  std::printf(
      "half-resolution SSAO: MAE vs ray-traced %.4f (full %.4f), vs full %.4f; "
      "%zu of %zu silhouette pixels off by > 0.2\n",
      halfErr, fullErr, between, off, edges);
  EXPECT_LT(halfErr, fullErr + 0.02);
  EXPECT_LT(between, 0.03);
  ASSERT_GT(edges, 30u);
  EXPECT_LT(double(off), 0.05 * double(edges));
  // The raw AO really is half size: its AOV repeats each texel over 2x2 pixels.
  const ImageData& raw = *half.find(Aov::AoRaw);
  size_t same = 0;
  for (uint32_t y = 0; y + 1 < kH; y += 2)
    for (uint32_t x = 0; x + 1 < kW; x += 2) same += raw.at(x, y, 0) == raw.at(x + 1, y + 1, 0);
  EXPECT_EQ(same, size_t(kW / 2) * (kH / 2));
}

TEST_F(GpuTest, HalfResolutionSsaoOnOddAndTinySizesStaysFinite) {
  const Scene s = cornerWithBox();
  const Camera c = Camera::lookAt({0, 1.5f, 2.0f}, {0, 0.3f, -3.0f});
  for (auto [w, h] : {std::pair{1u, 1u}, {2u, 1u}, {17u, 9u}, {33u, 19u}}) {
    Frame f =
        render(ctx, s, c, Preset::Balanced, SsaoResolution::Half, GBufferPrecision::Compact, w, h);
    for (Aov a : {Aov::Ao, Aov::AoRaw})
      for (float v : f.find(a)->pixels) {
        ASSERT_TRUE(std::isfinite(v)) << w << "x" << h;
        ASSERT_GE(v, 0.0f);
        ASSERT_LE(v, 1.0f);
      }
  }
}

// The high-precision layout holds what the compact one rounds: roughness 0.3 (compact: 76 or
// 77 / 255, 0.002 off), base colour to 16 bits, the normal as floats.
TEST_F(GpuTest, HighPrecisionGBufferKeepsWhatTheCompactOneRounds) {
  Material m;
  m.baseColorFactor = {0.8f, 0.4f, 0.2f, 1.0f};
  m.roughness = 0.3f;
  m.metallic = 0.7f;
  Scene s;
  s.name = "gbuffer_precision";
  s.materials.push_back(m);
  // A quad tilted about two axes, so the octahedral normal is not on an axis.
  const glm::vec3 u = glm::normalize(glm::vec3(1.0f, 0.31f, 0.2f));
  const glm::vec3 v = glm::normalize(glm::cross(glm::vec3(0.17f, 0.0f, 1.0f), u));
  addQuad(s, glm::vec3(0, 0, -5) - 2.0f * u - 2.0f * v, 4.0f * u, 4.0f * v, 0);
  const glm::vec3 n = glm::normalize(glm::cross(u, v));
  Camera c;
  c.zNear = 0.1f;
  const Frame compact = render(ctx, s, c, Preset::Balanced, SsaoResolution::Full);
  const Frame high =
      render(ctx, s, c, Preset::Balanced, SsaoResolution::Full, GBufferPrecision::High);
  const uint32_t x = kW / 2, y = kH / 2;
  auto angleDeg = [&](const Frame& f) {
    const ImageData& a = *f.find(Aov::Normal);
    const glm::vec3 m3(a.at(x, y, 0), a.at(x, y, 1), a.at(x, y, 2));
    return double(std::acos(std::min(1.0f, glm::dot(glm::normalize(m3), n)))) * 180.0 / M_PI;
  };
  EXPECT_NEAR(high.find(Aov::Roughness)->at(x, y, 0), 0.3f, 1e-5f);
  EXPECT_GT(std::abs(compact.find(Aov::Roughness)->at(x, y, 0) - 0.3f), 1e-3f);
  EXPECT_NEAR(high.find(Aov::Metallic)->at(x, y, 0), 0.7f, 1e-5f);
  const float base[3] = {0.8f, 0.4f, 0.2f};
  for (uint32_t ch = 0; ch < 3; ++ch)
    EXPECT_NEAR(high.find(Aov::Albedo)->at(x, y, ch), base[ch], 2e-4f) << "channel " << ch;
  EXPECT_LT(angleDeg(high), 1e-3) << "float normal";  // interpolation, not storage
  EXPECT_LT(angleDeg(compact), 0.0037 + 1e-3) << "docs/gbuffer.md's bound";
  EXPECT_EQ(high.stats.counters.at("gbuffer_bytes_per_pixel"), 28.0);
  EXPECT_EQ(compact.stats.counters.at("gbuffer_bytes_per_pixel"), 16.0);
  // The lit images differ only by the compact layout's rounding: under 1 % relative RMSE.
  double err = 0, ref = 0;
  const ImageData& depth = *high.find(Aov::Depth);
  for (size_t i = 0; i < depth.pixels.size(); ++i)
    if (depth.pixels[i] > 0.0f)
      for (size_t ch = 0; ch < 3; ++ch) {
        const double a = compact.beauty.pixels[i * 4 + ch], b = high.beauty.pixels[i * 4 + ch];
        err += (a - b) * (a - b);
        ref += b * b;
      }
  const double rel = std::sqrt(err / ref);
  std::printf("compact vs high-precision G-buffer: relative RMSE %.2e\n", rel);
  EXPECT_LT(rel, 0.01);
  EXPECT_GT(rel, 0.0) << "the two layouts should not be identical";
}
