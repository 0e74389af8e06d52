#include "gpu_fixture.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "vk/device.h"

namespace gloam::test {

std::shared_ptr<Context> GpuTest::ctx;

void GpuTest::SetUpTestSuite() {
  if (ctx) return;
  // What GLOAM_GPU_ENV sets for the other tests (ctest passes gtest-discovered tests only
  // its first entry): lavapipe's thread count, before the device exists.
  setenv("LP_NUM_THREADS", "2", 0);
  ContextOptions o;
  o.validation = true;  // regardless of the environment
  o.onMessage = [](const ValidationMessage& m) {
    std::fprintf(stderr, "validation %s [%s]: %s\n",
                 m.severity == MessageSeverity::Error ? "error" : "warning", m.vuid.c_str(),
                 m.text.c_str());
  };
  ctx = Context::createHeadless(o);
}

void GpuTest::TearDownTestSuite() {
  ctx.reset();
}

void GpuTest::SetUp() {
  messagesBefore_ = ctx->validationMessageCount();
}

void GpuTest::TearDown() {
  const uint32_t n = ctx->validationMessageCount() - messagesBefore_;
  EXPECT_EQ(n, 0u) << n << " validation message(s) during this test (see stderr)";
}

std::string sharedDir() {
  const char* env = std::getenv("GLOAM_SHARED_DIR");
  if (env && *env) return env;
#ifdef GLOAM_SOURCE_DIR
  return (std::filesystem::path(GLOAM_SOURCE_DIR) / ".." / "shared").string();
#else
  return "../shared";
#endif
}

std::string outputPath(const std::string& file) {
  const char* dir = std::getenv("GLOAM_TEST_OUTPUT_DIR");
#ifdef GLOAM_TEST_OUTPUT_DEFAULT
  if (!dir || !*dir) dir = GLOAM_TEST_OUTPUT_DEFAULT;
#endif
  std::filesystem::path p = dir && *dir ? dir : std::filesystem::temp_directory_path().string();
  std::filesystem::create_directories(p);
  return (p / file).string();
}

void addQuad(Scene& s, glm::vec3 o, glm::vec3 u, glm::vec3 v, uint32_t material) {
  Mesh m;
  m.name = "quad" + std::to_string(s.meshes.size());
  const glm::vec3 n = glm::normalize(glm::cross(u, v));
  m.vertices = {{o, n, {0, 0}}, {o + u, n, {1, 0}}, {o + u + v, n, {1, 1}}, {o + v, n, {0, 1}}};
  m.indices = {0, 1, 2, 0, 2, 3};
  s.meshes.push_back(m);
  s.draws.push_back({uint32_t(s.meshes.size() - 1), material, glm::mat4(1.0f)});
}

void addBox(Scene& s, glm::vec3 lo, glm::vec3 hi, uint32_t m) {
  const glm::vec3 d = hi - lo;
  addQuad(s, {lo.x, lo.y, hi.z}, {d.x, 0, 0}, {0, d.y, 0}, m);   // +Z
  addQuad(s, {hi.x, lo.y, lo.z}, {-d.x, 0, 0}, {0, d.y, 0}, m);  // -Z
  addQuad(s, {hi.x, lo.y, hi.z}, {0, 0, -d.z}, {0, d.y, 0}, m);  // +X
  addQuad(s, {lo.x, lo.y, lo.z}, {0, 0, d.z}, {0, d.y, 0}, m);   // -X
  addQuad(s, {lo.x, hi.y, hi.z}, {d.x, 0, 0}, {0, 0, -d.z}, m);  // +Y
  addQuad(s, {lo.x, lo.y, lo.z}, {d.x, 0, 0}, {0, 0, d.z}, m);   // -Y
}

void addSphere(Scene& s, glm::vec3 c, float r, uint32_t material, uint32_t slices,
               uint32_t stacks) {
  Mesh m;
  m.name = "sphere" + std::to_string(s.meshes.size());
  const float pi = 3.14159265358979f;
  for (uint32_t i = 0; i <= stacks; ++i) {
    const float th = pi * float(i) / float(stacks);  // 0 at +Y
    for (uint32_t j = 0; j <= slices; ++j) {
      const float ph = 2.0f * pi * float(j) / float(slices);
      const glm::vec3 n(std::sin(th) * std::cos(ph), std::cos(th), -std::sin(th) * std::sin(ph));
      m.vertices.push_back({c + r * n, n, {float(j) / float(slices), float(i) / float(stacks)}});
    }
  }
  for (uint32_t i = 0; i < stacks; ++i)
    for (uint32_t j = 0; j < slices; ++j) {
      const uint32_t a = i * (slices + 1) + j, b = a + slices + 1;  // b: the row below a
      m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  s.meshes.push_back(m);
  s.draws.push_back({uint32_t(s.meshes.size() - 1), material, glm::mat4(1.0f)});
}

Scene quadScene(float x0, float x1, float y0, float y1, float z, const Material& m) {
  Scene s;
  s.name = "quad";
  Mesh mesh;
  mesh.name = "quad";
  const glm::vec3 n(0, 0, 1);
  mesh.vertices = {{{x0, y0, z}, n, {0, 1}, {1, 0, 0, 1}},
                   {{x1, y0, z}, n, {1, 1}, {1, 0, 0, 1}},
                   {{x1, y1, z}, n, {1, 0}, {1, 0, 0, 1}},
                   {{x0, y1, z}, n, {0, 0}, {1, 0, 0, 1}}};
  mesh.indices = {0, 1, 2, 0, 2, 3};  // counter-clockwise seen from +Z
  s.meshes.push_back(mesh);
  s.materials.push_back(m);
  s.draws.push_back({0, 0, glm::mat4(1.0f)});
  return s;
}

VkResult submitSignalling(vk::Device& device, VkCommandBuffer cmd, const FrameSignal& signal) {
  VkCommandBufferSubmitInfo ci{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  ci.commandBuffer = cmd;
  VkSemaphoreSubmitInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  si.semaphore = signal.semaphore;
  si.value = signal.value;
  si.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  submit.commandBufferInfoCount = 1;
  submit.pCommandBufferInfos = &ci;
  submit.signalSemaphoreInfoCount = 1;
  submit.pSignalSemaphoreInfos = &si;
  return vkQueueSubmit2(device.queue(), 1, &submit, VK_NULL_HANDLE);
}

VkResult waitFor(vk::Device& device, const FrameSignal& signal, uint64_t timeoutNs) {
  VkSemaphoreWaitInfo wi{VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO};
  wi.semaphoreCount = 1;
  wi.pSemaphores = &signal.semaphore;
  wi.pValues = &signal.value;
  return vkWaitSemaphores(device.handle(), &wi, timeoutNs);
}

Light mirrorSceneSun() {
  Light sun;
  sun.type = LightType::Directional;
  sun.direction = glm::normalize(glm::vec3(-0.3f, -1.0f, -0.4f));
  sun.intensity = 2.0f;
  return sun;
}

Material diffuse(glm::vec4 color) {
  Material m;
  m.baseColorFactor = color;
  m.metallic = 0.0f;
  m.roughness = 1.0f;
  return m;
}

Material mirrorMaterial() {
  Material m;
  m.metallic = 1.0f;
  m.roughness = 0.0f;
  return m;
}

bool rayPassesBehind(const ImageData& depth, glm::vec2 from, glm::vec2 to, float thickness,
                     const std::function<bool(uint32_t, uint32_t)>& inside) {
  const float invFrom = 1.0f / depth.at(uint32_t(from.x), uint32_t(from.y), 0);
  const float invTo = 1.0f / depth.at(uint32_t(to.x), uint32_t(to.y), 0);
  for (int k = 1; k < 128; ++k) {
    const float f = float(k) / 128.0f;
    const glm::vec2 q = glm::mix(from, to, f);
    const float rayDepth = 1.0f / glm::mix(invFrom, invTo, f);
    if (inside(uint32_t(q.x), uint32_t(q.y)) &&
        rayDepth > depth.at(uint32_t(q.x), uint32_t(q.y), 0) + thickness)
      return true;
  }
  return false;
}

}  // namespace gloam::test
