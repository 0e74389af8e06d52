// Hostile values end-to-end: the corpus files whose factors overflow (emissiveFactor 1e20 x
// emissiveStrength 1e20, a 1e38 light of colour 10) load with a warning and render with every
// AOV finite (before the clamps, the emissive layer held Inf), under validation.
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "corpus/hostile.h"
#include "gpu_fixture.h"

using namespace gloam;
using gloam::test::GpuTest;

namespace {

class HostileRender : public GpuTest {};

TEST_F(HostileRender, OverflowingFactorsLeaveEveryAovFinite) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    ("gloam_hostile_render_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  gloam_corpus::writeCorpus(dir.string(), true);
  for (const char* name : {"emissive_overflow", "light_overflow"}) {
    SCOPED_TRACE(name);
    Scene scene = Scene::loadGltf((dir / name / (std::string(name) + ".gltf")).string());
    if (scene.lights.empty()) {
      Light key;
      key.type = LightType::Directional;
      key.direction = glm::normalize(glm::vec3(-0.3f, -0.5f, -1.0f));
      scene.lights.push_back(key);
    }
    Settings s;
    s.width = 32;
    s.height = 18;
    s.aovs = AovSet::all();
    const Camera cam = Camera::lookAt({0.3f, 0.3f, 2.0f}, {0.3f, 0.3f, 0.0f});
    const Frame f = Renderer(ctx, s).render(scene, cam);
    size_t checked = 0;
    const auto finite = [&](const ImageData& img, const char* what) {
      for (float v : img.pixels) {
        ASSERT_TRUE(std::isfinite(v)) << what << " holds " << v;
        ++checked;
      }
    };
    finite(f.beauty, "beauty");
    for (const auto& [aov, img] : f.aovs) finite(img, std::string(toString(aov)).c_str());
    EXPECT_GT(checked, 0u);
    if (const ImageData* e = f.find(Aov::Emissive); e && std::string(name) == "emissive_overflow") {
      float most = 0.0f;
      for (float v : e->pixels) most = std::max(most, v);
      EXPECT_GT(most, 1000.0f) << "the clamped emissive should still be bright";
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
