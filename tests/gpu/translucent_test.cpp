// TranslucentPass against analytic blending: with ambient 1 from every direction and no
// lights, a dielectric surface of base colour c shades to exactly c, so a pane of alpha a
// over a white wall must give a c + (1 - a) white.
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu_fixture.h"

using namespace gloam;
using gloam::test::GpuTest;

namespace {

constexpr uint32_t kW = 64, kH = 36;

uint32_t addMaterial(Scene& s, glm::vec4 color, AlphaMode mode) {
  Material m;
  m.name = "m" + std::to_string(s.materials.size());
  m.baseColorFactor = color;
  m.metallic = 0.0f;
  m.roughness = 1.0f;
  m.alphaMode = mode;
  m.doubleSided = true;
  s.materials.push_back(m);
  return uint32_t(s.materials.size() - 1);
}

void addQuad(Scene& s, float half, float z, uint32_t material) {
  Mesh m;
  m.name = "quad" + std::to_string(s.meshes.size());
  const glm::vec3 n(0, 0, 1);
  m.vertices = {{{-half, -half, z}, n, {0, 0}},
                {{half, -half, z}, n, {1, 0}},
                {{half, half, z}, n, {1, 1}},
                {{-half, half, z}, n, {0, 1}}};
  m.indices = {0, 1, 2, 0, 2, 3};
  s.meshes.push_back(m);
  s.draws.push_back({uint32_t(s.meshes.size() - 1), material, glm::mat4(1.0f)});
}

Frame render(const std::shared_ptr<Context>& ctx, const Scene& s, uint32_t k = 8,
             const Camera* camera = nullptr) {
  Settings st;
  st.width = kW;
  st.height = kH;
  st.hdr32 = true;
  st.ssao.enabled = false;
  st.translucentLights = k;
  for (int i = 0; i < 3; ++i) st.ambientSky[i] = st.ambientGround[i] = 1.0f;
  Camera c;
  c.zNear = 0.05f;
  return Renderer(ctx, st).render(s, camera ? *camera : c);
}

glm::vec3 centre(const Frame& f) {
  return {f.beauty.at(kW / 2, kH / 2, 0), f.beauty.at(kW / 2, kH / 2, 1),
          f.beauty.at(kW / 2, kH / 2, 2)};
}

}  // namespace

TEST_F(GpuTest, TranslucentPaneBlendsAnalytically) {
  Scene s;
  s.name = "pane";
  addQuad(s, 20.0f, -6.0f, addMaterial(s, {1, 1, 1, 1}, AlphaMode::Opaque));   // white wall
  addQuad(s, 1.0f, -3.0f, addMaterial(s, {1, 0, 0, 0.5f}, AlphaMode::Blend));  // red, 50 %
  const glm::vec3 got = centre(render(ctx, s));
  const glm::vec3 want(1.0f, 0.5f, 0.5f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-3f) << "channel " << c;
}

TEST_F(GpuTest, OverlappingPanesBlendBackToFrontInEitherSceneOrder) {
  for (bool redFirst : {true, false}) {
    Scene s;
    s.name = "panes";
    addQuad(s, 20.0f, -6.0f, addMaterial(s, {1, 1, 1, 1}, AlphaMode::Opaque));
    const uint32_t red = addMaterial(s, {1, 0, 0, 0.5f}, AlphaMode::Blend);
    const uint32_t blue = addMaterial(s, {0, 0, 1, 0.5f}, AlphaMode::Blend);
    if (redFirst) {
      addQuad(s, 1.0f, -3.0f, red);   // near
      addQuad(s, 1.5f, -4.0f, blue);  // far
    } else {
      addQuad(s, 1.5f, -4.0f, blue);
      addQuad(s, 1.0f, -3.0f, red);
    }
    // Far blue over white, then near red over that.
    const glm::vec3 behind = 0.5f * glm::vec3(0, 0, 1) + 0.5f * glm::vec3(1);
    const glm::vec3 want = 0.5f * glm::vec3(1, 0, 0) + 0.5f * behind;
    const glm::vec3 got = centre(render(ctx, s));
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(got[c], want[c], 1e-3f) << (redFirst ? "red listed first" : "blue first");
  }
}

// An orthographic camera: a near red pane far off the axis (its centre 10 units to the side,
// so farther from the camera's position than the blue pane straight ahead but 2 units in
// front of it) over the centre pixel. Sorted by distance, red would be drawn first and blue
// over it; by depth along the view, blue first and red over it, as they lie.
TEST_F(GpuTest, OrthographicPanesBlendByDepthNotByDistance) {
  Scene s;
  s.name = "ortho_panes";
  addQuad(s, 40.0f, -8.0f, addMaterial(s, {1, 1, 1, 1}, AlphaMode::Opaque));
  const uint32_t red = addMaterial(s, {1, 0, 0, 0.5f}, AlphaMode::Blend);
  const uint32_t blue = addMaterial(s, {0, 0, 1, 0.5f}, AlphaMode::Blend);
  addQuad(s, 11.0f, -3.0f, red);
  s.draws.back().transform = glm::translate(glm::mat4(1.0f), glm::vec3(10.0f, 0.0f, 0.0f));
  addQuad(s, 1.0f, -5.0f, blue);
  const Camera c = Camera::ortho({0, 0, 0}, {0, 0, -1}, 2.0f, 0.05f, 20.0f);
  const glm::vec3 behind = 0.5f * glm::vec3(0, 0, 1) + 0.5f * glm::vec3(1);
  const glm::vec3 want = 0.5f * glm::vec3(1, 0, 0) + 0.5f * behind;
  const glm::vec3 got = centre(render(ctx, s, 8, &c));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], 1e-3f) << "channel " << k;
}

TEST_F(GpuTest, PaneBehindAnOpaqueBoxIsHidden) {
  Scene s;
  s.name = "hidden";
  addQuad(s, 20.0f, -6.0f, addMaterial(s, {1, 1, 1, 1}, AlphaMode::Opaque));
  addQuad(s, 1.0f, -3.0f, addMaterial(s, {0.2f, 0.9f, 0.2f, 1}, AlphaMode::Opaque));  // occluder
  const glm::vec3 without = centre(render(ctx, s));
  addQuad(s, 1.5f, -4.0f, addMaterial(s, {1, 0, 0, 0.5f}, AlphaMode::Blend));  // behind it
  s.touchGeometry();
  const glm::vec3 with = centre(render(ctx, s));
  EXPECT_EQ(with, without) << "a pane behind an opaque surface must not show";
  EXPECT_NEAR(with.y, 0.9f, 5e-3f);  // the occluder itself (8-bit sRGB base colour)
}

TEST_F(GpuTest, RestrictedLightSetWithEnoughLightsEqualsAllLights) {
  Scene s = Scene::demo("courtyard", DemoOptions{12, 3});
  const Camera* cam = &s.cameras.at(0);
  Frame k12 = render(ctx, s, 12 + 1, cam);  // 12 point lights + the sun
  Frame all = render(ctx, s, 1024, cam);
  EXPECT_EQ(k12.beauty.pixels, all.beauty.pixels);
  Frame k1 = render(ctx, s, 1, cam);
  EXPECT_NE(k1.beauty.pixels, all.beauty.pixels) << "K = 1 must drop some light on the panes";
}
