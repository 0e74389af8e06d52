// The shared BRDF (shaders/shared/brdf_body.h) and light packing: every formula at its
// numerical extremes, float (what the GPU runs) against double (the CPU reference), energy
// conservation, reciprocity, the falloffs, the culling bounds, and the double-precision
// lighting reference built on them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "frame/lights.h"
#include "gloam/error.hpp"
#include "gloam/scene.hpp"
#include "reference/brdf_double.h"
#include "reference/lighting_reference.h"
#include "shared/brdf.h"

using glm::dvec3;
using glm::vec3;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
// A few float ulps of 1 (2^-24 each): the absolute error of a float dot product of unit
// vectors or of a float subtraction from 1. Divided by a small intermediate (NoL, the range
// window, the cone ramp), it is the relative error float arithmetic cannot avoid there.
constexpr double kFloatNoise = 4.0 * 5.9604644775390625e-8;

struct Rng {
  std::mt19937 gen;
  explicit Rng(uint32_t seed) : gen(seed) {}
  double uniform(double lo = 0.0, double hi = 1.0) {
    return std::uniform_real_distribution<double>(lo, hi)(gen);
  }
  dvec3 unit() {
    std::normal_distribution<double> g(0.0, 1.0);
    for (;;) {
      dvec3 v(g(gen), g(gen), g(gen));
      double len = glm::length(v);
      if (len > 1e-6) return v / len;
    }
  }
  // Uniform over the hemisphere around n.
  dvec3 hemisphere(dvec3 n) {
    dvec3 u = unit();
    return glm::dot(u, n) < 0.0 ? -u : u;
  }
};

// The inputs both precisions share are the float-rounded values, so a difference measures
// the float arithmetic, not the rounding of the inputs.
dvec3 f2d(vec3 v) {
  return dvec3(v);
}
vec3 d2f(dvec3 v) {
  return vec3(v);
}

dvec3 brdfF(dvec3 n, dvec3 v, dvec3 l, dvec3 bc, double m, double r) {
  return f2d(gloam::shared::brdfEvaluate(d2f(n), d2f(v), d2f(l), d2f(bc), float(m), float(r)));
}
dvec3 brdfD(dvec3 n, dvec3 v, dvec3 l, dvec3 bc, double m, double r) {
  return gloam::shared_d::brdfEvaluate(n, v, l, bc, m, r);
}

struct Shading {
  dvec3 p, n, v, baseColor;
  double metallic, roughness;
};

dvec3 lightF(const gloam::shared::GpuLight& L, const Shading& s) {
  return f2d(gloam::shared::lightEvaluate(
      d2f(s.p), d2f(s.n), d2f(s.v), d2f(s.baseColor), float(s.metallic), float(s.roughness),
      vec3(L.positionRange), vec3(L.directionType), L.directionType.w, vec3(L.colorIntensity),
      L.positionRange.w, L.spot.x, L.spot.y));
}
dvec3 lightD(const gloam::shared::GpuLight& L, const Shading& s) {
  return gloam::shared_d::lightEvaluate(s.p, s.n, s.v, s.baseColor, s.metallic, s.roughness,
                                        f2d(vec3(L.positionRange)), f2d(vec3(L.directionType)),
                                        L.directionType.w, f2d(vec3(L.colorIntensity)),
                                        L.positionRange.w, L.spot.x, L.spot.y);
}

gloam::shared::GpuLight rawLight(double type, dvec3 pos, dvec3 dir, double intensity, double range,
                                 double scale = 1.0, double offset = 0.0) {
  gloam::shared::GpuLight L{};
  L.positionRange = glm::vec4(d2f(pos), float(range));
  L.directionType = glm::vec4(d2f(dir), float(type));
  L.colorIntensity = glm::vec4(float(intensity), float(intensity), float(intensity), 0.0f);
  L.spot = glm::vec4(float(scale), float(offset), 0.0f, 0.0f);
  L.cullSphere = glm::vec4(d2f(pos), float(range));
  return L;
}

gloam::shared::GpuLight packOne(const gloam::Light& l, float cutoff = 0.01f) {
  return gloam::packLights({l}, cutoff).lights.at(0);
}

std::string str(dvec3 v) {
  char b[128];
  std::snprintf(b, sizeof b, "(%.9g, %.9g, %.9g)", v.x, v.y, v.z);
  return b;
}

::testing::AssertionResult finiteNonNegative(dvec3 c) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(c[i]) || !(c[i] >= 0.0))
      return ::testing::AssertionFailure() << "channel " << i << " of " << str(c);
  return ::testing::AssertionSuccess();
}

