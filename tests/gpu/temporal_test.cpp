// Temporal reuse (docs/temporal.md): motion vectors against analytic reprojection, the resolve
// against a CPU model of its blend and rejection (NaN and Inf included), convergence towards
// the ray-traced AO on a static camera, disocclusion, and history resets.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include <glm/gtc/packing.hpp>

#include "gpu_fixture.h"
#include "graph_run.h"
#include "passes/temporal_pass.h"
#include "reference/ao_reference.h"
#include "shared/debug_view.h"
#include "shared/depth.h"
#include "shared/gpu_types.h"
#include "shared/octahedral.h"
#include "vk/device.h"

using namespace gloam;
using gloam::test::addBox;
using gloam::test::addQuad;
using gloam::test::GpuTest;

namespace {

constexpr uint32_t kW = 160, kH = 90;

Scene greyScene() {
  Scene s;
  s.name = "temporal_test";
  Material m;
  m.baseColorFactor = {0.8f, 0.8f, 0.8f, 1.0f};
  s.materials.push_back(m);
  return s;
}

// A floor, a back wall and a box: corners for AO, depth edges for disocclusion.
Scene roomScene() {
  Scene s = greyScene();
  addQuad(s, {-6, -1, 2}, {12, 0, 0}, {0, 0, -10}, 0);  // floor y = -1, faces +Y
  addQuad(s, {-6, -1, -6}, {12, 0, 0}, {0, 6, 0}, 0);   // wall z = -6, faces +Z
  addBox(s, {-1.0f, -1.0f, -4.0f}, {0.2f, 0.2f, -3.0f});
  return s;
}

Settings temporalSettings(Preset preset = Preset::Fast) {
  Settings st;
  st.width = kW;
  st.height = kH;
  applyPreset(st, preset);
  st.ssao.radius = st.ssao.range = 0.5f;
  st.temporal.ao = true;
  st.aovs = AovSet::of({Aov::Ao, Aov::Depth, Aov::Normal, Aov::History});
  return st;
}

// The world position of pixel (x, y) from a linear-depth AOV, for a perspective camera.
glm::vec3 worldAt(const Camera& c, float t, uint32_t x, uint32_t y, uint32_t w, uint32_t h) {
  const glm::mat4 proj = c.projection(float(w) / float(h));
  const glm::vec2 ndc((x + 0.5f) / w * 2.0f - 1.0f, (y + 0.5f) / h * 2.0f - 1.0f);
  // View-space ray through the pixel, scaled to view distance t.
  const glm::vec3 ray(ndc.x / proj[0][0], ndc.y / proj[1][1], -1.0f);
  return glm::vec3(c.world * glm::vec4(ray * t, 1.0f));
}

glm::vec2 uvOf(const Camera& c, glm::vec3 p, uint32_t w, uint32_t h) {
  const glm::vec4 clip = c.projection(float(w) / float(h)) * c.view() * glm::vec4(p, 1.0f);
  return glm::vec2(clip) / clip.w * 0.5f + 0.5f;
}

}  // namespace

// A camera that moves and turns over a static scene: every pixel's motion vector is where
// the analytic reprojection of its surface point puts it, within 0.1 px, and its previous
// view distance within 0.2 %.
TEST_F(GpuTest, MotionVectorsMatchAnalyticReprojection) {
  const Scene s = roomScene();
  Settings st = temporalSettings();
  st.temporal.velocity = VelocitySource::Target;
  st.aovs.add(Aov::Velocity);
  const Camera a = Camera::lookAt({0.3f, 1.0f, 3.0f}, {0, 0, -4});
  const Camera b = Camera::lookAt({0.6f, 1.1f, 2.8f}, {0.4f, -0.1f, -4});  // moved and turned
  Renderer r(ctx, st);
  r.render(s, a);
  const Frame f = r.render(s, b);
  const ImageData& vel = *f.find(Aov::Velocity);
  const ImageData& depth = *f.find(Aov::Depth);
  double worst = 0, worstDepth = 0;
  uint32_t n = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const float t = depth.at(x, y, 0);
      if (!(t > 0.0f)) continue;
      const glm::vec3 p = worldAt(b, t, x, y, kW, kH);
      const glm::vec2 expected = glm::vec2((x + 0.5f) / kW, (y + 0.5f) / kH) - uvOf(a, p, kW, kH);
      const glm::vec2 got(vel.at(x, y, 0), vel.at(x, y, 1));
      worst = std::max(worst, double(glm::length((got - expected) * glm::vec2(kW, kH))));
      const float prevT = -(a.view() * glm::vec4(p, 1.0f)).z;
      worstDepth = std::max(worstDepth, std::abs(double(vel.at(x, y, 2)) - prevT) / prevT);
      ++n;
    }
  EXPECT_GT(n, kW * kH / 2);
  EXPECT_LT(worst, 0.1) << "pixels";
  EXPECT_LT(worstDepth, 0.002);
}

