// The Embree ambient-occlusion reference (engine/src/reference/ao_reference.h) on scenes
// whose answer is known: an open floor, a 90-degree corner against a quadrature of the
// cosine-weighted hemisphere, alpha-masked and blended occluders, determinism, and the
// per-pixel plumbing of aoImage() through hand-made depth and normal AOVs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "gloam/error.hpp"
#include "gloam/frame.hpp"
#include "gloam/scene.hpp"
#include "reference/ao_reference.h"
#include "reference/lighting_reference.h"

using glm::dvec3;
using glm::vec3;
using gloam::AlphaMode;
using gloam::Camera;
using gloam::ImageData;
using gloam::Scene;
using gloam::reference::AoReference;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kHuge = 1000.0f;  // "large" planes: no ray of the tested radii leaves them

// origin, origin + u, origin + u + v, origin + v, indices {0,1,2,0,2,3}: counter-clockwise
// seen from the side cross(u, v) points to. UVs run 0..1 along u and v, plus uvOffset.
gloam::Mesh quad(const std::string& name, vec3 origin, vec3 u, vec3 v,
                 glm::vec2 uvOffset = glm::vec2(0.0f)) {
  gloam::Mesh m;
  m.name = name;
  const vec3 n = glm::normalize(glm::cross(u, v));
  const vec3 corners[4] = {origin, origin + u, origin + u + v, origin + v};
  const glm::vec2 uvs[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int i = 0; i < 4; ++i) {
    gloam::Vertex vx;
    vx.position = corners[i];
    vx.normal = n;
    vx.uv = uvs[i] + uvOffset;
    m.vertices.push_back(vx);
  }
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

uint32_t addMaterial(Scene& s, AlphaMode mode, int32_t texture = -1, float alpha = 1.0f) {
  gloam::Material m;
  m.name = "material" + std::to_string(s.materials.size());
  m.alphaMode = mode;
  m.baseColorTexture = texture;
  m.baseColorFactor.a = alpha;
  m.alphaCutoff = 0.5f;
  s.materials.push_back(m);
  return uint32_t(s.materials.size() - 1);
}

void addDraw(Scene& s, gloam::Mesh mesh, uint32_t material) {
  s.meshes.push_back(std::move(mesh));
  gloam::Draw d;
  d.mesh = uint32_t(s.meshes.size() - 1);
  d.material = material;
  s.draws.push_back(d);
}

// A texture whose texels have the given alphas, left to right, one row.
int32_t addTexture(Scene& s, const std::vector<uint8_t>& alphas) {
  gloam::Texture t;
  t.name = "alpha" + std::to_string(s.textures.size());
  t.width = uint32_t(alphas.size());
  t.height = 1;
  for (uint8_t a : alphas) t.rgba.insert(t.rgba.end(), {255, 255, 255, a});
  s.textures.push_back(t);
  return int32_t(s.textures.size() - 1);
}

// The floor y = 0 facing +Y, x and z in [-half, half].
void addFloor(Scene& s, float half = kHuge) {
  addDraw(s, quad("floor", {-half, 0, half}, {2 * half, 0, 0}, {0, 0, -2 * half}),
          addMaterial(s, AlphaMode::Opaque));
}

// The wall x = 0 facing +X, y in [0, height], z in [-half, half].
void addWall(Scene& s, float height = kHuge, float half = kHuge) {
  addDraw(s, quad("wall", {0, 0, half}, {0, 0, -2 * half}, {0, height, 0}),
          addMaterial(s, AlphaMode::Opaque));
}

// A 2 x 2 quad at height 0.5 over the origin, facing +Y, U along +x.
gloam::Mesh roof(glm::vec2 uvOffset = glm::vec2(0.0f)) {
  return quad("roof", {-1, 0.5f, 1}, {2, 0, 0}, {0, 0, -2}, uvOffset);
}

// 1 - the cosine-weighted share of the hemisphere over a floor point at distance x from the
// wall whose rays reach the wall within r: midpoint quadrature in polar angle theta (from +Y)
// and azimuth phi, weight cos(theta) sin(theta) / pi. Direction (dx, dy, dz) with
// dx = sin(theta) cos(phi) hits the wall within r iff dx < 0 and x / |dx| < r.
double cornerQuadrature(double x, double r, int steps = 1024) {
  const double dt = 0.5 * kPi / steps, dp = 2.0 * kPi / steps;
  double occluded = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double theta = (i + 0.5) * dt;
    const double weight = std::cos(theta) * std::sin(theta) * dt * dp / kPi;
    for (int j = 0; j < steps; ++j) {
      const double dx = std::sin(theta) * std::cos((j + 0.5) * dp);
      if (dx < 0.0 && x < r * -dx) occluded += weight;
    }
  }
  return 1.0 - occluded;
}