// Relative error of a against reference b, per channel, 0 where both are 0.
double relError(dvec3 a, dvec3 b) {
  double e = 0.0;
  for (int i = 0; i < 3; ++i) {
    double d = std::abs(a[i] - b[i]);
    if (d == 0.0) continue;
    e = std::max(e, b[i] != 0.0 ? d / std::abs(b[i]) : INFINITY);
  }
  return e;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Float against double.

TEST(BrdfPrecision, FloatMatchesDoubleBrdfEvaluate) {
  // Relative 1e-4, widened only by the conditioning of NoL itself (kFloatNoise / NoL): the
  // result is proportional to NoL, and no float formula recovers more than ~1e-7 absolute
  // of a dot product, so near-tangent light carries that error through unchanged.
  Rng rng(20240601);
  double worstRatio = 0.0, worstPlain = 0.0;
  std::string worstCase;
  for (int i = 0; i < 100000; ++i) {
    dvec3 n = f2d(d2f(rng.unit()));
    dvec3 v = f2d(d2f(rng.hemisphere(n)));
    dvec3 l = f2d(d2f(rng.hemisphere(n)));
    double r = float(rng.uniform());
    double m = i % 3 == 0 ? 0.0 : i % 3 == 1 ? 1.0 : double(float(rng.uniform()));
    dvec3 bc = f2d(d2f(dvec3(rng.uniform(), rng.uniform(), rng.uniform())));
    dvec3 f = brdfF(n, v, l, bc, m, r);
    dvec3 d = brdfD(n, v, l, bc, m, r);
    double NoL = glm::dot(n, l);
    double tol = 1e-4 + kFloatNoise / std::max(NoL, 1e-30);
    double e = relError(f, d);
    if (e / tol > worstRatio) {
      worstRatio = e / tol;
      char b[512];
      std::snprintf(b, sizeof b,
                    "n=%s v=%s l=%s baseColor=%s metallic=%.9g roughness=%.9g: float %s "
                    "double %s (relative %.3g, tolerance %.3g)",
                    str(n).c_str(), str(v).c_str(), str(l).c_str(), str(bc).c_str(), m, r,
                    str(f).c_str(), str(d).c_str(), e, tol);
      worstCase = b;
    }
    if (NoL > 0.01) worstPlain = std::max(worstPlain, e);
  }
  std::printf(
      "brdfEvaluate float vs double: max relative error %.3g (NoL > 0.01), "
      "max error / tolerance %.3g\n",
      worstPlain, worstRatio);
  RecordProperty("max_relative_error", std::to_string(worstPlain));
  EXPECT_LE(worstRatio, 1.0) << "worst: " << worstCase;
}

TEST(BrdfPrecision, FloatMatchesDoubleLightEvaluate) {
  // As above, plus the two other places where float must subtract nearly equal numbers:
  // the range window 1 - (d^2/range^2)^2 near the range and the cone ramp near the outer
  // angle; each adds kFloatNoise x (the magnitude of its terms) / (its value).
  Rng rng(777);
  double worstRatio = 0.0, worstPlain = 0.0;
  std::string worstCase;
  int lit = 0;
  for (int i = 0; i < 100000; ++i) {
    Shading s;
    s.p = f2d(d2f(dvec3(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10))));
    s.n = f2d(d2f(rng.unit()));
    s.v = f2d(d2f(rng.hemisphere(s.n)));
    s.baseColor = f2d(d2f(dvec3(rng.uniform(), rng.uniform(), rng.uniform())));
    s.roughness = float(rng.uniform());
    s.metallic = i % 3 == 0 ? 0.0 : i % 3 == 1 ? 1.0 : double(float(rng.uniform()));

    gloam::Light light;
    const int type = (i / 3) % 3;
    light.type = type == 0   ? gloam::LightType::Point
                 : type == 1 ? gloam::LightType::Spot
                             : gloam::LightType::Directional;
    light.color = d2f(dvec3(rng.uniform(), rng.uniform(), rng.uniform()));
    light.intensity = float(rng.uniform(0.0, 100.0));
    light.range = i % 4 == 0 ? 0.0f : float(rng.uniform(0.5, 30.0));
    const double effectiveRange = light.range > 0 ? light.range
                                                  : gloam::shared::lightRangeFromIntensity(
                                                        light.color * light.intensity, 0.01f);
    const dvec3 toLight = rng.hemisphere(s.n);
    // Up to 1.1 x the range, so the window's edge and the outside are both exercised.
    light.position = d2f(s.p + toLight * (effectiveRange * 1.1 * std::cbrt(rng.uniform())));
    light.direction = d2f(-toLight);
    if (light.type == gloam::LightType::Spot) {
      light.outerConeAngle = float(rng.uniform(0.01, kPi / 2));
      light.innerConeAngle = float(light.outerConeAngle * rng.uniform());
      // Aim within 1.2 x the outer angle of the point: inside, the ramp, and just outside.
      const dvec3 axis = glm::normalize(
          rng.unit() * std::tan(light.outerConeAngle * 1.2 * rng.uniform()) - toLight);
      light.direction = d2f(glm::any(glm::isnan(axis)) ? -toLight : axis);
    }
    const gloam::shared::GpuLight L = packOne(light);
    dvec3 f = lightF(L, s);
    dvec3 d = lightD(L, s);

    // The conditioning terms, from the double-precision intermediates.
    double tol = 1e-4;
    double nearEdge = INFINITY;  // how close (in float noise) the double result is to a cutoff
    dvec3 l = -f2d(vec3(L.directionType));
    if (L.directionType.w < 1.5) {
      dvec3 tl = f2d(vec3(L.positionRange)) - s.p;
      double d2 = glm::dot(tl, tl);
      double range = L.positionRange.w;
      l = tl / std::sqrt(d2);
      // toLight loses digits when the light is close compared with the coordinates.
      double cancel = (glm::length(s.p) + glm::length(tl)) / std::sqrt(d2);
      tol += kFloatNoise * cancel;
      double r = d2 / (range * range);
      double window = 1.0 - r * r;
      tol += 2.0 * kFloatNoise * (1.0 + cancel) / std::max(window, 1e-30);
      nearEdge = std::min(nearEdge, std::abs(window) / (kFloatNoise * (1.0 + cancel)));
      if (L.directionType.w > 0.5) {
        double cd = glm::dot(f2d(vec3(L.directionType)), -l);
        double a = cd * L.spot.x + L.spot.y;
        // cd is a dot product (absolute error ~kFloatNoise, more when l lost digits), then
        // scaled and offset by terms up to ~1000 that cancel at the cone's edge.
        double mag = (1.0 + cancel) * L.spot.x + std::abs(L.spot.y);
        tol += 2.0 * kFloatNoise * mag / std::max(a, 1e-30);
        nearEdge = std::min(nearEdge, std::abs(a) / (kFloatNoise * mag));
      }
      tol += kFloatNoise * cancel / std::max(glm::dot(s.n, l), 1e-30);
    }
    double NoL = glm::dot(s.n, l);
    tol += kFloatNoise / std::max(NoL, 1e-30);
    nearEdge = std::min(nearEdge, std::abs(NoL) / kFloatNoise);

    double e = relError(f, d);
    if (d != dvec3(0.0)) ++lit;
    // A result that float and double put on opposite sides of a cutoff (range, cone, NoL)
    // cannot be compared relatively; within float noise of the edge either side is right.
    if (std::isinf(e) && nearEdge < 4.0) continue;
    if (e / tol > worstRatio) {
      worstRatio = e / tol;
      char b[512];
      std::snprintf(b, sizeof b,
                    "p=%s n=%s v=%s roughness %.9g metallic %.9g light type %g pos %s dir %s range "
                    "%.9g spot (%.9g, %.9g) "
                    "float %s double %s (relative %.3g, tolerance %.3g)",
                    str(s.p).c_str(), str(s.n).c_str(), str(s.v).c_str(), s.roughness, s.metallic,
                    L.directionType.w, str(f2d(vec3(L.positionRange))).c_str(),
                    str(f2d(vec3(L.directionType))).c_str(), L.positionRange.w, L.spot.x, L.spot.y,
                    str(f).c_str(), str(d).c_str(), e, tol);
      worstCase = b;
    }
    if (tol < 2e-4) worstPlain = std::max(worstPlain, e);
  }
  std::printf(
      "lightEvaluate float vs double: max relative error %.3g (well-conditioned "
      "inputs), max error / tolerance %.3g, %d of 100000 lit\n",
      worstPlain, worstRatio, lit);
  RecordProperty("max_relative_error", std::to_string(worstPlain));
  EXPECT_GT(lit, 50000);  // the sampling must mostly produce light, not zeros
  EXPECT_LE(worstRatio, 1.0) << "worst: " << worstCase;
}

// ---------------------------------------------------------------------------------------
// Extremes: finite and non-negative, in both precisions.

