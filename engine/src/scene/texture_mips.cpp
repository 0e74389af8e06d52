#include "scene/texture_mips.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/glm.hpp>

namespace gloam {

namespace {

float srgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
float linearToSrgb(float c) {
  return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}
uint8_t toByte(float v) {
  return uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

// A level in floats: linear RGBA (or, for normal maps, the mean unit normal in xyz).
struct FloatLevel {
  uint32_t width = 0, height = 0;
  std::vector<glm::vec4> texels;
};

FloatLevel halve(const FloatLevel& src) {
  FloatLevel dst;
  dst.width = std::max(src.width / 2, 1u);
  dst.height = std::max(src.height / 2, 1u);
  dst.texels.resize(size_t(dst.width) * dst.height);
  for (uint32_t y = 0; y < dst.height; ++y) {
    for (uint32_t x = 0; x < dst.width; ++x) {
      glm::vec4 sum(0.0f);
      int n = 0;
      for (uint32_t dy = 0; dy < 2; ++dy) {
        for (uint32_t dx = 0; dx < 2; ++dx) {
          const uint32_t sx = 2 * x + dx, sy = 2 * y + dy;
          if (sx >= src.width || sy >= src.height) continue;
          sum += src.texels[size_t(sy) * src.width + sx];
          ++n;
        }
      }
      dst.texels[size_t(y) * dst.width + x] = sum / float(n);
    }
  }
  return dst;
}

// The share of alphas (scaled by `scale`, clamped to 1) at or above the cutoff; the
// comparison is the byte the level will store against the cutoff, as the shader sees it.
double coverage(const FloatLevel& l, float cutoff, float scale) {
  size_t above = 0;
  for (const glm::vec4& t : l.texels)
    if (float(toByte(t.a * scale)) / 255.0f >= cutoff) ++above;
  return double(above) / double(l.texels.size());
}

}  // namespace

double alphaCoverage(const MipLevel& level, float cutoff) {
  size_t above = 0, n = size_t(level.width) * level.height;
  for (size_t i = 0; i < n; ++i)
    if (float(level.rgba[4 * i + 3]) / 255.0f >= cutoff) ++above;
  return n ? double(above) / double(n) : 0.0;
}

std::vector<MipLevel> buildMips(const Texture& t, const MipOptions& options) {
  std::array<float, 256> decode{};
  for (int i = 0; i < 256; ++i)
    decode[size_t(i)] = t.srgb ? srgbToLinear(float(i) / 255.0f) : float(i) / 255.0f;
  FloatLevel level;
  level.width = t.width;
  level.height = t.height;
  level.texels.resize(size_t(t.width) * t.height);
  for (size_t i = 0; i < level.texels.size(); ++i) {
    const uint8_t* p = &t.rgba[4 * i];
    glm::vec4& v = level.texels[i];
    if (options.normalLength) {
      // Each level-0 normal as a unit vector, so the mean's length measures only spread.
      glm::vec3 n = glm::vec3(p[0], p[1], p[2]) / 255.0f * 2.0f - 1.0f;
      const float len = glm::length(n);
      n = len > 1e-6f ? n / len : glm::vec3(0.0f, 0.0f, 1.0f);
      v = glm::vec4(n, float(p[3]) / 255.0f);
    } else {
      v = glm::vec4(decode[p[0]], decode[p[1]], decode[p[2]], float(p[3]) / 255.0f);
    }
  }
  const double coverage0 =
      options.coverageCutoff >= 0.0f ? coverage(level, options.coverageCutoff, 1.0f) : 0.0;

  std::vector<MipLevel> out;
  for (uint32_t m = 0;; ++m) {
    MipLevel l;
    l.width = level.width;
    l.height = level.height;
    if (m == 0) {
      l.rgba = t.rgba;
    } else {
      // Coverage: the scale whose coverage comes closest to level 0's; coverage grows with
      // the scale, so bisect [0, 1 / (smallest nonzero alpha)].
      float scale = 1.0f;
      if (options.coverageCutoff >= 0.0f) {
        float lo = 0.0f, hi = 1.0f;
        for (const glm::vec4& v : level.texels)
          if (v.a > 0.0f) hi = std::max(hi, 1.0f / v.a);
        for (int i = 0; i < 20; ++i) {
          const float mid = 0.5f * (lo + hi);
          (coverage(level, options.coverageCutoff, mid) < coverage0 ? lo : hi) = mid;
        }
        // The end of the bracket nearer level 0's coverage.
        scale = std::abs(coverage(level, options.coverageCutoff, lo) - coverage0) <
                        std::abs(coverage(level, options.coverageCutoff, hi) - coverage0)
                    ? lo
                    : hi;
      }
      l.rgba.resize(level.texels.size() * 4);
      for (size_t i = 0; i < level.texels.size(); ++i) {
        const glm::vec4& v = level.texels[i];
        uint8_t* p = &l.rgba[4 * i];
        if (options.normalLength) {
          const glm::vec3 e = glm::vec3(v) * 0.5f + 0.5f;
          p[0] = toByte(e.x);
          p[1] = toByte(e.y);
          p[2] = toByte(e.z);
        } else {
          const auto enc = [&](float c) { return toByte(t.srgb ? linearToSrgb(c) : c); };
          p[0] = enc(v.r);
          p[1] = enc(v.g);
          p[2] = enc(v.b);
        }
        p[3] = options.normalLength ? toByte(glm::length(glm::vec3(v))) : toByte(v.a * scale);
      }
    }
    if (options.normalLength && m == 0) {
      l.rgba = t.rgba;
      for (size_t i = 0; i < level.texels.size(); ++i) l.rgba[4 * i + 3] = 255;
    }
    out.push_back(std::move(l));
    if (level.width == 1 && level.height == 1) break;
    level = halve(level);
  }
  return out;
}

}  // namespace gloam