// A draw that moves while the camera stands still: its pixels carry its own motion (the
// projected translation), the static background none.
TEST_F(GpuTest, MovingDrawPixelsCarryTheirOwnMotion) {
  Scene s = roomScene();
  const size_t box = s.draws.size() - 6;  // the box's six faces
  Settings st = temporalSettings();
  st.aovs.add(Aov::Velocity);
  const Camera c = Camera::lookAt({0, 1, 3}, {0, 0, -4});
  Renderer r(ctx, st);
  r.render(s, c);
  const glm::vec3 shift(0.3f, 0.0f, 0.0f);
  for (size_t i = box; i < s.draws.size(); ++i)
    s.draws[i].transform = glm::translate(glm::mat4(1.0f), shift) * s.draws[i].transform;
  const Frame f = r.render(s, c);
  EXPECT_TRUE(r.plan().velocityTarget) << "auto: a moving draw wants the velocity target";
  const ImageData& vel = *f.find(Aov::Velocity);
  const ImageData& depth = *f.find(Aov::Depth);
  // The box's front face is at z = -3: its points moved by `shift` in world space.
  uint32_t onBox = 0, onWall = 0;
  double worstBox = 0, worstStatic = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const float t = depth.at(x, y, 0);
      if (!(t > 0.0f)) continue;
      const glm::vec3 p = worldAt(c, t, x, y, kW, kH);
      const glm::vec2 got(vel.at(x, y, 0), vel.at(x, y, 1));
      if (std::abs(p.z + 3.0f) < 1e-3f && p.x > -0.6f && p.x < 0.4f && p.y > -0.9f && p.y < 0.1f) {
        const glm::vec2 expected =
            glm::vec2((x + 0.5f) / kW, (y + 0.5f) / kH) - uvOf(c, p - shift, kW, kH);
        worstBox = std::max(worstBox, double(glm::length((got - expected) * glm::vec2(kW, kH))));
        ++onBox;
      } else if (p.z < -5.99f) {
        worstStatic = std::max(worstStatic, double(glm::length(got * glm::vec2(kW, kH))));
        ++onWall;
      }
    }
  EXPECT_GT(onBox, 50u);
  EXPECT_GT(onWall, 500u);
  EXPECT_LT(worstBox, 0.1) << "pixels";
  EXPECT_LT(worstStatic, 0.01) << "pixels: the wall did not move";
}

