#pragma once
// The G-buffer surface of one pixel, read back from a frame's AOVs, as the double-precision
// lighting reference takes it (tests comparing GPU shading with reference::shade).
#include "gloam/gloam.hpp"
#include "reference/lighting_reference.h"

namespace gloam::test {

// Needs the Depth, Normal, Albedo, Emissive, Roughness and Metallic AOVs.
inline reference::Surface surfaceFromAovs(const Frame& f, const Camera& cam, uint32_t x,
                                          uint32_t y) {
  reference::Surface s;
  s.position =
      reference::worldPosition(cam, f.width, f.height, x, y, f.find(Aov::Depth)->at(x, y, 0));
  for (int c = 0; c < 3; ++c) {
    s.normal[c] = f.find(Aov::Normal)->at(x, y, c);
    s.baseColor[c] = f.find(Aov::Albedo)->at(x, y, c);
    // No emissive layer: planFrame left it out because no drawn material emits.
    const ImageData* e = f.find(Aov::Emissive);
    s.emissive[c] = e ? e->at(x, y, c) : 0.0f;
  }
  s.roughness = f.find(Aov::Roughness)->at(x, y, 0);
  s.metallic = f.find(Aov::Metallic)->at(x, y, 0);
  return s;
}

}  // namespace gloam::test
