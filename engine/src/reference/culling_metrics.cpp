#include "reference/culling_metrics.h"

#include <algorithm>
#include <vector>

#include "gloam/error.hpp"
#include "reference/lighting_reference.h"

namespace gloam::reference {

CullingMetrics cullingMetrics(const Camera& camera, const ImageData& depth, const TileLists& t,
                              const PackedLights& lights, bool bruteForce) {
  const uint32_t w = depth.width, h = depth.height;
  const size_t tileCount = size_t(t.tilesX) * t.tilesY;
  if (t.tileSize == 0 || t.counts.size() != tileCount ||
      t.indices.size() != tileCount * t.capacity || t.tilesX * t.tileSize < w ||
      t.tilesY * t.tileSize < h)
    throw Error("culling metrics need the frame's tile lists read back (readTileLists)");
  CullingMetrics m;
  m.bruteForce = bruteForce;
  std::vector<uint8_t> listedHere(lights.lights.size(), 0);
  std::vector<uint8_t> reachedInTile;
  for (uint32_t ty = 0; ty < t.tilesY; ++ty) {
    for (uint32_t tx = 0; tx < t.tilesX; ++tx) {
      const size_t tile = size_t(ty) * t.tilesX + tx;
      const uint32_t* list = t.indices.data() + tile * t.capacity;
      const uint32_t count = t.counts[tile];
      m.listed += count;
      reachedInTile.assign(count, 0);
      uint64_t covered = 0;
      for (uint32_t i = 0; i < count; ++i) listedHere.at(list[i]) = 1;
      for (uint32_t y = ty * t.tileSize; y < std::min(h, (ty + 1) * t.tileSize); ++y) {
        for (uint32_t x = tx * t.tileSize; x < std::min(w, (tx + 1) * t.tileSize); ++x) {
          const float d = depth.at(x, y, 0);
          if (!(d > 0.0f)) continue;
          const glm::dvec3 p = worldPosition(camera, w, h, x, y, d);
          ++m.pixels;
          ++covered;
          m.evaluated += count;
          for (uint32_t i = 0; i < count; ++i) {
            if (lightReaches(lights.lights[list[i]], p)) {
              reachedInTile[i] = 1;
              if (!bruteForce) ++m.necessary;
            } else {
              ++m.pixelFalsePositives;
            }
          }
          if (bruteForce) {
            for (uint32_t li = lights.directionalCount; li < lights.lights.size(); ++li) {
              if (!lightReaches(lights.lights[li], p)) continue;
              ++m.necessary;
              m.falseNegatives += !listedHere[li];
            }
          }
        }
      }
      for (uint32_t i = 0; i < count; ++i) {
        m.tileFalsePositives += !reachedInTile[i];
        m.tileOracle += reachedInTile[i] * covered;
        listedHere[list[i]] = 0;
      }
    }
  }
  return m;
}

}  // namespace gloam::reference