TEST(BrdfExtremes, BrdfEvaluateFiniteAndNonNegative) {
  const dvec3 n(0, 0, 1);
  const double s = std::sqrt(0.5);
  const std::vector<dvec3> dirs = {
      n,                     // normal incidence
      dvec3(1, 0, 0),        // tangent: NoV / NoL = 0
      dvec3(s, 0, s),        // 45°
      dvec3(-s, 0, s),       // mirror of the above (l == reflect(v))
      dvec3(0, 1, 1e-7),     // just above the surface
      dvec3(0, 1, -1e-7),    // just below
      dvec3(0.6, 0, -0.8),   // below
      -dvec3(0.6, 0, -0.8),  // its negation (l == -v pairs)
      -n,                    // straight down
  };
  const std::vector<double> roughness = {0.0, 1e-8, 0.03, 0.1, 0.5, 1.0};
  const std::vector<double> metallic = {0.0, 0.5, 1.0};
  const std::vector<dvec3> colors = {dvec3(0.0), dvec3(1.0), dvec3(1, 0, 0.5)};
  int cases = 0;
  for (dvec3 v : dirs)
    for (dvec3 l : dirs)
      for (double r : roughness)
        for (double m : metallic)
          for (dvec3 bc : colors) {
            ++cases;
            dvec3 f = brdfF(n, v, l, bc, m, r);
            dvec3 d = brdfD(n, v, l, bc, m, r);
            EXPECT_TRUE(finiteNonNegative(f)) << "float v " << str(v) << " l " << str(l) << " r "
                                              << r << " m " << m << " bc " << str(bc);
            EXPECT_TRUE(finiteNonNegative(d)) << "double v " << str(v) << " l " << str(l) << " r "
                                              << r << " m " << m << " bc " << str(bc);
            if (glm::dot(n, l) <= 0.0) {
              EXPECT_EQ(f, dvec3(0.0));  // no light from below, exactly
              EXPECT_EQ(d, dvec3(0.0));
            }
          }
  EXPECT_EQ(cases, 9 * 9 * 6 * 3 * 3);
  // l == v == n: h = 2n before normalization; l == -v: h = 0 falls back to n.
  EXPECT_TRUE(finiteNonNegative(brdfF(n, n, n, dvec3(1), 1, 0)));
  EXPECT_TRUE(finiteNonNegative(brdfF(n, -dvec3(s, 0, s), dvec3(s, 0, s), dvec3(1), 0, 0)));
  // h close to -n: l just above the horizon, v just below it on the other side, so v + l
  // points down (the half vector's NoH clamps to 0).
  for (double r : roughness) {
    const dvec3 l(std::sin(89.9 * kDeg), 0, std::cos(89.9 * kDeg));
    const dvec3 v(-std::sin(89.8 * kDeg), 0, -std::cos(89.8 * kDeg));
    EXPECT_TRUE(finiteNonNegative(brdfF(n, v, l, dvec3(1), 1, r))) << r;
    EXPECT_TRUE(finiteNonNegative(brdfD(n, v, l, dvec3(1), 1, r))) << r;
  }
  // Black dielectric: only the 4% specular remains, and it is not negative.
  EXPECT_GT(brdfD(n, n, n, dvec3(0), 0, 0.5).x, 0.0);
}

TEST(BrdfExtremes, LightEvaluateFiniteAndNonNegative) {
  Shading base{dvec3(1, 2, 3), dvec3(0, 0, 1), dvec3(0, 0.6, 0.8), dvec3(1), 0.0, 0.5};
  const dvec3 above = base.p + dvec3(0.3, 0.1, 1.0);
  const double spotScale = 1.0 / std::max(std::cos(0.2) - std::cos(0.5), 0.001);
  const double spotOffset = -std::cos(0.5) * spotScale;
  std::vector<std::pair<std::string, gloam::shared::GpuLight>> lights = {
      {"point above", rawLight(0, above, dvec3(0, 0, -1), 1, 10)},
      {"point at the surface point", rawLight(0, base.p, dvec3(0, 0, -1), 1, 10)},
      {"spot at the surface point",
       rawLight(1, base.p, dvec3(0, 0, -1), 1, 10, 1000, -1000 * std::cos(0.5))},
      {"point range 0", rawLight(0, above, dvec3(0, 0, -1), 1, 0)},
      {"point range 1e6", rawLight(0, above, dvec3(0, 0, -1), 1, 1e6)},
      {"point range 1e6 far away", rawLight(0, base.p + dvec3(0, 0, 9e5), dvec3(0, 0, -1), 1, 1e6)},
      {"point intensity 0", rawLight(0, above, dvec3(0, 0, -1), 0, 10)},
      {"point intensity 1e6", rawLight(0, above, dvec3(0, 0, -1), 1e6, 10)},
      {"point intensity 1e6 at the surface", rawLight(0, base.p, dvec3(0, 0, -1), 1e6, 10)},
      {"point below the surface", rawLight(0, base.p - dvec3(0, 0, 1), dvec3(0, 0, 1), 1, 10)},
      {"point in the tangent plane", rawLight(0, base.p + dvec3(1, 0, 0), dvec3(0), 1, 10)},
      {"spot", rawLight(1, above, glm::normalize(base.p - above), 1, 10, spotScale, spotOffset)},
      {"spot inner == outer",
       rawLight(1, above, glm::normalize(base.p - above), 1, 10, 1000, -1000 * std::cos(0.5))},
      {"directional", rawLight(2, dvec3(0), dvec3(0, 0, -1), 1, 0)},
      {"directional grazing", rawLight(2, dvec3(0), dvec3(-1, 0, 0), 1, 0)},
      {"directional from below", rawLight(2, dvec3(0), dvec3(0, 0, 1), 1, 0)},
      {"directional intensity 1e6", rawLight(2, dvec3(0), glm::normalize(dvec3(1, 0, -1)), 1e6, 0)},
  };
  const std::vector<dvec3> views = {dvec3(0, 0.6, 0.8), dvec3(0, 1, 0), dvec3(0, 0.6, -0.8),
                                    dvec3(0, 0, 1)};
  for (const auto& [name, L] : lights)
    for (dvec3 v : views)
      for (double r : {0.0, 0.03, 1.0})
        for (double m : {0.0, 1.0})
          for (double c : {0.0, 1.0}) {
            Shading s = base;
            s.v = v;
            s.roughness = r;
            s.metallic = m;
            s.baseColor = dvec3(c);
            dvec3 f = lightF(L, s), d = lightD(L, s);
            EXPECT_TRUE(finiteNonNegative(f)) << name << ": float, v " << str(v) << " r " << r;
            EXPECT_TRUE(finiteNonNegative(d)) << name << ": double, v " << str(v) << " r " << r;
          }
  // Range 0 reaches nothing (d^2 < 0 fails), even at the light's own position.
  for (const auto& L :
       {rawLight(0, above, dvec3(0, 0, -1), 1, 0), rawLight(0, base.p, dvec3(0, 0, -1), 1, 0)}) {
    EXPECT_EQ(lightF(L, base), dvec3(0.0));
    EXPECT_EQ(lightD(L, base), dvec3(0.0));
  }
  // A light on the surface shades along the normal at the 1 cm clamp: 1e4 x the BRDF.
  const dvec3 atSurface = lightD(rawLight(0, base.p, dvec3(0, 0, -1), 1, 10), base);
  const dvec3 expected = brdfD(base.n, base.v, base.n, base.baseColor, 0, 0.5) * 1e4;
  EXPECT_NEAR(atSurface.x, expected.x, 1e-9 * expected.x);
  // Intensity 0 is exactly dark.
  EXPECT_EQ(lightF(rawLight(0, above, dvec3(0, 0, -1), 0, 10), base), dvec3(0.0));
}

