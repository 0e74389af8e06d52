// The three ways of lighting a frame agree, and every lighting formula survives its
// numerical extremes on the GPU: no Inf/NaN in any output, no validation message.
#include <algorithm>
#include <cmath>

#include "gpu_fixture.h"

using namespace gloam;
using gloam::test::GpuTest;
using gloam::test::quadScene;

namespace {

Frame renderMode(const std::shared_ptr<Context>& ctx, const Scene& s, const Camera& c,
                 LightingMode mode, uint32_t w, uint32_t h, AovSet aovs = AovSet::of({})) {
  Settings st;
  st.width = w;
  st.height = h;
  st.mode = mode;
  st.aovs = aovs;
  st.ssao.enabled = false;  // forward has no SSAO or SSR: compare the lighting alone
  st.ssr.enabled = false;
  return Renderer(ctx, st).render(s, c);
}

// RMSE of (a - b) over RMS of b, on pixels with geometry (depth > 0): the bench's
// rgb_rmse_vs_forward.
double relativeRmse(const ImageData& a, const ImageData& b, const ImageData& depth) {
  double err = 0, ref = 0;
  for (size_t i = 0; i < depth.pixels.size(); ++i) {
    if (!(depth.pixels[i] > 0.0f)) continue;
    for (size_t c = 0; c < 3; ++c) {
      const double d = double(a.pixels[i * 4 + c]) - b.pixels[i * 4 + c];
      err += d * d;
      ref += double(b.pixels[i * 4 + c]) * b.pixels[i * 4 + c];
    }
  }
  return std::sqrt(err / ref);
}

size_t nonFinite(const ImageData& img) {
  size_t n = 0;
  for (float v : img.pixels) n += !std::isfinite(v);
  return n;
}

void expectAllFinite(const Frame& f, const std::string& what) {
  EXPECT_EQ(nonFinite(f.beauty), 0u) << what << ": beauty";
  for (const auto& [aov, img] : f.aovs)
    EXPECT_EQ(nonFinite(img), 0u) << what << ": " << toString(aov);
  for (float v : f.beauty.pixels) {
    ASSERT_GE(v, 0.0f) << what;
    ASSERT_LE(v, 65504.0f) << what;  // fp16 max: nothing overflows to Inf
  }
}

Camera origin() {
  Camera c;
  c.zNear = 0.05f;
  return c;
}

}  // namespace

// The classic light-volume baseline adds each local light over its screen rectangle; it must
// light every pixel exactly as deferred shading's loop over all lights does (same BRDF,
// summed in another order): the many-small-lights scene, some lights made spots, and the
// courtyard (sun + point lights), in HDR32 so the sum's order is the only difference. A
// volume that missed part of its light's reach would leave a dark seam well above that.
TEST_F(GpuTest, LightVolumesRenderWhatDeferredShadingDoes) {
  DemoOptions o;
  o.lights = 96;
  Scene lights = Scene::demo("lights", o);
  for (size_t i = 0; i < lights.lights.size(); i += 3) {
    Light& l = lights.lights[i];
    l.type = LightType::Spot;
    l.direction = glm::normalize(glm::vec3(0.3f, -1.0f, 0.2f));
    l.innerConeAngle = 0.3f;
    l.outerConeAngle = 0.7f;
  }
  const Scene courtyard = Scene::demo("courtyard", DemoOptions{32, 2});
  for (const Scene* s : {static_cast<const Scene*>(&lights), &courtyard}) {
    SCOPED_TRACE(s->name);
    const Camera cam = s->cameras.at(0);
    auto render = [&](LightingMode mode) {
      Settings st;
      st.width = 160;
      st.height = 90;
      st.mode = mode;
      st.hdr32 = true;
      st.ssao.enabled = false;
      st.aovs = AovSet::of({Aov::Depth});
      return Renderer(ctx, st).render(*s, cam);
    };
    Renderer volumes(ctx, [] {
      Settings st;
      st.width = 160, st.height = 90, st.mode = LightingMode::Volumes;
      return st;
    }());
    const Frame vol = render(LightingMode::Volumes), def = render(LightingMode::Deferred);
    double worst = 0.0;
    for (size_t i = 0; i < vol.beauty.pixels.size(); ++i) {
      if (i % 4 == 3) continue;
      const double a = vol.beauty.pixels[i], b = def.beauty.pixels[i];
      worst = std::max(worst, std::abs(a - b) / std::max(std::abs(b), 1e-2));
    }
    EXPECT_LT(worst, 1e-4) << "largest relative difference per channel";
    const double rmse = relativeRmse(vol.beauty, def.beauty, *def.find(Aov::Depth));
    EXPECT_LT(rmse, 1e-5);
    expectAllFinite(vol, "volumes");
    volumes.render(*s, cam);
    EXPECT_TRUE(volumes.plan().has(PassId::LightVolumes));
    EXPECT_FALSE(volumes.plan().has(PassId::LightCulling));
  }
}

