#pragma once
// The minification reference (docs/gltf.md, "Texture minification"): what a pixel that
// covers many texels should show. Render with TextureSettings::mip0Only (every texture at
// mip 0, no mip averaging) at k x the width and height, then box-filter the HDR beauty down
// by k: each pixel averages k x k point samples of the full-resolution textures. Tests and
// `gloam bench --reference` measure the mip chains' error against it.
#include <cstdint>
#include <memory>

#include "frame.hpp"
#include "scene.hpp"
#include "settings.hpp"

namespace gloam {

class Context;

// `s` at k x the size with TextureSettings::mip0Only. Throws gloam::Error when k is 0 or
// the size would exceed 16384 per side.
Settings minificationReferenceSettings(const Settings& s, uint32_t k);

// The reference image: the scene rendered with minificationReferenceSettings(s, k) at j x j
// stratified sub-pixel shifts of the k x image (Camera::jitter), each box-filtered down by k,
// averaged: (k j)^2 point samples per pixel, each of the full-resolution textures. A glossy
// surface's glints (sub-pixel highlights thousands of times brighter than their pixel's
// mean) make a k x k grid alone converge slowly (docs/gltf.md measures it); the shifts buy
// samples without the memory of a (k j) x image. Throws gloam::Error as
// minificationReferenceSettings does, or when j is 0 or above 16.
ImageData renderMinificationReference(const std::shared_ptr<Context>& context, const Scene& scene,
                                      const Camera& camera, const Settings& s, uint32_t k,
                                      uint32_t j);

// Each k x k block of `image` averaged into one pixel (width and height must be multiples
// of k; NaN and infinite values are not expected in an HDR beauty and propagate).
ImageData boxDownsample(const ImageData& image, uint32_t k);

struct MinificationError {
  double energyRatio = 1.0;   // sum of test luminance / sum of reference luminance
  double relativeRmse = 0.0;  // sqrt(sum |test - ref|^2 / sum |ref|^2) over RGB
};
// `test` against `reference` (same size; the first three channels as linear RGB).
MinificationError compareToReference(const ImageData& test, const ImageData& reference);

}  // namespace gloam
