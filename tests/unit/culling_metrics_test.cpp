// The culling metrics (engine/src/reference/culling_metrics.h) on a hand-built frame whose
// every count is worked out below: a 4 x 4 image of 2 x 2 tiles, one light that reaches a
// single pixel, one that reaches none.
#include <gtest/gtest.h>

#include "gloam/error.hpp"
#include "reference/culling_metrics.h"
#include "reference/lighting_reference.h"

using namespace gloam;

namespace {

struct HandBuilt {
  Camera camera = Camera::lookAt({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 1.5707964f);
  ImageData depth;
  TileLists tiles;
  PackedLights lights;
};

// Every pixel at view depth 5 except pixel (3, 3), sky. With a 90-degree field of view the
// pixels' surface points lie 2.5 units apart, so light 0 (range 0.5, on pixel (0, 0)'s point)
// reaches that pixel only, and light 1 (behind the camera) reaches none.
HandBuilt handBuilt() {
  HandBuilt f;
  f.depth.width = f.depth.height = 4;
  f.depth.channels = {"Z"};
  f.depth.pixels.assign(16, 5.0f);
  f.depth.pixels[15] = 0.0f;
  std::vector<Light> lights(2);
  lights[0].position = glm::vec3(reference::worldPosition(f.camera, 4, 4, 0, 0, 5.0));
  lights[0].range = 0.5f;
  lights[1].position = {0.0f, 0.0f, 100.0f};
  lights[1].range = 1.0f;
  f.lights = packLights(lights, 0.01f);
  TileLists& t = f.tiles;
  t.tileSize = 2, t.tilesX = t.tilesY = 2, t.capacity = 2;
  // Tile 0 (pixels 0-1 x 0-1) lists {0, 1}, tile 1 {1}, tile 2 nothing, tile 3 {0}.
  t.counts = {2, 1, 0, 1};
  t.indices = {0, 1, 1, 0, 0, 0, 0, 0};
  return f;
}

}  // namespace

TEST(CullingMetrics, CountsAHandBuiltFrame) {
  const HandBuilt f = handBuilt();
  ASSERT_TRUE(reference::lightReaches(f.lights.lights[0],
                                      reference::worldPosition(f.camera, 4, 4, 0, 0, 5.0)));
  ASSERT_FALSE(reference::lightReaches(f.lights.lights[0],
                                       reference::worldPosition(f.camera, 4, 4, 1, 0, 5.0)));
  const reference::CullingMetrics m =
      reference::cullingMetrics(f.camera, f.depth, f.tiles, f.lights, true);
  EXPECT_EQ(m.pixels, 15u);              // 16 less the sky pixel
  EXPECT_EQ(m.evaluated, 8u + 4u + 3u);  // tile 0: 4 px x 2, tile 1: 4 x 1, tile 3: 3 x 1
  EXPECT_EQ(m.necessary, 1u);            // light 0 at pixel (0, 0)
  EXPECT_EQ(m.pixelFalsePositives, 14u);
  EXPECT_EQ(m.listed, 4u);
  EXPECT_EQ(m.tileFalsePositives, 3u);  // light 1 in tiles 0 and 1, light 0 in tile 3
  EXPECT_EQ(m.falseNegatives, 0u);
  EXPECT_EQ(m.tileOracle, 4u);  // only tile 0 needs a light (light 0), for its 4 pixels
  EXPECT_DOUBLE_EQ(m.lightsPerPixel(), 1.0);
  EXPECT_DOUBLE_EQ(m.pixelFalsePositiveRate(), 14.0 / 15.0);
  EXPECT_DOUBLE_EQ(m.tileFalsePositiveRate(), 0.75);
}

TEST(CullingMetrics, CountsAMissedLightAsAFalseNegative) {
  HandBuilt f = handBuilt();
  f.tiles.counts[0] = 1;
  f.tiles.indices[0] = 1;  // tile 0 lists only light 1: light 0's pixel is missed
  const reference::CullingMetrics m =
      reference::cullingMetrics(f.camera, f.depth, f.tiles, f.lights, true);
  EXPECT_EQ(m.falseNegatives, 1u);
  EXPECT_EQ(m.necessary, 1u);
  EXPECT_EQ(m.evaluated, 4u + 4u + 3u);
  EXPECT_EQ(m.pixelFalsePositives, 11u);
  // Without brute force the miss cannot be seen: necessary counts only listed reaching pairs.
  EXPECT_EQ(reference::cullingMetrics(f.camera, f.depth, f.tiles, f.lights, false).necessary, 0u);
}

TEST(CullingMetrics, RefusesAFrameWithoutItsLists) {
  HandBuilt f = handBuilt();
  f.tiles.indices.clear();  // counts only: readTileLists was off
  EXPECT_THROW(reference::cullingMetrics(f.camera, f.depth, f.tiles, f.lights, false), Error);
}