namespace {

// The resolve run directly on uploaded inputs, against a CPU model of its blend: a plane
// facing a static camera, so every pixel's history is its own texel.
struct ResolveCase {
  std::vector<float> current, history, age, geometryDepth;
  std::vector<glm::vec3> geometryNormal;
  bool historyValid = true;
  bool velocityTarget = false;
};

constexpr uint32_t kRw = 32, kRh = 18;
constexpr float kPlane = 3.0f;

std::vector<glm::vec2> runResolve(vk::Device& device, const ResolveCase& in,
                                  const TemporalSettings& ts) {
  const size_t n = size_t(kRw) * kRh;
  const VkImageUsageFlags up = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  vk::Image depthImg(device, {"test.depth", VK_FORMAT_D32_SFLOAT, kRw, kRh, 1,
                              up | VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT});
  vk::Image normals(device, {"test.normals", VK_FORMAT_R16G16_SNORM, kRw, kRh, 1, up});
  vk::Image velocity(device, {"test.velocity", TemporalPass::kVelocityFormat, kRw, kRh, 1, up});
  vk::Image current(device, {"test.ao", VK_FORMAT_R16_SFLOAT, kRw, kRh, 1, up});
  vk::Image history(device, {"test.history", TemporalPass::kAoFormat, kRw, kRh, 1,
                             up | VK_IMAGE_USAGE_TRANSFER_SRC_BIT});
  // The previous frame's depth and normals, as the frame copies them into the history.
  vk::Image prevDepth(device, {"test.history_depth", VK_FORMAT_D32_SFLOAT, kRw, kRh, 1,
                               up | VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT});
  vk::Image prevNormals(device, {"test.history_normals", VK_FORMAT_R16G16_SNORM, kRw, kRh, 1, up});
  Camera cam;
  cam.zNear = 0.1f;
  shared::GpuCamera c{};
  c.view = c.prevView = cam.view();
  c.proj = cam.projection(float(kRw) / kRh);
  c.viewProj = c.prevViewProj = c.proj * c.view;
  c.invViewProj = glm::inverse(c.viewProj);
  c.depthParams = c.prevDepthParams = glm::vec4(cam.zNear, cam.zFar, 0, 0);
  c.viewport = glm::vec4(kRw, kRh, 1.0f / kRw, 1.0f / kRh);
  c.frame = glm::uvec4(5, in.historyValid ? 1u : 0u, 1u, 0u);
  vk::Buffer camera(device, "test.camera", sizeof(c), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                    vk::MemoryUsage::Upload);
  std::memcpy(camera.mapped(), &c, sizeof(c));
  camera.flush();

  // Upload layout: depth f32, normals 2 x i16, velocity 4 x f16, current f16, history 2 x f16,
  // the history's depth f32 and normals 2 x i16.
  const size_t oDepth = 0, oNormal = n * 4, oVel = n * 8, oCur = n * 16, oHist = n * 18,
               oPrevDepth = n * 22, oPrevNormal = n * 26, total = n * 30;
  vk::Buffer upload(device, "test.upload", total, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                    vk::MemoryUsage::Upload);
  char* u = static_cast<char*>(upload.mapped());
  const glm::vec2 e = shared::octEncode({0, 0, 1});
  const float d = 0.1f / kPlane;  // reversed-Z, infinite far: d = n / t
  for (size_t i = 0; i < n; ++i) {
    std::memcpy(u + oDepth + i * 4, &d, 4);
    const int16_t nrm[2] = {int16_t(std::lround(e.x * 32767)), int16_t(std::lround(e.y * 32767))};
    std::memcpy(u + oNormal + i * 4, nrm, 4);
    const uint16_t vel[4] = {glm::packHalf1x16(0.0f), glm::packHalf1x16(0.0f),
                             glm::packHalf1x16(kPlane), 0};
    std::memcpy(u + oVel + i * 8, vel, 8);
    const uint16_t cur = glm::packHalf1x16(in.current[i]);
    std::memcpy(u + oCur + i * 2, &cur, 2);
    const uint16_t hist[2] = {glm::packHalf1x16(in.history[i]), glm::packHalf1x16(in.age[i])};
    std::memcpy(u + oHist + i * 4, hist, 4);
    const float prevD = 0.1f / in.geometryDepth[i];  // view distance t -> d = n / t
    std::memcpy(u + oPrevDepth + i * 4, &prevD, 4);
    const glm::vec2 pe = shared::octEncode(in.geometryNormal[i]);
    const int16_t pn[2] = {int16_t(std::lround(pe.x * 32767)), int16_t(std::lround(pe.y * 32767))};
    std::memcpy(u + oPrevNormal + i * 4, pn, 4);
  }
  upload.flush();
  vk::Buffer readback(device, "test.readback", n * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      vk::MemoryUsage::Readback);

  graph::FrameGraph g;
  const graph::BufferRef staging = g.importBuffer(upload);
  const TemporalPass::Inputs inputs{g.importBuffer(camera), g.importImage(depthImg),
                                    g.importImage(normals), g.importImage(velocity)};
  TemporalPass::History h;
  h.ao = g.importImage(history);
  h.depth = g.importImage(prevDepth);
  h.normal = g.importImage(prevNormals);
  const graph::ImageRef cur = g.importImage(current);
  test::addUpload(g, inputs.depth, staging, oDepth);
  test::addUpload(g, inputs.gbuffer1, staging, oNormal);
  test::addUpload(g, inputs.velocity, staging, oVel);
  test::addUpload(g, cur, staging, oCur);
  test::addUpload(g, h.ao, staging, oHist);
  test::addUpload(g, h.depth, staging, oPrevDepth);
  test::addUpload(g, h.normal, staging, oPrevNormal);
  const graph::ImageRef out =
      TemporalPass::addAo(g, inputs, cur, h, {kRw, kRh, ts, in.velocityTarget});
  const graph::BufferRef rb = test::importReadback(g, readback);
  test::addDownload(g, out, 0, rb, 0);
  test::runGraph(device, std::move(g), "temporal resolve test");
  readback.invalidate();
  std::vector<glm::vec2> result(n);
  const uint16_t* p = static_cast<const uint16_t*>(readback.mapped());
  for (size_t i = 0; i < n; ++i)
    result[i] = {glm::unpackHalf1x16(p[i * 2]), glm::unpackHalf1x16(p[i * 2 + 1])};
  return result;
}

}  // namespace

