#pragma once
#include <cstdint>
#include <vector>

#include "gloam/scene.hpp"

namespace gloam {

// One mip level of an RGBA8 texture (the format Texture::rgba holds).
struct MipLevel {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> rgba;
};

// The full mip chain of `t` (level 0 = its texels, then down to 1x1; Vulkan's sizes,
// max(size >> m, 1)), each texel the box average of the 2x2 texels above it (an odd last row
// or column is dropped, as the GPU's linear blit does). sRGB textures average their colour in
// linear light; alpha is linear. Built on the CPU for the textures whose mips need more than
// an average (docs/gltf.md, "Texture minification"):
//  - coverageCutoff >= 0: alpha-tested base colour. Each level's alpha is scaled so that the
//    share of its texels with alpha >= coverageCutoff matches level 0's (Castaño 2010,
//    "Computing alpha mipmaps"; the scale is found by binary search).
//  - normalLength: a tangent-space normal map. Each level's alpha holds |mean normal|, the
//    length of the average of the unit level-0 normals it covers (255 at level 0); the
//    G-buffer widens roughness where it shortens (Toksvig 2005).
struct MipOptions {
  float coverageCutoff = -1.0f;
  bool normalLength = false;
};
std::vector<MipLevel> buildMips(const Texture& t, const MipOptions& options);

// The share of a level's texels whose alpha (/255) is >= cutoff.
double alphaCoverage(const MipLevel& level, float cutoff);

}  // namespace gloam
