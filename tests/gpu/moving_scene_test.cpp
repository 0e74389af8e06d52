// Moving scenes without re-upload (docs/embedding.md): a Renderer that draws a Scene whose
// draw transforms and material factors changed since its last frame renders exactly what a
// fresh upload of the same state renders, while writing only the changed records (bytes
// asserted); a structural edit uploads again; several views share one upload; frames
// recorded back to back with different cameras and transforms each show their own state.
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstring>
#include <fstream>

#include "corpus/hostile.h"
#include "gpu_fixture.h"
#include "scene/gpu_scene.h"
#include "shared/gpu_types.h"
#include "vk/device.h"
#include "vk/resources.h"

using namespace gloam;
using gloam::test::GpuTest;

namespace {

constexpr uint64_t kInstance = sizeof(shared::GpuInstance);
constexpr uint64_t kMaterial = sizeof(shared::GpuMaterial);
// The camera block as written without shadows: up to its shadow maps (only those in use are).
constexpr uint64_t kCamera = offsetof(shared::GpuCamera, shadowMaps);

Settings smallSettings() {
  Settings s;
  s.width = 96, s.height = 54;
  s.aovs = AovSet::all();
  return s;
}

// A crowd of 24 boxes with the courtyard's translucent and masked surfaces absent: every
// draw is moved by the tests, so every draw's placement matters.
Scene crowd() {
  return Scene::demo("crowd", DemoOptions{4, 1, 24});
}

// Places box `i` (draw i + 1) at a pose of step `k`: turned, lifted, and for odd i mirrored
// (a negative determinant flips the winding the draw loop must follow).
glm::mat4 pose(uint32_t i, int k, const glm::mat4& base) {
  glm::mat4 t = glm::translate(base, glm::vec3(0.3f * k, 0.2f * float(i % 3), 0.0f));
  t = glm::rotate(t, 0.4f * float(k + 1) + 0.1f * float(i), glm::vec3(0, 1, 0));
  if (i % 2) t = glm::scale(t, glm::vec3(-1.0f, 1.0f, 1.0f));
  return t;
}

// The same frame as a renderer that never saw the scene before (its own upload).
Frame freshRender(const std::shared_ptr<Context>& ctx, const Scene& s, const Camera& cam,
                  const Settings& st) {
  Scene copy = s;
  copy.touchGeometry();
  Renderer r(ctx, st);
  return r.render(copy, cam);
}

// Exact equality of beauty and every AOV (the same shaders on the same data).
void expectSameFrame(const Frame& a, const Frame& b) {
  ASSERT_EQ(a.beauty.pixels.size(), b.beauty.pixels.size());
  EXPECT_EQ(std::memcmp(a.beauty.pixels.data(), b.beauty.pixels.data(),
                        a.beauty.pixels.size() * sizeof(float)),
            0)
      << "beauty differs";
  EXPECT_EQ(a.ldrRgba8, b.ldrRgba8);
  for (const auto& [aov, img] : b.aovs) {
    const auto it = a.aovs.find(aov);
    ASSERT_NE(it, a.aovs.end());
    ASSERT_EQ(it->second.pixels.size(), img.pixels.size());
    EXPECT_EQ(std::memcmp(it->second.pixels.data(), img.pixels.data(),
                          img.pixels.size() * sizeof(float)),
              0)
        << "AOV " << toString(aov) << " differs";
  }
}

}  // namespace

