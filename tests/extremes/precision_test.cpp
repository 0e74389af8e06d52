// The precision cases of the extremes matrix, measured against double-precision math: a lit
// floor seen at world offsets, near/far planes and light intensities at their extremes.
// The truth is the same float inputs (scene, camera, lights) evaluated in double: each
// pixel-centre ray meets the plane y = 0 exactly, and reference::shade (the double twin of
// the shading pass) lights that point. The G-buffer inputs are chosen exactly representable
// (white base colour, roughness 128/255, metallic 0 or 1, normal +Y) and the HDR target is
// RGBA32F, so what is measured is the float pipeline itself: depth, position reconstruction,
// and shading. The figures are written to test-output/precision.txt (docs/tradeoffs.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "frame/lights.h"
#include "gpu_fixture.h"
#include "reference/lighting_reference.h"

using namespace gloam;
using gloam::test::addQuad;
using gloam::test::GpuTest;

namespace {

constexpr uint32_t kW = 64, kH = 36;

struct Case {
  std::string name;
  glm::dvec3 offset{0.0};
  float zNear = 0.05f, zFar = 0.0f;
  float intensity = 20.0f;
  float metallic = 0.0f;
  bool ambient = true;  // off for the intensity cases: only the light's term is measured
  double depthBound = 1e-5, shadeBound = 1e-3;
};

struct Errors {
  double depthMax = 0, shadeMax = 0, shadeMedian = 0;
  size_t pixels = 0, clamped = 0;
};

Errors measure(const std::shared_ptr<Context>& ctx, const Case& k) {
  const glm::vec3 o(k.offset);
  Scene s;
  s.name = "precision";
  Material m;
  m.name = "floor";
  m.baseColorFactor = {1, 1, 1, 1};
  m.roughness = 128.0f / 255.0f;
  m.metallic = k.metallic;
  s.materials = {m};
  addQuad(s, o + glm::vec3(-20, 0, 20), {40, 0, 0}, {0, 0, -40}, 0);  // y = 0, faces +Y
  Light lamp;
  lamp.type = LightType::Point;
  lamp.position = o + glm::vec3(0.5f, 2.0f, -1.0f);
  lamp.intensity = k.intensity;
  lamp.range = 10.0f;  // a set range: a faint light is not cut off by the illuminance threshold
  s.lights = {lamp};
  Camera c = Camera::lookAt(o + glm::vec3(0, 1.5f, 3), o + glm::vec3(0, 0, -1), {0, 1, 0}, 0.8f,
                            k.zNear, k.zFar);
  Settings st;
  st.width = kW;
  st.height = kH;
  st.hdr32 = true;
  st.ssao.enabled = false;
  st.ssr.enabled = false;
  st.aovs = AovSet::of({Aov::Depth});
  if (!k.ambient)
    for (int ch = 0; ch < 3; ++ch) st.ambientSky[ch] = st.ambientGround[ch] = 0.0f;
  const Frame f = Renderer(ctx, st).render(s, c);

  const PackedLights packed = packLights(s.lights, st.lightCutoff);
  const reference::Ambient ambient{{st.ambientSky[0], st.ambientSky[1], st.ambientSky[2]},
                                   {st.ambientGround[0], st.ambientGround[1], st.ambientGround[2]}};
  const glm::dmat4 world(c.world);
  const glm::dvec3 eye(world[3]);
  Errors e;
  std::vector<double> errs;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const glm::dvec3 dir =
          glm::dmat3(world) * reference::viewRay(c, kW, kH, x + 0.5, y + 0.5);  // at t = 1
      if (!(dir.y < -1e-3)) continue;                                         // no floor here
      const double t = (double(o.y) - eye.y) / dir.y;  // the view depth (z = -1 at t = 1)
      const glm::dvec3 p = eye + t * dir;
      if (std::abs(p.x - o.x) > 19.0 || std::abs(p.z - o.z) > 19.0) continue;
      if (k.zFar > 0.0f && t > 0.99 * k.zFar) continue;  // beyond the far plane
      const double depth = f.find(Aov::Depth)->at(x, y, 0);
      e.depthMax = std::max(e.depthMax, std::abs(depth - t) / t);
      reference::Surface surf;
      surf.position = p;
      surf.normal = {0, 1, 0};
      surf.baseColor = {1, 1, 1};
      surf.metallic = k.metallic;
      surf.roughness = 128.0 / 255.0;
      const glm::dvec3 ref = reference::shade(packed, ambient, surf, eye);
      for (int ch = 0; ch < 3; ++ch) {
        const double gpu = f.beauty.at(x, y, ch);
        if (ref[ch] >= 65000.0) {  // the HDR target's clamp (GLOAM_HDR_MAX), not an error
          e.clamped += ch == 0;
          continue;
        }
        errs.push_back(std::abs(gpu - ref[ch]) / std::max(std::abs(ref[ch]), 1e-30));
      }
      ++e.pixels;
    }
  if (!errs.empty()) {
    std::sort(errs.begin(), errs.end());
    e.shadeMax = errs.back();
    e.shadeMedian = errs[errs.size() / 2];
  }
  return e;
}

