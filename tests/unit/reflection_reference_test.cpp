// The Embree reflection reference (engine/src/reference/reflection_reference.h) on a mirror
// floor under a floating box, with depth / normal / roughness AOVs built analytically (ray
// against plane and slabs): the classes agree with an analytic mirror-ray/box test, front-face
// hits are visible at the right pixel, bottom-face hits are hidden, colours are sane, the
// result is deterministic, and rough pixels are not traced.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "frame/lights.h"
#include "gloam/error.hpp"
#include "gloam/frame.hpp"
#include "gloam/scene.hpp"
#include "reference/lighting_reference.h"
#include "reference/reflection_reference.h"
#include "scene/mesh_builders.h"

using glm::dvec3;
using gloam::Camera;
using gloam::ImageData;
using gloam::Scene;
using gloam::reference::ReflectionClass;
using gloam::reference::ReflectionReference;
using gloam::reference::ReflectionTracer;

namespace {

constexpr uint32_t kW = 40, kH = 24;
const dvec3 kBoxMin(-0.5, 0.5, -0.5), kBoxMax(0.5, 1.5, 0.5);
const glm::vec3 kBoxColor(0.8f, 0.2f, 0.1f);

enum Face { kNone = -1, kFloor = 0, kPosX, kNegX, kPosY, kNegY, kPosZ, kNegZ };

dvec3 faceNormal(int f) {
  switch (f) {
    case kPosX: return {1, 0, 0};
    case kNegX: return {-1, 0, 0};
    case kPosY: return {0, 1, 0};
    case kNegY: return {0, -1, 0};
    case kPosZ: return {0, 0, 1};
    case kNegZ: return {0, 0, -1};
    default: return {0, 1, 0};
  }
}

struct Hit {
  double t;
  int face;
};

// Slab test against the box grown by `grow` on every side; the entry face.
std::optional<Hit> hitBox(dvec3 o, dvec3 d, double grow = 0.0) {
  double tmin = -1e300, tmax = 1e300;
  int face = kNone;
  for (int a = 0; a < 3; ++a) {
    const double lo = kBoxMin[a] - grow, hi = kBoxMax[a] + grow;
    if (d[a] == 0.0) {
      if (o[a] < lo || o[a] > hi) return std::nullopt;
      continue;
    }
    double t0 = (lo - o[a]) / d[a], t1 = (hi - o[a]) / d[a];
    int f0 = kPosX + 2 * a + 1, f1 = kPosX + 2 * a;  // entering through lo: the -axis face
    if (t0 > t1) {
      std::swap(t0, t1);
      std::swap(f0, f1);
    }
    if (t0 > tmin) {
      tmin = t0;
      face = f0;
    }
    tmax = std::min(tmax, t1);
  }
  if (tmin > tmax || tmax <= 0.0 || tmin <= 0.0) return std::nullopt;
  return Hit{tmin, face};
}

struct Fixture {
  Scene scene;
  Camera cam = Camera::lookAt({0, 1, 4}, {0, 0.3f, 0});
  ImageData depth, normal, rough;
  std::vector<int> face;  // primary face per pixel, kNone = sky
  gloam::PackedLights lights;
  gloam::reference::Ambient ambient{{0.2, 0.3, 0.5}, {0.1, 0.1, 0.1}};