// The same in closed form: cosine-weighted directions project to points uniform on the unit
// disc (Malley), so the occluded share is the disc segment beyond dx = -x / r over pi.
double cornerClosedForm(double x, double r) {
  const double a = std::min(x / r, 1.0);
  return 1.0 - (std::acos(a) - a * std::sqrt(1.0 - a * a)) / kPi;
}

// The standard error of a Monte Carlo visibility of `rays` samples around expectation v.
double standardError(double v, uint32_t rays) {
  return std::sqrt(std::max(v * (1.0 - v), 1e-12) / rays);
}

Scene cornerScene() {
  Scene s;
  s.name = "corner";
  addFloor(s);
  addWall(s);
  return s;
}

const dvec3 kUp(0, 1, 0);

}  // namespace

TEST(AoReference, OpenFloorIsExactlyOne) {
  Scene s;
  addFloor(s);
  const AoReference ao(s);
  for (dvec3 p : {dvec3(0, 0, 0), dvec3(3.7, 0, -12.1), dvec3(100, 0, 50), dvec3(-999, 0, 999)}) {
    for (float radius : {1e-3f, 0.5f, 1.0f, 100.0f, 1e6f}) {
      EXPECT_EQ(ao.visibility(p, kUp, radius, 512, 7), 1.0f)
          << "p = (" << p.x << ", " << p.z << "), radius " << radius;
    }
  }
}

TEST(AoReference, ZeroRadiusOrRaysIsOne) {
  const AoReference ao(cornerScene());
  EXPECT_EQ(ao.visibility({1e-3, 0, 0}, kUp, 0.0f, 64, 1), 1.0f);
  EXPECT_EQ(ao.visibility({1e-3, 0, 0}, kUp, -1.0f, 64, 1), 1.0f);
  EXPECT_EQ(ao.visibility({1e-3, 0, 0}, kUp, 1.0f, 0, 1), 1.0f);
  EXPECT_EQ(ao.visibility({1e-3, 0, 0}, dvec3(0.0), 1.0f, 64, 1), 1.0f);  // no normal
}

TEST(AoReference, QuadratureMatchesClosedForm) {
  // Checks the test's own yardstick before the Monte Carlo is compared with it.
  for (double x : {0.0, 0.05, 0.2, 0.5, 0.9, 1.0, 1.5})
    EXPECT_NEAR(cornerQuadrature(x, 1.0), cornerClosedForm(x, 1.0), 2e-3) << "x = " << x;
}

TEST(AoReference, CornerMatchesQuadrature) {
  const AoReference ao(cornerScene());
  constexpr uint32_t kRays = 4096;
  uint32_t seed = 11;
  for (double r : {0.5, 1.0, 3.0}) {
    for (double xr : {0.02, 0.1, 0.3, 0.6, 0.9}) {
      const double x = xr * r;
      const double expected = cornerQuadrature(x, r);
      const double got = ao.visibility({x, 0, 0.37}, kUp, float(r), kRays, seed++);
      EXPECT_NEAR(got, expected, 3.0 * standardError(expected, kRays))
          << "x = " << x << ", r = " << r;
    }
  }
}

TEST(AoReference, CornerLimits) {
  const AoReference ao(cornerScene());
  constexpr uint32_t kRays = 4096;
  // At the crease half the cosine-weighted hemisphere faces the wall.
  const double edge = cornerClosedForm(1e-3, 10.0);  // 0.5 + 6e-5
  EXPECT_NEAR(ao.visibility({1e-3, 0, 0}, kUp, 10.0f, kRays, 3), edge,
              3.0 * standardError(edge, kRays));
  // No ray of length r reaches a wall r or more away.
  for (double r : {0.25, 1.0, 4.0}) {
    EXPECT_EQ(ao.visibility({r, 0, 0}, kUp, float(r), kRays, 4), 1.0f) << "r = " << r;
    EXPECT_EQ(ao.visibility({2 * r, 0, 5}, kUp, float(r), kRays, 5), 1.0f) << "r = " << r;
  }
  // The wall seen from itself (normal +X, the floor at distance y below) is the same corner.
  const double expected = cornerClosedForm(0.3, 1.0);
  EXPECT_NEAR(ao.visibility({0, 0.3, 0}, {1, 0, 0}, 1.0f, kRays, 6), expected,
              3.0 * standardError(expected, kRays));
}