// Per pixel: accepted history (same depth and normal, finite) blends with weight 1/age, age =
// its age + 1 capped at maxHistory; anything else (a depth or normal that differ, NaN or Inf
// in the history or its age, a reset) starts again from the new frame alone. A NaN in the new
// frame counts as AO 1. Both motion sources (velocity target, depth) give the same result.
TEST_F(GpuTest, TemporalResolveMatchesItsCpuModel) {
  const size_t n = size_t(kRw) * kRh;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  ResolveCase c;
  c.current.resize(n), c.history.resize(n), c.age.resize(n), c.geometryDepth.resize(n);
  c.geometryNormal.assign(n, glm::vec3(0, 0, 1));
  enum Kind { Accept, FarDepth, OtherNormal, NanHistory, InfAge, NanCurrent };
  std::vector<Kind> kind(n, Accept);
  for (size_t i = 0; i < n; ++i) {
    c.current[i] = glm::unpackHalf1x16(glm::packHalf1x16(unit(rng)));
    c.history[i] = glm::unpackHalf1x16(glm::packHalf1x16(unit(rng)));
    c.age[i] = float(1 + rng() % 24);
    c.geometryDepth[i] = kPlane * (1.0f + 0.01f * (unit(rng) - 0.5f));  // within 2 %
    const uint32_t r = rng() % 12;
    if (r == 0) kind[i] = FarDepth, c.geometryDepth[i] = kPlane * 1.05f;
    if (r == 1) kind[i] = OtherNormal, c.geometryNormal[i] = glm::normalize(glm::vec3(1, 0, 1));
    if (r == 2) kind[i] = NanHistory, c.history[i] = NAN;
    if (r == 3) kind[i] = InfAge, c.age[i] = INFINITY;
    if (r == 4) kind[i] = NanCurrent, c.current[i] = NAN;
  }
  TemporalSettings ts;
  ts.maxHistory = 16;
  for (bool target : {false, true}) {
    for (bool valid : {true, false}) {
      c.velocityTarget = target;
      c.historyValid = valid;
      const std::vector<glm::vec2> got = runResolve(ctx->device(), c, ts);
      uint32_t bad = 0;
      for (size_t i = 0; i < n; ++i) {
        const float cur = kind[i] == NanCurrent ? 1.0f : c.current[i];
        const bool accept = valid && kind[i] != FarDepth && kind[i] != OtherNormal &&
                            kind[i] != NanHistory && kind[i] != InfAge;
        float age = 1.0f, v = cur;
        if (accept) {
          age = std::min(c.age[i] + 1.0f, float(ts.maxHistory));
          v = c.history[i] + (cur - c.history[i]) / age;
        }
        ASSERT_TRUE(std::isfinite(got[i].x) && std::isfinite(got[i].y)) << "pixel " << i;
        if (std::abs(got[i].x - v) > 2e-3f || std::abs(got[i].y - age) > 1e-2f) {
          if (++bad <= 5)
            ADD_FAILURE() << (target ? "target" : "depth") << (valid ? "" : " reset") << " pixel "
                          << i << " kind " << kind[i] << ": got " << got[i].x << " age "
                          << got[i].y << ", want " << v << " age " << age;
        }
      }
      EXPECT_EQ(bad, 0u);
    }
  }
}

// A static camera over 16 frames: accumulated AO of one ray per pixel (each frame's error is
// mostly noise) moves towards the ray-traced AO: its error against the reference falls,
// within noise, from frame to frame and ends well below the single frame's; it never leaves
// [0, 1], and its age counts the frames.
TEST_F(GpuTest, StaticCameraAccumulatedAoConverges) {
  const Scene s = roomScene();
  const Camera c = Camera::lookAt({0.5f, 1.0f, 2.5f}, {-0.4f, -0.6f, -3.5f});
  Settings st = temporalSettings(Preset::Fast);
  st.ssao.rays = 1;
  st.ssao.steps = 6;
  st.temporal.shrinkAge = 0;  // the full blur always: what accumulation alone does
  Renderer r(ctx, st);
  ImageData ref;
  std::vector<double> mae;
  for (uint32_t k = 1; k <= 16; ++k) {
    const Frame f = r.render(s, c);
    if (k == 1)
      ref = reference::AoReference(s).aoImage(c, *f.find(Aov::Depth), *f.find(Aov::Normal),
                                              st.ssao.radius, 256);
    const ImageData& ao = *f.find(Aov::Ao);
    const ImageData& hist = *f.find(Aov::History);
    double sum = 0;
    uint32_t covered = 0, younger = 0;
    for (uint32_t y = 0; y < kH; ++y)
      for (uint32_t x = 0; x < kW; ++x) {
        const float v = ao.at(x, y, 0);
        ASSERT_TRUE(v >= 0.0f && v <= 1.0f) << "frame " << k;
        if (!(f.find(Aov::Depth)->at(x, y, 0) > 0.0f)) continue;
        // Ages are bilinear blends: a texel whose reprojection lands a hair off its centre
        // also reads a neighbour on another surface, rejected there; the rest count frames.
        if (std::abs(hist.at(x, y, 0) - float(k)) > 0.05f) ++younger;
        sum += std::abs(double(v) - ref.at(x, y, 0));
        ++covered;
      }
    EXPECT_LE(younger, covered / 100) << "frame " << k << ": pixels whose history was rejected";
    mae.push_back(sum / covered);
  }
  for (size_t k : {1u, 3u, 7u, 15u})
    EXPECT_LE(mae[k], mae[(k - 1) / 2] * 1.03 + 1e-3) << "frame " << k + 1 << " vs " << (k + 1) / 2;
  // What is left is the bias of 6 steps and of the blur, which no number of frames removes.
  EXPECT_LT(mae[15], 0.9 * mae[0]) << "16 frames did not reduce the AO error";
  std::printf("AO MAE vs ray-traced, frames 1, 2, 4, 8, 16: %.4f %.4f %.4f %.4f %.4f\n", mae[0],
              mae[1], mae[3], mae[7], mae[15]);
}