TEST(BrdfExtremes, AmbientFiniteAndNonNegative) {
  for (dvec3 n : {dvec3(0, 1, 0), dvec3(0, -1, 0), dvec3(1, 0, 0), dvec3(0, 0.6, 0.8)})
    for (double m : {0.0, 0.5, 1.0})
      for (double c : {0.0, 1.0})
        for (double ao : {0.0, 1.0}) {
          dvec3 d = gloam::shared_d::ambientEvaluate(n, dvec3(c), m, dvec3(1e6), dvec3(0), ao);
          dvec3 f = f2d(gloam::shared::ambientEvaluate(d2f(n), vec3(float(c)), float(m), vec3(1e6f),
                                                       vec3(0.0f), float(ao)));
          EXPECT_TRUE(finiteNonNegative(d));
          EXPECT_TRUE(finiteNonNegative(f));
        }
  // Straight up sees only the sky, straight down only the ground.
  EXPECT_EQ(gloam::shared_d::ambientEvaluate(dvec3(0, 1, 0), dvec3(1), 0, dvec3(2), dvec3(3), 1),
            dvec3(2));
  EXPECT_EQ(gloam::shared_d::ambientEvaluate(dvec3(0, -1, 0), dvec3(1), 0, dvec3(2), dvec3(3), 1),
            dvec3(3));
}

// ---------------------------------------------------------------------------------------
// Energy.

namespace {

// Hemispherical integral of brdfEvaluate over l (cosine included), by midpoint quadrature
// in half-vector space: l = reflect(-v, h), dω_l = 4 |v·h| dω_h. The polar angle of h is
// spaced as θ = π u², so the GGX peak around h = n (width ~alpha) is resolved even at
// roughness 0.03, and every h with v·h > 0 maps to one l (the rest of the sphere is l below
// the surface, where the BRDF is 0 anyway). At 750 x 256 the result moves by < 1e-5 when
// the resolution is doubled or quadrupled (and matches the closed form below to ~1e-6).
double albedo(dvec3 v, dvec3 baseColor, double metallic, double roughness, int nu = 750,
              int nphi = 256) {
  double sum = 0.0;
  for (int i = 0; i < nu; ++i) {
    const double u = (i + 0.5) / nu;
    const double theta = kPi * u * u;
    const double dTheta = 2.0 * kPi * u / nu;
    const double st = std::sin(theta), ct = std::cos(theta);
    for (int j = 0; j < nphi; ++j) {
      const double phi = 2.0 * kPi * (j + 0.5) / nphi;
      const dvec3 h(st * std::cos(phi), st * std::sin(phi), ct);
      const double voh = glm::dot(v, h);
      if (voh <= 0.0) continue;
      const dvec3 l = 2.0 * voh * h - v;
      const double f = brdfD(dvec3(0, 0, 1), v, l, baseColor, metallic, roughness).x;
      sum += f * 4.0 * voh * st * dTheta * (2.0 * kPi / nphi);
    }
  }
  return sum;
}

dvec3 viewAt(double thetaDeg) {
  return dvec3(std::sin(thetaDeg * kDeg), 0.0, std::cos(thetaDeg * kDeg));
}

}  // namespace

TEST(BrdfEnergy, NdfIsNormalized) {
  // ∫ D(h) (n·h) dω_h = 1 over the hemisphere: the NDF's normalization, and a check that
  // the u² polar spacing albedo() relies on resolves even the narrowest lobe.
  for (double r : {0.03, 0.1, 0.5, 1.0}) {
    const double alpha = r * r;
    const int nu = 1500;
    double sum = 0.0;
    for (int i = 0; i < nu; ++i) {
      const double u = (i + 0.5) / nu;
      const double theta = 0.5 * kPi * u * u;
      const double dTheta = kPi * u / nu;
      sum +=
          gloam::shared_d::brdfDistributionGgx(
              dvec3(0, 0, 1), dvec3(std::sin(theta), 0, std::cos(theta)), std::cos(theta), alpha) *
          std::cos(theta) * std::sin(theta) * dTheta * 2.0 * kPi;
    }
    EXPECT_NEAR(sum, 1.0, 1e-4) << "roughness " << r;
  }
}

TEST(BrdfEnergy, WhiteFurnaceDielectric) {
  // A white dielectric reflects at most what it receives from views up to 40°. Beyond that
  // the glTF coupling (diffuse weighted by 1 - F(v·h) per light direction, brdf_body.h,
  // glTF 2.0 Appendix B fresnel_mix) gains energy: the specular lobe reflects F(n·v) ~ 0.9
  // of the light at grazing views while the diffuse layer, seeing mostly small F(v·h),
  // keeps ~0.96 of its own. Measured: 1.025 at 60°, 1.35 at 80°, 1.71 at 89° for roughness
  // 0.1. The model is kept for glTF conformance; those views are bounded by the sum of the
  // two layers' albedos (specular <= 1, diffuse <= 1 - 0.04) instead.
  for (double r : {0.03, 0.1, 0.5, 1.0}) {
    for (double theta : {0.0, 20.0, 40.0, 60.0, 80.0, 89.0}) {
      const double e = albedo(viewAt(theta), dvec3(1), 0.0, r);
      std::printf("white furnace: dielectric baseColor 1 roughness %.2f view %2.0f°: %.6f\n", r,
                  theta, e);
      if (theta <= 40.0) {
        EXPECT_LE(e, 1.0 + 1e-3) << "roughness " << r << " view " << theta;
      } else {
        EXPECT_LT(e, 1.96) << "roughness " << r << " view " << theta;
      }
      EXPECT_GT(e, 0.95) << "roughness " << r << " view " << theta;
    }
  }
}