TEST_F(GpuTest, MovedDrawsAndEditedMaterialsRenderAsAFreshUploadDoes) {
  Scene s = crowd();
  const Settings st = smallSettings();
  Renderer r(ctx, st);
  const Camera cam = s.cameras.at(0);
  const Frame first = r.render(s, cam);
  bool uploaded = true;
  const uint64_t sceneUpload = ctx->gpuScene(s, &uploaded)->uploadBytes();
  EXPECT_FALSE(uploaded) << "the context holds the renderer's upload";
  EXPECT_EQ(first.stats.bytesUploaded, sceneUpload + kCamera + s.lights.size() * sizeof(shared::GpuLight));
  // The second frame slot writes its own camera and lights once; then only changes count.
  EXPECT_EQ(r.render(s, cam).stats.bytesUploaded, kCamera + s.lights.size() * sizeof(shared::GpuLight));
  const std::vector<Draw> base = s.draws;

  // Step 1: a third of the boxes move, one material changes colour.
  uint32_t moved = 0;
  for (uint32_t i = 0; i + 1 < s.draws.size(); i += 3, ++moved)
    s.draws[i + 1].transform = pose(i, 1, base[i + 1].transform);
  s.materials[2].baseColorFactor = {0.1f, 0.9f, 0.3f, 1.0f};
  const Frame f1 = r.render(s, cam);
  EXPECT_EQ(f1.stats.bytesUploaded, moved * kInstance + kMaterial);
  expectSameFrame(f1, freshRender(ctx, s, cam, st));

  // Step 2: every box moves (those that moved before again, the rest for the first time).
  for (uint32_t i = 0; i + 1 < s.draws.size(); ++i)
    s.draws[i + 1].transform = pose(i, 2, base[i + 1].transform);
  const Frame f2 = r.render(s, cam);
  EXPECT_EQ(f2.stats.bytesUploaded, (s.draws.size() - 1) * kInstance);
  expectSameFrame(f2, freshRender(ctx, s, cam, st));

  // Step 3: nothing moves; the boxes' previous transforms catch up (prevModel = model), once.
  const Frame f3 = r.render(s, cam);
  EXPECT_EQ(f3.stats.bytesUploaded, (s.draws.size() - 1) * kInstance);
  const Frame f4 = r.render(s, cam);
  EXPECT_EQ(f4.stats.bytesUploaded, 0u) << "a frame that changes nothing writes nothing";
  expectSameFrame(f4, f2);

  // Camera only: the camera block and nothing else.
  Camera moving = cam;
  moving.world = glm::translate(glm::mat4(1.0f), glm::vec3(0.5f, 0.0f, 0.0f)) * cam.world;
  const Frame f5 = r.render(s, moving);
  EXPECT_EQ(f5.stats.bytesUploaded, kCamera);
  EXPECT_LE(f5.stats.bytesUploaded, 1024u);
  expectSameFrame(f5, freshRender(ctx, s, moving, st));
  // Only the first frame built pipelines; moving built none and kept the graph.
  EXPECT_TRUE(f5.stats.pipelinesBuilt.empty());
}

TEST_F(GpuTest, AStructuralEditUploadsTheSceneAgain) {
  Scene s = crowd();
  const Settings st = smallSettings();
  Renderer r(ctx, st);
  const Camera cam = s.cameras.at(0);
  const Frame first = r.render(s, cam);
  // A new draw, without touchGeometry(): detected (the draw list changed) and uploaded anew.
  Draw extra = s.draws.back();
  extra.transform = glm::translate(extra.transform, glm::vec3(0.0f, 1.0f, 0.0f));
  s.draws.push_back(extra);
  const Frame f = r.render(s, cam);
  EXPECT_GE(f.stats.bytesUploaded, first.stats.bytesUploaded);
  expectSameFrame(f, freshRender(ctx, s, cam, st));
}

TEST_F(GpuTest, ANonFiniteTransformIsAnErrorNamingTheDraw) {
  Scene s = crowd();
  const Settings st = smallSettings();
  Renderer r(ctx, st);
  const Camera cam = s.cameras.at(0);
  r.render(s, cam);
  const glm::mat4 good = s.draws[5].transform;
  s.draws[5].transform[3][1] = std::nanf("");
  try {
    r.render(s, cam);
    ADD_FAILURE() << "a NaN transform rendered";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("draw 5"), std::string::npos) << e.what();
  }
  // Nothing was half-applied: with the transform repaired the frame is right.
  s.draws[5].transform = good;
  s.draws[6].transform = pose(6, 1, s.draws[6].transform);
  expectSameFrame(r.render(s, cam), freshRender(ctx, s, cam, st));
}

