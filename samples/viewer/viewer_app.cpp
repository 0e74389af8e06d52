// The viewer's frame loop: input, panel, Gloam's frame recorded into the swapchain image,
// the panel drawn over it, present; plus the scripted runs the tests use.
#include "viewer_app.h"

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "fly_camera.h"
#include "panel.h"
#include "vulkan_host.h"

namespace viewer {

using namespace gloam;
using namespace gloam::cli;

namespace {

// Where the first write into an acquired swapchain image can happen: Gloam's copy, or the
// colour attachment of its present pass.
constexpr VkPipelineStageFlags2 kAcquireStages = VK_PIPELINE_STAGE_2_COPY_BIT |
                                                 VK_PIPELINE_STAGE_2_BLIT_BIT |
                                                 VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;

void check(VkResult r, const char* call) {
  if (r < 0) throw Error(std::string(call) + " failed (VkResult " + std::to_string(int(r)) + ")");
}

void checkUi(VkResult r) {
  check(r, "ImGui Vulkan backend");
}

// ImGui's context and backends, shut down before the device goes.
struct ImGuiScope {
  ImGuiScope(GLFWwindow* window, VulkanHost& host) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini written into the working directory
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForVulkan(window, true);
    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = host.instance;
    info.PhysicalDevice = host.physical;
    info.Device = host.device;
    info.QueueFamily = host.family;
    info.Queue = host.queue;
    info.DescriptorPool = host.uiDescriptors;
    info.MinImageCount = host.minImageCount;
    info.ImageCount = uint32_t(std::max<size_t>(host.images.size(), host.minImageCount));
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = checkUi;
    ImGui_ImplVulkan_Init(&info, host.uiPass);
    host.submitOnce(
        "viewer.ui.fonts",
        [](VkCommandBuffer cmd, void*) { ImGui_ImplVulkan_CreateFontsTexture(cmd); }, nullptr);
    ImGui_ImplVulkan_DestroyFontUploadObjects();
  }
  ~ImGuiScope() {
    ImGui_ImplVulkan_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
};

// A host-visible buffer the screenshots are copied into.
struct ReadbackBuffer {
  VulkanHost& host;
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize size = 0;
  void* mapped = nullptr;
  explicit ReadbackBuffer(VulkanHost& h) : host(h) {}
  ~ReadbackBuffer() { release(); }
  void release() {
    if (memory) vkFreeMemory(host.device, memory, nullptr);
    if (buffer) vkDestroyBuffer(host.device, buffer, nullptr);
    buffer = VK_NULL_HANDLE, memory = VK_NULL_HANDLE, size = 0, mapped = nullptr;
  }
  void ensure(VkDeviceSize bytes) {
    if (size >= bytes) return;
    release();
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = bytes;
    bi.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    check(vkCreateBuffer(host.device, &bi, nullptr, &buffer), "vkCreateBuffer");
    host.name(buffer, VK_OBJECT_TYPE_BUFFER, "viewer.screenshot");
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(host.device, buffer, &req);
    VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    mai.allocationSize = req.size;
    mai.memoryTypeIndex =
        host.memoryType(req.memoryTypeBits,
                        VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    check(vkAllocateMemory(host.device, &mai, nullptr, &memory), "vkAllocateMemory");
    host.name(memory, VK_OBJECT_TYPE_DEVICE_MEMORY, "viewer.screenshot.memory");
    check(vkBindBufferMemory(host.device, buffer, memory, 0), "vkBindBufferMemory");
    check(vkMapMemory(host.device, memory, 0, VK_WHOLE_SIZE, 0, &mapped), "vkMapMemory");
    size = bytes;
  }
};

void imageBarrier(VkCommandBuffer cmd, VkImage image, VkPipelineStageFlags2 srcStage,
                  VkAccessFlags2 srcAccess, VkImageLayout from, VkPipelineStageFlags2 dstStage,
                  VkAccessFlags2 dstAccess, VkImageLayout to) {
  VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  b.srcStageMask = srcStage;
  b.srcAccessMask = srcAccess;
  b.dstStageMask = dstStage;
  b.dstAccessMask = dstAccess;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dep.imageMemoryBarrierCount = 1;
  dep.pImageMemoryBarriers = &b;
  vkCmdPipelineBarrier2(cmd, &dep);
}

float sceneSize(const Scene& scene) {
  const Bounds b = scene.bounds();
  return b.empty() ? 1.0f : glm::length(b.max - b.min);
}

class Viewer {
 public:
  Viewer(const Args& args, GLFWwindow* window, VulkanHost& host, Scene scene, Settings settings,
         View firstView)
      : args_(args),
        window_(window),
        host_(host),
        scene_(std::move(scene)),
        context_(Context::borrow(host.borrowed(), contextOptions(host))),
        renderer_(context_, settings),
        readback_(host) {
    panel_.settings = settings;
    panel_.preset = parsePreset(args.preset).value_or(Preset::Balanced);
    panel_.lights = args.scene.lights;
    goodSettings_ = settings;
    firstView_ = firstView;
    fly_.reset(pickCamera(scene_, args.scene.camera), sceneSize(scene_));
    panel_.orbitLights = args.orbitLights;
    panel_.playing = args.play;
    baseLights_ = scene_.lights;
    const Bounds b = scene_.bounds();
    orbitCentre_ = b.empty() ? glm::vec3(0.0f) : 0.5f * (b.min + b.max);
  }

