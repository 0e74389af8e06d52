// glTF animation on the CPU: samplers against independent evaluations (LINEAR as a lerp or
// a rotation angle, CUBICSPLINE through its Bezier control points and de Casteljau, STEP as
// the key before), quaternion normalization, and a generated animated file whose nodes pose
// the draws, light and camera they place.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "corpus/hostile.h"
#include "gloam/error.hpp"
#include "gloam/scene.hpp"

using namespace gloam;

namespace {

AnimationChannel channel(AnimationPath path, Interpolation how, std::vector<float> times,
                         std::vector<glm::vec4> values) {
  AnimationChannel c;
  c.path = path;
  c.interpolation = how;
  c.times = std::move(times);
  c.values = std::move(values);
  return c;
}

glm::vec4 yRotation(float angle) {
  return {0.0f, std::sin(angle / 2), 0.0f, std::cos(angle / 2)};
}

// The cubic Hermite segment as a Bezier curve (control points p0, p0 + m0/3, p1 - m1/3, p1)
// evaluated by de Casteljau: the same curve, computed another way.
glm::vec3 bezierHermite(glm::vec3 p0, glm::vec3 m0, glm::vec3 p1, glm::vec3 m1, float u) {
  glm::vec3 c[4] = {p0, p0 + m0 / 3.0f, p1 - m1 / 3.0f, p1};
  for (int level = 3; level > 0; --level)
    for (int i = 0; i < level; ++i) c[i] = glm::mix(c[i], c[i + 1], u);
  return c[0];
}

void expectNear(glm::vec4 a, glm::vec4 b, float tol, const std::string& what) {
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a[i], b[i], tol) << what << " component " << i;
}

std::string writeAnimated() {
  const auto dir = std::filesystem::temp_directory_path() / "gloam_animation_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "animated.gltf";
  std::ofstream(file) << gloam_corpus::animatedGltf();
  return file.string();
}

}  // namespace

TEST(Animation, LinearTranslationAndScaleInterpolateAndHoldOutside) {
  const AnimationChannel c = channel(AnimationPath::Translation, Interpolation::Linear, {1, 3},
                                     {{0, 0, 0, 0}, {4, -2, 8, 0}});
  expectNear(c.sample(1.5f), {1, -0.5f, 2, 0}, 1e-6f, "t = 1.5");
  expectNear(c.sample(3.0f), {4, -2, 8, 0}, 0, "at the last key");
  expectNear(c.sample(0.0f), {0, 0, 0, 0}, 0, "before the first key");
  expectNear(c.sample(10.0f), {4, -2, 8, 0}, 0, "after the last key");
}

TEST(Animation, LinearRotationsSlerpAlongTheShorterArcAndStayUnit) {
  // 0 to 120 degrees about +Y: at u = 0.25 the angle is 30 degrees (slerp is linear in angle;
  // a normalized lerp would give about 27 degrees).
  AnimationChannel c = channel(AnimationPath::Rotation, Interpolation::Linear, {0, 1},
                               {yRotation(0), yRotation(2.0943951f)});
  expectNear(c.sample(0.25f), yRotation(0.5235988f), 1e-5f, "30 degrees");
  // The same end rotation given as its negative quaternion: still the short way round.
  c.values[1] = -c.values[1];
  const glm::vec4 q = c.sample(0.25f);
  EXPECT_NEAR(std::abs(q.y), std::sin(0.5235988f / 2), 1e-5f);
  // Keys that are not unit are normalized, and so is every result.
  c.values = {yRotation(0) * 3.0f, yRotation(1.0f) * 0.5f};
  EXPECT_NEAR(glm::length(c.sample(0.0f)), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::length(c.sample(0.7f)), 1.0f, 1e-6f);
  expectNear(c.sample(1.0f), yRotation(1.0f), 1e-6f, "a half-length key, normalized");
  // A zero key cannot become NaN.
  c.values[0] = glm::vec4(0.0f);
  EXPECT_TRUE(std::isfinite(c.sample(0.0f).w));
}

TEST(Animation, StepHoldsTheKeyBefore) {
  const AnimationChannel c = channel(AnimationPath::Scale, Interpolation::Step, {0, 1, 2},
                                     {{1, 1, 1, 0}, {2, 2, 2, 0}, {0.5f, 0.5f, 0.5f, 0}});
  expectNear(c.sample(0.5f), {1, 1, 1, 0}, 0, "t = 0.5");
  expectNear(c.sample(1.0f), {2, 2, 2, 0}, 0, "at key 1");
  expectNear(c.sample(1.999f), {2, 2, 2, 0}, 0, "just before key 2");
  expectNear(c.sample(2.0f), {0.5f, 0.5f, 0.5f, 0}, 0, "at key 2");
}

