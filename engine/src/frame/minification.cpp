#include "gloam/minification.hpp"

#include <cmath>
#include <string>

#include "gloam/error.hpp"
#include "gloam/renderer.hpp"

namespace gloam {

Settings minificationReferenceSettings(const Settings& s, uint32_t k) {
  if (k == 0 || uint64_t(s.width) * k > 16384 || uint64_t(s.height) * k > 16384)
    throw Error("minification reference: " + std::to_string(k) + " x " +
                std::to_string(s.width) + "x" + std::to_string(s.height) +
                " must be 1..16384 per side");
  Settings r = s;
  r.width = s.width * k;
  r.height = s.height * k;
  r.textures.mip0Only = true;
  // Nothing widened: the reference's samples see the full-resolution normals as they are
  // (geometric AA at its own footprint would prefilter its glints, but measurably biases
  // the energy, by 5-6 % on NormalTangentTest and LightsPunctualLamp: docs/gltf.md).
  r.textures.specularAa = SpecularAa::Off;
  return r;
}

ImageData renderMinificationReference(const std::shared_ptr<Context>& context, const Scene& scene,
                                      const Camera& camera, const Settings& s, uint32_t k,
                                      uint32_t j) {
  if (j == 0 || j > 16)
    throw Error("minification reference: " + std::to_string(j) +
                " x j sub-pixel shifts must be 1..16 per side");
  const Settings rs = minificationReferenceSettings(s, k);
  Renderer renderer(context, rs);
  ImageData sum;
  for (uint32_t y = 0; y < j; ++y)
    for (uint32_t x = 0; x < j; ++x) {
      // The centre of stratum (x, y) of a pixel of the k x image, in clip units.
      Camera shifted = camera;
      shifted.jitter = camera.jitter + glm::vec2((float(x) + 0.5f) / float(j) - 0.5f,
                                                 (float(y) + 0.5f) / float(j) - 0.5f) *
                                           glm::vec2(2.0f / float(rs.width), 2.0f / float(rs.height));
      ImageData frame = boxDownsample(renderer.render(scene, shifted).beauty, k);
      if (sum.pixels.empty()) {
        sum = std::move(frame);
        continue;
      }
      for (size_t i = 0; i < sum.pixels.size(); ++i) sum.pixels[i] += frame.pixels[i];
    }
  const float inv = 1.0f / float(j * j);
  for (float& v : sum.pixels) v *= inv;
  return sum;
}

ImageData boxDownsample(const ImageData& image, uint32_t k) {
  if (k == 0 || image.width % k != 0 || image.height % k != 0)
    throw Error("boxDownsample: " + std::to_string(image.width) + "x" +
                std::to_string(image.height) + " is not a multiple of " + std::to_string(k));
  ImageData out;
  out.layer = image.layer;
  out.width = image.width / k;
  out.height = image.height / k;
  out.channels = image.channels;
  out.type = image.type;
  const size_t c = image.channelCount();
  out.pixels.assign(size_t(out.width) * out.height * c, 0.0f);
  const double inv = 1.0 / double(k * k);
  for (uint32_t y = 0; y < out.height; ++y)
    for (uint32_t x = 0; x < out.width; ++x)
      for (size_t ch = 0; ch < c; ++ch) {
        double sum = 0.0;
        for (uint32_t j = 0; j < k; ++j)
          for (uint32_t i = 0; i < k; ++i) sum += image.at(x * k + i, y * k + j, uint32_t(ch));
        out.pixels[(size_t(y) * out.width + x) * c + ch] = float(sum * inv);
      }
  return out;
}

MinificationError compareToReference(const ImageData& test, const ImageData& reference) {
  if (test.width != reference.width || test.height != reference.height ||
      test.channelCount() < 3 || reference.channelCount() < 3)
    throw Error("compareToReference: the images differ in size or have fewer than 3 channels");
  double lt = 0.0, lr = 0.0, err = 0.0, norm = 0.0;
  for (uint32_t y = 0; y < test.height; ++y)
    for (uint32_t x = 0; x < test.width; ++x) {
      double yt = 0.0, yr = 0.0;
      for (uint32_t ch = 0; ch < 3; ++ch) {
        const double w = ch == 0 ? 0.2126 : ch == 1 ? 0.7152 : 0.0722;  // Rec. 709 luminance
        const double t = test.at(x, y, ch), r = reference.at(x, y, ch);
        yt += w * t;
        yr += w * r;
        err += (t - r) * (t - r);
        norm += r * r;
      }
      lt += yt;
      lr += yr;
    }
  MinificationError e;
  e.energyRatio = lr > 0.0 ? lt / lr : (lt > 0.0 ? INFINITY : 1.0);
  e.relativeRmse = norm > 0.0 ? std::sqrt(err / norm) : 0.0;
  return e;
}

}  // namespace gloam