// A box slides off the wall behind it: the wall pixels it uncovers reject their history (age
// 1: the box's AO and shadowed history are not reused), the wall pixels that stayed visible
// keep theirs.
TEST_F(GpuTest, DisoccludedPixelsRejectTheirHistory) {
  Scene s = greyScene();
  addQuad(s, {-6, -4, -6}, {12, 0, 0}, {0, 8, 0}, 0);  // wall z = -6
  addBox(s, {-1.0f, -0.6f, -4.0f}, {0.2f, 0.6f, -3.0f});
  const size_t box = s.draws.size() - 6;
  const Camera c = Camera::lookAt({0, 0, 2}, {0, 0, -6});
  Settings st = temporalSettings();
  Renderer r(ctx, st);
  Frame before;
  for (int k = 0; k < 6; ++k) before = r.render(s, c);
  for (size_t i = box; i < s.draws.size(); ++i)
    s.draws[i].transform = glm::translate(glm::mat4(1.0f), glm::vec3(1.6f, 0, 0));
  const Frame after = r.render(s, c);
  const ImageData &d0 = *before.find(Aov::Depth), &d1 = *after.find(Aov::Depth);
  const ImageData& age = *after.find(Aov::History);
  uint32_t uncovered = 0, uncoveredKept = 0, stayed = 0, stayedLost = 0;
  for (uint32_t y = 1; y + 1 < kH; ++y)
    for (uint32_t x = 1; x + 1 < kW; ++x) {
      // Wall now, box before, and so for the 8 neighbours too (no bilinear edge texels).
      bool wasBox = true, isWall = true, wasWall = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const float t0 = d0.at(x + dx, y + dy, 0), t1 = d1.at(x + dx, y + dy, 0);
          wasBox = wasBox && t0 > 0.0f && t0 < 6.0f;
          wasWall = wasWall && t0 > 7.9f;
          isWall = isWall && t1 > 7.9f;
        }
      if (wasBox && isWall) {
        ++uncovered;
        if (age.at(x, y, 0) != 1.0f) ++uncoveredKept;
      } else if (wasWall && isWall) {
        ++stayed;
        if (age.at(x, y, 0) != 7.0f) ++stayedLost;
      }
    }
  EXPECT_GT(uncovered, 100u);
  EXPECT_EQ(uncoveredKept, 0u) << "uncovered wall pixels reused the box's history";
  EXPECT_GT(stayed, 1000u);
  EXPECT_LT(stayedLost, stayed / 50) << "visible wall pixels lost their history";
}

namespace {
// A wall (z = -6) and a floor (y = -1) with a box before the wall, its six faces the last
// draws, seen by boxBeforeWallCamera(): the scene of the tests that move the box off the wall.
Scene boxBeforeWallScene() {
  Scene s = greyScene();
  addQuad(s, {-6, -4, -6}, {12, 0, 0}, {0, 8, 0}, 0);  // wall z = -6
  addQuad(s, {-6, -1, 2}, {12, 0, 0}, {0, 0, -10}, 0);  // floor y = -1
  addBox(s, {-1.0f, -1.0f, -4.0f}, {0.2f, 0.6f, -3.0f});
  return s;
}
Camera boxBeforeWallCamera() { return Camera::lookAt({0, 0.5f, 2}, {0, -0.5f, -6}); }
}  // namespace

// The blur over the listed tiles only (TemporalSettings::blurTiles) gives the AO of the blur
// over every pixel, bit for bit, in every frame: while all history is young (every tile
// listed), once it is old (the resolve writes it, nothing listed but the edges), and after a
// box moves off the wall (the uncovered pixels start again at age 1 beside old ones).
TEST_F(GpuTest, BlurOverYoungTilesOnlyGivesTheFullBlursAo) {
  Scene s = boxBeforeWallScene();
  const size_t box = s.draws.size() - 6;  // the box's six faces, drawn last
  const Camera c = boxBeforeWallCamera();
  Settings st = temporalSettings(Preset::Balanced);
  st.temporal.shrinkAge = 4;
  ASSERT_TRUE(st.temporal.blurTiles);  // the default
  Renderer tiles(ctx, st);
  st.temporal.blurTiles = false;
  Renderer every(ctx, st);
  uint32_t young = 0, old = 0;
  for (int k = 0; k < 8; ++k) {
    if (k == 6)
      for (size_t i = box; i < s.draws.size(); ++i)
        s.draws[i].transform = glm::translate(glm::mat4(1.0f), glm::vec3(1.6f, 0, 0));
    const Frame a = tiles.render(s, c), b = every.render(s, c);
    const ImageData &aoA = *a.find(Aov::Ao), &aoB = *b.find(Aov::Ao);
    const ImageData &age = *a.find(Aov::History), &depth = *a.find(Aov::Depth);
    uint32_t differ = 0;
    for (size_t i = 0; i < aoA.pixels.size(); ++i) differ += aoA.pixels[i] != aoB.pixels[i];
    EXPECT_EQ(differ, 0u) << "frame " << k;
    if (k == 6)
      for (uint32_t i = 0; i < kW * kH; ++i) {
        if (!(depth.pixels[i] > 0.0f)) continue;  // the sky
        const float g = age.pixels[i * age.channelCount()];
        young += g < 4.0f;
        old += g >= 4.0f;
      }
  }
  // Frame 7 held both: pixels the blur still widens and pixels it copies.
  EXPECT_GT(young, 100u);
  EXPECT_GT(old, 1000u);
}

