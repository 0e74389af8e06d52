// Octahedral normal encoding: the maximum angular error over a dense sphere sampling, the
// axes and the octahedron's folds, with and without RG16_SNORM quantization, checked
// against the figure documented in docs/gbuffer.md.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

#include "shared/octahedral.h"

using gloam::shared::octDecode;
using gloam::shared::octEncode;

namespace {

// Exactly what the GPU does: the fragment shader's float output is rounded to SNORM16
// (round to nearest, clamp), and the reader decodes max(c / 32767, -1).
glm::vec2 quantizeSnorm16(glm::vec2 e) {
  auto q = [](float v) {
    float c = std::round(std::clamp(v, -1.0f, 1.0f) * 32767.0f);
    return std::max(c / 32767.0f, -1.0f);
  };
  return {q(e.x), q(e.y)};
}

double angleDeg(glm::dvec3 a, glm::dvec3 b) {
  double c = glm::dot(glm::normalize(a), glm::normalize(b));
  // acos loses precision near 1; use atan2 of the cross and dot products instead.
  double s = glm::length(glm::cross(glm::normalize(a), glm::normalize(b)));
  (void)c;
  return std::atan2(s, glm::dot(glm::normalize(a), glm::normalize(b))) * 180.0 / M_PI;
}

std::vector<glm::vec3> testDirections() {
  std::vector<glm::vec3> dirs;
  // Fibonacci sphere: 2 million near-uniform directions.
  const int n = 2000000;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    double y = 1.0 - 2.0 * (i + 0.5) / n;
    double r = std::sqrt(1.0 - y * y);
    double phi = golden * i;
    dirs.push_back(glm::vec3(float(r * std::cos(phi)), float(y), float(r * std::sin(phi))));
  }
  // Axes, and points on and next to the folds (x = 0, y = 0, |x| + |y| = 1 at z = 0).
  for (int s = -1; s <= 1; s += 2) {
    dirs.push_back({float(s), 0, 0});
    dirs.push_back({0, float(s), 0});
    dirs.push_back({0, 0, float(s)});
  }
  for (int i = 0; i <= 4000; ++i) {
    float t = float(i) / 4000.0f * 2.0f * float(M_PI);
    for (float z : {-1e-7f, 0.0f, 1e-7f, -0.3f, 0.3f}) {
      glm::vec3 v(std::cos(t), std::sin(t), z);
      dirs.push_back(glm::normalize(v));
    }
    dirs.push_back(glm::normalize(glm::vec3(0.0f, std::cos(t), std::sin(t))));
    dirs.push_back(glm::normalize(glm::vec3(std::cos(t), 0.0f, std::sin(t))));
  }
  return dirs;
}

double documentedMaxErrorDeg() {
  std::ifstream f(GLOAM_SOURCE_DIR "/docs/gbuffer.md");
  std::stringstream ss;
  ss << f.rdbuf();
  std::smatch m;
  std::string text = ss.str();
  std::regex re("measured maximum normal error: ([0-9.eE+-]+) degrees");
  if (!std::regex_search(text, m, re)) return -1.0;
  return std::stod(m[1]);
}

}  // namespace

TEST(Octahedral, RoundTripWithoutQuantizationIsExact) {
  double worst = 0.0;
  for (glm::vec3 d : testDirections())
    worst = std::max(worst, angleDeg(d, octDecode(octEncode(d))));
  EXPECT_LT(worst, 1e-4) << "float round trip error " << worst << " deg";
}

TEST(Octahedral, Snorm16ErrorMatchesDocumentation) {
  double worst = 0.0;
  glm::vec3 worstDir{};
  for (glm::vec3 d : testDirections()) {
    double e = angleDeg(d, octDecode(quantizeSnorm16(octEncode(d))));
    if (e > worst) {
      worst = e;
      worstDir = d;
    }
  }
  RecordProperty("max_error_deg", std::to_string(worst));
  std::printf("octahedral RG16_SNORM: measured maximum normal error %.6f deg at (%g, %g, %g)\n",
              worst, worstDir.x, worstDir.y, worstDir.z);
  // The quantization step is 2/65534 per axis on the octahedron; the error must stay
  // well under a hundredth of a degree.
  EXPECT_LT(worst, 0.01);
  const double documented = documentedMaxErrorDeg();
  ASSERT_GT(documented, 0.0) << "docs/gbuffer.md must state 'measured maximum normal error: "
                                "X degrees'";
  // The documented figure must be an honest upper bound, and not a loose one.
  EXPECT_LE(worst, documented);
  EXPECT_GE(worst, documented * 0.8);
}

TEST(Octahedral, DegenerateInputsStayFinite) {
  for (glm::vec3 v : {glm::vec3(0.0f), glm::vec3(NAN, 0.0f, 1.0f), glm::vec3(INFINITY, 0, 0)}) {
    glm::vec2 e = octEncode(v);
    EXPECT_TRUE(std::isfinite(e.x) && std::isfinite(e.y));
    EXPECT_LE(std::abs(e.x) + std::abs(e.y), 1.0f + 1e-6f);
  }
}

TEST(Octahedral, EncodingStaysInSquare) {
  for (glm::vec3 d : testDirections()) {
    glm::vec2 e = octEncode(d);
    ASSERT_LE(std::abs(e.x), 1.0f);
    ASSERT_LE(std::abs(e.y), 1.0f);
  }
}