TEST(AoReference, AlphaMaskFollowsTextureAndFactor) {
  constexpr uint32_t kRays = 2048;
  const dvec3 p(0, 0, 0);
  auto visibilityWithRoof = [&](AlphaMode mode, std::vector<uint8_t> alphas, float factor,
                                glm::vec2 uvOffset = glm::vec2(0.0f)) {
    Scene s;
    addFloor(s);
    const int32_t tex = alphas.empty() ? -1 : addTexture(s, alphas);
    addDraw(s, roof(uvOffset), addMaterial(s, mode, tex, factor));
    return AoReference(s).visibility(p, kUp, 2.0f, kRays, 21);
  };
  const float opaque = visibilityWithRoof(AlphaMode::Opaque, {}, 1.0f);
  EXPECT_LT(opaque, 0.5f);  // the roof covers directions within 63 degrees of the zenith

  // Texture alpha 0 everywhere: every hit on the roof is filtered out.
  EXPECT_EQ(visibilityWithRoof(AlphaMode::Mask, {0}, 1.0f), 1.0f);
  // Alpha 255: the same rays (same seed) are blocked as by the opaque roof.
  EXPECT_EQ(visibilityWithRoof(AlphaMode::Mask, {255}, 1.0f), opaque);
  // baseColorFactor.a x texture alpha is tested: 0.4 x 1 < cutoff 0.5.
  EXPECT_EQ(visibilityWithRoof(AlphaMode::Mask, {255}, 0.4f), 1.0f);
  // Untextured MASK: the factor alone decides, for the whole draw.
  EXPECT_EQ(visibilityWithRoof(AlphaMode::Mask, {}, 0.4f), 1.0f);
  EXPECT_EQ(visibilityWithRoof(AlphaMode::Mask, {}, 1.0f), opaque);
  // Alpha is not tested outside MASK: an OPAQUE roof with a transparent texture occludes.
  EXPECT_EQ(visibilityWithRoof(AlphaMode::Opaque, {0}, 0.1f), opaque);

  // Left texel cut out: only the x > 0 half of the roof remains, which by symmetry blocks
  // half of what the whole roof blocks.
  const float half = visibilityWithRoof(AlphaMode::Mask, {0, 255}, 1.0f);
  const double expectedHalf = 0.5 * (1.0 + opaque);
  EXPECT_NEAR(half, expectedHalf, 4.0 * standardError(expectedHalf, kRays));
  // Repeat wrap: UVs shifted by whole periods pick the same texels.
  EXPECT_EQ(visibilityWithRoof(AlphaMode::Mask, {0, 255}, 1.0f, {1, 0}), half);
  EXPECT_EQ(visibilityWithRoof(AlphaMode::Mask, {0, 255}, 1.0f, {-3, 2}), half);
}

TEST(AoReference, BlendDrawsDoNotOcclude) {
  Scene s;
  addFloor(s);
  addDraw(s, roof(), addMaterial(s, AlphaMode::Blend));
  const AoReference ao(s);
  EXPECT_EQ(ao.visibility({0, 0, 0}, kUp, 2.0f, 1024, 1), 1.0f);

  // Only BLEND geometry: an empty Embree scene, everything open.
  Scene onlyBlend;
  addDraw(onlyBlend, roof(), addMaterial(onlyBlend, AlphaMode::Blend));
  EXPECT_EQ(AoReference(onlyBlend).visibility({0, 0, 0}, kUp, 2.0f, 64, 1), 1.0f);
}

TEST(AoReference, DrawTransformsApply) {
  // A wall mesh built at x = 0 and moved to x = -0.3 is the corner seen from 0.3 further.
  Scene s;
  addFloor(s);
  addWall(s);
  s.draws.back().transform = glm::mat4(1.0f);
  s.draws.back().transform[3] = glm::vec4(-0.3f, 0.0f, 0.0f, 1.0f);
  const AoReference ao(s);
  const double expected = cornerClosedForm(0.5, 1.0);
  EXPECT_NEAR(ao.visibility({0.2, 0, 0}, kUp, 1.0f, 4096, 9), expected,
              3.0 * standardError(expected, 4096));
}

TEST(AoReference, InvalidSceneThrows) {
  Scene s;
  addFloor(s);
  s.meshes[0].indices.push_back(99);  // not a multiple of 3, and out of range
  EXPECT_THROW(AoReference{s}, gloam::Error);
}

