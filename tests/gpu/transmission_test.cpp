// Transmission as screen-space refraction (docs/transmission.md) against analytic optics. With
// ambient 1 from every direction and no lights, a fully transmitting pane of base colour c
// shows exactly (1 - F(n.v)) c x what lies behind it + F x the ambient it reflects (1), F
// Schlick's with F0 0.04. What lies behind is read
// from a render of the same scene without the pane, at the point the CPU's refraction puts
// it: the pane's plane hit by the pixel's view ray, Snell's law into a slab of the pane's
// thickness, and from the exit point parallel to the view ray on to the wall, projected back
// onto the image.
#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu_fixture.h"

using namespace gloam;
using gloam::test::GpuTest;

namespace {

constexpr uint32_t kW = 160, kH = 90;

Material glass(float transmission, float ior, float thickness, float roughness = 0.0f) {
  Material m;
  m.name = "glass";
  m.baseColorFactor = glm::vec4(1.0f);
  m.metallic = 0.0f;
  m.roughness = roughness;
  m.doubleSided = true;
  m.transmission = transmission;
  m.ior = ior;
  m.thickness = thickness;
  return m;
}

// A wall at z = -8 whose colour ramps along x through COLOR_0 (red rises to the right, green
// falls), or, with `edge`, a sharp white/black split at x = 0.
void addWall(Scene& s, bool edge = false) {
  Material m;
  m.name = "wall";
  m.metallic = 0.0f;
  m.roughness = 1.0f;
  s.materials.push_back(m);
  const uint32_t mat = uint32_t(s.materials.size() - 1);
  auto quad = [&](float x0, float x1, glm::vec4 c0, glm::vec4 c1) {
    Mesh mesh;
    mesh.name = "wall" + std::to_string(s.meshes.size());
    mesh.vertexColors = true;
    const glm::vec3 n(0, 0, 1);
    const float z = -8.0f, y = 12.0f;
    mesh.vertices = {{{x0, -y, z}, n, {0, 0}, {1, 0, 0, 1}, {0, 0}, c0},
                     {{x1, -y, z}, n, {1, 0}, {1, 0, 0, 1}, {0, 0}, c1},
                     {{x1, y, z}, n, {1, 1}, {1, 0, 0, 1}, {0, 0}, c1},
                     {{x0, y, z}, n, {0, 1}, {1, 0, 0, 1}, {0, 0}, c0}};
    mesh.indices = {0, 1, 2, 0, 2, 3};
    s.meshes.push_back(mesh);
    s.draws.push_back({uint32_t(s.meshes.size() - 1), mat, glm::mat4(1.0f)});
  };
  if (edge) {
    quad(-20.0f, 0.0f, glm::vec4(1), glm::vec4(1));
    quad(0.0f, 20.0f, glm::vec4(0, 0, 0, 1), glm::vec4(0, 0, 0, 1));
  } else {
    quad(-20.0f, 20.0f, {0, 1, 0.5f, 1}, {1, 0, 0.5f, 1});
  }
}

// A square pane of half size `half` centred at `centre`, turned by `yaw` radians about y.
void addPane(Scene& s, const Material& m, glm::vec3 centre, float half, float yaw) {
  s.materials.push_back(m);
  Mesh mesh;
  mesh.name = "pane";
  const glm::vec3 n(0, 0, 1);
  mesh.vertices = {{{-half, -half, 0}, n, {0, 0}},
                   {{half, -half, 0}, n, {1, 0}},
                   {{half, half, 0}, n, {1, 1}},
                   {{-half, half, 0}, n, {0, 1}}};
  mesh.indices = {0, 1, 2, 0, 2, 3};
  s.meshes.push_back(mesh);
  const glm::mat4 t = glm::rotate(glm::translate(glm::mat4(1.0f), centre), yaw, {0, 1, 0});
  s.draws.push_back({uint32_t(s.meshes.size() - 1), uint32_t(s.materials.size() - 1), t});
}

Settings settings(uint32_t levels = 7) {
  Settings st;
  st.width = kW;
  st.height = kH;
  st.hdr32 = true;
  st.ssao.enabled = false;
  st.ssr.enabled = false;
  st.refractionLevels = levels;
  for (int i = 0; i < 3; ++i) st.ambientSky[i] = st.ambientGround[i] = 1.0f;
  return st;
}

Frame render(const std::shared_ptr<Context>& ctx, const Scene& s, uint32_t levels = 7) {
  return Renderer(ctx, settings(levels)).render(s, Camera{});
}

glm::vec3 pixel(const Frame& f, int x, int y) {
  return {f.beauty.at(uint32_t(x), uint32_t(y), 0), f.beauty.at(uint32_t(x), uint32_t(y), 1),
          f.beauty.at(uint32_t(x), uint32_t(y), 2)};
}

// Bilinear at continuous image position (px, py) (pixel centres at i + 0.5).
glm::vec3 bilinear(const Frame& f, double px, double py) {
  const double tx = px - 0.5, ty = py - 0.5;
  const int x0 = int(std::floor(tx)), y0 = int(std::floor(ty));
  const float fx = float(tx - x0), fy = float(ty - y0);
  auto at = [&](int x, int y) {
    return pixel(f, std::clamp(x, 0, int(kW) - 1), std::clamp(y, 0, int(kH) - 1));
  };
  return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), fx),
                  glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), fx), fy);
}

