// Every glTF scene in ../shared/assets/gltf renders at a small size with zero validation
// messages and no Inf/NaN in any output. Skips cleanly when ../shared is absent.
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "gpu_fixture.h"

using namespace gloam;
using gloam::test::GpuTest;
namespace fs = std::filesystem;

namespace {
fs::path sharedDir() {
  return fs::path(gloam::test::sharedDir());
}

// The directional key light gloam adds to a file without lights (samples/gloam/common.cpp).
void addKeyLight(Scene& scene) {
  Light key;
  key.type = LightType::Directional;
  key.direction = glm::normalize(glm::vec3(-0.5f, -1.0f, -0.6f));
  key.intensity = 3.0f;
  scene.lights.push_back(key);
}

// Inf or NaN values in the beauty and (with `aovs`) every AOV.
size_t nonFinite(const Frame& f, bool aovs) {
  size_t bad = 0;
  for (float v : f.beauty.pixels) bad += !std::isfinite(v);
  if (aovs)
    for (const auto& [aov, img] : f.aovs)
      for (float v : img.pixels) bad += !std::isfinite(v);
  return bad;
}
}  // namespace

TEST_F(GpuTest, EverySharedSceneRendersCleanly) {
  const fs::path root = sharedDir() / "assets" / "gltf";
  if (!fs::is_directory(root)) GTEST_SKIP() << "no shared scenes at " << root;
  size_t rendered = 0;
  for (const auto& model : fs::directory_iterator(root)) {
    const fs::path dir = model.path() / "glTF";
    if (!fs::is_directory(dir)) continue;
    for (const auto& file : fs::directory_iterator(dir)) {
      if (file.path().extension() != ".gltf") continue;
      SCOPED_TRACE(file.path().string());
      Scene scene = Scene::loadGltf(file.path().string());
      if (scene.lights.empty()) addKeyLight(scene);
      Settings st;
      st.width = 96;
      st.height = 54;
      st.aovs = AovSet::all();
      const Camera cam = scene.cameras.empty() ? scene.defaultCamera() : scene.cameras[0];
      Frame f = Renderer(ctx, st).render(scene, cam);
      EXPECT_EQ(nonFinite(f, true), 0u);
      size_t drawn = 0;
      for (float d : f.find(Aov::Depth)->pixels) drawn += d > 0.0f;
      EXPECT_GT(drawn, 50u) << "the default camera must see the model";
      ++rendered;
    }
  }
  EXPECT_GE(rendered, 10u);
}

TEST_F(GpuTest, CamerasRendersBothCameras) {
  // Cameras.gltf: camera 0 perspective, camera 1 orthographic (xmag = ymag = 1).
  const fs::path file = sharedDir() / "assets" / "gltf" / "Cameras" / "glTF" / "Cameras.gltf";
  if (!fs::is_regular_file(file)) GTEST_SKIP() << "no shared Cameras.gltf at " << file;
  Scene scene = Scene::loadGltf(file.string());
  ASSERT_EQ(scene.cameras.size(), 2u);
  ASSERT_TRUE(scene.cameras[1].orthographic);
  addKeyLight(scene);
  Settings st;
  st.width = 160;
  st.height = 90;
  st.aovs = AovSet::all();
  for (size_t i = 0; i < 2; ++i) {
    SCOPED_TRACE("camera " + std::to_string(i));
    const Camera& cam = scene.cameras[i];
    Frame f = Renderer(ctx, st).render(scene, cam);
    size_t drawn = 0;
    const size_t bad = nonFinite(f, false);
    const ImageData& depth = *f.find(Aov::Depth);
    for (uint32_t y = 0; y < depth.height; ++y)
      for (uint32_t x = 0; x < depth.width; ++x) {
        const float d = depth.at(x, y, 0);
        if (!(d > 0.0f)) continue;
        ++drawn;
        // Every covered depth lies inside the camera's depth range.
        if (cam.zFar > 0.0f) {
          EXPECT_LE(d, cam.zFar * 1.0001f);
        }
        EXPECT_GE(d, cam.zNear * 0.9999f);
      }
    EXPECT_EQ(bad, 0u);
    EXPECT_GT(drawn, 500u);
  }
}