TEST(BrdfEnergy, WhiteFurnaceMetal) {
  // Roughness 1 (alpha 1) has a closed form: D = 1/π and V = 1 / (2 (NoL + NoV)), so with
  // F = 1 the albedo is ∫0^1 μ / (μ + c) dμ = 1 - c ln((1 + c) / c), c = NoV: 1 - ln 2 =
  // 0.307 at normal incidence. GGX is single scattering and loses the light that bounces
  // between microfacets; at this roughness that is most of it from above (up to 69%).
  for (double theta : {0.0, 30.0, 60.0, 80.0, 89.0}) {
    const double e = albedo(viewAt(theta), dvec3(1), 1.0, 1.0);
    const double c = std::cos(theta * kDeg);
    const double exact = 1.0 - c * std::log((1.0 + c) / c);
    std::printf("white furnace: metal baseColor 1 roughness 1.0 view %2.0f°: %.6f (exact %.6f)\n",
                theta, e, exact);
    EXPECT_NEAR(e, exact, 1e-4) << "view " << theta;  // 3e-5 quadrature error at 89°
    EXPECT_GT(e, 0.3) << "view " << theta;
    EXPECT_LE(e, 1.0) << "view " << theta;
  }
  // Smooth metals keep (nearly) everything, and never more.
  for (double r : {0.03, 0.1, 0.5}) {
    for (double theta : {0.0, 30.0, 60.0, 80.0}) {
      const double e = albedo(viewAt(theta), dvec3(1), 1.0, r);
      std::printf("white furnace: metal baseColor 1 roughness %.2f view %2.0f°: %.6f\n", r, theta,
                  e);
      EXPECT_LE(e, 1.0 + 1e-4) << "roughness " << r << " view " << theta;
      EXPECT_GT(e, r <= 0.1 ? 0.97 : 0.75) << "roughness " << r << " view " << theta;
    }
  }
}

TEST(BrdfEnergy, HelmholtzReciprocity) {
  // f(v, l) = f(l, v): brdfEvaluate returns f x NoL, so divide the cosine out. NoV and NoL
  // are kept above the 1e-4 clamp on NoV, which is a deliberate one-sided asymmetry.
  Rng rng(99);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const dvec3 n = rng.unit();
    const dvec3 v = rng.hemisphere(n), l = rng.hemisphere(n);
    const double NoV = glm::dot(n, v), NoL = glm::dot(n, l);
    if (NoV < 1e-3 || NoL < 1e-3) continue;
    const dvec3 bc(rng.uniform(), rng.uniform(), rng.uniform());
    const double m = rng.uniform(), r = rng.uniform();
    const dvec3 a = brdfD(n, v, l, bc, m, r) / NoL;
    const dvec3 b = brdfD(n, l, v, bc, m, r) / NoV;
    worst = std::max(worst, relError(a, b));
  }
  std::printf("Helmholtz reciprocity (double): max relative asymmetry %.3g\n", worst);
  EXPECT_LE(worst, 1e-9);
}

// ---------------------------------------------------------------------------------------
// Falloffs.

TEST(LightFalloff, DistanceAttenuationWindow) {
  namespace sd = gloam::shared_d;
  using sd::real;  // GLOAM_MIN_DISTANCE2 expands to real(1e-4)
  for (double range : {0.5, 1.0, 10.0, 1e6}) {
    // The window itself (attenuation x the clamped d^2): 1 at the light, ~1 close to it.
    EXPECT_EQ(sd::lightDistanceAttenuation(0.0, range) * GLOAM_MIN_DISTANCE2, 1.0);
    const double dSmall = range * 1e-3;
    EXPECT_NEAR(
        sd::lightDistanceAttenuation(dSmall * dSmall, range) * std::max(dSmall * dSmall, 1e-4), 1.0,
        1e-11);
    // Exactly 0 at and beyond the range.
    for (double k : {1.0, 1.0 + 1e-12, 2.0, 1e3}) {
      EXPECT_EQ(sd::lightDistanceAttenuation(range * range * k, range), 0.0) << range;
      EXPECT_EQ(gloam::shared::lightDistanceAttenuation(float(range * range * k), float(range)),
                0.0f)
          << range;
    }
    // Monotone non-increasing in d, in both precisions, through the clamp and the window.
    double prevD = INFINITY;
    float prevF = INFINITY;
    for (int i = 0; i <= 20000; ++i) {
      const double d = range * 1.2 * i / 20000.0;
      const double a = sd::lightDistanceAttenuation(d * d, range);
      const float af = gloam::shared::lightDistanceAttenuation(float(d * d), float(range));
      ASSERT_LE(a, prevD) << "range " << range << " d " << d;
      ASSERT_LE(af, prevF) << "range " << range << " d " << d;
      ASSERT_TRUE(std::isfinite(a) && a >= 0.0);
      ASSERT_TRUE(std::isfinite(af) && af >= 0.0f);
      prevD = a;
      prevF = af;
    }
  }
  // range <= 0: pure inverse square, clamped at 1 cm.
  for (double range : {0.0, -1.0}) {
    for (double d : {0.01, 0.5, 1.0, 7.0, 1e3, 1e6}) {
      EXPECT_DOUBLE_EQ(sd::lightDistanceAttenuation(d * d, range), 1.0 / (d * d));
      EXPECT_NEAR(gloam::shared::lightDistanceAttenuation(float(d * d), float(range)),
                  1.0 / (d * d), 1e-6 / (d * d));
    }
    EXPECT_EQ(sd::lightDistanceAttenuation(0.0, range), 1.0 / GLOAM_MIN_DISTANCE2);
    EXPECT_TRUE(std::isfinite(gloam::shared::lightDistanceAttenuation(0.0f, float(range))));
    EXPECT_EQ(sd::lightDistanceAttenuation(1e-6, range), 1e4);  // inside the clamp
  }
}