struct Prediction {
  bool onPane = false;
  glm::dvec2 behind{0.0};  // image position of the exit point
  double fresnel = 0.0;    // Schlick at the pane, F0 0.04
};

// Where pixel (x, y) of the default camera sees through a slab pane (centre c, normal n
// facing the camera) of thickness `t` and index `ior`.
Prediction predict(int x, int y, glm::dvec3 c, glm::dvec3 n, double t, double ior, double half) {
  const Camera cam;
  const glm::dmat4 vp =
      glm::dmat4(cam.projection(float(kW) / float(kH))) * glm::dmat4(cam.view());
  const glm::dmat4 inv = glm::inverse(vp);
  const glm::dvec2 ndc((x + 0.5) / kW * 2.0 - 1.0, (y + 0.5) / kH * 2.0 - 1.0);
  const glm::dvec4 onRay = inv * glm::dvec4(ndc, 0.5, 1.0);
  const glm::dvec3 d = glm::normalize(glm::dvec3(onRay) / onRay.w);  // camera at the origin
  Prediction p;
  const double along = glm::dot(c, n) / glm::dot(d, n);
  const glm::dvec3 hit = d * along;
  const glm::dvec3 local = hit - c;
  const glm::dvec3 side = glm::normalize(glm::cross(glm::dvec3(0, 1, 0), n));
  if (along <= 0.0 || std::abs(glm::dot(local, side)) > half || std::abs(local.y) > half)
    return p;
  p.onPane = true;
  const double cosI = -glm::dot(d, n);
  const double eta = 1.0 / ior;
  const double k = 1.0 - eta * eta * (1.0 - cosI * cosI);
  const glm::dvec3 r = eta * d + (eta * cosI - std::sqrt(k)) * n;
  const glm::dvec3 exit = hit + r * (t / std::max(-glm::dot(r, n), 0.05));
  // The slab's ray leaves parallel to d and reaches the wall at view depth 8.
  const glm::dvec3 far = t > 0.0 ? exit + d * ((8.0 + exit.z) / -d.z) : exit;
  const glm::dvec4 clip = vp * glm::dvec4(far, 1.0);
  p.behind = {(clip.x / clip.w * 0.5 + 0.5) * kW, (clip.y / clip.w * 0.5 + 0.5) * kH};
  const double m = 1.0 - cosI;
  p.fresnel = 0.04 + 0.96 * m * m * m * m * m;
  return p;
}

}  // namespace

// A thin pane (no volume) does not bend the view: it shows what is straight behind it, through
// (1 - F); a pane that transmits nothing would show its white base colour.
TEST_F(GpuTest, ThinPaneShowsWhatIsStraightBehind) {
  Scene bare;
  bare.name = "wall";
  addWall(bare);
  const Frame wall = render(ctx, bare);
  Scene s = bare;
  s.name = "thin_pane";
  addPane(s, glass(1.0f, 1.5f, 0.0f), {0, 0, -3}, 1.0f, 0.0f);
  const Frame f = render(ctx, s);
  int checked = 0;
  for (int y = 30; y < 60; y += 7)
    for (int x = 60; x < 100; x += 5) {
      const Prediction p = predict(x, y, {0, 0, -3}, {0, 0, 1}, 0.0, 1.5, 1.0);
      ASSERT_TRUE(p.onPane) << x << "," << y;
      const glm::vec3 want = float(1.0 - p.fresnel) * pixel(wall, x, y) + float(p.fresnel);
      const glm::vec3 got = pixel(f, x, y);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 2e-3f) << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 20);
}