std::string row(const Case& k, const Errors& e) {
  char b[256];
  std::snprintf(b, sizeof b, "| %-28s | %5zu | %9.2e | %9.2e | %9.2e | %4zu |", k.name.c_str(),
                e.pixels, e.depthMax, e.shadeMedian, e.shadeMax, e.clamped);
  return b;
}

}  // namespace

TEST_F(GpuTest, PrecisionAgainstDoubleMath) {
  std::vector<Case> cases;
  for (double off : {0.0, 1e4, 1e6}) {
    Case k;
    k.offset = {off, 0.0, off};
    k.name = "world offset " + (off == 0.0 ? std::string("0") : (off == 1e4 ? "1e4" : "1e6"));
    // Float positions are quantized to their ulp: 1 mm at 1e4, 6 cm at 1e6. The vertices,
    // the reconstructed point and the light all move by up to that much.
    if (off == 1e4) k.depthBound = 1e-4, k.shadeBound = 1e-2;
    if (off == 1e6) k.depthBound = 3e-2, k.shadeBound = 0.3;
    cases.push_back(k);
  }
  for (float zNear : {1e-4f, 1e-2f, 1.0f})
    for (float zFar : {1e2f, 1e7f, 0.0f}) {
      Case k;
      k.zNear = zNear;
      k.zFar = zFar;
      std::ostringstream n;
      n << "near " << zNear << " far " << (zFar > 0 ? std::to_string(int(zFar)) : "inf");
      k.name = n.str();
      cases.push_back(k);
    }
  for (float intensity : {1e-6f, 1e6f}) {
    for (float metallic : {0.0f, 1.0f}) {
      Case k;
      k.intensity = intensity;
      k.metallic = metallic;
      k.ambient = false;
      k.name = std::string("intensity ") + (intensity < 1 ? "1e-6" : "1e6") + " metallic " +
               (metallic > 0 ? "1" : "0");
      cases.push_back(k);
    }
  }
  std::ostringstream table;
  table << "| case                         | px    | depth max | shade p50 | shade max | clamped |\n"
        << "|------------------------------|------:|----------:|----------:|----------:|-----:|\n";
  for (const Case& k : cases) {
    SCOPED_TRACE(k.name);
    const Errors e = measure(ctx, k);
    table << row(k, e) << "\n";
    EXPECT_GT(e.pixels, 500u);
    EXPECT_LT(e.depthMax, k.depthBound) << "linear view depth from reversed-Z float";
    EXPECT_LT(e.shadeMax, k.shadeBound) << "relative error of the lit colour";
  }
  std::printf("%s", table.str().c_str());
  std::ofstream(gloam::test::outputPath("precision.txt")) << table.str();
}
