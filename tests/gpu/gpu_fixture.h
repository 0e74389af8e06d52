#pragma once
// GPU tests: lavapipe (or GLOAM_DEVICE) with VK_LAYER_KHRONOS_validation and
// synchronization validation; any validation warning or error fails the test.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

#include "gloam/gloam.hpp"

namespace gloam::vk {
class Device;
}

namespace gloam::test {

// The host's side of Renderer::record: submits `cmd` signalling the frame's FrameSignal (no
// wait), and waits for a signal (at most `timeoutNs`).
VkResult submitSignalling(vk::Device& device, VkCommandBuffer cmd, const FrameSignal& signal);
VkResult waitFor(vk::Device& device, const FrameSignal& signal, uint64_t timeoutNs = UINT64_MAX);

class GpuTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite();
  static void TearDownTestSuite();
  void SetUp() override;
  void TearDown() override;
  static std::shared_ptr<Context> ctx;
  uint32_t messagesBefore_ = 0;
};

// Where tests write EXR/PNG outputs (GLOAM_TEST_OUTPUT_DIR, kept by CI).
std::string outputPath(const std::string& file);

// The shared assets folder (GLOAM_SHARED_DIR, else ../shared beside the source tree); tests
// that need it skip when it is absent.
std::string sharedDir();

// Appends a quad o, o+u, o+u+v, o+v (counter-clockwise seen from u x v) as its own mesh and
// draw with `material`.
void addQuad(Scene& s, glm::vec3 o, glm::vec3 u, glm::vec3 v, uint32_t material);
// An axis-aligned box of six outward-facing quads (addQuad) from `lo` to `hi`.
void addBox(Scene& s, glm::vec3 lo, glm::vec3 hi, uint32_t material = 0);

// A UV sphere (smooth normals, counter-clockwise seen from outside) with one draw.
void addSphere(Scene& s, glm::vec3 centre, float radius, uint32_t material, uint32_t slices = 48,
               uint32_t stacks = 24);
// A scene of one axis-aligned quad in the plane z = zPlane facing +Z, spanning
// [x0,x1]x[y0,y1], with one material.
Scene quadScene(float x0, float x1, float y0, float y1, float zPlane, const Material& m);

// The sun of the SSR tests' mirror-floor scenes: from above, slightly behind the camera.
Light mirrorSceneSun();
// A rough dielectric of `color` (metallic 0, roughness 1), and a perfect metal mirror
// (metallic 1, roughness 0).
Material diffuse(glm::vec4 color);
Material mirrorMaterial();

// Whether the screen-space segment from pixel `from` to `to` passes behind an object (pixels
// where `inside` holds) by more than `thickness`: along a projected ray 1 / view depth is
// affine, and `depth` holds view depth (the depth AOV). 128 samples.
bool rayPassesBehind(const ImageData& depth, glm::vec2 from, glm::vec2 to, float thickness,
                     const std::function<bool(uint32_t, uint32_t)>& inside);

}  // namespace gloam::test