TEST(LightFalloff, SpotCone) {
  for (auto [innerDeg, outerDeg] :
       {std::pair{0.0, 30.0}, {20.0, 30.0}, {44.0, 45.0}, {80.0, 90.0}, {29.9, 30.0}}) {
    gloam::Light light;
    light.type = gloam::LightType::Spot;
    light.innerConeAngle = float(innerDeg * kDeg);
    light.outerConeAngle = float(outerDeg * kDeg);
    const gloam::shared::GpuLight L = packOne(light);
    auto att = [&](double angleDeg) {
      return gloam::shared_d::lightSpotAttenuation(std::cos(angleDeg * kDeg), L.spot.x, L.spot.y);
    };
    auto attF = [&](double angleDeg) {
      return gloam::shared::lightSpotAttenuation(float(std::cos(angleDeg * kDeg)), L.spot.x,
                                                 L.spot.y);
    };
    for (double a = 0.0; a < innerDeg - 0.05; a += 0.01) {
      ASSERT_EQ(att(a), 1.0) << innerDeg << "/" << outerDeg << " at " << a;
      ASSERT_EQ(attF(a), 1.0f) << innerDeg << "/" << outerDeg << " at " << a;
    }
    for (double a = outerDeg + 0.05; a <= 180.0; a += 0.01) {
      ASSERT_EQ(att(a), 0.0) << innerDeg << "/" << outerDeg << " at " << a;
      ASSERT_EQ(attF(a), 0.0f) << innerDeg << "/" << outerDeg << " at " << a;
    }
    // The ramp: monotone, in [0, 1], and continuous (no step larger than the slope allows:
    // d/dangle of saturate(cos x scale + offset)^2 is at most 2 x scale x sin(angle)).
    const double step = 1e-4;
    double prev = att(0.0);
    for (double a = step; a <= std::min(outerDeg + 1.0, 180.0); a += step) {
      const double x = att(a);
      ASSERT_LE(x, prev) << innerDeg << "/" << outerDeg << " at " << a;
      ASSERT_GE(x, 0.0);
      ASSERT_LE(x, 1.0);
      ASSERT_LE(prev - x, 2.0 * L.spot.x * step * kDeg * 1.0001 + 1e-12) << a;
      prev = x;
    }
  }
  // inner == outer (and inner > outer): packLights clamps the ramp width to 0.001 in cos, so
  // the scale is finite and the cone is a hard (but still monotone) edge.
  for (auto [inner, outer] : {std::pair{0.5f, 0.5f}, {0.6f, 0.5f}, {0.0f, 0.0f}}) {
    gloam::Light light;
    light.type = gloam::LightType::Spot;
    light.innerConeAngle = inner;
    light.outerConeAngle = outer;
    const gloam::shared::GpuLight L = packOne(light);
    EXPECT_TRUE(std::isfinite(L.spot.x) && std::isfinite(L.spot.y));
    EXPECT_NEAR(L.spot.x, 1000.0f, 1e-3f);
    for (double c = -1.0; c <= 1.0; c += 1e-4) {
      const float a = gloam::shared::lightSpotAttenuation(float(c), L.spot.x, L.spot.y);
      ASSERT_TRUE(std::isfinite(a) && a >= 0.0f && a <= 1.0f) << c;
    }
    EXPECT_EQ(gloam::shared::lightSpotAttenuation(1.0f, L.spot.x, L.spot.y),
              outer > 0 ? 1.0f : 0.0f);
  }
}

TEST(LightFalloff, RangeFromIntensity) {
  namespace s = gloam::shared;
  EXPECT_EQ(s::lightRangeFromIntensity(vec3(0.0f), 0.01f), 0.0f);
  EXPECT_EQ(gloam::shared_d::lightRangeFromIntensity(dvec3(0.0), 0.01), 0.0);
  // The brightest channel decides.
  EXPECT_FLOAT_EQ(s::lightRangeFromIntensity(vec3(1, 4, 2), 0.01f), std::sqrt(4.0f / 0.01f));
  EXPECT_DOUBLE_EQ(gloam::shared_d::lightRangeFromIntensity(dvec3(1, 4, 2), 0.01), 20.0);
  EXPECT_FLOAT_EQ(s::lightRangeFromIntensity(vec3(1e6f), 0.01f), 1e4f);
  // 1e30 cd: sqrt(1e32) = 1e16, finite in float (and its square, 1e32, still fits).
  const float huge = s::lightRangeFromIntensity(vec3(1e30f), 0.01f);
  EXPECT_TRUE(std::isfinite(huge));
  EXPECT_FLOAT_EQ(huge, 1e16f);
  EXPECT_TRUE(std::isfinite(huge * huge));
  // Such a light still shades finitely at distance 1 with its derived range.
  Shading sh{dvec3(0), dvec3(0, 0, 1), dvec3(0, 0, 1), dvec3(1), 0.0, 1.0};
  EXPECT_TRUE(
      finiteNonNegative(lightF(rawLight(0, dvec3(0, 0, 1), dvec3(0, 0, -1), 1e30, huge), sh)));
}

// ---------------------------------------------------------------------------------------
// Packing and culling bounds.

TEST(PackLights, DirectionalFirstAndDerivedRanges) {
  using gloam::Light;
  using gloam::LightType;
  std::vector<Light> in(5);
  in[0].type = LightType::Point;
  in[0].intensity = 4.0f;
  in[0].color = vec3(1.0f, 0.5f, 0.25f);
  in[1].type = LightType::Directional;
  in[1].direction = vec3(0, -2, 0);  // not unit: packing normalizes
  in[2].type = LightType::Spot;
  in[2].range = 7.0f;
  in[3].type = LightType::Directional;
  in[4].type = LightType::Point;
  in[4].range = 3.0f;
  in[4].position = vec3(1, 2, 3);
  const gloam::PackedLights p = gloam::packLights(in, 0.01f);
  ASSERT_EQ(p.lights.size(), 5u);
  EXPECT_EQ(p.directionalCount, 2u);
  EXPECT_EQ(p.localCount(), 3u);
  EXPECT_EQ(p.lights[0].directionType, glm::vec4(0, -1, 0, GLOAM_LIGHT_DIRECTIONAL));
  EXPECT_EQ(p.lights[1].directionType.w, float(GLOAM_LIGHT_DIRECTIONAL));
  EXPECT_EQ(p.lights[2].directionType.w, float(GLOAM_LIGHT_POINT));
  EXPECT_EQ(p.lights[3].directionType.w, float(GLOAM_LIGHT_SPOT));
  EXPECT_EQ(p.lights[4].directionType.w, float(GLOAM_LIGHT_POINT));
  // No range given: the intensity decides (peak 4 cd at 0.01 lux -> 20 m).
  EXPECT_FLOAT_EQ(p.lights[2].positionRange.w,
                  gloam::shared::lightRangeFromIntensity(vec3(4, 2, 1), 0.01f));
  EXPECT_FLOAT_EQ(p.lights[2].positionRange.w, 20.0f);
  EXPECT_EQ(p.lights[2].cullSphere, glm::vec4(0, 0, 0, p.lights[2].positionRange.w));
  EXPECT_EQ(p.lights[3].positionRange.w, 7.0f);
  EXPECT_EQ(p.lights[4].positionRange, glm::vec4(1, 2, 3, 3));
  EXPECT_EQ(p.lights[4].cullSphere, glm::vec4(1, 2, 3, 3));
  EXPECT_EQ(p.lights[2].colorIntensity, glm::vec4(4, 2, 1, 0));
}

