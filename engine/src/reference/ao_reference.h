// CPU reference for SsaoPass: ray-traced ambient occlusion with Embree 3. It estimates the
// quantity shaders/ssao.comp approximates from the depth buffer: the fraction of
// cosine-weighted rays of length `radius` (world units) leaving a surface point around its
// G-buffer normal that hit nothing (1 = open, 0 = fully occluded), but against the real
// geometry, so it sees what is off screen or hidden behind the first depth layer.
#pragma once
#include <glm/glm.hpp>

#include <cstdint>
#include <memory>

#include "gloam/frame.hpp"
#include "gloam/scene.hpp"

namespace gloam::reference {

class AoReference {
 public:
  // Builds one Embree scene from every OPAQUE and MASK draw, in world space. MASK materials
  // keep their alpha test (baseColorFactor.a x nearest texel alpha < alphaCutoff lets the ray
  // through). BLEND draws are left out: the G-buffer does not contain them, so SSAO cannot
  // see them, and the reference has to agree. Throws gloam::Error for an invalid scene
  // (Scene::validate) or an Embree failure.
  explicit AoReference(const Scene& scene);
  ~AoReference();
  AoReference(const AoReference&) = delete;
  AoReference& operator=(const AoReference&) = delete;

  // Monte Carlo visibility at world point p with unit normal n: `rays` cosine-weighted
  // directions from a generator seeded with `seed` (the same arguments always give the same
  // result). Occluders nearer than about 1e-4 x max(1, |p|) are not seen (self-intersection
  // guard). radius <= 0 or rays == 0 gives 1. Thread-safe.
  float visibility(glm::dvec3 p, glm::dvec3 n, float radius, uint32_t rays, uint32_t seed) const;

  // AO for every pixel of a depth AOV (linear view depth, "Z"; 0 = sky) and a normal AOV
  // (world-space "X","Y","Z") of the same size, as seen through `cam`. Sky pixels, and
  // pixels whose normal is zero or not finite, get 1. Pixel i draws its directions from
  // seed hashed with i, so the image is deterministic and independent of the thread count.
  // Layer "ao_reference", channel "Y", PixelType::Half. Throws gloam::Error when the AOVs
  // do not match in size or have the wrong channel count.
  ImageData aoImage(const Camera& cam, const ImageData& depthAov, const ImageData& normalAov,
                    float radius, uint32_t rays, uint32_t seed = 1) const;

  // The seed aoImage() passes to visibility() for pixel index y * width + x.
  static uint32_t pixelSeed(uint32_t seed, uint64_t pixelIndex);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gloam::reference
