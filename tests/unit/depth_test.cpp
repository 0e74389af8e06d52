// Reversed-Z: linear depth reconstruction error against double precision, for near planes
// 1e-3 ... 1e2 and far planes 1e2 ... 1e6 and infinity, through the same float math the GPU
// runs (projection matrix in float, D32 storage, float linearization).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gloam/scene.hpp"
#include "shared/depth.h"

namespace {

struct Result {
  double maxRel = 0.0;
  bool monotonic = true;
};

Result measure(float zNear, float zFar) {
  gloam::Camera cam;
  cam.zNear = zNear;
  cam.zFar = zFar;
  const glm::mat4 proj = cam.projection(16.0f / 9.0f);
  const double tMax = zFar > 0 ? double(zFar) : double(zNear) * 1e7;
  Result r;
  float prevD = 2.0f;
  const int n = 20000;
  for (int i = 0; i <= n; ++i) {
    // Log-spaced view distances from the near to the far plane.
    double t = double(zNear) * std::pow(tMax / zNear, double(i) / n);
    glm::vec4 clip = proj * glm::vec4(0.3f, -0.2f, float(-t), 1.0f);
    float d = clip.z / clip.w;  // what the rasterizer writes to D32_SFLOAT
    if (d > prevD) r.monotonic = false;
    prevD = d;
    // Double-precision truth of the same formula.
    double dTrue = zFar > 0 ? double(zNear) * (double(zFar) - t) / (t * (double(zFar) - zNear))
                            : double(zNear) / t;
    EXPECT_NEAR(d, dTrue, 2e-6 * std::max(1.0, dTrue) + 1e-7 * dTrue)
        << "near " << zNear << " far " << zFar << " t " << t;
    if (d <= 0.0f) continue;  // the far plane itself maps to the clear value
    double back = gloam::shared::linearizeReversedZ(d, zNear, zFar);
    r.maxRel = std::max(r.maxRel, std::abs(back - t) / t);
  }
  return r;
}

}  // namespace

TEST(ReversedZ, PlaneValues) {
  gloam::Camera cam;
  cam.zNear = 0.1f;
  cam.zFar = 100.0f;
  glm::mat4 p = cam.projection(1.0f);
  glm::vec4 nearClip = p * glm::vec4(0, 0, -0.1f, 1);
  glm::vec4 farClip = p * glm::vec4(0, 0, -100.0f, 1);
  EXPECT_NEAR(nearClip.z / nearClip.w, 1.0f, 1e-6f);
  EXPECT_NEAR(farClip.z / farClip.w, 0.0f, 1e-6f);
  cam.zFar = 0.0f;  // infinite
  p = cam.projection(1.0f);
  nearClip = p * glm::vec4(0, 0, -0.1f, 1);
  EXPECT_NEAR(nearClip.z / nearClip.w, 1.0f, 1e-6f);
  glm::vec4 veryFar = p * glm::vec4(0, 0, -1e30f, 1);
  EXPECT_GE(veryFar.z / veryFar.w, 0.0f);
  EXPECT_LT(veryFar.z / veryFar.w, 1e-20f);
}

TEST(ReversedZ, LinearizationErrorAcrossRanges) {
  const float nears[] = {1e-3f, 1e-2f, 1e-1f, 1.0f, 10.0f, 100.0f};
  const float fars[] = {1e2f, 1e3f, 1e4f, 1e5f, 1e6f, 0.0f /* infinite */};
  for (float n : nears) {
    for (float f : fars) {
      if (f > 0 && f <= n * 1.5f) continue;
      Result r = measure(n, f);
      std::printf("reversed-Z near %-7g far %-7s: max relative linear depth error %.3g\n", n,
                  f > 0 ? std::to_string(int(f)).c_str() : "inf", r.maxRel);
      EXPECT_TRUE(r.monotonic) << "depth must decrease with distance (near " << n << ")";
      // Reversed-Z float keeps the relative error near float epsilon at every distance.
      EXPECT_LT(r.maxRel, 2e-6) << "near " << n << " far " << f;
    }
  }
}

TEST(ReversedZ, ClearValueAndExtremesStayFinite) {
  EXPECT_TRUE(std::isfinite(gloam::shared::linearizeReversedZ(0.0f, 0.1f, 0.0f)));
  EXPECT_TRUE(std::isfinite(gloam::shared::linearizeReversedZ(0.0f, 0.1f, 100.0f)));
  EXPECT_NEAR(gloam::shared::linearizeReversedZ(0.0f, 0.1f, 100.0f), 100.0f, 1e-3f);
  EXPECT_NEAR(gloam::shared::linearizeReversedZ(1.0f, 0.1f, 100.0f), 0.1f, 1e-7f);
  EXPECT_NEAR(gloam::shared::linearizeReversedZ(1.0f, 0.1f, 0.0f), 0.1f, 1e-7f);
}

