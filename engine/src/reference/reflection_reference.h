// CPU reference for screen-space reflections, with Embree 3: for every reflective G-buffer
// pixel it traces the exact mirror ray against the real geometry and says whether an SSR
// pass, which can only march the depth buffer, could have found the hit (VisibleHit, with
// the hit's pixel position) or not (HiddenHit: off screen or behind the first depth layer;
// Miss: nothing at all), plus the hit's direct-lit colour as seen from the reflecting point.
#pragma once
#include <glm/glm.hpp>

#include <cstdint>
#include <memory>
#include <vector>

#include "frame/lights.h"
#include "gloam/frame.hpp"
#include "gloam/scene.hpp"
#include "reference/lighting_reference.h"

namespace gloam::reference {

enum class ReflectionClass : uint8_t {
  NotReflective,  // sky, roughness >= cutoff, or an unusable normal
  VisibleHit,     // the mirror ray hits the surface the depth buffer shows at the hit pixel
  HiddenHit,      // it hits geometry that is off screen, behind the camera or occluded
  Miss,           // it hits nothing (or points into the surface: dot(R, N) <= 0)
};

struct ReflectionReference {
  std::vector<ReflectionClass> cls;  // width * height, row 0 = top
  // Continuous pixel coordinates (x right, y down, pixel centres at +0.5) of the hit for
  // VisibleHit; (-1, -1) otherwise.
  std::vector<glm::vec2> hitPixel;
  // Layer "reflection_reference", channels R, G, B, PixelType::Float: the hit's shaded colour
  // (VisibleHit and HiddenHit); for a Miss, the environment in the mirror direction (the
  // `ambient` hemisphere: sky above, ground below, what the SSR sky fallback reflects); 0
  // elsewhere.
  ImageData color;
  // Per pixel: 1 for a HiddenHit whose hit lies off the image or behind the camera (0 for
  // one occluded on screen, and for every other class).
  std::vector<uint8_t> offScreen;
};

class ReflectionTracer {
 public:
  // One Embree scene of every OPAQUE and MASK draw in world space (BLEND left out, as the
  // G-buffer leaves it out); MASK keeps its alpha test as in AoReference. Throws gloam::Error
  // for an invalid scene or an Embree failure.
  explicit ReflectionTracer(const Scene& scene);
  ~ReflectionTracer();
  ReflectionTracer(const ReflectionTracer&) = delete;
  ReflectionTracer& operator=(const ReflectionTracer&) = delete;

  // depthAov: linear view depth, 1 channel (0 = sky); normalAov: world normal, 3 channels;
  // roughnessAov: 1 channel; all the same size. Pixels with depth > 0 and roughness <
  // roughnessCutoff are traced. Hits are shaded with every light, shadowed (one shadow ray,
  // ShadowTracer's) for the lights marked shadowed (spot.w > 0.5: markShadowedLights), so
  // the colour matches a frame that shadows exactly those. Deterministic and independent of the
  // thread count. Throws gloam::Error when the AOVs do not match.
  ReflectionReference trace(const Camera& cam, const ImageData& depthAov,
                            const ImageData& normalAov, const ImageData& roughnessAov,
                            float roughnessCutoff, const PackedLights& lights,
                            const Ambient& ambient) const;

  // The glossy reference (layer "reflection_glossy_reference", RGB, float): per pixel below the
  // roughness cutoff, the radiance of `samples` rays drawn from the GGX lobe of the pixel's
  // roughness (alpha = roughness^2, half vectors importance-sampled, Hammersley points shifted
  // per pixel) and averaged with weight n.l, the prefiltered radiance of Karis 2013's split
  // sum: what a rough surface's reflection converges to, and what SSR's jittered rays averaged
  // over frames approximate. Misses take the ambient hemisphere in the ray's direction. 0
  // elsewhere. Deterministic and independent of the thread count.
  ImageData traceGlossy(const Camera& cam, const ImageData& depthAov, const ImageData& normalAov,
                        const ImageData& roughnessAov, float roughnessCutoff,
                        const PackedLights& lights, const Ambient& ambient,
                        uint32_t samples) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gloam::reference