// The resolve fused into the SSAO pass (TemporalSettings::fusedResolve) gives the AO and the
// ages of the resolve pass of its own, in every frame and while a box moves off the wall: bit
// for bit with 4 rays (the raw AO, multiples of 1/4, is exact in half floats), within the raw
// AO's half-float rounding (2^-11 relative, so 5e-4 for AO in [0, 1]) with 3 rays. Asked
// for, the raw AO is the same bit for bit; the ao_raw debug view without the AOV shows it too.
TEST_F(GpuTest, FusedAoResolveGivesTheResolvePassesAo) {
  Scene s = boxBeforeWallScene();
  const size_t box = s.draws.size() - 6;  // the box's six faces, drawn last
  const Camera c = boxBeforeWallCamera();
  for (const uint32_t rays : {4u, 3u}) {
    Scene moving = s;
    Settings st = temporalSettings(Preset::Balanced);
    st.ssao.rays = rays;
    st.temporal.shrinkAge = 4;
    st.aovs.add(Aov::AoRaw);
    ASSERT_TRUE(st.temporal.fusedResolve);  // the default
    Renderer fused(ctx, st);
    st.temporal.fusedResolve = false;
    Renderer apart(ctx, st);
    const float tolerance = rays == 4 ? 0.0f : 5e-4f;
    // The pipelines the first frame built: the fused SSAO program, or the resolve's.
    const auto built = [](const Frame& f, const std::string& prefix) {
      for (const std::string& p : f.stats.pipelinesBuilt)
        if (p.rfind(prefix, 0) == 0) return true;
      return false;
    };
    for (int k = 0; k < 7; ++k) {
      if (k == 5)
        for (size_t i = box; i < moving.draws.size(); ++i)
          moving.draws[i].transform = glm::translate(glm::mat4(1.0f), glm::vec3(1.6f, 0, 0));
      const Frame a = fused.render(moving, c), b = apart.render(moving, c);
      if (k == 0) {
        const std::string ssao = "ssao." + std::to_string(rays) + "x3.temporal.";
        EXPECT_TRUE(built(a, ssao)) << "not fused";
        EXPECT_FALSE(built(a, "temporal.ao."));
        EXPECT_TRUE(built(b, "temporal.ao."));
        EXPECT_FALSE(built(b, ssao));
      }
      for (const Aov aov : {Aov::Ao, Aov::History, Aov::AoRaw}) {
        ASSERT_NE(a.find(aov), nullptr) << toString(aov);
        ASSERT_NE(b.find(aov), nullptr) << toString(aov);
        const ImageData &x = *a.find(aov), &y = *b.find(aov);
        ASSERT_EQ(x.pixels.size(), y.pixels.size());
        float worst = 0.0f;
        uint32_t differ = 0;
        for (size_t i = 0; i < x.pixels.size(); ++i) {
          const float e = std::abs(x.pixels[i] - y.pixels[i]);
          worst = std::max(worst, e);
          differ += e > 0.0f;
        }
        EXPECT_LE(worst, aov == Aov::Ao ? tolerance : 0.0f)
            << rays << " rays, frame " << k << ", " << toString(aov) << ": " << differ
            << " values differ";
      }
    }
  }
  // The ao_raw debug view with no ao_raw AOV: the fused pass stores the raw AO for it.
  Settings st = temporalSettings(Preset::Balanced);
  st.view = View::AoRaw;
  st.aovs = AovSet::of({Aov::Beauty});
  Renderer viewFused(ctx, st);
  st.temporal.fusedResolve = false;
  Renderer viewApart(ctx, st);
  for (int k = 0; k < 2; ++k) {
    const Frame a = viewFused.render(s, c), b = viewApart.render(s, c);
    ASSERT_EQ(a.find(Aov::Beauty)->pixels, b.find(Aov::Beauty)->pixels) << "frame " << k;
  }
}