TEST(PackLights, SpotBoundingSphereContainsTheLitRegion) {
  Rng rng(4242);
  for (double outerDeg : {0.5, 5.0, 30.0, 44.0, 45.0, 46.0, 60.0, 89.0, 90.0}) {
    const double outer = double(float(outerDeg * kDeg));
    const dvec3 apex =
        f2d(d2f(dvec3(rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50))));
    const dvec3 axis = f2d(d2f(rng.unit()));
    const double range = float(rng.uniform(0.5, 50.0));
    const glm::vec4 s = gloam::spotBoundingSphere(d2f(apex), d2f(axis), float(range), float(outer));
    const dvec3 c = f2d(vec3(s));
    // Float rounding of the centre and radius, relative to the coordinates involved.
    const double slack = 1e-6 * (glm::length(apex) + range);
    // A bound no looser than the cone's bounding sphere (apex, range).
    EXPECT_LE(s.w, range * (1.0 + 1e-6)) << outerDeg;
    // An orthonormal frame around the axis.
    const dvec3 t0 =
        glm::normalize(glm::cross(axis, std::abs(axis.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0)));
    const dvec3 t1 = glm::cross(axis, t0);
    auto point = [&](double r, double cosA, double phi) {
      const double sinA = std::sqrt(std::max(0.0, 1.0 - cosA * cosA));
      return apex + r * (cosA * axis + sinA * (std::cos(phi) * t0 + std::sin(phi) * t1));
    };
    double worst = 0.0;
    auto check = [&](dvec3 p) {
      const double out = glm::length(p - c) - s.w;
      worst = std::max(worst, out);
      return out <= slack;
    };
    const double cosOuter = std::cos(outer);
    for (int i = 0; i < 10000; ++i) {
      // Uniform in the cone-capped ball: cos of the angle uniform in [cos outer, 1] gives
      // uniform solid angle, r = range x cbrt(u) uniform volume.
      const dvec3 p = point(range * std::cbrt(rng.uniform()), rng.uniform(cosOuter, 1.0),
                            rng.uniform(0, 2 * kPi));
      ASSERT_TRUE(check(p)) << "outer " << outerDeg << "°: point " << str(p) << " outside by "
                            << glm::length(p - c) - s.w;
    }
    // The extreme points: apex, tip, and the rim circle (which touches the bound).
    EXPECT_TRUE(check(apex)) << outerDeg;
    EXPECT_TRUE(check(apex + axis * range)) << outerDeg;
    for (int k = 0; k < 64; ++k)
      EXPECT_TRUE(check(point(range, cosOuter, 2 * kPi * k / 64))) << outerDeg;
    std::printf("spot bound, outer %4.1f°: radius / range %.4f, worst excess %.2g\n", outerDeg,
                s.w / range, worst);
  }
}

TEST(PackLights, TooManyLightsThrows) {
  std::vector<gloam::Light> lights(gloam::kMaxLights + 1);
  try {
    gloam::packLights(lights, 0.01f);
    FAIL() << "expected gloam::Error";
  } catch (const gloam::Error& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(gloam::kMaxLights + 1)), std::string::npos)
        << e.what();
  }
  lights.pop_back();  // exactly the limit is fine
  EXPECT_EQ(gloam::packLights(lights, 0.01f).lights.size(), gloam::kMaxLights);
}

// ---------------------------------------------------------------------------------------
// The lighting reference.

TEST(LightingReference, CentrePixelLooksDownMinusZ) {
  gloam::Camera cam;  // at the origin, looking down -Z
  for (double t : {0.05, 1.0, 37.5, 1e4}) {
    // Odd sizes have a true centre pixel.
    const dvec3 p = gloam::reference::worldPosition(cam, 65, 49, 32, 24, t);
    EXPECT_NEAR(p.x, 0.0, 1e-12 * t);
    EXPECT_NEAR(p.y, 0.0, 1e-12 * t);
    EXPECT_DOUBLE_EQ(p.z, -t);
  }
  // Image y points down, world y up: the top-left pixel is left of and above the axis.
  const dvec3 tl = gloam::reference::worldPosition(cam, 64, 48, 0, 0, 1.0);
  EXPECT_LT(tl.x, 0.0);
  EXPECT_GT(tl.y, 0.0);
  // The image edge is at the field of view: y = tan(yfov / 2) at the top edge, x = aspect x
  // that at the right edge.
  const dvec3 top = gloam::reference::viewRay(cam, 64, 48, 32.0, 0.0);
  EXPECT_NEAR(top.y, std::tan(double(cam.yfov) / 2), 1e-15);
  const dvec3 right = gloam::reference::viewRay(cam, 64, 48, 64.0, 24.0);
  EXPECT_NEAR(right.x, 64.0 / 48.0 * std::tan(double(cam.yfov) / 2), 1e-15);
}

TEST(LightingReference, WorldPositionProjectsBackToItsPixel) {
  const vec3 eye(3, 2, 5);
  const gloam::Camera cam =
      gloam::Camera::lookAt(eye, vec3(0, 0.5, 0), vec3(0, 1, 0), 0.9f, 0.1f, 0.0f);
  const uint32_t w = 1920, h = 1080;
  // Through the engine's own float matrices. view() = inverse(world) rounds the translation
  // to ~ulp(|eye|), which moves a point at distance t by that / t in angle; with f x w / 2
  // pixels per radian that is the tolerance below (0.06 px at t = 0.1, 6e-4 px at 10).
  // A convention error (y flip, missing half-pixel offset, inverted aspect) is >= 0.5 px.
  const glm::dmat4 vpFloat =
      glm::dmat4(cam.projection(float(w) / float(h))) * glm::dmat4(cam.view());
  const double f = 1.0 / std::tan(double(cam.yfov) / 2);
  const double pxPerRadian = f * w / 2;
  // The same transform in double: the exact inverse of the camera's world matrix and
  // Camera::projection()'s formula (infinite far plane: A = 0, B = near). Here the round
  // trip must hold to 1e-6 px.
  glm::dmat4 proj(0.0);
  proj[0][0] = f / (double(w) / h);
  proj[1][1] = -f;
  proj[2][3] = -1.0;
  proj[3][2] = double(cam.zNear);
  const glm::dmat4 vpDouble = proj * glm::inverse(glm::dmat4(cam.world));
  double worstFloat = 0.0, worstDouble = 0.0;
  for (uint32_t y : {0u, 1u, 539u, 540u, 1079u})
    for (uint32_t x : {0u, 7u, 959u, 960u, 1919u})
      for (double t : {0.1, 1.0, 6.0, 500.0}) {
        const dvec3 p = gloam::reference::worldPosition(cam, w, h, x, y, t);
        auto pixelError = [&](const glm::dmat4& vp, double depthTol) {
          const glm::dvec4 clip = vp * glm::dvec4(p, 1.0);
          // clip.w is the view distance: the depth AOV value we started from.
          EXPECT_NEAR(clip.w, t, depthTol) << "pixel " << x << "," << y;
          const double px = (clip.x / clip.w + 1.0) * 0.5 * w;
          const double py = (clip.y / clip.w + 1.0) * 0.5 * h;
          return std::max(std::abs(px - (x + 0.5)), std::abs(py - (y + 0.5)));
        };
        const double ulpEye = 4.0 * FLT_EPSILON * glm::length(dvec3(eye));
        const double ef = pixelError(vpFloat, ulpEye + 1e-6 * t);
        const double ed = pixelError(vpDouble, 1e-12 * t);
        const double tolFloat = 1e-4 + ulpEye / t * pxPerRadian;
        EXPECT_LE(ef, tolFloat) << "pixel " << x << "," << y << " t " << t;
        EXPECT_LE(ed, 1e-6) << "pixel " << x << "," << y << " t " << t;
        worstFloat = std::max(worstFloat, ef);
        worstDouble = std::max(worstDouble, ed);
      }
  std::printf(
      "worldPosition round trip at 1920x1080: %.3g px (float matrices), %.3g px "
      "(double)\n",
      worstFloat, worstDouble);
}

