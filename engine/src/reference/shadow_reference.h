// CPU reference for shadowed lights (docs/shadows.md): Embree 3 shadow rays towards exactly
// the lights a frame shadowed (Stats::shadowedLights, the lights planShadows chose), so the
// reference is shadowed for those and unshadowed for the rest, like the engine. All Gloam
// lights are punctual, so one ray per light gives the exact (0 or 1) visibility.
#pragma once
#include <glm/glm.hpp>

#include <cstdint>
#include <memory>
#include <vector>

#include "frame/lights.h"
#include "gloam/frame.hpp"
#include "gloam/scene.hpp"
#include "shared/gpu_types.h"

namespace gloam::reference {

// Marks the packed lights that a frame shadowed: spot.w = 1 (the engine's "has maps" test,
// spot.w > 0.5) for the scene indices in `shadowed` (Stats::shadowedLights), 0 for every
// other light; spot.z = 0. Throws gloam::Error for an index past the scene's lights.
void markShadowedLights(PackedLights& packed, const std::vector<Light>& sceneLights,
                        const std::vector<uint32_t>& shadowed);

// Per pixel, what the shadow metrics need of the reference.
struct ShadowVisibility {
  uint32_t width = 0, height = 0;
  // Layer "shadow_reference", channel "Y": the shadowed lights' visibility weighted like the
  // `shadow` AOV (lightShadowWeight), 1 where none of them reaches (or sky).
  ImageData visibility;
  // 1 where a shadowed light brings light (the summed weight > 0): the pixels measured.
  std::vector<uint8_t> measured;
  // The nearest blocker along a blocked shadow ray, in pixel footprints at the receiver (the
  // world size of one pixel at its view depth); +inf where no ray is blocked.
  std::vector<float> occluderPixels;
};

class ShadowTracer {
 public:
  // One Embree scene of the OPAQUE and MASK draws (BLEND casts no shadow in the engine
  // either); MASK keeps its alpha test. Throws gloam::Error for an invalid scene.
  explicit ShadowTracer(const Scene& scene);
  ~ShadowTracer();
  ShadowTracer(const ShadowTracer&) = delete;
  ShadowTracer& operator=(const ShadowTracer&) = delete;

  // 1 when nothing blocks light `l` from p (unit normal n), else 0; `hitDistance` (if not
  // null) gets the blocker's distance along the ray (+inf when unblocked). The origin moves
  // eps = 1e-4 x max(|p|, viewDepth) along n (towards the light's side) and hits nearer than
  // eps are ignored; a point or spot light's ray stops eps short of the light. Thread-safe.
  double visibility(const shared::GpuLight& l, glm::dvec3 p, glm::dvec3 n, double viewDepth,
                    double* hitDistance = nullptr) const;

  // Every pixel of a depth AOV (linear view depth, 0 = sky) and normal AOV (world X, Y, Z) seen
  // through `cam`: the visibility of the packed lights marked shadowed (spot.w > 0.5,
  // markShadowedLights), weighted by lightShadowWeight. The rays leave from the pixel's point
  // lifted onto the surface its mesh's vertex normals describe (Hanika 2021's shadow-terminator
  // offset, found by a view ray to the pixel's triangle): without it, a smooth-shaded coarse
  // mesh shadows itself in lines along its terminator that the engine does not draw. Deterministic
  // and independent of the thread count. Throws gloam::Error when the AOVs do not match in size or
  // channels.
  ShadowVisibility image(const Camera& cam, const ImageData& depthAov, const ImageData& normalAov,
                         const PackedLights& lights) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

namespace detail {
class EmbreeScene;
// The shadow ray ShadowTracer::visibility traces, against any Embree scene of the draws (the
// reflection reference shades its hits with it).
double shadowRay(const EmbreeScene& embree, const shared::GpuLight& l, glm::dvec3 p, glm::dvec3 n,
                 double eps, double* hitDistance);
}  // namespace detail

}  // namespace gloam::reference