  int loop();
  uint32_t gloamMessages() const { return context_->validationMessageCount(); }

 private:
  static ContextOptions contextOptions(const VulkanHost& host) {
    ContextOptions o;
    o.validation = host.validation();
    return o;  // the viewer's own messenger prints; Gloam's only counts
  }
  bool waitWhileMinimised();
  View cycledView(uint32_t frame) const {
    return View((uint32_t(firstView_) + frame) % uint32_t(View::Count));
  }
  void script(uint32_t frame);
  void shadowPanelScript(uint32_t frame);
  void handleKeys();
  void applyPanel();
  bool tryApply(const Settings& candidate);
  std::string save(const std::string& prefix);
  bool recordAndPresent(bool shot, bool shotUi);
  void moveScene(float dt);
  void writeShots();

  const Args& args_;
  GLFWwindow* window_;
  VulkanHost& host_;
  Scene scene_;
  std::shared_ptr<Context> context_;
  Renderer renderer_;
  ReadbackBuffer readback_;
  FlyCamera fly_;
  PanelState panel_;
  Settings goodSettings_;  // the last settings the plan accepted
  View firstView_ = View::Beauty;
  Stats stats_;
  bool recorded_ = false;
  bool needRecreate_ = false;
  bool hideUi_ = false;
  uint32_t recreations_ = 1;  // swapchains created (the first by run())
  uint32_t saves_ = 0;
  double lastTime_ = 0.0, cpuMs_ = 0.0, recordMs_ = 0.0;
  uint32_t slot_ = 0;  // host_.frames entry of the frame being recorded
  // Moving content: the demo's lights orbit the scene's centre; glTF animations play.
  std::vector<Light> baseLights_;
  glm::vec3 orbitCentre_{0.0f};
  float orbitAngle_ = 0.0f;
  double iconifiedAt_ = -1.0;
  bool keyDown_[GLFW_KEY_LAST + 1] = {};
};

// Waits (without spinning) while the window is iconified or its framebuffer is 0x0.
// Returns false when the window was closed meanwhile.
bool Viewer::waitWhileMinimised() {
  bool reported = false;
  for (;;) {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    const bool minimised = w == 0 || h == 0 || glfwGetWindowAttrib(window_, GLFW_ICONIFIED);
    if (!minimised) return true;
    if (!reported) {
      std::printf("gloam-viewer: minimised (%dx%d): waiting\n", w, h);
      reported = true;
    }
    glfwWaitEventsTimeout(0.05);
    if (glfwWindowShouldClose(window_)) return false;
    // The scripted test restores the window it iconified after a short while.
    if (args_.resizeTest && iconifiedAt_ >= 0.0 && glfwGetTime() - iconifiedAt_ > 0.3) {
      glfwRestoreWindow(window_);
      iconifiedAt_ = -1.0;
    }
  }
}

// --resize-test: larger, odd and smaller sizes, an iconify and restore, then the original.
void Viewer::script(uint32_t frame) {
  if (!args_.resizeTest) return;
  const int w = int(args_.width), h = int(args_.height);
  switch (frame) {
    case 2:
      glfwSetWindowSize(window_, w * 3 / 2, h * 3 / 2);
      break;
    case 4:
      glfwSetWindowSize(window_, w / 2 + 1, h / 2 + 1);
      break;
    case 6:
      std::printf("gloam-viewer: resize test: iconify\n");
      glfwIconifyWindow(window_);
      iconifiedAt_ = glfwGetTime();
      break;
    case 8:
      glfwRestoreWindow(window_);
      iconifiedAt_ = -1.0;
      glfwSetWindowSize(window_, w, h);
      break;
    default:
      return;
  }
  // Let the resize reach the window system before the next frame asks the surface.
  glfwWaitEventsTimeout(0.05);
}

// --shadow-panel-test: what the Shadows section's controls do, one change a frame, through the
// same PanelState fields and apply path as a click.
void Viewer::shadowPanelScript(uint32_t frame) {
  if (!args_.shadowPanelTest) return;
  Settings& s = panel_.settings;
  switch (frame) {
    case 1:  // "shadows on", "cascades" 2, "map size" 512
      s.shadows.enabled = true;
      s.shadows.cascades = 2;
      s.shadows.mapSize = 512;
      break;
    case 2:  // "show shadow map"
      s.view = View::ShadowMap;
      break;
    case 3:  // "show cascades"
      s.view = View::Cascades;
      break;
    default:
      return;
  }
  panel_.changed = true;
}

void Viewer::handleKeys() {
  const bool free = !ImGui::GetIO().WantCaptureKeyboard;
  auto pressed = [&](int key) {
    const bool down = glfwGetKey(window_, key) == GLFW_PRESS;
    const bool edge = down && !keyDown_[key];
    keyDown_[key] = down;
    return edge && free;
  };
  if (pressed(GLFW_KEY_F12) | pressed(GLFW_KEY_P)) panel_.saveRequested = true;
  if (pressed(GLFW_KEY_H)) hideUi_ = !hideUi_;
  if (pressed(GLFW_KEY_SPACE)) panel_.playing = !panel_.playing;
  if (pressed(GLFW_KEY_ESCAPE)) glfwSetWindowShouldClose(window_, GLFW_TRUE);
  if (pressed(GLFW_KEY_V)) {
    panel_.settings.view = View((uint32_t(panel_.settings.view) + 1) % uint32_t(View::Count));
    panel_.changed = true;
  }
  for (int i = 0; i < 9; ++i)
    if (pressed(GLFW_KEY_1 + i) && size_t(i) < std::max<size_t>(1, scene_.cameras.size()))
      panel_.cameraRequest = i;
}

// A change is applied only when the plan accepts it (say a view the mode cannot produce):
// otherwise the panel shows why and keeps the last good settings.
bool Viewer::tryApply(const Settings& candidate) {
  try {
    planFrame(scene_.features(), candidate, context_->limits());
    renderer_.setSettings(candidate);
    goodSettings_ = candidate;
    panel_.error.clear();
    return true;
  } catch (const Error& e) {
    panel_.error = e.what();
    panel_.settings = goodSettings_;
    return false;
  }
}

void Viewer::applyPanel() {
  if (panel_.lightsChanged && args_.scene.scene.empty()) {
    SceneArgs sa = args_.scene;
    sa.lights = panel_.lights;
    const Camera keep = fly_.camera();
    scene_ = loadScene(sa);
    fly_.reset(keep, sceneSize(scene_));
  }
  panel_.lightsChanged = false;
  if (panel_.cameraRequest >= 0) {
    fly_.reset(pickCamera(scene_, panel_.cameraRequest), sceneSize(scene_));
    panel_.cameraRequest = -1;
  }
  Settings s = panel_.settings;
  s.width = host_.extent.width;
  s.height = host_.extent.height;
  if (panel_.changed || s.width != goodSettings_.width || s.height != goodSettings_.height)
    tryApply(s);
  panel_.changed = false;
  if (panel_.resetHistory) renderer_.resetHistory();
  panel_.resetHistory = false;
}

// The same engine code as `gloam render`: a frame with every AOV, then writeExr/writePng.
std::string Viewer::save(const std::string& prefix) {
  Settings s = goodSettings_;
  s.aovs = AovSet::all();
  renderer_.setSettings(s);
  Frame f = renderer_.render(scene_, fly_.camera());
  renderer_.setSettings(goodSettings_);
  writeExr(prefix + ".exr", f, s.aovs);
  writePng(prefix + ".png", f.width, f.height, f.ldrRgba8);
  std::printf("gloam-viewer: saved %s.exr (all AOVs) and %s.png (%ux%u, view %s)\n", prefix.c_str(),
              prefix.c_str(), f.width, f.height, std::string(toString(s.view)).c_str());
  return prefix + ".exr + .png";
}

// The scene's motion for this frame: orbiting lights (the demo's point and spot lights turn
// about the vertical through the scene's centre, 20 degrees a second) and the glTF animation
// (played, paused or scrubbed in the panel). Gloam uploads only what moved.
void Viewer::moveScene(float dt) {
  if (baseLights_.size() != scene_.lights.size()) baseLights_ = scene_.lights;  // new scene
  if (panel_.orbitLights) {
    orbitAngle_ += dt * 0.349066f;
    const float c = std::cos(orbitAngle_), sn = std::sin(orbitAngle_);
    for (size_t i = 0; i < scene_.lights.size(); ++i) {
      const Light& base = baseLights_[i];
      if (base.type == LightType::Directional) continue;
      const glm::vec3 p = base.position - orbitCentre_;
      scene_.lights[i].position = orbitCentre_ + glm::vec3(c * p.x + sn * p.z, p.y, -sn * p.x + c * p.z);
      const glm::vec3 d = base.direction;
      scene_.lights[i].direction = glm::vec3(c * d.x + sn * d.z, d.y, -sn * d.x + c * d.z);
    }
  }
  if (scene_.animations.empty()) return;
  const float duration = scene_.animations[0].duration();
  if (panel_.playing) {
    panel_.animationTime += dt;
    if (duration > 0.0f) panel_.animationTime = std::fmod(panel_.animationTime, duration);
  }
  scene_.animate(panel_.animationTime, 0);
}

// One frame: Gloam's frame into the acquired image, optionally copied out before the panel
// (`shot`) and after it (`shotUi`), the panel, present. False when the swapchain must be
// recreated first.
bool Viewer::recordAndPresent(bool shot, bool shotUi) {
  uint32_t index = 0;
  VulkanHost::FrameSync& sync = host_.frames[slot_];
  VkResult r = vkAcquireNextImageKHR(host_.device, host_.swapchain(), UINT64_MAX, sync.acquired,
                                     VK_NULL_HANDLE, &index);
  if (r == VK_ERROR_OUT_OF_DATE_KHR) {
    needRecreate_ = true;
    return false;
  }
  check(r, "vkAcquireNextImageKHR");
  if (r == VK_SUBOPTIMAL_KHR) needRecreate_ = true;
  check(vkResetFences(host_.device, 1, &sync.fence), "vkResetFences");
  VkCommandBuffer cmd = sync.cmd;
  check(vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");

  const VkImage image = host_.images[index];
  const uint32_t w = host_.extent.width, h = host_.extent.height;
  const VkDeviceSize bytes = VkDeviceSize(w) * h * 4;
  if (shot || shotUi) readback_.ensure(2 * bytes);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {w, h, 1};

  // Gloam's frame, written into the swapchain image (copied, or drawn for BGRA order). The
  // acquire semaphore is waited for at those stages, so that is where Gloam's layout
  // transition starts.
  HostTarget t;
  t.image = image;
  t.format = host_.format;
  t.width = w;
  t.height = h;
  t.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
            VK_IMAGE_USAGE_TRANSFER_SRC_BIT;  // the swapchain's (vulkan_host.cpp)
  t.layoutBefore = VK_IMAGE_LAYOUT_UNDEFINED;
  t.stageBefore = kAcquireStages;
  t.accessBefore = VK_ACCESS_2_NONE;
  if (shot) {
    t.layoutAfter = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    t.stageAfter = VK_PIPELINE_STAGE_2_COPY_BIT;
    t.accessAfter = VK_ACCESS_2_TRANSFER_READ_BIT;
  } else {
    t.layoutAfter = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    t.stageAfter = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    t.accessAfter = VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
  }
  const double recordStart = glfwGetTime();
  const FrameSignal done = renderer_.record(cmd, scene_, fly_.camera(), t);
  recordMs_ = (glfwGetTime() - recordStart) * 1000.0;
  recorded_ = true;
  if (shot) {  // Gloam's image alone, before the panel
    host_.beginLabel(cmd, "viewer.screenshot");
    vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.buffer, 1,
                           &region);
    imageBarrier(cmd, image, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE,
                 VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                 VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                 VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    host_.endLabel(cmd);
  }

  // The panel, drawn over Gloam's image.
  host_.beginLabel(cmd, "viewer.ui");
  VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  rp.renderPass = host_.uiPass;
  rp.framebuffer = host_.framebuffers[index];
  rp.renderArea = {{0, 0}, host_.extent};
  vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
  if (!hideUi_) ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
  vkCmdEndRenderPass(cmd);
  host_.endLabel(cmd);

  if (shotUi) {
    host_.beginLabel(cmd, "viewer.screenshot_ui");
    imageBarrier(cmd, image, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                 VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                 VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    region.bufferOffset = bytes;
    vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.buffer, 1,
                           &region);
    imageBarrier(cmd, image, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE,
                 VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                 VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
    host_.endLabel(cmd);
  } else {
    imageBarrier(cmd, image, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                 VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
  }
  if (shot || shotUi) {
    VkBufferMemoryBarrier2 toHost{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
    toHost.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    toHost.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
    toHost.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
    toHost.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
    toHost.srcQueueFamilyIndex = toHost.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    toHost.buffer = readback_.buffer;
    toHost.size = VK_WHOLE_SIZE;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.bufferMemoryBarrierCount = 1;
    dep.pBufferMemoryBarriers = &toHost;
    vkCmdPipelineBarrier2(cmd, &dep);
  }
  check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");

  VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  wait.semaphore = sync.acquired;
  wait.stageMask = kAcquireStages;
  // The swapchain's semaphore, and Gloam's timeline: the frame it recorded is complete.
  VkSemaphoreSubmitInfo signal[2] = {{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO},
                                     {VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO}};
  signal[0].semaphore = host_.rendered[index];
  signal[0].stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  signal[1].semaphore = done.semaphore;
  signal[1].value = done.value;
  signal[1].stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cbi.commandBuffer = cmd;
  VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  submit.waitSemaphoreInfoCount = 1;
  submit.pWaitSemaphoreInfos = &wait;
  submit.commandBufferInfoCount = 1;
  submit.pCommandBufferInfos = &cbi;
  submit.signalSemaphoreInfoCount = 2;
  submit.pSignalSemaphoreInfos = signal;
  check(vkQueueSubmit2(host_.queue, 1, &submit, sync.fence), "vkQueueSubmit2");
  slot_ = (slot_ + 1) % VulkanHost::kFramesInFlight;

  VkSwapchainKHR swapchain = host_.swapchain();
  VkPresentInfoKHR present{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  present.waitSemaphoreCount = 1;
  present.pWaitSemaphores = &host_.rendered[index];
  present.swapchainCount = 1;
  present.pSwapchains = &swapchain;
  present.pImageIndices = &index;
  r = vkQueuePresentKHR(host_.queue, &present);
  if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR)
    needRecreate_ = true;
  else
    check(r, "vkQueuePresentKHR");
  return true;
}

// The screenshots of the frame just submitted: BGRA swapchain bytes to RGBA PNGs.
void Viewer::writeShots() {
  host_.waitFrames();
  const uint32_t w = host_.extent.width, h = host_.extent.height;
  const size_t bytes = size_t(w) * h * 4;
  const bool bgra = host_.format == VK_FORMAT_B8G8R8A8_UNORM;
  auto write = [&](const std::string& path, size_t offset) {
    const uint8_t* src = static_cast<const uint8_t*>(readback_.mapped) + offset;
    std::vector<uint8_t> rgba(src, src + bytes);
    for (size_t i = 0; i < rgba.size(); i += 4) {
      if (bgra) std::swap(rgba[i], rgba[i + 2]);
      rgba[i + 3] = 255;
    }
    writePng(path, w, h, rgba);
    std::printf("gloam-viewer: screenshot %s (%ux%u)\n", path.c_str(), w, h);
  };
  if (!args_.screenshot.empty()) write(args_.screenshot, 0);
  if (!args_.screenshotUi.empty()) write(args_.screenshotUi, bytes);
}

int Viewer::loop() {
  hideUi_ = args_.hideUi;
  uint32_t frames = args_.frames;
  if (frames == 0 && args_.resizeTest) frames = 12;  // the script needs a few frames
  if (frames == 0 && args_.shadowPanelTest) frames = 4;
  uint32_t frame = 0;
  lastTime_ = glfwGetTime();
  while (!glfwWindowShouldClose(window_) && (frames == 0 || frame < frames)) {
    glfwPollEvents();
    script(frame);
    if (!waitWhileMinimised()) break;
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    if (needRecreate_ || !host_.hasSwapchain() || uint32_t(fw) != host_.extent.width ||
        uint32_t(fh) != host_.extent.height) {
      if (!host_.recreateSwapchain()) continue;  // 0x0 meanwhile: wait again
      ImGui_ImplVulkan_SetMinImageCount(host_.minImageCount);
      needRecreate_ = false;
      ++recreations_;
      std::printf("gloam-viewer: swapchain recreated at %ux%u\n", host_.extent.width,
                  host_.extent.height);
    }
    // Two frames in flight: only the frame that used this slot two frames ago must be done
    // (it is, or this waits); the previous one may still run while this one is recorded.
    // lastStats() is the newest completed frame's, without waiting.
    const VkFence fence = host_.frames[slot_].fence;
    check(vkWaitForFences(host_.device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    if (recorded_) stats_ = renderer_.lastStats();
    if (panel_.saveRequested) {
      host_.waitFrames();  // render() uses a frame slot too
      char name[32];
      std::snprintf(name, sizeof name, "-%04u", ++saves_);
      panel_.lastSaved = save(args_.savePrefix + name);
      panel_.saveRequested = false;
    }

    const double now = glfwGetTime();
    cpuMs_ = (now - lastTime_) * 1000.0;
    const float dt = float(std::min(now - lastTime_, 0.1));
    lastTime_ = now;
    if (args_.cycleViews) {  // from the --view it started in, one view per frame
      panel_.settings.view = cycledView(frame);
      panel_.changed = true;
    }
    shadowPanelScript(frame);
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    handleKeys();
    const ImGuiIO& io = ImGui::GetIO();
    fly_.update(window_, dt, !io.WantCaptureKeyboard, !io.WantCaptureMouse);
    moveScene(dt);
    if (!hideUi_)
      drawPanel(panel_, {scene_, args_.scene.scene.empty(), stats_, context_->deviceName(),
                         host_.extent.width, host_.extent.height, cpuMs_, recordMs_,
                         fly_.speed()});
    ImGui::Render();
    applyPanel();
    if (args_.cycleViews) {
      if (goodSettings_.view != cycledView(frame))
        std::printf("gloam-viewer: frame %u: view %s unavailable: %s\n", frame,
                    std::string(toString(cycledView(frame))).c_str(), panel_.error.c_str());
      else
        std::printf("gloam-viewer: frame %u: view %s\n", frame,
                    std::string(toString(goodSettings_.view)).c_str());
    }

    const bool last = frames != 0 && frame + 1 == frames;
    const bool shot = last && !args_.screenshot.empty();
    const bool shotUi = last && !args_.screenshotUi.empty();
    if ((shot || shotUi) && !host_.transferSrc)
      throw Error("this surface's images cannot be copied: no screenshot possible");
    if (!recordAndPresent(shot, shotUi)) continue;  // out of date: recreate, same frame again
    if (args_.shadowPanelTest) {
      const FramePlan& plan = renderer_.plan();
      std::printf(
          "gloam-viewer: frame %u: shadows %s, view %s, %u shadow maps of %u, %u "
          "cascades\n",
          frame, goodSettings_.shadows.enabled ? "on" : "off",
          std::string(toString(goodSettings_.view)).c_str(), plan.shadowMaps,
          goodSettings_.shadows.mapSize, plan.shadowCascades);
    }
    if (shot || shotUi) writeShots();
    ++frame;
  }
  host_.waitFrames();
  if (recorded_) {
    stats_ = renderer_.lastStats();
    if (panel_.orbitLights)
      std::printf("gloam-viewer: lights orbited %.1f degrees\n", orbitAngle_ * 57.29578f);
    if (!scene_.animations.empty())
      std::printf("gloam-viewer: animation '%s' at t = %.2f s of %.2f (%s)\n",
                  scene_.animations[0].name.c_str(), panel_.animationTime,
                  scene_.animations[0].duration(), panel_.playing ? "playing" : "paused");
    std::printf("gloam-viewer: %u frames, last %ux%u: %.2f ms GPU (", frame, host_.extent.width,
                host_.extent.height, stats_.frameMs);
    for (size_t i = 0; i < stats_.passes.size(); ++i)
      std::printf("%s%s %.2f", i ? ", " : "", stats_.passes[i].name.c_str(), stats_.passes[i].ms);
    std::printf("), %u swapchain(s)\n", recreations_);
  }
  if (!args_.saveLast.empty()) save(args_.saveLast);
  return 0;
}

}  // namespace

int run(const Args& a) {
  // Everything that can be wrong with the input fails before a window opens.
  Settings settings = makeSettings(a.width, a.height, a.preset, a.hdr32, a.lighting);
  settings.mode = parseMode(a.mode);
  settings.view = parseViewName(a.view);
  // --cycle-views starts at --view but skips views the scene cannot show; without it, an
  // unavailable --view is an error before the window opens.
  const View firstView = settings.view;
  if (a.cycleViews) settings.view = View::Beauty;
  for (const std::string* path : {&a.screenshot, &a.screenshotUi})
    if (!path->empty()) checkWritable(*path, "--screenshot");
  if (!a.saveLast.empty()) checkWritable(a.saveLast + ".exr", "--save-last");
  Scene scene = loadScene(a.scene);
  pickCamera(scene, a.scene.camera);
  scaleToScene(settings, scene, a.lighting);  // as gloam render does
  // A window is at most 16384 px a side here (no display makes larger ones); the device's own
  // limits are checked again once it exists.
  validate(settings, 16384);
  planFrame(scene.features(), settings, anyDeviceLimits());

  glfwSetErrorCallback([](int code, const char* text) {
    std::fprintf(stderr, "gloam-viewer: GLFW %d: %s\n", code, text);
  });
  if (!glfwInit())
    throw Error(
        "GLFW could not open the display (no X server? run under xvfb-run, or set DISPLAY)");
  struct GlfwScope {
    ~GlfwScope() { glfwTerminate(); }
  } glfwScope;
  if (!glfwVulkanSupported()) throw Error("GLFW found no Vulkan loader or window-system support");
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  GLFWwindow* window =
      glfwCreateWindow(int(a.width), int(a.height), "gloam-viewer", nullptr, nullptr);
  if (!window)
    throw Error("could not create a " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                " window");
  struct WindowScope {
    GLFWwindow* w;
    ~WindowScope() { glfwDestroyWindow(w); }
  } windowScope{window};

  const char* env = std::getenv("GLOAM_VALIDATION");
  const bool validation = env && *env && std::strcmp(env, "0") != 0;
  uint32_t hostMessages = 0, gloamMessages = 0;
  int rc = 0;
  {
    VulkanHost host(window, validation);
    while (!host.recreateSwapchain()) {  // a window that starts minimised: wait for it
      glfwWaitEventsTimeout(0.1);
      if (glfwWindowShouldClose(window)) return 0;
    }
    {
      ImGuiScope ui(window, host);
      Viewer viewer(a, window, host, std::move(scene), settings, firstView);
      rc = viewer.loop();
      gloamMessages = viewer.gloamMessages();
    }  // Gloam's renderer and context, then ImGui, go before the device
  }
  hostMessages = VulkanHost::validationMessages();  // including the teardown's
  if (hostMessages + gloamMessages > 0) {
    std::fprintf(
        stderr,
        "gloam-viewer: %u validation message(s) (viewer messenger), %u (Gloam's); failing\n",
        hostMessages, gloamMessages);
    return 3;
  }
  return rc;
}

}  // namespace viewer
