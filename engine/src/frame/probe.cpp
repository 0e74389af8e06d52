#include "frame/probe.h"

#include <cmath>

#include "gloam/renderer.hpp"
#include "shared/probe.h"

namespace gloam {

Settings probeSettings(const Settings& frame) {
  Settings s = frame;
  s.width = s.height = frame.ssr.probeSize;
  s.aovs = AovSet::of({Aov::Beauty, Aov::Depth});
  s.view = View::Beauty;
  // Knobs that do not change what the probe sees are reset, so that changing them does not
  // render it again: SSR (off: a probe does not reflect), temporal reuse, the exposure (the
  // probe holds linear HDR colour).
  s.ssr = SsrSettings{};
  s.ssr.enabled = false;
  s.temporal = TemporalSettings{};
  s.exposure = 1.0f;
  s.guardBand = 0;
  s.depthLayers = 1;
  s.readTileLists = false;
  s.shadows.readAtlas = false;
  return s;
}

ProbeFaces renderProbe(std::shared_ptr<Context> context, const Settings& frame, const Scene& scene,
                       glm::vec3 position, float zNear) {
  const Settings s = probeSettings(frame);
  const uint32_t n = s.width;
  Renderer renderer(std::move(context), s, RendererOptions{1});
  ProbeFaces out;
  out.size = n;
  out.texels.resize(size_t(GLOAM_PROBE_FACES) * n * n * 4);
  for (uint32_t face = 0; face < GLOAM_PROBE_FACES; ++face) {
    const glm::vec3 forward = shared::probeFaceForward(face), up = shared::probeFaceUp(face);
    Camera cam = Camera::lookAt(position, position + forward, up, 0.5f * 3.14159265f, zNear, 0.0f);
    cam.name = "ssr.probe.face" + std::to_string(face);
    const Frame f = renderer.render(scene, cam);
    out.ms += renderer.lastStats().frameMs;
    const ImageData& beauty = f.beauty;
    const ImageData& depth = f.aovs.at(Aov::Depth);
    float* dst = out.texels.data() + size_t(face) * n * n * 4;
    for (uint32_t y = 0; y < n; ++y)
      for (uint32_t x = 0; x < n; ++x) {
        // The view depth along the face's axis, to the distance along the texel's ray (a
        // 90-degree face: the texel centre's direction is (sx, sy, 1) in the face's basis).
        const float sx = (2.0f * (float(x) + 0.5f)) / float(n) - 1.0f;
        const float sy = (2.0f * (float(y) + 0.5f)) / float(n) - 1.0f;
        const float z = depth.at(x, y, 0);
        float* t = dst + (size_t(y) * n + x) * 4;
        for (uint32_t c = 0; c < 3; ++c) t[c] = beauty.at(x, y, c);
        t[3] = z > 0.0f && std::isfinite(z) ? z * std::sqrt(1.0f + sx * sx + sy * sy) : 0.0f;
      }
  }
  return out;
}

}  // namespace gloam