// A slab pane turned 40 degrees shifts the image behind it by Snell's law: every pixel on the
// pane matches the bare wall at the CPU's exit point (the ramp makes colour a position), the
// shift is several pixels, and ior 1 shifts nothing.
TEST_F(GpuTest, SlabPaneRefractsByIorAndThickness) {
  Scene bare;
  bare.name = "wall";
  addWall(bare);
  const Frame wall = render(ctx, bare);
  const float yaw = 0.7f;
  const glm::dvec3 c(0, 0, -3), n(std::sin(yaw), 0, std::cos(yaw));
  for (float ior : {1.5f, 1.0f}) {
    Scene s = bare;
    s.name = "slab";
    addPane(s, glass(1.0f, ior, 0.8f), glm::vec3(c), 1.0f, yaw);
    const Frame f = render(ctx, s);
    double maxShift = 0.0;
    int checked = 0;
    for (int y = 35; y < 56; y += 5)
      for (int x = 66; x < 95; x += 3) {
        const Prediction p = predict(x, y, c, n, 0.8, ior, 0.9);
        if (!p.onPane) continue;
        maxShift = std::max(maxShift, std::abs(p.behind.x - (x + 0.5)));
        const glm::vec3 want =
            float(1.0 - p.fresnel) * bilinear(wall, p.behind.x, p.behind.y) + float(p.fresnel);
        const glm::vec3 got = pixel(f, x, y);
        // Red and green encode x: 1e-2 is about a tenth of a pixel of the ramp at 160 px.
        for (int ch = 0; ch < 3; ++ch)
          EXPECT_NEAR(got[ch], want[ch], 4e-3f) << "ior " << ior << " at " << x << "," << y;
        ++checked;
      }
    EXPECT_GT(checked, 20);
    if (ior > 1.0f)
      EXPECT_GT(maxShift, 3.0) << "the slab should move the image by pixels";
    else
      EXPECT_LT(maxShift, 1e-3) << "ior 1 bends nothing";
  }
}

// Beer-Lambert inside the volume: seen straight on, a slab of thickness t with attenuation
// colour a after distance d passes a^(t/d) of what is behind it.
TEST_F(GpuTest, VolumeAttenuatesByBeerLambert) {
  Scene bare;
  bare.name = "wall";
  addWall(bare);
  const Frame wall = render(ctx, bare);
  Scene s = bare;
  s.name = "tinted";
  Material m = glass(1.0f, 1.0f, 0.5f);
  m.attenuationColor = {0.5f, 0.8f, 0.25f};
  m.attenuationDistance = 0.25f;
  addPane(s, m, {0, 0, -3}, 1.0f, 0.0f);
  const Frame f = render(ctx, s);
  for (int x : {70, 80, 90}) {
    const Prediction p = predict(x, 45, {0, 0, -3}, {0, 0, 1}, 0.5, 1.0, 1.0);
    ASSERT_TRUE(p.onPane);
    // The view ray's path inside is t / cos(theta) (ior 1: straight through).
    const double cosI = 1.0 - std::pow(((p.fresnel - 0.04) / 0.96), 0.2);
    const double inside = 0.5 / cosI;
    const glm::vec3 behind = pixel(wall, x, 45);
    for (int ch = 0; ch < 3; ++ch) {
      const double want = (1.0 - p.fresnel) * std::pow(double(m.attenuationColor[ch]),
                                                        inside / 0.25) * behind[ch] +
                          p.fresnel;
      EXPECT_NEAR(pixel(f, x, 45)[ch], want, 2e-3) << "x " << x << " channel " << ch;
    }
  }
}