TEST_F(GpuTest, TwoViewsOfOneSceneUploadItOnce) {
  Scene s = crowd();
  const Settings st = smallSettings();
  Renderer left(ctx, st), right(ctx, st);
  const Camera a = s.cameras.at(0);
  Camera b = a;
  b.world = glm::rotate(glm::mat4(1.0f), 0.6f, glm::vec3(0, 1, 0)) * a.world;
  const Frame fa = left.render(s, a);
  const Frame fb = right.render(s, b);
  // The second view writes its own camera and lights, not the scene.
  const uint64_t perView = kCamera + s.lights.size() * sizeof(shared::GpuLight);
  EXPECT_EQ(fa.stats.bytesUploaded, perView + ctx->gpuScene(s)->uploadBytes());
  EXPECT_EQ(fb.stats.bytesUploaded, perView);
  EXPECT_EQ(fa.stats.sceneBytes, fb.stats.sceneBytes);
  left.render(s, a), right.render(s, b);  // each view's second frame slot, written once
  // One world step, two views: the first view stages the moved draws, the second nothing.
  s.draws[3].transform = pose(2, 1, s.draws[3].transform);
  const Frame ma = left.render(s, a), mb = right.render(s, b);
  EXPECT_EQ(ma.stats.bytesUploaded, kInstance);
  EXPECT_EQ(mb.stats.bytesUploaded, 0u);
  expectSameFrame(ma, freshRender(ctx, s, a, st));
  expectSameFrame(mb, freshRender(ctx, s, b, st));
}

TEST_F(GpuTest, FramesInFlightEachShowTheStateTheyWereRecordedWith) {
  vk::Device& d = ctx->device();
  Scene s = Scene::demo("courtyard", {16, 1});  // translucency, masks, every pass
  Settings st;
  st.width = 96, st.height = 54;
  st.aovs = AovSet::of({Aov::Beauty});
  RendererOptions opt;
  opt.framesInFlight = 3;
  Renderer r(ctx, st, opt);
  const std::vector<Draw> base = s.draws;
  struct State {
    Camera camera;
    std::vector<Draw> draws;
  };
  std::vector<State> states;
  for (int k = 0; k < 3; ++k) {
    State state{s.cameras.at(0), base};
    state.camera.world =
        glm::rotate(glm::mat4(1.0f), 0.15f * float(k), glm::vec3(0, 1, 0)) * state.camera.world;
    for (size_t i = 0; i < state.draws.size(); i += 4)
      state.draws[i].transform = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.4f * k, 0.0f)) *
                                 base[i].transform;
    states.push_back(state);
  }
  // Record all three before any is submitted, into three host images.
  std::vector<vk::Image> targets;
  std::vector<vk::Buffer> readbacks;
  std::vector<VkCommandBuffer> cmds;
  std::vector<FrameSignal> signals;
  for (int k = 0; k < 3; ++k) {
    targets.emplace_back(d, vk::ImageDesc{"test.flight_target" + std::to_string(k),
                                          VK_FORMAT_R8G8B8A8_UNORM, st.width, st.height, 1,
                                          VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                                              VK_IMAGE_USAGE_TRANSFER_SRC_BIT});
    readbacks.emplace_back(d, "test.flight_readback" + std::to_string(k),
                           VkDeviceSize(st.width) * st.height * 4,
                           VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::Readback);
  }
  for (int k = 0; k < 3; ++k) {
    s.draws = states[k].draws;
    VkCommandBuffer cmd = d.allocateCommandBuffer("test.flight" + std::to_string(k));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    vkBeginCommandBuffer(cmd, &bi);
    HostTarget t;
    t.image = targets[k].handle();
    t.format = VK_FORMAT_R8G8B8A8_UNORM;
    t.width = st.width, t.height = st.height;
    t.usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    t.layoutAfter = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    t.stageAfter = VK_PIPELINE_STAGE_2_COPY_BIT;
    t.accessAfter = VK_ACCESS_2_TRANSFER_READ_BIT;
    signals.push_back(r.record(cmd, s, states[k].camera, t));
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {st.width, st.height, 1};
    vkCmdCopyImageToBuffer(cmd, targets[k].handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                           readbacks[k].handle(), 1, &region);
    vkEndCommandBuffer(cmd);
    cmds.push_back(cmd);
  }
  for (int k = 0; k < 3; ++k)
    ASSERT_EQ(gloam::test::submitSignalling(d, cmds[k], signals[k]), VK_SUCCESS);
  ASSERT_EQ(gloam::test::waitFor(d, signals[2], 60'000'000'000ull), VK_SUCCESS);
  for (VkCommandBuffer c : cmds) d.freeCommandBuffer(c);
  std::vector<std::vector<uint8_t>> got(3);
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    readbacks[k].invalidate();
    got[k].resize(size_t(st.width) * st.height * 4);
    std::memcpy(got[k].data(), readbacks[k].mapped(), got[k].size());
    s.draws = states[k].draws;
    const Frame want = freshRender(ctx, s, states[k].camera, st);
    EXPECT_EQ(got[k], want.ldrRgba8);
  }
  // The states are distinguishable: a frame showing another frame's state would fail above.
  EXPECT_NE(got[0], got[1]);
  EXPECT_NE(got[1], got[2]);
}

