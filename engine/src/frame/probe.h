#pragma once
#include <glm/glm.hpp>

#include <memory>
#include <vector>

#include "gloam/context.hpp"
#include "gloam/scene.hpp"
#include "gloam/settings.hpp"

namespace gloam {

// The SSR probe fallback's faces (SsrSettings::fallback = Probe, shared/probe.h, docs/ssr.md):
// six 90-degree views of the lit scene from one point, each size x size texels of RGBA: the
// linear HDR colour and the distance from the probe to the surface seen (0: sky).
struct ProbeFaces {
  uint32_t size = 0;
  std::vector<float> texels;  // face-major, then rows (row 0 at the top), 4 floats per texel
  double ms = 0.0;            // GPU frame time of the six renders, summed
};

// Settings for the probe's own renders, from the frame's: the same lighting, materials and
// shadows at size x size, beauty and depth read back, and nothing that needs a previous frame
// or reflects (no SSR, no temporal reuse, no guard band, one depth layer).
Settings probeSettings(const Settings& frame);

// Renders the six faces with a renderer of its own on `context` (a probe is rendered once, so
// its cost is that of six small frames, not a pass of every frame). zNear: the faces' near
// plane (the frame camera's, so the probe sees what the camera would from there).
ProbeFaces renderProbe(std::shared_ptr<Context> context, const Settings& frame, const Scene& scene,
                       glm::vec3 position, float zNear);

}  // namespace gloam