namespace {

// Hand-made AOVs for the corner scene with a finite floor (half size 4) and a wall 2 high:
// each pixel's view ray intersected with both planes, like a rasteriser would see them.
struct Aovs {
  ImageData depth, normal;
};

Aovs cornerAovs(const Camera& cam, uint32_t w, uint32_t h) {
  Aovs a;
  a.depth.layer = "depth";
  a.depth.channels = {"Z"};
  a.depth.type = gloam::PixelType::Float;
  a.normal.layer = "normal";
  a.normal.channels = {"X", "Y", "Z"};
  for (ImageData* img : {&a.depth, &a.normal}) {
    img->width = w;
    img->height = h;
    img->pixels.assign(size_t(w) * h * img->channelCount(), 0.0f);
  }
  const dvec3 o = dvec3(cam.position());
  const glm::dmat3 rot(glm::dmat4(cam.world));
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      // Direction with view z = -1, so the ray parameter is the linear view depth.
      const dvec3 d = rot * gloam::reference::viewRay(cam, w, h, x + 0.5, y + 0.5);
      double best = 0.0;
      dvec3 n(0.0);
      if (d.y < 0.0) {
        const double t = -o.y / d.y;
        const dvec3 q = o + d * t;
        if (std::abs(q.x) <= 4.0 && std::abs(q.z) <= 4.0) best = t, n = {0, 1, 0};
      }
      if (d.x < 0.0) {
        const double t = -o.x / d.x;
        const dvec3 q = o + d * t;
        if (q.y >= 0.0 && q.y <= 2.0 && std::abs(q.z) <= 4.0 && (best == 0.0 || t < best))
          best = t, n = {1, 0, 0};
      }
      const size_t i = size_t(y) * w + x;
      a.depth.pixels[i] = float(best);
      for (int c = 0; c < 3; ++c) a.normal.pixels[i * 3 + c] = float(n[c]);
    }
  }
  return a;
}

Scene finiteCorner() {
  Scene s;
  s.name = "finite corner";
  addFloor(s, 4.0f);
  addWall(s, 2.0f, 4.0f);
  return s;
}

}  // namespace

TEST(AoReference, AoImageOfHandMadeAovs) {
  const Camera cam = Camera::lookAt({3, 1.5f, 3}, {0, 0.8f, 0});
  constexpr uint32_t kW = 16, kH = 8, kRays = 64;
  const Aovs aovs = cornerAovs(cam, kW, kH);
  const AoReference ao(finiteCorner());
  const ImageData img = ao.aoImage(cam, aovs.depth, aovs.normal, 1.0f, kRays, 5);

  EXPECT_EQ(img.layer, "ao_reference");
  EXPECT_EQ(img.channels, std::vector<std::string>{"Y"});
  EXPECT_EQ(img.type, gloam::PixelType::Half);
  ASSERT_EQ(img.width, kW);
  ASSERT_EQ(img.height, kH);
  ASSERT_EQ(img.pixels.size(), size_t(kW) * kH);
  uint32_t sky = 0, partly = 0;
  for (uint32_t y = 0; y < kH; ++y) {
    for (uint32_t x = 0; x < kW; ++x) {
      const size_t i = size_t(y) * kW + x;
      const float v = img.pixels[i];
      EXPECT_GE(v, 0.0f);
      EXPECT_LE(v, 1.0f);
      if (aovs.depth.pixels[i] == 0.0f) {
        EXPECT_EQ(v, 1.0f) << "sky pixel " << x << ", " << y;
        ++sky;
        continue;
      }
      if (v < 1.0f) ++partly;
      // Each pixel is visibility() at its reconstructed point with its own seed.
      const dvec3 p = gloam::reference::worldPosition(cam, kW, kH, x, y, aovs.depth.pixels[i]);
      const dvec3 n(aovs.normal.pixels[i * 3], aovs.normal.pixels[i * 3 + 1],
                    aovs.normal.pixels[i * 3 + 2]);
      EXPECT_EQ(v, ao.visibility(p, n, 1.0f, kRays, AoReference::pixelSeed(5, i)));
    }
  }
  EXPECT_GT(sky, 0u);     // the view looks over the wall
  EXPECT_GT(partly, 0u);  // and sees the crease

  // Same inputs, same image; another seed, another image (the seed reaches the pixels).
  EXPECT_EQ(ao.aoImage(cam, aovs.depth, aovs.normal, 1.0f, kRays, 5).pixels, img.pixels);
  EXPECT_NE(ao.aoImage(cam, aovs.depth, aovs.normal, 1.0f, kRays, 6).pixels, img.pixels);
  // Radius 0: nothing occludes.
  for (float v : ao.aoImage(cam, aovs.depth, aovs.normal, 0.0f, kRays).pixels) EXPECT_EQ(v, 1.0f);
}

TEST(AoReference, AoImageRejectsMismatchedAovs) {
  const Camera cam = Camera::lookAt({3, 1.5f, 3}, {0, 0.8f, 0});
  const AoReference ao(finiteCorner());
  Aovs a = cornerAovs(cam, 8, 4);
  Aovs small = cornerAovs(cam, 4, 4);
  EXPECT_THROW(ao.aoImage(cam, a.depth, small.normal, 1.0f, 4), gloam::Error);
  EXPECT_THROW(ao.aoImage(cam, a.normal, a.normal, 1.0f, 4), gloam::Error);  // 3 channels
  a.depth.pixels.pop_back();
  EXPECT_THROW(ao.aoImage(cam, a.depth, a.normal, 1.0f, 4), gloam::Error);
}
