// The extremes matrix (ctest label `extremes`): every pass of the whole frame at numerical
// and size extremes. For each case: no Inf/NaN in any output (every channel of the beauty,
// every AOV and the display image's source), and no validation message (the fixture).
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "frame/frame_builder.h"
#include "gpu_fixture.h"

using namespace gloam;
using gloam::test::GpuTest;

namespace {

size_t nonFinite(const Frame& f) {
  size_t bad = 0;
  for (float v : f.beauty.pixels) bad += !std::isfinite(v);
  for (const auto& [aov, img] : f.aovs)
    for (float v : img.pixels) bad += !std::isfinite(v);
  return bad;
}

Frame render(const std::shared_ptr<Context>& ctx, const Scene& s, const Camera& c, uint32_t w,
             uint32_t h, Preset preset = Preset::Balanced) {
  Settings st;
  st.width = w;
  st.height = h;
  applyPreset(st, preset);
  st.aovs = AovSet::all();
  return Renderer(ctx, st).render(s, c);
}

Scene courtyard(uint32_t lights) {
  return Scene::demo("courtyard", DemoOptions{lights, 1});
}

}  // namespace

TEST_F(GpuTest, ExtremeResolutions) {
  const Scene s = courtyard(16);
  for (auto [w, h] : {std::pair{1u, 1u}, {2u, 1u}, {1u, 2u}, {17u, 9u}, {1921u, 1079u}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    Frame f = render(ctx, s, s.cameras.at(0), w, h, w > 1000 ? Preset::Fast : Preset::Balanced);
    EXPECT_EQ(nonFinite(f), 0u);
    EXPECT_EQ(f.beauty.width, w);
  }
  // 7680x4320: planned and checked against the device limits, not rendered.
  Settings big;
  big.width = 7680;
  big.height = 4320;
  const DeviceLimits limits = ctx->limits();
  const PureFrame plan = describeFrame(s.features(), big, limits);
  EXPECT_LE(plan.plan.tileBufferBytes, limits.maxStorageBufferRange);
  EXPECT_GT(plan.compiled.transientBytes, uint64_t(7680) * 4320 * 24);
  // Aliasing: the arena is smaller than the resources it holds, never larger.
  EXPECT_LE(plan.compiled.aliasedBytes, plan.compiled.transientBytes);
}

TEST_F(GpuTest, ExtremeNearAndFarPlanes) {
  const Scene s = courtyard(16);
  for (float zNear : {1e-4f, 1e-2f, 1.0f, 1e2f})
    for (float zFar : {0.0f, 1e2f, 1e5f, 1e7f}) {
      if (zFar > 0.0f && zFar <= zNear * 1.01f) continue;
      Camera c = s.cameras.at(0);
      c.zNear = zNear;
      c.zFar = zFar;
      SCOPED_TRACE("near " + std::to_string(zNear) + " far " + std::to_string(zFar));
      EXPECT_EQ(nonFinite(render(ctx, s, c, 33, 19)), 0u);
    }
}

TEST_F(GpuTest, ExtremeWorldOffsets) {
  for (float offset : {0.0f, 1e4f, 1e6f}) {
    Scene s = courtyard(16);
    const glm::mat4 shift = glm::translate(glm::mat4(1.0f), glm::vec3(offset, 0.0f, offset));
    for (Draw& d : s.draws) d.transform = shift * d.transform;
    for (Light& l : s.lights) l.position += glm::vec3(offset, 0.0f, offset);
    Camera c = s.cameras.at(0);
    c.world = shift * c.world;
    SCOPED_TRACE("offset " + std::to_string(offset));
    EXPECT_EQ(nonFinite(render(ctx, s, c, 48, 27)), 0u);
  }
}

TEST_F(GpuTest, ExtremeLightCountsAndIntensities) {
  for (uint32_t n : {0u, 1u, 4096u, 65536u}) {
    SCOPED_TRACE(std::to_string(n) + " lights");
    EXPECT_EQ(nonFinite(render(ctx, courtyard(n), courtyard(0).cameras.at(0), 40, 22)), 0u);
  }
  for (float intensity : {0.0f, 1e-6f, 1e6f}) {
    for (float range : {0.0f, 1e-6f, 1e6f}) {
      Scene s = courtyard(8);
      for (Light& l : s.lights) {
        l.intensity = intensity;
        if (l.type != LightType::Directional) l.range = range;
      }
      SCOPED_TRACE("intensity " + std::to_string(intensity) + " range " + std::to_string(range));
      Frame f = render(ctx, s, s.cameras.at(0), 40, 22);
      EXPECT_EQ(nonFinite(f), 0u);
      for (float v : f.beauty.pixels) ASSERT_LE(v, 65504.0f);  // near fp16 max, never Inf
    }
  }
}

TEST_F(GpuTest, ExtremeMaterialsAndCameras) {
  Scene s = courtyard(16);
  for (float value : {0.0f, 1.0f}) {
    for (Material& m : s.materials) {
      m.roughness = value;
      m.metallic = value;
      m.emissiveFactor = glm::vec3(value * 3e4f);  // HDR near fp16 max
    }
    s.touchGeometry();
    EXPECT_EQ(nonFinite(render(ctx, s, s.cameras.at(0), 40, 22)), 0u) << "value " << value;
  }
  const Scene plain = courtyard(16);
  const Camera inside = Camera::lookAt({-6.0f, 3.0f, -6.0f}, {-6.0f, 3.0f, 0.0f});  // in a column
  const Camera grazing = Camera::lookAt({-9.0f, 0.01f, 9.0f}, {9.0f, 0.01f, -9.0f});
  const Camera down = Camera::lookAt({0.0f, 15.0f, 0.001f}, {0.0f, 0.0f, 0.0f}, {0, 0, -1});
  for (const Camera& c : {inside, grazing, down})
    EXPECT_EQ(nonFinite(render(ctx, plain, c, 40, 22, Preset::Quality)), 0u);
}