TEST_F(GpuTest, AnAnimatedFileRendersEachPoseAsAFreshUploadDoes) {
  const std::string file = gloam::test::outputPath("animated_gpu.gltf");
  std::ofstream(file) << gloam_corpus::animatedGltf();
  Scene s = Scene::loadGltf(file);
  ASSERT_FALSE(s.animations.empty());
  Settings st = smallSettings();
  Renderer r(ctx, st);
  const Camera cam = s.cameras.at(0);
  std::vector<std::vector<uint8_t>> seen;
  for (float t : {0.0f, 0.5f, 1.25f, 2.0f}) {
    SCOPED_TRACE("t = " + std::to_string(t));
    s.animate(t);
    const Frame f = r.render(s, cam);
    expectSameFrame(f, freshRender(ctx, s, cam, st));
    writePng(gloam::test::outputPath("animated_t" + std::to_string(int(t * 100)) + ".png"),
             f.width, f.height, f.ldrRgba8);
    for (const std::vector<uint8_t>& other : seen) EXPECT_NE(f.ldrRgba8, other);
    seen.push_back(f.ldrRgba8);
  }
}

// A scene uploaded again every frame (touchGeometry) with other colours and light: each frame
// shows its own data, not a cached set's. This does not reproduce the handle-reuse bug the
// executor's object ids fixed (graph/executor.cpp): the validation layer wraps handles and
// never reuses them, and without it lavapipe's reuse was not deterministic enough (the
// test passed with the bug too); bench/host_loop/frame_loop.cpp --move reupload showed it.
TEST_F(GpuTest, ASceneUploadedEveryFrameShowsEachFramesData) {
  Scene s = crowd();
  const Settings st = smallSettings();
  Renderer r(ctx, st);
  const Camera cam = s.cameras.at(0);
  for (int k = 0; k < 8; ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    s.materials[1].baseColorFactor =
        k % 2 ? glm::vec4(0.9f, 0.1f, 0.1f, 1.0f) : glm::vec4(0.1f, 0.2f, 0.9f, 1.0f);
    s.lights[0].intensity = 1.0f + 0.25f * float(k);
    s.touchGeometry();
    expectSameFrame(r.render(s, cam), freshRender(ctx, s, cam, st));
  }
}