namespace {

gloam::PackedLights randomLights(Rng& rng, int points, int spots, int directionals) {
  std::vector<gloam::Light> in;
  for (int i = 0; i < points + spots + directionals; ++i) {
    gloam::Light l;
    l.type = i < points           ? gloam::LightType::Point
             : i < points + spots ? gloam::LightType::Spot
                                  : gloam::LightType::Directional;
    l.position = d2f(dvec3(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10)));
    l.direction = d2f(rng.unit());
    l.color = d2f(dvec3(rng.uniform(0.1, 1), rng.uniform(0.1, 1), rng.uniform(0.1, 1)));
    l.intensity = float(rng.uniform(0.01, 2.0));
    l.range = i % 2 ? float(rng.uniform(0.5, 8.0)) : 0.0f;
    l.outerConeAngle = float(rng.uniform(0.05, kPi / 2));
    l.innerConeAngle = float(l.outerConeAngle * rng.uniform());
    in.push_back(l);
  }
  return gloam::packLights(in, 0.01f);
}

}  // namespace

TEST(LightingReference, LightsReachingAgreesWithLightReachesAndTheBounds) {
  Rng rng(5150);
  const gloam::PackedLights lights = randomLights(rng, 40, 40, 3);
  ASSERT_EQ(lights.directionalCount, 3u);
  int reached = 0;
  for (int i = 0; i < 2000; ++i) {
    const dvec3 p(rng.uniform(-12, 12), rng.uniform(-12, 12), rng.uniform(-12, 12));
    const std::vector<uint32_t> list = gloam::reference::lightsReaching(lights, p);
    ASSERT_TRUE(std::is_sorted(list.begin(), list.end()));
    size_t next = 0;
    for (uint32_t k = 0; k < lights.lights.size(); ++k) {
      const gloam::shared::GpuLight& L = lights.lights[k];
      const bool reaches = gloam::reference::lightReaches(L, p);
      if (k < lights.directionalCount) {
        EXPECT_TRUE(reaches);  // directional lights reach everything, but are never listed
        continue;
      }
      const bool listed = next < list.size() && list[next] == k;
      if (listed) ++next;
      ASSERT_EQ(listed, reaches) << "light " << k;
      // What culling may rely on: a light reaches p only inside its cull sphere.
      if (reaches) {
        ++reached;
        const double dist = glm::length(p - f2d(vec3(L.cullSphere)));
        EXPECT_LE(dist, L.cullSphere.w * (1.0 + 1e-6)) << "light " << k;
      }
      // And lightReaches is exactly "lightEvaluate is non-zero for some normal": the normal
      // facing the light lights it, and any normal leaves it dark when it does not reach.
      const dvec3 toLight = f2d(vec3(L.positionRange)) - p;
      const dvec3 facing = glm::length(toLight) > 0 ? glm::normalize(toLight) : dvec3(0, 0, 1);
      Shading s{p, facing, facing, dvec3(1), 0.0, 0.5};
      const dvec3 c = lightD(L, s);
      EXPECT_EQ(c != dvec3(0.0), reaches) << "light " << k << " at " << str(p);
      if (!reaches) {
        s.n = s.v = rng.unit();
        EXPECT_EQ(lightD(L, s), dvec3(0.0));
      }
    }
    ASSERT_EQ(next, list.size());
  }
  EXPECT_GT(reached, 500);  // the scene is dense enough for the check to mean something
}

TEST(LightingReference, ShadeSumsEmissiveAmbientAndLights) {
  using gloam::reference::Ambient;
  using gloam::reference::Surface;
  const gloam::PackedLights none;
  Surface s;
  s.position = dvec3(1, 2, 3);
  s.normal = glm::normalize(dvec3(0.2, 1, 0.1));
  s.baseColor = dvec3(0.8, 0.5, 0.2);
  s.metallic = 0.3;
  s.roughness = 0.4;
  s.emissive = dvec3(0.1, 1e-30, 12345.678);
  // No lights, no ambient: the emissive, exactly.
  EXPECT_EQ(gloam::reference::shade(none, Ambient{}, s, dvec3(0, 5, 10)), s.emissive);
  EXPECT_EQ(gloam::reference::shade(none, Ambient{dvec3(1), dvec3(1)}, s, dvec3(0, 5, 10), 0.0),
            s.emissive);  // ao 0 removes the ambient

  // With lights: the sum of the parts, and summing only the reaching lights (what a tiled
  // pass does) gives the same result exactly, since the others contribute exact zeros.
  Rng rng(31337);
  const gloam::PackedLights lights = randomLights(rng, 30, 30, 2);
  const Ambient amb{dvec3(0.2, 0.3, 0.5), dvec3(0.1, 0.08, 0.05)};
  const dvec3 cam(0, 5, 10);
  int lit = 0;
  for (int i = 0; i < 200; ++i) {
    s.position = dvec3(rng.uniform(-8, 8), rng.uniform(-8, 8), rng.uniform(-8, 8));
    s.normal = rng.hemisphere(glm::normalize(cam - s.position));
    const dvec3 full = gloam::reference::shade(lights, amb, s, cam, 0.7);
    gloam::PackedLights culled;
    culled.directionalCount = lights.directionalCount;
    culled.lights.assign(lights.lights.begin(), lights.lights.begin() + lights.directionalCount);
    for (uint32_t k : gloam::reference::lightsReaching(lights, s.position))
      culled.lights.push_back(lights.lights[k]);
    lit += culled.localCount() > 0;
    EXPECT_EQ(gloam::reference::shade(culled, amb, s, cam, 0.7), full);
    dvec3 parts = s.emissive + gloam::shared_d::ambientEvaluate(s.normal, s.baseColor, s.metallic,
                                                                amb.sky, amb.ground, 0.7);
    for (const auto& L : lights.lights)
      parts += lightD(L, Shading{s.position, s.normal, glm::normalize(cam - s.position),
                                 s.baseColor, s.metallic, s.roughness});
    EXPECT_EQ(full, parts);
  }
  EXPECT_GT(lit, 20);
}