  Fixture() {
    gloam::Mesh floor;
    floor.name = "floor";
    gloam::scene::addQuad(floor, {-50, 0, 50}, {100, 0, 0}, {0, 0, -100});
    gloam::Mesh box;
    box.name = "box";
    gloam::scene::addBox(box, {0, 1, 0}, {0.5f, 0.5f, 0.5f});
    gloam::Material mirror;
    mirror.name = "mirror";
    mirror.metallic = 1.0f;
    mirror.roughness = 0.0f;
    gloam::Material boxMat;
    boxMat.name = "box";
    boxMat.baseColorFactor = glm::vec4(kBoxColor, 1.0f);
    boxMat.metallic = 0.0f;
    boxMat.roughness = 0.5f;
    scene.meshes = {floor, box};
    scene.materials = {mirror, boxMat};
    gloam::Draw d0, d1;
    d0.mesh = 0;
    d0.material = 0;
    d1.mesh = 1;
    d1.material = 1;
    scene.draws = {d0, d1};
    gloam::Light sun;
    sun.type = gloam::LightType::Directional;
    sun.direction = glm::normalize(glm::vec3(-0.3f, -1.0f, -0.2f));
    sun.intensity = 3.0f;
    scene.lights = {sun};
    lights = gloam::packLights(scene.lights, 0.01f);

    auto init = [](ImageData& img, const char* layer, std::vector<std::string> ch) {
      img.layer = layer;
      img.width = kW;
      img.height = kH;
      img.channels = std::move(ch);
      img.type = gloam::PixelType::Float;
      img.pixels.assign(size_t(kW) * kH * img.channels.size(), 0.0f);
    };
    init(depth, "depth", {"Z"});
    init(normal, "normal", {"X", "Y", "Z"});
    init(rough, "roughness", {"Y"});
    face.assign(size_t(kW) * kH, kNone);
    const dvec3 eye(cam.position());
    for (uint32_t y = 0; y < kH; ++y) {
      for (uint32_t x = 0; x < kW; ++x) {
        // viewRay has z = -1, so the ray parameter is the view depth.
        const dvec3 dir = glm::dmat3(glm::dmat4(cam.world)) *
                          gloam::reference::viewRay(cam, kW, kH, x + 0.5, y + 0.5);
        double t = std::numeric_limits<double>::infinity();
        int f = kNone;
        if (dir.y < 0.0) {
          t = -eye.y / dir.y;
          f = kFloor;
        }
        if (auto b = hitBox(eye, dir); b && b->t < t) {
          t = b->t;
          f = b->face;
        }
        const size_t i = size_t(y) * kW + x;
        face[i] = f;
        if (f == kNone) continue;
        depth.pixels[i] = float(t);
        const dvec3 n = faceNormal(f);
        for (int k = 0; k < 3; ++k) normal.pixels[i * 3 + k] = float(n[k]);
        rough.pixels[i] = f == kFloor ? 0.0f : 1.0f;
      }
    }
  }

  ReflectionReference trace(float cutoff = 0.5f) const {
    const ReflectionTracer tracer(scene);
    return tracer.trace(cam, depth, normal, rough, cutoff, lights, ambient);
  }