TEST(ReversedZ, OrthographicIsLinearAndInvertedByLinearizeOrthoZ) {
  const gloam::Camera cam = gloam::Camera::ortho({0, 0, 0}, {0, 0, -1}, 2.0f, 0.5f, 50.5f);
  const glm::mat4 p = cam.projection(2.0f);
  for (double t : {0.5, 1.0, 7.25, 30.0, 50.5}) {
    const glm::vec4 c = p * glm::vec4(3.0f, -1.5f, -float(t), 1.0f);
    EXPECT_FLOAT_EQ(c.w, 1.0f);  // parallel rays: no perspective divide
    const float d = c.z / c.w;
    EXPECT_NEAR(d, (50.5 - t) / 50.0, 1e-6);  // 1 at the near plane, 0 at the far plane
    EXPECT_NEAR(gloam::shared::linearizeOrthoZ(d, 0.5f, 50.5f), t, 1e-5 * 50.0);
    EXPECT_NEAR(gloam::shared::linearizeDepth(d, 0.5f, 50.5f, 1.0f), t, 1e-5 * 50.0);
    // x and y do not depend on t: ymag 2 above and below, ymag x aspect = 4 to the sides.
    EXPECT_NEAR(c.x, 3.0f / 4.0f, 1e-6f);
    EXPECT_NEAR(c.y, 1.5f / 2.0f, 1e-6f);  // clip y points down
  }
}

// depthOfViewDistance inverts linearizeDepth for the three projections (perspective with an
// infinite and a finite far plane, orthographic) and equals the projection's own depth
// clip.z / clip.w; SSAO's depth-space tests rely on that. At and behind the eye a perspective
// distance has no depth: it gives a value above every depth, so "a surface nearer than it"
// never holds.
TEST(ReversedZ, DepthOfViewDistanceInvertsTheLinearization) {
  using gloam::shared::depthOfViewDistance;
  using gloam::shared::linearizeDepth;
  const gloam::Camera persp = gloam::Camera::lookAt({0, 0, 0}, {0, 0, -1});
  const gloam::Camera ortho = gloam::Camera::ortho({0, 0, 0}, {0, 0, -1}, 2.0f, 0.5f, 50.5f);
  struct Case {
    float zNear, zFar, isOrtho;
    glm::mat4 proj;
  };
  gloam::Camera finite = persp;
  finite.zFar = 200.0f;
  const Case cases[] = {{persp.zNear, 0.0f, 0.0f, persp.projection(1.5f)},
                        {finite.zNear, 200.0f, 0.0f, finite.projection(1.5f)},
                        {0.5f, 50.5f, 1.0f, ortho.projection(1.5f)}};
  for (const Case& c : cases) {
    for (float t : {c.zNear, 0.75f, 3.0f, 47.0f, 50.5f, 1.0e4f}) {
      if (c.zFar > 0.0f && t > c.zFar) continue;
      const float d = depthOfViewDistance(t, c.zNear, c.zFar, c.isOrtho);
      const glm::vec4 clip = c.proj * glm::vec4(0.0f, 0.0f, -t, 1.0f);
      EXPECT_NEAR(d, clip.z / clip.w, 1e-6f * std::max(1.0f, std::abs(d))) << "t " << t;
      EXPECT_NEAR(linearizeDepth(d, c.zNear, c.zFar, c.isOrtho), t, 2e-6f * t) << "t " << t;
    }
    if (c.isOrtho < 0.5f) {
      for (float t : {0.0f, -1.0f, -INFINITY, NAN})
        EXPECT_GT(depthOfViewDistance(t, c.zNear, c.zFar, 0.0f), 1.0e38f) << "t " << t;
    }
  }
  // Nearer is larger: the order of distances reverses.
  EXPECT_GT(depthOfViewDistance(1.0f, 0.1f, 0.0f, 0.0f),
            depthOfViewDistance(2.0f, 0.1f, 0.0f, 0.0f));
  EXPECT_GT(depthOfViewDistance(1.0f, 0.5f, 50.5f, 1.0f),
            depthOfViewDistance(2.0f, 0.5f, 50.5f, 1.0f));
}
