// CPU reference for screen-space refraction (docs/transmission.md), with Embree 3: for every
// pixel whose nearest surface transmits, it traces the view ray through the real glass - into
// the surface by Snell's law, to the far side of the glass geometry and out again (a
// thin-walled material, thickness 0, does not bend the ray; an open surface with a thickness
// is left as the slab the engine assumes) - and on into the opaque scene, and says whether
// the refraction pass, which can only read the lit opaque image, could have seen what the
// ray reaches (Visible, with its pixel) or not (Hidden, OffScreen, Miss, Internal). It also
// gives the pixel the engine's slab model reads, so the bench can measure the model's error
// where screen space has the answer.
#pragma once
#include <glm/glm.hpp>

#include <cstdint>
#include <memory>
#include <vector>

#include "gloam/frame.hpp"
#include "gloam/scene.hpp"

namespace gloam::reference {

enum class RefractionClass : uint8_t {
  NotTransmitting,  // the nearest surface (or sky) does not transmit
  Visible,          // the traced ray reaches the opaque surface the image shows at its pixel
  Hidden,           // it reaches a surface that is occluded at its pixel
  OffScreen,        // it reaches a surface outside the image or behind the camera
  Miss,             // it leaves the scene (sky)
  Internal,         // total internal reflection inside the glass: never leaves it
};

struct RefractionReference {
  std::vector<RefractionClass> cls;  // width * height, row 0 = top
  // Continuous pixel coordinates (x right, y down, centres at +0.5): where the traced ray
  // lands (Visible only; -1 elsewhere), and where the engine's model reads (every
  // transmitting pixel; may lie off the image).
  std::vector<glm::vec2> truePixel, modelPixel;
  // The alternative model for closed volumes (Filament's "solid sphere"): the ray goes
  // thickness x cos(theta_t) into the glass (the chord of a sphere of that diameter) instead
  // of the slab's thickness / cos(theta_t); measured against the slab by the bench.
  std::vector<glm::vec2> chordPixel;
  std::vector<uint32_t> material;  // per pixel: the transmitting surface's material index
  uint32_t transmitting = 0;       // pixels not NotTransmitting
};

class RefractionTracer {
 public:
  // Two Embree scenes: the transmitting draws, and the opaque and MASK ones the G-buffer holds.
  // Throws gloam::Error for an invalid scene or an Embree failure.
  explicit RefractionTracer(const Scene& scene);
  ~RefractionTracer();
  RefractionTracer(const RefractionTracer&) = delete;
  RefractionTracer& operator=(const RefractionTracer&) = delete;

  // depthAov: the frame's linear view depth (opaque surfaces only: transmitting ones write
  // none), 1 channel, 0 = sky. Deterministic and independent of the thread count.
  RefractionReference trace(const Camera& cam, const ImageData& depthAov) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

const char* toString(RefractionClass c);

}  // namespace gloam::reference