// History starts again (age 1 everywhere) after resetHistory(), a camera cut, a settings
// change and a resize; it keeps counting otherwise.
TEST_F(GpuTest, HistoryResetsOnCutResizeAndSettings) {
  const Scene s = roomScene();
  const Camera c = Camera::lookAt({0, 1, 3}, {0, 0, -4});
  Settings st = temporalSettings();
  Renderer r(ctx, st);
  auto maxAge = [](const Frame& f) {
    const ImageData& h = *f.find(Aov::History);
    float m = 0;
    for (uint32_t i = 0; i < h.width * h.height; ++i) m = std::max(m, h.pixels[i * 2]);
    return m;
  };
  r.render(s, c);
  EXPECT_EQ(maxAge(r.render(s, c)), 2.0f);
  r.resetHistory();
  EXPECT_EQ(maxAge(r.render(s, c)), 1.0f) << "resetHistory";
  EXPECT_EQ(maxAge(r.render(s, c)), 2.0f);
  EXPECT_EQ(maxAge(r.render(s, Camera::lookAt({0, 1, 3}, {6, 0, 3}))), 1.0f) << "a 90-degree cut";
  Settings other = st;
  other.ssao.bias *= 2.0f;
  r.setSettings(other);
  EXPECT_EQ(maxAge(r.render(s, c)), 1.0f) << "a settings change";
  Settings resized = other;
  resized.width = kW / 2;
  r.setSettings(resized);
  EXPECT_EQ(maxAge(r.render(s, c)), 1.0f) << "a resize";
  EXPECT_EQ(maxAge(r.render(s, c)), 2.0f);
}

// The history's geometry is the previous frame's own depth and normals, linearized with the
// previous camera: a static view whose near plane moves every frame keeps its history (each
// depth is linearized with the near plane it was rendered with; with this frame's instead,
// every view distance would be off by the change, 20 %, and rejected), with the compact and
// the high-precision G-buffer's normal formats alike.
TEST_F(GpuTest, HistorySurvivesANearPlaneChangeInBothGBufferPrecisions) {
  const Scene s = roomScene();
  for (GBufferPrecision precision : {GBufferPrecision::Compact, GBufferPrecision::High}) {
    Settings st = temporalSettings();
    st.gbuffer = precision;
    st.temporal.ssr = true;  // its resolve reads the same history, under validation too
    Renderer r(ctx, st);
    Camera c = Camera::lookAt({0, 1, 3}, {0, 0, -4});
    Frame f;
    for (int k = 0; k < 4; ++k) {
      c.zNear = 0.1f * std::pow(1.2f, float(k));
      f = r.render(s, c);
    }
    const ImageData& h = *f.find(Aov::History);
    const ImageData& depth = *f.find(Aov::Depth);
    uint32_t covered = 0, kept = 0;
    for (uint32_t y = 0; y < kH; ++y)
      for (uint32_t x = 0; x < kW; ++x) {
        if (!(depth.at(x, y, 0) > 0.0f)) continue;
        ++covered;
        kept += std::abs(h.at(x, y, 0) - 4.0f) < 0.05f;
      }
    ASSERT_GT(covered, kW * kH / 2);
    std::printf("%s G-buffer: %u of %u covered pixels at age 4\n",
                precision == GBufferPrecision::High ? "high" : "compact", kept, covered);
    EXPECT_GE(kept, covered * 995 / 1000)  // all 13,506 on lavapipe
        << (precision == GBufferPrecision::High ? "high" : "compact")
        << " G-buffer: pixels whose history was rejected after near-plane changes";
  }
}

// Temporal SSR over 8 frames on a rough mirror: reflection weights stay within [0, 1] and
// colours finite, and the accumulated reflection of a static camera stays within the range
// of the single frames (the clamp keeps it inside the new frame's neighbourhood).
TEST_F(GpuTest, TemporalSsrStaysInRange) {
  Scene s = roomScene();
  s.materials[0].roughness = 0.3f;
  s.materials[0].metallic = 1.0f;
  const Camera c = Camera::lookAt({0, 1, 3}, {0, -0.5f, -4});
  Settings st = temporalSettings();
  st.temporal.ssr = true;
  st.aovs = AovSet::of({Aov::Reflection, Aov::History});
  Renderer r(ctx, st);
  for (int k = 1; k <= 8; ++k) {
    const Frame f = r.render(s, c);
    const ImageData& refl = *f.find(Aov::Reflection);
    uint32_t weighted = 0;
    for (uint32_t i = 0; i < kW * kH; ++i) {
      for (uint32_t ch = 0; ch < 3; ++ch) ASSERT_TRUE(std::isfinite(refl.pixels[i * 4 + ch]));
      const float wgt = refl.pixels[i * 4 + 3];
      ASSERT_TRUE(wgt >= 0.0f && wgt <= 1.0f) << "frame " << k;
      weighted += wgt > 0.0f;
    }
    EXPECT_GT(weighted, kW * kH / 10) << "frame " << k << ": the floor reflects nothing";
    float maxAge = 0;
    const ImageData& h = *f.find(Aov::History);
    for (uint32_t i = 0; i < kW * kH; ++i) maxAge = std::max(maxAge, h.pixels[i * 2 + 1]);
    EXPECT_EQ(maxAge, float(k));
  }
}