  // Continuous pixel coordinates of world point p.
  glm::dvec2 project(dvec3 p) const {
    const glm::dvec4 c = glm::dmat4(cam.projection(float(kW) / float(kH))) *
                         glm::dmat4(cam.view()) * glm::dvec4(p, 1.0);
    return {(c.x / c.w + 1.0) * 0.5 * kW, (c.y / c.w + 1.0) * 0.5 * kH};
  }
};

TEST(ReflectionReference, MirrorFloorUnderBox) {
  const Fixture fx;
  const ReflectionReference r = fx.trace();
  ASSERT_EQ(r.cls.size(), size_t(kW) * kH);
  ASSERT_EQ(r.hitPixel.size(), size_t(kW) * kH);
  ASSERT_EQ(r.color.layer, "reflection_reference");
  ASSERT_EQ(r.color.pixels.size(), size_t(kW) * kH * 3);

  const dvec3 eye(fx.cam.position());
  int visible = 0, hidden = 0, miss = 0, bottomHits = 0, frontChecked = 0;
  for (uint32_t y = 0; y < kH; ++y) {
    for (uint32_t x = 0; x < kW; ++x) {
      const size_t i = size_t(y) * kW + x;
      const ReflectionClass c = r.cls[i];
      const dvec3 col(r.color.pixels[i * 3], r.color.pixels[i * 3 + 1], r.color.pixels[i * 3 + 2]);
      for (int k = 0; k < 3; ++k) {
        EXPECT_TRUE(std::isfinite(col[k])) << x << "," << y;
        EXPECT_GE(col[k], 0.0) << x << "," << y;
      }
      visible += c == ReflectionClass::VisibleHit;
      hidden += c == ReflectionClass::HiddenHit;
      miss += c == ReflectionClass::Miss;
      if (c == ReflectionClass::VisibleHit) {
        EXPECT_GE(r.hitPixel[i].x, 0.0f);
        EXPECT_LT(r.hitPixel[i].x, float(kW));
        EXPECT_GE(r.hitPixel[i].y, 0.0f);
        EXPECT_LT(r.hitPixel[i].y, float(kH));
      }
      if (fx.face[i] != kFloor) {
        EXPECT_EQ(c, ReflectionClass::NotReflective) << x << "," << y;
        EXPECT_EQ(col, dvec3(0.0));
        continue;
      }
      const dvec3 p = gloam::reference::worldPosition(fx.cam, kW, kH, x, y, fx.depth.pixels[i]);
      const dvec3 rd = glm::reflect(glm::normalize(p - eye), dvec3(0, 1, 0));
      const auto inner = hitBox(p, rd, -1e-3), outer = hitBox(p, rd, 1e-3);
      if (bool(inner) != bool(outer)) continue;  // grazes an edge: too close to call
      if (!outer) {
        EXPECT_EQ(c, ReflectionClass::Miss) << x << "," << y;
        // A miss reflects the environment: the ambient hemisphere in the mirror direction.
        const dvec3 env = glm::mix(fx.ambient.ground, fx.ambient.sky,
                                   std::clamp(rd.y * 0.5 + 0.5, 0.0, 1.0));
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(col[k], env[k], 1e-6) << x << "," << y;
        continue;
      }
      ASSERT_TRUE(c == ReflectionClass::VisibleHit || c == ReflectionClass::HiddenHit)
          << x << "," << y << " class " << int(c);
      EXPECT_GT(col.x, 0.0);
      const auto exact = hitBox(p, rd);
      if (!exact || inner->face != outer->face || exact->face != inner->face) continue;
      const dvec3 hp = p + rd * exact->t;
      if (exact->face == kNegY) {
        ++bottomHits;
        // Well inside the bottom face: far deeper than the front face the camera sees there.
        if (hp.z < 0.4) {
          EXPECT_EQ(c, ReflectionClass::HiddenHit) << x << "," << y;
        }
      } else if (exact->face == kPosZ) {
        const glm::dvec2 px = fx.project(hp);
        const uint32_t hx = uint32_t(px.x), hy = uint32_t(px.y);
        if (px.x < 0 || px.y < 0 || hx >= kW || hy >= kH) continue;
        if (fx.face[size_t(hy) * kW + hx] != kPosZ) continue;  // pixel centre off the face
        ++frontChecked;
        ASSERT_EQ(c, ReflectionClass::VisibleHit) << x << "," << y;
        EXPECT_NEAR(r.hitPixel[i].x, px.x, 1e-2);
        EXPECT_NEAR(r.hitPixel[i].y, px.y, 1e-2);
        // Shaded as the box front face, seen from the floor point.
        gloam::reference::Surface s;
        s.position = hp;
        s.normal = {0, 0, 1};
        s.baseColor = dvec3(kBoxColor);
        s.metallic = 0.0;
        s.roughness = 0.5;
        const dvec3 want = gloam::reference::shade(fx.lights, fx.ambient, s, p, 1.0);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(col[k], want[k], 1e-3 * want[k] + 1e-6);
      }
    }
  }
  EXPECT_GT(visible, 0);
  EXPECT_GT(hidden, 0);
  EXPECT_GT(miss, 0);
  EXPECT_GT(bottomHits, 0);
  EXPECT_GT(frontChecked, 0);

  // A floor pixel just below the box in the image: its mirror ray meets the box's bottom.
  const glm::dvec2 below = fx.project({0.0, 0.0, 1.3});
  const size_t bi = size_t(below.y) * kW + size_t(below.x);
  ASSERT_EQ(fx.face[bi], kFloor);
  EXPECT_TRUE(r.cls[bi] == ReflectionClass::VisibleHit || r.cls[bi] == ReflectionClass::HiddenHit)
      << "class " << int(r.cls[bi]);
}

TEST(ReflectionReference, Deterministic) {
  const Fixture fx;
  const ReflectionReference a = fx.trace(), b = fx.trace();
  EXPECT_EQ(a.cls, b.cls);
  EXPECT_EQ(a.hitPixel, b.hitPixel);
  EXPECT_EQ(a.color.pixels, b.color.pixels);
}

TEST(ReflectionReference, RoughPixelsAreNotReflective) {
  const Fixture fx;
  // The floor's roughness is 0: a cutoff of 0 excludes it (roughness < cutoff is traced).
  const ReflectionReference r = fx.trace(0.0f);
  for (size_t i = 0; i < r.cls.size(); ++i) {
    EXPECT_EQ(r.cls[i], ReflectionClass::NotReflective) << i;
    EXPECT_EQ(r.hitPixel[i], glm::vec2(-1.0f));
  }
  for (float v : r.color.pixels) EXPECT_EQ(v, 0.0f);
}

// The glossy reference (traceGlossy): at roughness 0 every GGX sample is the mirror ray, so it
// equals the mirror reference; under a uniform environment with nothing to hit it is that
// colour at every roughness (the weights normalise); under the sky-over-ground hemisphere it
// matches a quadrature of the lobe integral; and the pixels the mirror reference leaves out
// stay 0.
TEST(ReflectionReference, GlossyReference) {
  Fixture fx;
  const ReflectionTracer tracer(fx.scene);
  const ReflectionReference mirror = fx.trace();
  const ImageData g0 =
      tracer.traceGlossy(fx.cam, fx.depth, fx.normal, fx.rough, 0.5f, fx.lights, fx.ambient, 16);
  ASSERT_EQ(g0.layer, "reflection_glossy_reference");
  ASSERT_EQ(g0.pixels.size(), mirror.color.pixels.size());
  size_t floor = 0;
  for (size_t i = 0; i < fx.face.size(); ++i) {
    if (fx.face[i] != kFloor) {
      for (int k = 0; k < 3; ++k) EXPECT_EQ(g0.pixels[i * 3 + k], 0.0f);
      continue;
    }
    ++floor;
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(g0.pixels[i * 3 + k], mirror.color.pixels[i * 3 + k],
                  1e-4 * mirror.color.pixels[i * 3 + k] + 1e-6)
          << i;
  }
  ASSERT_GT(floor, 100u);

  // No box, no lights: only the environment.
  Fixture open;
  open.scene.draws.resize(1);  // the floor
  open.lights = gloam::PackedLights{};
  const ReflectionTracer openTracer(open.scene);
  for (size_t i = 0; i < open.face.size(); ++i)
    if (open.face[i] == kFloor) open.rough.pixels[i] = 0.4f;
  gloam::reference::Ambient uniform;
  uniform.sky = uniform.ground = dvec3(0.3, 0.5, 0.7);
  const ImageData u = openTracer.traceGlossy(open.cam, open.depth, open.normal, open.rough, 0.5f,
                                             open.lights, uniform, 32);
  for (size_t i = 0; i < open.face.size(); ++i) {
    if (open.face[i] != kFloor) continue;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(u.pixels[i * 3 + k], uniform.sky[k], 1e-6) << i;
  }

  // Under the sky-over-ground hemisphere, against a quadrature of the same integral: the
  // n.l-weighted mean of the environment over the directions l = reflect(v, h), h distributed
  // as GGX's D(h) (n.h), i.e. l with density D (n.h) / (4 |v.h|), on a 512 x 1024 grid of the
  // hemisphere.
  gloam::reference::Ambient hemisphere;
  hemisphere.sky = dvec3(0.2, 0.4, 0.8);
  hemisphere.ground = dvec3(0.05);
  const double kPi = 3.14159265358979323846;
  for (const float r : {0.2f, 0.45f}) {
    for (size_t i = 0; i < open.face.size(); ++i)
      if (open.face[i] == kFloor) open.rough.pixels[i] = r;
    const ImageData img = openTracer.traceGlossy(open.cam, open.depth, open.normal, open.rough,
                                                 0.5f, open.lights, hemisphere, 1024);
    const double alpha = double(r) * r, a2 = alpha * alpha;
    for (const uint32_t x : {8u, 20u, 31u}) {
      const uint32_t y = kH - 3;
      const size_t i = size_t(y) * kW + x;
      ASSERT_EQ(open.face[i], kFloor);
      const dvec3 p =
          gloam::reference::worldPosition(open.cam, kW, kH, x, y, open.depth.pixels[i]);
      const dvec3 v = glm::normalize(p - dvec3(open.cam.position()));  // eye to surface
      const dvec3 n(0, 1, 0);
      double num = 0, den = 0;
      const int nt = 512, np = 1024;
      for (int it = 0; it < nt; ++it) {
        const double th = (it + 0.5) / nt * 0.5 * kPi;
        for (int ip = 0; ip < np; ++ip) {
          const double ph = (ip + 0.5) / np * 2.0 * kPi;
          const dvec3 l(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
          const dvec3 hv = glm::normalize(l - v);
          const double noh = glm::dot(n, hv), voh = std::abs(glm::dot(-v, hv));
          if (noh <= 0.0 || voh <= 0.0) continue;
          const double dd = noh * noh * (a2 - 1.0) + 1.0;
          const double d = a2 / (kPi * dd * dd);
          const double w = l.y * d * noh / (4.0 * voh) * std::sin(th);
          num += w * (hemisphere.ground.z + (hemisphere.sky.z - hemisphere.ground.z) *
                                                std::clamp(l.y * 0.5 + 0.5, 0.0, 1.0));
          den += w;
        }
      }
      EXPECT_NEAR(img.pixels[i * 3 + 2], num / den, 5e-3 * num / den)
          << "roughness " << r << " pixel " << x;
    }
  }
  EXPECT_THROW(tracer.traceGlossy(fx.cam, fx.depth, fx.normal, fx.rough, 0.5f, fx.lights,
                                  fx.ambient, 0),
               gloam::Error);
}

TEST(ReflectionReference, MismatchedAovsThrow) {
  const Fixture fx;
  const ReflectionTracer tracer(fx.scene);
  ImageData small = fx.rough;
  small.width = 1;
  EXPECT_THROW(tracer.trace(fx.cam, fx.depth, fx.normal, small, 0.5f, fx.lights, fx.ambient),
               gloam::Error);
}

}  // namespace
