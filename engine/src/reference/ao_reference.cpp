#include "reference/ao_reference.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gloam/error.hpp"
#include "reference/embree_scene.h"
#include "reference/lighting_reference.h"
#include "reference/parallel_rows.h"

namespace gloam::reference {

namespace {

constexpr double kTwoPi = 6.28318530717958647692;

uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// PCG32 (XSH RR, O'Neill 2014): small, fast and the same on every platform and standard
// library, unlike std::uniform_real_distribution, so reference images are reproducible.
class Pcg32 {
 public:
  explicit Pcg32(uint32_t seed) : state_(splitmix64(seed)) { next(); }
  uint32_t next() {
    const uint64_t old = state_;
    state_ = old * 6364136223846793005ull + 1442695040888963407ull;
    const uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
    const uint32_t rot = uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  // [0, 1): 1 itself would put a direction exactly in the tangent plane.
  double uniform() { return next() * (1.0 / 4294967296.0); }

 private:
  uint64_t state_;
};

}  // namespace

struct AoReference::Impl {
  detail::EmbreeScene embree;

  explicit Impl(const Scene& scene)
      : embree(scene, {"AoReference",
                       // Occluders are hit from either side (a closed object's back faces
                       // occlude as well as its front faces).
                       "this Embree build culls back faces; the AO reference needs "
                       "two-sided occluders",
                       /*cornerAttributes=*/false}) {}
};

AoReference::AoReference(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}

AoReference::~AoReference() = default;

uint32_t AoReference::pixelSeed(uint32_t seed, uint64_t pixelIndex) {
  return uint32_t(splitmix64(splitmix64(seed) + pixelIndex) >> 32);
}

float AoReference::visibility(glm::dvec3 p, glm::dvec3 n, float radius, uint32_t rays,
                              uint32_t seed) const {
  if (!(radius > 0.0f) || rays == 0) return 1.0f;
  const double len = glm::length(n);
  if (!(len > 0.0) || !std::isfinite(len)) return 1.0f;
  n /= len;

  // Self-intersection guard, relative to the magnitude of p: float positions far from the
  // origin are coarser. The origin moves off the surface along n and hits nearer than eps
  // along the ray are ignored, so creases narrower than ~eps read as open. The floor is the
  // radius, not 1 world unit: the reference must not change with the scene's units.
  const double eps = 1e-4 * std::max(double(radius), glm::length(p));
  const glm::dvec3 o = p + n * eps;

  // Orthonormal basis around n (Duff et al. 2017), the one ssao.comp builds.
  const double sgn = n.z >= 0.0 ? 1.0 : -1.0;
  const double a = -1.0 / (sgn + n.z);
  const double b = n.x * n.y * a;
  const glm::dvec3 t(1.0 + sgn * n.x * n.x * a, sgn * b, -sgn * n.x);
  const glm::dvec3 bt(b, sgn + n.y * n.y * a, -n.y);

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  Pcg32 rng(seed);
  uint32_t occluded = 0;
  for (uint32_t k = 0; k < rays; ++k) {
    // Cosine-weighted (Malley): a uniform point on the unit disc lifted onto the hemisphere.
    const double u1 = rng.uniform(), u2 = rng.uniform();
    const double r = std::sqrt(u1), phi = kTwoPi * u2;
    const glm::dvec3 d =
        t * (r * std::cos(phi)) + bt * (r * std::sin(phi)) + n * std::sqrt(1.0 - u1);
    RTCRay ray;
    ray.org_x = float(o.x);
    ray.org_y = float(o.y);
    ray.org_z = float(o.z);
    ray.tnear = float(eps);
    ray.dir_x = float(d.x);
    ray.dir_y = float(d.y);
    ray.dir_z = float(d.z);
    ray.time = 0.0f;
    ray.tfar = radius;  // d is unit length, so t is the distance in world units
    ray.mask = ~0u;
    ray.id = k;
    ray.flags = 0;
    rtcOccluded1(impl_->embree.scene(), &context, &ray);
    // Embree marks an occluded ray by setting tfar to -inf.
    if (ray.tfar < 0.0f) ++occluded;
  }
  return float(1.0 - double(occluded) / double(rays));
}

ImageData AoReference::aoImage(const Camera& cam, const ImageData& depthAov,
                               const ImageData& normalAov, float radius, uint32_t rays,
                               uint32_t seed) const {
  const uint32_t w = depthAov.width, h = depthAov.height;
  if (depthAov.channelCount() != 1 || depthAov.pixels.size() != size_t(w) * h) {
    throw Error("AoReference::aoImage: depth AOV must be " + std::to_string(w) + "x" +
                std::to_string(h) + " with 1 channel (has " +
                std::to_string(depthAov.channelCount()) + " channels, " +
                std::to_string(depthAov.pixels.size()) + " values)");
  }
  if (normalAov.width != w || normalAov.height != h || normalAov.channelCount() != 3 ||
      normalAov.pixels.size() != size_t(w) * h * 3) {
    throw Error("AoReference::aoImage: normal AOV is " + std::to_string(normalAov.width) + "x" +
                std::to_string(normalAov.height) + " with " +
                std::to_string(normalAov.channelCount()) + " channels; expected " +
                std::to_string(w) + "x" + std::to_string(h) + " with 3 (X, Y, Z)");
  }
  ImageData out;
  out.layer = "ao_reference";
  out.width = w;
  out.height = h;
  out.channels = {"Y"};
  out.type = PixelType::Half;
  out.pixels.assign(size_t(w) * h, 1.0f);
  if (w == 0 || h == 0) return out;

  // Each pixel's result depends only on its own seed: the thread count does not change it.
  forEachRowParallel(h, [&](uint32_t y) {
    for (uint32_t x = 0; x < w; ++x) {
      const size_t i = size_t(y) * w + x;
      const double depth = depthAov.pixels[i];
      if (!(depth > 0.0) || !std::isfinite(depth)) continue;  // sky: nothing to occlude
      const glm::dvec3 n(normalAov.pixels[i * 3 + 0], normalAov.pixels[i * 3 + 1],
                         normalAov.pixels[i * 3 + 2]);
      const glm::dvec3 p = worldPosition(cam, w, h, x, y, depth);
      out.pixels[i] = visibility(p, n, radius, rays, pixelSeed(seed, i));
    }
  });
  return out;
}

}  // namespace gloam::reference