// The history view (docs/viewer.md): each pixel's AO history age on the heat ramp, full scale
// maxHistory, within 1/255 of the same mapping applied to the history AOV; without temporal
// reuse the view is an error that says why.
TEST_F(GpuTest, HistoryViewShowsTheAgeOnTheHeatRamp) {
  const Scene s = roomScene();
  const Camera c = Camera::lookAt({0, 1, 3}, {0, 0, -4});
  Settings st = temporalSettings();
  st.view = View::History;
  Renderer r(ctx, st);
  Frame f;
  for (int k = 0; k < 3; ++k) f = r.render(s, Camera::lookAt({0.05f * k, 1, 3}, {0, 0, -4}));
  const ImageData& age = *f.find(Aov::History);
  const ImageData& depth = *f.find(Aov::Depth);
  int worst = 0;
  for (uint32_t i = 0; i < kW * kH; ++i) {
    const glm::vec3 want = depth.pixels[i] > 0.0f
                               ? shared::heatRamp(age.pixels[i * 2] / float(st.temporal.maxHistory))
                               : glm::vec3(0.0f);
    for (int ch = 0; ch < 3; ++ch)
      worst = std::max(worst, std::abs(int(f.ldrRgba8[i * 4 + ch]) -
                                       int(std::lround(std::clamp(want[ch], 0.0f, 1.0f) * 255.0f))));
  }
  EXPECT_LE(worst, 1);
  Settings off = st;
  off.temporal.ao = false;
  r.setSettings(off);
  EXPECT_THROW(r.render(s, c), Error);
}

// Temporal SSR: a rough tile of a floor whose reprojected history lands on a mirror tile of
// the same depth and normal shows no reflection, in both dispatches of the resolve (over the
// trace's pixel list, SsrSettings::compact, and over every pixel). Before the resolve tested
// roughness, the every-pixel one let that history through: 35 rough pixels reflected here.
// Both dispatches give the mirror tiles the same weights.
TEST_F(GpuTest, TemporalSsrLeavesSurfacesThatDoNotReflectWithoutReflection) {
  Scene s;
  s.name = "tiles";
  Material mirror = gloam::test::mirrorMaterial();
  mirror.roughness = 0.05f;
  s.materials = {mirror, gloam::test::diffuse({0.6f, 0.6f, 0.6f, 1.0f}),
                 gloam::test::diffuse({0.9f, 0.3f, 0.1f, 1.0f})};
  for (int z = 0; z < 8; ++z)
    for (int x = 0; x < 8; ++x)
      addQuad(s, {-4.0f + float(x), -1.0f, 2.0f - float(z)}, {1, 0, 0}, {0, 0, -1},
              (x + z) & 1 ? 1u : 0u);
  addBox(s, {-0.8f, -1.0f, -3.5f}, {0.6f, 0.4f, -2.5f}, 2);
  Settings st = temporalSettings();
  st.temporal.ao = false;
  st.temporal.ssr = true;
  st.aovs = AovSet::of({Aov::Reflection, Aov::Roughness});
  std::vector<Frame> last;
  for (bool compact : {true, false}) {
    st.ssr.compact = compact;
    Renderer r(ctx, st);
    Frame f;
    for (int k = 0; k < 8; ++k)  // strafing sideways, 0.13 units a frame
      f = r.render(s, Camera::lookAt({-0.5f + 0.13f * float(k), 0.8f, 3.0f},
                                     {-0.5f + 0.13f * float(k), -1.0f, -2.0f}));
    last.push_back(std::move(f));
  }
  const ImageData& rough = *last[0].find(Aov::Roughness);
  const ImageData& listed = *last[0].find(Aov::Reflection);
  const ImageData& full = *last[1].find(Aov::Reflection);
  uint32_t roughPixels = 0, leakListed = 0, leakFull = 0, mirrorPixels = 0, reflecting = 0;
  double diff = 0.0;
  for (uint32_t i = 0; i < kW * kH; ++i) {
    if (rough.pixels[i] >= st.ssr.roughnessCutoff) {
      ++roughPixels;
      leakListed += listed.pixels[i * 4 + 3] > 0.0f;
      leakFull += full.pixels[i * 4 + 3] > 0.0f;
    } else {
      ++mirrorPixels;
      reflecting += listed.pixels[i * 4 + 3] > 0.0f;
      diff = std::max(diff, double(std::abs(listed.pixels[i * 4 + 3] - full.pixels[i * 4 + 3])));
    }
  }
  std::printf("tiles: %u rough pixels, with a reflection: %u listed, %u every-pixel resolve; "
              "%u of %u mirror pixels reflect, largest weight difference %.2g\n",
              roughPixels, leakListed, leakFull, reflecting, mirrorPixels, diff);
  ASSERT_GT(roughPixels, kW * kH / 5);
  ASSERT_GT(reflecting, 200u);  // measured 313: the box mirrored in the tiles
  EXPECT_EQ(leakListed, 0u);
  EXPECT_EQ(leakFull, 0u);
  EXPECT_EQ(diff, 0.0);  // the same resolve of the same pixels
}