TEST(Animation, CubicSplineMatchesTheHermiteCurveWithScaledTangents) {
  // Uneven key spacing, so tangents must be scaled by the interval (glTF Appendix C).
  const std::vector<float> times = {0.0f, 0.5f, 2.0f};
  const glm::vec3 in[3] = {{0, 0, 0}, {1, 0, -2}, {0, 3, 0}};
  const glm::vec3 val[3] = {{0, 0, 0}, {1, 2, 3}, {-1, 0, 1}};
  const glm::vec3 out[3] = {{4, 0, 0}, {0, 1, 0}, {0, 0, 0}};
  std::vector<glm::vec4> values;
  for (int k = 0; k < 3; ++k)
    for (glm::vec3 v : {in[k], val[k], out[k]}) values.emplace_back(v, 0.0f);
  const AnimationChannel c =
      channel(AnimationPath::Translation, Interpolation::CubicSpline, times, values);
  for (float t : {0.1f, 0.25f, 0.5f, 0.9f, 1.25f, 1.999f}) {
    const int k = t < 0.5f ? 0 : 1;
    const float dt = times[k + 1] - times[k], u = (t - times[k]) / dt;
    const glm::vec3 want = bezierHermite(val[k], dt * out[k], val[k + 1], dt * in[k + 1], u);
    expectNear(c.sample(t), glm::vec4(want, 0.0f), 1e-5f, "t = " + std::to_string(t));
  }
  expectNear(c.sample(0.5f), glm::vec4(val[1], 0.0f), 1e-6f, "at a key: its value");
  // Rotations through a spline come out unit length.
  AnimationChannel r = c;
  r.path = AnimationPath::Rotation;
  for (glm::vec4& v : r.values) v.w = 1.0f;
  EXPECT_NEAR(glm::length(r.sample(0.3f)), 1.0f, 1e-6f);
}

TEST(Animation, AnAnimatedFilePosesItsDrawsLightAndCamera) {
  Scene s = Scene::loadGltf(writeAnimated());
  for (const std::string& w : s.warnings)
    EXPECT_EQ(w.find("animation"), std::string::npos) << "no animation is ignored: " << w;
  ASSERT_EQ(s.animations.size(), 1u);
  ASSERT_EQ(s.animations[0].channels.size(), 3u);
  EXPECT_FLOAT_EQ(s.animations[0].duration(), 2.0f);
  ASSERT_EQ(s.draws.size(), 2u);
  ASSERT_EQ(s.lights.size(), 1u);
  ASSERT_EQ(s.cameras.size(), 1u);
  const glm::vec3 lightDir = s.lights[0].direction;
  const glm::mat4 eye = s.cameras[0].world;
  // At t = 0 the pose is the file's own (the channels' first keys equal the node values).
  const Draw bob0 = s.draws[0], pulse0 = s.draws[1];
  s.animate(0.0f);
  for (int c = 0; c < 4; ++c) {
    expectNear(s.draws[0].transform[c], bob0.transform[c], 1e-6f, "bob at t = 0");
    expectNear(s.draws[1].transform[c], pulse0.transform[c], 1e-6f, "pulse at t = 0");
  }
  // t = 0.5: spinner turned 45 degrees about +Y; bob on its spline; pulse at scale 1 (STEP).
  for (float t : {0.5f, 1.0f, 1.5f}) {
    SCOPED_TRACE("t = " + std::to_string(t));
    s.animate(t);
    const int k = t < 1.0f ? 0 : 1;
    const float u = t - float(k);
    glm::vec3 p[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        p[i][j] = {gloam_corpus::kAnimatedBob[i][j][0], gloam_corpus::kAnimatedBob[i][j][1],
                   gloam_corpus::kAnimatedBob[i][j][2]};
    const glm::vec3 bobT = bezierHermite(p[k][1], p[k][2], p[k + 1][1], p[k + 1][0], u);
    const glm::mat4 spin = glm::rotate(glm::mat4(1.0f), t * 1.5707963f, glm::vec3(0, 1, 0));
    const glm::mat4 bob = spin * glm::translate(glm::mat4(1.0f), bobT);
    const float sc = gloam_corpus::kAnimatedPulse[k];
    const glm::mat4 pulse = spin * glm::translate(glm::mat4(1.0f), glm::vec3(-1.5f, 0, 0)) *
                            glm::scale(glm::mat4(1.0f), glm::vec3(sc));
    for (int c = 0; c < 4; ++c) {
      expectNear(s.draws[0].transform[c], bob[c], 1e-5f, "bob column " + std::to_string(c));
      expectNear(s.draws[1].transform[c], pulse[c], 1e-5f, "pulse column " + std::to_string(c));
    }
    // The light and camera are not animated: they keep their placement.
    expectNear(glm::vec4(s.lights[0].direction, 0), glm::vec4(lightDir, 0), 1e-6f, "light");
    for (int c = 0; c < 4; ++c) expectNear(s.cameras[0].world[c], eye[c], 1e-6f, "camera");
  }
  EXPECT_THROW(s.animate(0.5f, 1), Error);
  EXPECT_THROW(s.animate(std::nanf("")), Error);
}

TEST(Animation, BadSamplersAreErrorsNamingTheChannel) {
  std::string f = gloam_corpus::animatedGltf();
  const auto dir = std::filesystem::temp_directory_path() / "gloam_animation_test";
  std::filesystem::create_directories(dir);
  auto load = [&](const std::string& text) -> std::string {
    std::ofstream(dir / "bad.gltf") << text;
    try {
      Scene::loadGltf((dir / "bad.gltf").string());
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string g = f;
    const size_t at = g.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? g : g.replace(at, from.size(), to);
  };
  EXPECT_NE(load(replaced(R"("interpolation":"STEP")", R"("interpolation":"SMOOTH")"))
                .find("interpolation 'SMOOTH'"),
            std::string::npos);
  EXPECT_NE(load(replaced(R"({"sampler":2,)", R"({"sampler":7,)")).find("sampler 7 out of range"),
            std::string::npos);
  // The spline's output has 9 values for 3 keys; as LINEAR it would need 3.
  EXPECT_NE(load(replaced(R"("interpolation":"CUBICSPLINE")", R"("interpolation":"LINEAR")"))
                .find("9 output values for 3 keys"),
            std::string::npos);
}