// Roughness widens the transmitted lobe: behind a rough pane the white/black edge of the wall
// spreads over more pixels, the more so the rougher, while the pane's mean stays put; one
// refraction level (no blur chain) keeps it sharp.
TEST_F(GpuTest, RoughPaneBlursWhatIsBehind) {
  Scene bare;
  bare.name = "edge";
  addWall(bare, true);
  // The white and black sides seen through a smooth pane straight on: (1 - F) x wall + F.
  const float black = 0.04f, white = 1.0f;
  auto width = [&](float roughness, uint32_t levels, double* mean) {
    Scene s = bare;
    s.name = "rough";
    addPane(s, glass(1.0f, 1.5f, 0.0f, roughness), {0, 0, -3}, 1.0f, 0.0f);
    const Frame f = render(ctx, s, levels);
    // Pixels of the centre row strictly between 10 % and 90 % of the white level.
    int between = 0;
    double sum = 0.0;
    for (int x = 50; x < 110; ++x) {
      const float v = pixel(f, x, 45).r;
      between += v > black + 0.1f * (white - black) && v < black + 0.9f * (white - black);
      sum += v;
    }
    *mean = sum / 60.0;
    return between;
  };
  double m0, m1, m2, mFlat;
  const int sharp = width(0.0f, 7, &m0);
  const int some = width(0.2f, 7, &m1);
  const int more = width(0.35f, 7, &m2);
  const int flat = width(0.35f, 1, &mFlat);
  EXPECT_LE(sharp, 2);
  EXPECT_GT(some, sharp + 2);
  EXPECT_GT(more, some + 2);
  EXPECT_LE(flat, 2) << "one level has nothing to blur with";
  EXPECT_NEAR(m1, m0, 0.03 * m0);
  EXPECT_NEAR(m2, m0, 0.03 * m0);
}

// A refracted point beyond the image edge is not on screen: near the border the pane fades to
// what is straight behind it, and never reads a clamped edge texel as if it were the hit.
TEST_F(GpuTest, RefractionLeavingTheScreenFadesToStraightBehind) {
  Scene bare;
  bare.name = "wall";
  addWall(bare);
  const Frame wall = render(ctx, bare);
  const float yaw = -1.1f;  // bends the rays towards +x, off the right edge
  const glm::dvec3 c(2.1, 0, -3), n(std::sin(yaw), 0, std::cos(yaw));
  Scene s = bare;
  s.name = "edge_pane";
  addPane(s, glass(1.0f, 1.5f, 3.0f), glm::vec3(c), 1.0f, yaw);
  const Frame f = render(ctx, s);
  int off = 0;
  for (int x = 110; x < int(kW); ++x) {
    const Prediction p = predict(x, 45, c, n, 3.0, 1.5, 0.95);
    if (!p.onPane || p.behind.x < kW + 1.0) continue;
    const glm::vec3 want = float(1.0 - p.fresnel) * pixel(wall, x, 45) + float(p.fresnel);
    const glm::vec3 got = pixel(f, x, 45);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(got[ch], want[ch], 3e-3f) << "x " << x;
    ++off;
  }
  EXPECT_GT(off, 3) << "the set-up should send some rays off screen";
}

// With refraction off (Settings::refractionLevels 0) a transmitting pane is drawn as its base
// layer: opaque white under ambient 1, the wall hidden; extreme factors stay finite.
TEST_F(GpuTest, RefractionOffDrawsTheBaseLayerAndExtremesStayFinite) {
  Scene s;
  s.name = "wall";
  addWall(s);
  addPane(s, glass(1.0f, 1.5f, 0.0f), {0, 0, -3}, 1.0f, 0.0f);
  Renderer r(ctx, settings(0));
  const Frame off = r.render(s, Camera{});
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(pixel(off, 80, 45)[c], 1.0f, 2e-3f);
  EXPECT_FALSE(r.plan().has(PassId::Refraction));
  EXPECT_TRUE(r.plan().has(PassId::Translucent));

  Scene extreme;
  extreme.name = "extreme";
  addWall(extreme);
  Material m = glass(1.0f, 1e6f, 1e6f, 1.0f);
  m.attenuationDistance = 1e-30f;
  m.attenuationColor = glm::vec3(0.0f);
  addPane(extreme, m, {0, 0, -3}, 1.0f, 0.3f);
  const Frame f = render(ctx, extreme);
  for (float v : f.beauty.pixels) ASSERT_TRUE(std::isfinite(v));
}