TEST_F(GpuTest, ForwardDeferredAndTiledRenderTheSameImage) {
  DemoOptions o;
  o.lights = 64;
  Scene scene = Scene::demo("courtyard", o);
  const Camera cam = scene.cameras.at(0);
  Frame fwd = renderMode(ctx, scene, cam, LightingMode::Forward, 160, 90);
  Frame def =
      renderMode(ctx, scene, cam, LightingMode::Deferred, 160, 90, AovSet::of({Aov::Depth}));
  Frame til = renderMode(ctx, scene, cam, LightingMode::Tiled, 160, 90);
  ASSERT_EQ(til.tiles.overflowTiles, 0u);
  const ImageData& depth = *def.find(Aov::Depth);
  const double defVsFwd = relativeRmse(def.beauty, fwd.beauty, depth);
  const double tilVsFwd = relativeRmse(til.beauty, fwd.beauty, depth);
  const double tilVsDef = relativeRmse(til.beauty, def.beauty, depth);
  std::printf(
      "relative RMSE: deferred vs forward %.3g, tiled vs forward %.3g, tiled vs "
      "deferred %.3g\n",
      defVsFwd, tilVsFwd, tilVsDef);
  // Tiled and deferred read the same G-buffer and differ only in which lights a pixel
  // visits: culling drops only lights that contribute exactly 0, so the images agree to
  // fp16 rounding of the summation order.
  EXPECT_LT(tilVsDef, 1e-4);
  // Forward rounds its material inputs as the G-buffer stores them (forward.frag,
  // kMatchGBuffer), so what remains is float arithmetic order, interpolated versus
  // reconstructed positions, and fp16 storage: the bound is fp16's half-ulp (4.9e-4).
  // Measured on lavapipe: 4.5e-5.
  EXPECT_LT(defVsFwd, 4.9e-4);
  EXPECT_LT(tilVsFwd, 4.9e-4);
}

TEST_F(GpuTest, LightingExtremesStayFinite) {
  struct Case {
    const char* name;
    Light light;
    float roughness, metallic;
  };
  auto point = [](glm::vec3 p, float intensity, float range) {
    Light l;
    l.position = p;
    l.intensity = intensity;
    l.range = range;
    return l;
  };
  Light spot = point({0, 0, -4.0f}, 50.0f, 10.0f);
  spot.type = LightType::Spot;
  spot.direction = {0, 0, -1};
  spot.innerConeAngle = 0.29999f;  // inner just below outer: a hard cone edge
  spot.outerConeAngle = 0.3f;
  Light sunGrazing;
  sunGrazing.type = LightType::Directional;
  sunGrazing.direction = glm::normalize(glm::vec3(1.0f, 0.0f, -1e-6f));
  sunGrazing.intensity = 1e6f;
  const std::vector<Case> cases = {
      {"light on the surface (distance 0)", point({0, 0, -5.0f}, 10.0f, 5.0f), 0.5f, 0.0f},
      {"zero intensity", point({0, 0, -4.0f}, 0.0f, 5.0f), 0.5f, 0.0f},
      {"intensity 1e6", point({0, 0, -4.9f}, 1e6f, 5.0f), 0.0f, 1.0f},
      {"no range given (derived from intensity)", point({0, 0, -4.0f}, 10.0f, 0.0f), 1.0f, 0.0f},
      {"tiny range", point({0, 0, -4.999f}, 10.0f, 1e-6f), 0.5f, 0.0f},
      {"range 1e6", point({0, 0, -4.0f}, 10.0f, 1e6f), 0.0f, 0.0f},
      {"light behind the camera", point({0, 0, 3.0f}, 10.0f, 20.0f), 1.0f, 1.0f},
      {"hard-edged spot", spot, 0.0f, 1.0f},
      {"grazing 1e6 lux sun", sunGrazing, 0.0f, 1.0f},
  };
  for (const Case& c : cases) {
    Material m;
    m.baseColorFactor = {1, 1, 1, 1};
    m.roughness = c.roughness;
    m.metallic = c.metallic;
    Scene s = quadScene(-2.0f, 2.0f, -1.0f, 1.0f, -5.0f, m);
    s.lights.push_back(c.light);
    for (LightingMode mode : {LightingMode::Forward, LightingMode::Deferred, LightingMode::Tiled}) {
      for (auto [w, h] : {std::pair{1u, 1u}, {17u, 9u}}) {
        Frame f = renderMode(ctx, s, origin(), mode, w, h,
                             mode == LightingMode::Forward ? AovSet::of({}) : AovSet::all());
        expectAllFinite(f, std::string(c.name) + " / " + std::string(toString(mode)) + " " +
                               std::to_string(w) + "x" + std::to_string(h));
      }
    }
  }
}

TEST_F(GpuTest, NoLightsAndGrazingViewsStayFinite) {
  Scene s = Scene::demo("courtyard", DemoOptions{0, 1});
  s.lights.clear();
  Camera grazing = Camera::lookAt({-9.0f, 0.02f, -9.0f}, {9.0f, 0.0f, 9.0f});
  Camera down = Camera::lookAt({0.0f, 12.0f, 0.001f}, {0.0f, 0.0f, 0.0f}, {0, 0, -1});
  for (const Camera& c : {grazing, down}) {
    Frame f = renderMode(ctx, s, c, LightingMode::Tiled, 64, 36, AovSet::all());
    expectAllFinite(f, "no lights");
  }
  DemoOptions many;
  many.lights = 4096;
  Scene crowded = Scene::demo("courtyard", many);
  Frame f = renderMode(ctx, crowded, grazing, LightingMode::Tiled, 64, 36, AovSet::all());
  expectAllFinite(f, "4096 lights, grazing");
}
