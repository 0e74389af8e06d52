// Renderer: plans a frame, declares it as a frame graph (frame/frame_builder.cpp, the one
// place that orders passes), lets the graph executor realize and record it, then submits
// and reads it back (render) or leaves it in the host's command buffer (record).
#include "gloam/renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <optional>

#include <glm/gtc/packing.hpp>

#include "frame/frame_builder.h"
#include "frame/frame_decode.h"
#include "frame/host_target.h"
#include "frame/lights.h"
#include "frame/probe.h"
#include "frame/shadows.h"
#include "gloam/error.hpp"
#include "graph/executor.h"
#include "passes/gbuffer_pass.h"
#include "passes/ssao_pass.h"
#include "passes/temporal_pass.h"
#include "passes/translucent_pass.h"
#include "scene/gpu_scene.h"
#include "shared/depth.h"
#include "shared/gpu_types.h"
#include "shared/probe.h"
#include "vk/check.h"
#include "vk/device.h"
#include "vk/timestamps.h"

namespace gloam {

namespace {

glm::vec3 vec3Of(const float (&v)[3]) {
  return {v[0], v[1], v[2]};
}

void checkCamera(const Camera& camera) {
  if (camera.orthographic) {
    if (!(camera.zNear >= 0.0f) || !(camera.zFar > camera.zNear) || !(camera.ymag > 0.0f))
      throw Error("camera '" + camera.name +
                  "': an orthographic camera needs 0 <= zNear < zFar and ymag > 0");
    return;
  }
  if (!(camera.zNear > 0.0f) || !(camera.yfov > 0.0f && camera.yfov < 3.14159f))
    throw Error("camera '" + camera.name + "': zNear must be > 0 and yfov in (0, pi)");
  if (camera.zFar > 0.0f && camera.zFar <= camera.zNear)
    throw Error("camera '" + camera.name + "': zFar must exceed zNear (or be 0 for infinite)");
}

constexpr uint32_t kTimingScopes = 48;

}  // namespace

struct Renderer::Impl {
  // What the host writes for one frame and a frame in flight still reads. A slot is reused
  // only after the frame recorded into it has completed.
  // What a frame's graph is built from: while it stays the same, a slot's graph is reused
  // (the per-frame data the passes read, camera, lights and draw order, lives in buffers).
  struct FrameKey {
    Settings settings;
    SceneFeatures features;
    uint64_t geometry = 0;
    uint32_t directionalLights = 0, lights = 0;
    float zNear = 0, zFar = 0;
    bool ortho = false;  // the camera's projection (the debug view's depth linearization)
    uint64_t probe = 0;  // the SSR probe image bound (vk::Image::uid), 0: the placeholder
    VkBuffer lightsBuffer = VK_NULL_HANDLE, drawLightsBuffer = VK_NULL_HANDLE;
    uint64_t sceneUpload = 0;  // GpuScene::uploadId: which upload the imports name
    bool dynamic = false;      // the scene-update pass is declared
    VkBuffer uploadBuffer = VK_NULL_HANDLE;
    bool hostTarget = false;
    HostTarget target;
    HostWrite how = HostWrite::Copy;
    VkImageView view = VK_NULL_HANDLE;
    bool operator==(const FrameKey& o) const {
      const HostTarget &a = target, &b = o.target;
      return settings == o.settings && features == o.features && geometry == o.geometry &&
             directionalLights == o.directionalLights && lights == o.lights && zNear == o.zNear &&
             zFar == o.zFar && ortho == o.ortho && probe == o.probe &&
             lightsBuffer == o.lightsBuffer &&
             sceneUpload == o.sceneUpload && dynamic == o.dynamic &&
             uploadBuffer == o.uploadBuffer &&
             drawLightsBuffer == o.drawLightsBuffer && hostTarget == o.hostTarget &&
             how == o.how && view == o.view &&
             (!hostTarget || (a.image == b.image && a.format == b.format && a.width == b.width &&
                              a.height == b.height && a.usage == b.usage && a.layoutBefore == b.layoutBefore &&
                              a.layoutAfter == b.layoutAfter && a.stageBefore == b.stageBefore &&
                              a.accessBefore == b.accessBefore && a.stageAfter == b.stageAfter &&
                              a.accessAfter == b.accessAfter));
    }
  };

  // What a host-visible slot buffer holds, so that unchanged data is not written again.
  struct Shadow {
    VkBuffer buffer = VK_NULL_HANDLE;
    std::vector<uint8_t> bytes;
  };

  struct Slot {
    VkCommandBuffer cmd = VK_NULL_HANDLE;  // render()'s own command buffer
    vk::Buffer camera, lights, drawLights, readback;
    Shadow cameraShadow, lightsShadow, drawLightsShadow;
    // The world step's staged scene changes and the ring they are copied from.
    GpuScene::Updates updates;
    vk::Buffer upload;
    uint64_t bytesUploaded = 0;  // host bytes written for the frame being prepared
    // The frame graph last built for this slot, what it was built from and produced.
    std::unique_ptr<graph::FrameGraph> graph;
    FrameKey key;
    FrameOutputs outputs;
    ReadbackLayout readbackLayout;
    std::unique_ptr<vk::Timestamps> timestamps;
    uint64_t serial = 0;    // the frame recorded into this slot (0: none yet)
    bool harvested = true;  // its timings were read into `completed`
    Stats info;             // what that frame planned and allocated (timings come later)
  };

  std::shared_ptr<Context> context;
  vk::Device& device;
  Settings settings;
  DeviceLimits limits;
  FramePlan plan;
  vk::RetireQueue retire;
  graph::PersistentStore store;
  graph::Executor executor;
  HostViews hostViews;
  VkSemaphore timeline = VK_NULL_HANDLE;
  uint64_t serial = 0;  // the newest recorded frame
  std::vector<Slot> slots;
  uint32_t current = 0;
  Stats completed;  // the newest completed frame's stats (lastStats)
  uint64_t completedFrame = 0;

  vk::Image aoWhite, noise, unusedDiffuse, unusedHits, unusedVelocity, unusedShadow;

  // The SSR probe fallback (SsrSettings::fallback = Probe): rendered once, when a frame first
  // plans it, and again only when what it shows changes (the scene's geometry, the probe's
  // place or size, the ambient); `unusedProbe` is bound in its place otherwise.
  // The placement, not the place it resolves to: a camera or centre probe is not rendered
  // again when the camera or a draw moves.
  struct ProbeKey {
    uint64_t geometry = 0;  // GpuScene::uploadId: a new or restructured scene
    ProbeAt placement = ProbeAt::Camera;
    glm::vec3 named{0.0f};  // SsrSettings::probePosition, for ProbeAt::Position only
    uint32_t size = 0;
    Settings settings;  // probeSettings() of the frame that rendered it
    bool operator==(const ProbeKey&) const = default;
  };
  vk::Image probe, unusedProbe;
  std::optional<ProbeKey> probeKey;
  ProbeParams probeParams;  // GpuSsrPush::probe*
  double probeMs = 0.0;         // GPU time of its six renders

  // Temporal reuse (docs/temporal.md): the previous frame's camera, and whether the history
  // images hold that frame (recorded with temporal passes, these settings, no reset since).
  struct PrevCamera {
    glm::mat4 view{1.0f}, viewProj{1.0f};
    glm::vec4 depthParams{0.0f};  // GpuCamera::depthParams
    glm::vec3 position{0.0f}, forward{0.0f, 0.0f, -1.0f};
    bool ortho = false;
  };
  std::optional<PrevCamera> prevCamera;
  bool historyValid = false;
  bool resetRequested = false;
  Settings historySettings;
  uint64_t historyGeometry = 0;  // Scene::geometryId of the frame the history holds
  uint64_t temporalIndex = 0;    // the sampling sequence's frame index k
  std::shared_ptr<GpuScene> scene;  // shared with the context's other views (Context::gpuScene)
  // This view's identity for the scene's world steps (GpuScene::step).
  std::shared_ptr<const void> viewToken = std::make_shared<int>(0);
  PackedLights packed;
  ShadowSetup shadows;  // this frame's maps (read when the frame is recorded)
  std::vector<TranslucentPass::DrawOrder> translucentOrder;
  float cameraNear = 0.05f, cameraFar = 0.0f;  // this frame's camera planes (debug views)

  Impl(std::shared_ptr<Context> ctx, const Settings& s, const RendererOptions& options)
      : context(std::move(ctx)),
        device(context->device()),
        settings(s),
        limits(context->limits()),
        store(device, retire),
        executor(device, retire),
        hostViews(device) {
    validate(settings, limits.maxImageDimension2D);
    if (options.maxTexelBufferElements > 0)
      limits.maxTexelBufferElements =
          std::min(limits.maxTexelBufferElements, options.maxTexelBufferElements);
    if (options.framesInFlight < 1 || options.framesInFlight > 8)
      throw Error("RendererOptions::framesInFlight " + std::to_string(options.framesInFlight) +
                  " is out of range (1..8)");
    VkSemaphoreTypeCreateInfo type{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO};
    type.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    si.pNext = &type;
    vk::check(vkCreateSemaphore(device.handle(), &si, nullptr, &timeline), "vkCreateSemaphore",
              "renderer.timeline");
    device.name(timeline, VK_OBJECT_TYPE_SEMAPHORE, "renderer.timeline");
    slots.resize(options.framesInFlight);
    for (uint32_t i = 0; i < slots.size(); ++i) {
      const std::string n = "frame.slot" + std::to_string(i);
      slots[i].camera = vk::Buffer(device, n + ".camera", sizeof(shared::GpuCamera),
                                   VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, vk::MemoryUsage::Upload);
      slots[i].timestamps = std::make_unique<vk::Timestamps>(device, kTimingScopes);
    }
    createConstantImages();
  }

  ~Impl() {
    for (Slot& s : slots) device.freeCommandBuffer(s.cmd);
    if (timeline) vkDestroySemaphore(device.handle(), timeline, nullptr);
  }

  uint64_t completedSerial() const {
    uint64_t v = 0;
    vk::check(vkGetSemaphoreCounterValue(device.handle(), timeline, &v),
              "vkGetSemaphoreCounterValue", "renderer.timeline");
    return v;
  }

  // Waits (at most `timeoutNs`) for the timeline to reach `value`.
  void waitFor(uint64_t value, uint64_t timeoutNs) const {
    VkSemaphoreWaitInfo wi{VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO};
    wi.semaphoreCount = 1;
    wi.pSemaphores = &timeline;
    wi.pValues = &value;
    (void)vkWaitSemaphores(device.handle(), &wi, timeoutNs);
  }

  // Waits for every frame this renderer recorded (bounded: a host that never signals a
  // frame's FrameSignal cannot hang its own teardown), then destroys what was retired.
  void waitIdle() {
    if (serial > 0) waitFor(serial, 5'000'000'000ull);
    retire.clear();
  }

  // Images that never change: the AO input when SSAO is off (1), the noise tile, and the
  // 1x1 images bound where a shader's optional output is not written.
  void createConstantImages() {
    const VkImageUsageFlags fill = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    aoWhite = vk::Image(device, {"frame.ao_white", VK_FORMAT_R8_UNORM, 1, 1, 1, fill});
    noise = vk::Image(device, {"ssao.noise_tile", VK_FORMAT_R8G8B8A8_UNORM, GLOAM_SSAO_NOISE_SIZE,
                               GLOAM_SSAO_NOISE_SIZE, 1, fill});
    unusedDiffuse = vk::Image(device, {"shading.unused_diffuse", VK_FORMAT_R16G16B16A16_SFLOAT, 1,
                                       1, 1, VK_IMAGE_USAGE_STORAGE_BIT});
    unusedHits = vk::Image(device, {"ssr.unused_hits", VK_FORMAT_R32G32B32A32_SFLOAT, 1, 1, 1,
                                    VK_IMAGE_USAGE_STORAGE_BIT});
    unusedShadow = vk::Image(device, {"shading.unused_shadow", VK_FORMAT_R16_SFLOAT, 1, 1, 1,
                                      VK_IMAGE_USAGE_STORAGE_BIT});
    unusedVelocity = vk::Image(device, {"temporal.unused_velocity", TemporalPass::kVelocityFormat,
                                        1, 1, 1, VK_IMAGE_USAGE_SAMPLED_BIT});
    unusedProbe = vk::Image(device, {"ssr.unused_probe", VK_FORMAT_R16G16B16A16_SFLOAT, 1, 1, 1,
                                     fill, 2});
    const std::array<uint8_t, 64> tile = SsaoPass::noiseTile();
    vk::Buffer staging(device, "ssao.noise_tile.staging", tile.size(),
                       VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUsage::Upload);
    std::memcpy(staging.mapped(), tile.data(), tile.size());
    staging.flush();
    device.submitAndWait(
        [&](VkCommandBuffer cmd) {
          vk::BarrierBatch b;
          aoWhite.use(b, vk::Use::TransferDst);
          noise.use(b, vk::Use::TransferDst);
          unusedProbe.use(b, vk::Use::TransferDst);
          b.flush(cmd);
          const VkClearColorValue one{{1.0f, 1.0f, 1.0f, 1.0f}}, zero{{0.0f, 0.0f, 0.0f, 0.0f}};
          const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
          vkCmdClearColorImage(cmd, aoWhite.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &one, 1,
                               &range);
          const VkImageSubresourceRange both{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 2};
          vkCmdClearColorImage(cmd, unusedProbe.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                               &zero, 1, &both);
          VkBufferImageCopy region{};
          region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
          region.imageExtent = {GLOAM_SSAO_NOISE_SIZE, GLOAM_SSAO_NOISE_SIZE, 1};
          vkCmdCopyBufferToImage(cmd, staging.handle(), noise.handle(),
                                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
        },
        "constant images");
  }

  // Host-visible per-slot buffers grow when a frame needs more; a slot's buffer is replaced
  // only after its frame completed, so nothing the GPU reads is freed.
  void ensure(vk::Buffer& buffer, const std::string& name, VkDeviceSize bytes,
              VkBufferUsageFlags usage, vk::MemoryUsage memory) {
    if (!buffer || buffer.size() < bytes) buffer = vk::Buffer(device, name, bytes, usage, memory);
  }

  // Writes `bytes` into a slot's mapped buffer unless it already holds them (what it was
  // last written with, while it is the same buffer); counts what it wrote.
  void write(Slot& slot, vk::Buffer& buffer, Shadow& shadow, const void* data, size_t bytes) {
    const uint8_t* p = static_cast<const uint8_t*>(data);
    if (shadow.buffer == buffer.handle() && shadow.bytes.size() == bytes &&
        (bytes == 0 || std::memcmp(shadow.bytes.data(), p, bytes) == 0))
      return;
    if (bytes) std::memcpy(buffer.mapped(), p, bytes);
    buffer.flush();
    shadow.buffer = buffer.handle();
    shadow.bytes.assign(p, p + bytes);
    slot.bytesUploaded += bytes;
  }

  // The drawn (opaque and masked) draws' world boxes, from the GPU scene's per-draw bounds
  // (kept current by the world step), into `drawnBoxes` (reused: no allocation once it has
  // grown), and their union: the shadow casters and receivers (planShadows).
  std::vector<Bounds> drawnBoxes;
  Bounds collectDrawnBoxes() {
    drawnBoxes.clear();
    Bounds all;
    for (const GpuScene::DrawRange& d : scene->draws) {
      if (d.alphaMode == AlphaMode::Blend) continue;
      Bounds b;
      b.extend(d.boundsMin);
      b.extend(d.boundsMax);
      drawnBoxes.push_back(b);
      all.extend(d.boundsMin);
      all.extend(d.boundsMax);
    }
    return all;
  }

  void uploadLights(Slot& slot, const Scene& sc, const Camera& camera) {
    packed = packLights(sc.lights, settings.lightCutoff);
    // Without shadow maps planShadows only clears the lights' map slots: no boxes needed.
    const Bounds drawn = plan.shadowMaps > 0 ? collectDrawnBoxes() : Bounds{};
    // Guard band: the cascades fit the widened view that is rendered, band included.
    Camera shadowView = camera;
    const float iw = float(plan.width(settings)), ih = float(plan.height(settings));
    if (plan.guardBand > 0) {
      const float grow = ih / float(settings.height);
      shadowView.yfov = 2.0f * std::atan(std::tan(0.5f * camera.yfov) * grow);
      shadowView.ymag = camera.ymag * grow;
    }
    shadows = planShadows(packed, sc.lights, shadowView, iw / ih, drawn, settings.shadows, plan,
                          &drawnBoxes);
    const size_t bytes = std::max<size_t>(1, packed.lights.size()) * sizeof(shared::GpuLight);
    ensure(slot.lights, "frame.lights", bytes,
           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
           vk::MemoryUsage::Upload);
    write(slot, slot.lights, slot.lightsShadow, packed.lights.data(),
          packed.lights.size() * sizeof(shared::GpuLight));
  }

  // The scene on the GPU, shared with the context's other views: uploaded when first seen or
  // when its structure changed, then one world step (GpuScene::step) staged into the slot's
  // upload ring.
  void updateScene(Slot& slot, const Scene& sc) {
    if (!scene || !scene->matches(sc) || scene->textureSettings() != settings.textures) {
      bool uploaded = false;
      std::shared_ptr<GpuScene> next = context->gpuScene(sc, &uploaded, settings.textures);
      if (scene) retire.retireShared(serial, std::move(scene));
      scene = std::move(next);
      if (uploaded) slot.bytesUploaded += scene->uploadBytes();
    }
    slot.updates.clear();
    scene->step(sc, slot.updates, viewToken);
    if (!scene->dynamic()) return;
    const size_t bytes = slot.updates.data.size();
    ensure(slot.upload, "frame.scene_upload", std::max<size_t>(bytes, 256),
           VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUsage::Upload);
    if (bytes) {
      std::memcpy(slot.upload.mapped(), slot.updates.data.data(), bytes);
      slot.upload.flush();
      slot.bytesUploaded += bytes;
    }
  }

  // The translucent draws' order and light lists, from this frame's camera and lights.
  void planTranslucency(Slot& slot, const Camera& camera) {
    translucentOrder.clear();
    std::vector<uint32_t> list;
    if (plan.has(PassId::Translucent))
      translucentOrder = TranslucentPass::order(*scene, packed, camera,
                                                settings.translucentLights, list);
    const size_t bytes = std::max<size_t>(1, list.size()) * sizeof(uint32_t);
    ensure(slot.drawLights, "translucent.draw_lights", bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
           vk::MemoryUsage::Upload);
    write(slot, slot.drawLights, slot.drawLightsShadow, list.data(), list.size() * 4);
  }

  // A camera cut: the projection changed kind, or the camera moved more than a quarter of the
  // scene's size or turned more than 45 degrees in one frame. Reprojection would find some
  // history there, but of a view that has nothing to do with this one.
  bool cameraCut(const Camera& camera, float sceneSize) const {
    if (!prevCamera) return true;
    const PrevCamera& p = *prevCamera;
    const glm::vec3 forward = -glm::vec3(camera.world[2]);
    const float len = glm::length(forward);
    if (p.ortho != camera.orthographic || !(len > 0.0f)) return true;
    if (glm::dot(forward / len, p.forward) < std::cos(glm::radians(45.0f))) return true;
    const float moved = glm::length(camera.position() - p.position);
    return sceneSize > 0.0f && moved > 0.25f * sceneSize;
  }

  // The temporal state of this frame: whether history may be read, and the sequence index.
  // History is valid when the previous frame wrote it with these settings and this scene, no
  // reset was asked for, and the camera did not cut.
  bool temporalFrame(const Scene& sc, const Camera& camera, const SceneFeatures& features) {
    const bool temporal = plan.has(PassId::History);
    const bool valid = temporal && historyValid && !resetRequested &&
                       historySettings == settings && historyGeometry == sc.geometryId() &&
                       !cameraCut(camera, features.size);
    historyValid = temporal;
    historySettings = settings;
    historyGeometry = sc.geometryId();
    resetRequested = false;
    temporalIndex = temporal ? (valid ? temporalIndex + 1 : 0) : 0;
    return valid;
  }

  void updateCamera(Slot& slot, const Camera& camera, bool historyReadable) {
    cameraNear = camera.zNear;
    cameraFar = camera.zFar;
    shared::GpuCamera c{};
    const float aspect = float(settings.width) / float(settings.height);
    c.view = camera.view();
    c.proj = camera.projection(aspect);
    // Guard band: the projection widened so the view is the exact centre of the enlarged
    // image. Scaling the rows of x and y (every column, the off-axis terms included) by
    // W / (W + 2M) and H / (H + 2M) keeps a pixel offset a pixel offset: view pixel p lands
    // on internal pixel p + M.
    if (plan.guardBand > 0) {
      glm::mat4 widen(1.0f);
      widen[0][0] = float(settings.width) / float(plan.width(settings));
      widen[1][1] = float(settings.height) / float(plan.height(settings));
      c.proj = widen * c.proj;
    }
    c.viewProj = c.proj * c.view;
    // Temporal: the previous camera (this one when there is no usable history), the sequence.
    const bool temporal = plan.has(PassId::History);
    c.prevView = historyReadable ? prevCamera->view : c.view;
    c.prevViewProj = historyReadable ? prevCamera->viewProj : c.viewProj;
    c.depthParams = glm::vec4(camera.zNear, camera.zFar, camera.orthographic ? 1.0f : 0.0f, 0.0f);
    c.prevDepthParams = historyReadable ? prevCamera->depthParams : c.depthParams;
    const uint32_t k = temporal ? uint32_t(temporalIndex % 65536) : 0u;
    const uint32_t advances = (plan.has(PassId::AoTemporal) ? 1u : 0u) |
                              (plan.has(PassId::SsrTemporal) ? 2u : 0u);
    c.frame = glm::uvec4(k, historyReadable ? 1u : 0u, k ? advances : 0u, 0u);
    double unused = 0;
    c.sequence = glm::vec4(float(std::modf(k * GLOAM_TEMPORAL_A1, &unused)),
                           float(std::modf(k * GLOAM_TEMPORAL_A2, &unused)), 0.0f, 0.0f);
    PrevCamera next;
    next.view = c.view;
    next.viewProj = c.viewProj;
    next.depthParams = c.depthParams;
    next.position = camera.position();
    const glm::vec3 forward = -glm::vec3(camera.world[2]);
    next.forward = glm::length(forward) > 0.0f ? glm::normalize(forward) : glm::vec3(0, 0, -1);
    next.ortho = camera.orthographic;
    prevCamera = next;
    c.invViewProj = glm::inverse(c.viewProj);
    c.position = glm::vec4(camera.position(), 1.0f);
    const uint32_t iw = plan.width(settings), ih = plan.height(settings);  // the internal extent
    c.viewport = glm::vec4(iw, ih, 1.0f / iw, 1.0f / ih);
    c.ambientSky = glm::vec4(vec3Of(settings.ambientSky), 0.0f);
    c.ambientGround = glm::vec4(vec3Of(settings.ambientGround), 0.0f);
    c.lightCounts = glm::uvec4(packed.directionalCount, uint32_t(packed.lights.size()), 0, 0);
    const ShadowSettings& sh = settings.shadows;
    c.shadowParams = glm::vec4(sh.normalBias, sh.slopeBias, float(sh.pcf), 0.0f);
    // At most ShadowSettings::localLights, which validation keeps within the camera's slots: a
    // light left out here would be skipped by the tile lists and never added (shading.comp).
    const uint32_t shadowedLocal = uint32_t(shadows.packedLocal.size());
    if (shadowedLocal > GLOAM_MAX_SHADOWED_LOCAL)
      throw Error("internal: " + std::to_string(shadowedLocal) + " spot/point lights with maps, " +
                  "more than GpuCamera::shadowedLocal holds");
    c.shadowCounts = glm::uvec4(shadows.count, shadowedLocal, 0, 0);
    for (uint32_t i = 0; i < shadowedLocal; ++i) c.shadowedLocal[i] = shadows.packedLocal[i];
    c.contactParams = glm::vec4(sh.contactLength, sh.contactThickness, 0.0f, 0.0f);
    for (uint32_t i = 0; i < shadows.count; ++i) c.shadowMaps[i] = shadows.maps[i];
    // Only the maps in use: no shader reads past them (a light names maps below the count).
    write(slot, slot.camera, slot.cameraShadow, &c,
          offsetof(shared::GpuCamera, shadowMaps) + shadows.count * sizeof(shared::GpuShadowMap));
  }

  FrameImports imports(graph::FrameGraph& g, Slot& slot, uint64_t frame) {
    FrameImports in;
    in.camera = g.importBuffer(slot.camera);
    in.lights = g.importBuffer(slot.lights);
    in.drawLights = g.importBuffer(slot.drawLights);
    in.scene = {g.importBuffer(scene->vertices), g.importBuffer(scene->indices),
                g.importBuffer(scene->materials), g.importBuffer(scene->instances), scene.get()};
    if (scene->dynamic()) {
      in.upload = g.importBuffer(slot.upload);
      in.updates = &slot.updates;
    }
    in.noise = g.importImage(noise);
    in.aoWhite = g.importImage(aoWhite);
    in.unusedDiffuse = g.importImage(unusedDiffuse);
    in.unusedHits = g.importImage(unusedHits);
    in.unusedShadow = g.importImage(unusedShadow);
    in.probe = g.importImage(usesProbe() ? probe : unusedProbe);
    if (plan.has(PassId::History)) {
      // Persistent: the history survives frames and is shared by every slot (the GPU runs the
      // frames in order, so frame k+1 reads what frame k stored). The internal extent: with a
      // guard band the band keeps history too.
      const uint32_t w = plan.width(settings), h = plan.height(settings);
      const VkImageUsageFlags copied = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
      TemporalPass::History& hist = in.history;
      if (plan.has(PassId::AoTemporal))
        store.declare(g, {"history.ao", TemporalPass::kAoFormat, w, h}, copied, frame, hist.ao);
      if (plan.has(PassId::SsrTemporal)) {
        store.declare(g, {"history.ssr", TemporalPass::kSsrFormat, w, h}, copied, frame, hist.ssr);
        store.declare(g, {"history.ssr_age", TemporalPass::kAgeFormat, w, h}, copied, frame,
                      hist.ssrAge);
      }
      store.declare(g, {"history.depth", GBufferPass::kDepthFormat, w, h}, copied, frame,
                    hist.depth);
      store.declare(g,
                    {"history.normal", GBufferPass::layout(settings.gbuffer).formats[1], w, h},
                    copied, frame, hist.normal);
      in.unusedVelocity = g.importImage(unusedVelocity);
    }
    return in;
  }

  // Timings of a slot's frame, once the GPU has finished it.
  void harvest(Slot& slot) {
    if (slot.harvested || slot.serial == 0 || slot.serial > completedSerial()) return;
    slot.harvested = true;
    if (slot.serial < completedFrame) return;  // a newer frame's figures are already kept
    Stats st = slot.info;
    st.passes = slot.timestamps->read(&st.frameMs);
    completed = std::move(st);
    completedFrame = slot.serial;
  }

  // Guard band: what the enlarged images cost, as the difference of two pure compiles of this
  // frame (describeFrame, texel-size estimates) with and without the band.
  void guardBandBytes(Stats& st, const SceneFeatures& features) const {
    if (plan.guardBand == 0) return;
    Settings none = settings;
    none.guardBand = 0;
    const PureFrame with = describeFrame(features, settings, limits);
    const PureFrame without = describeFrame(features, none, limits);
    // The arenas' placement is a heuristic: clamp at 0 rather than wrap if it packs the larger
    // frame tighter.
    auto more = [](uint64_t a, uint64_t b) { return a > b ? a - b : 0; };
    st.guardBandBytes = more(with.compiled.transientBytes, without.compiled.transientBytes);
    st.guardBandBytesAliased = more(with.compiled.aliasedBytes, without.compiled.aliasedBytes);
    char note[160];
    std::snprintf(note, sizeof note,
                  "guard band: +%.2f MiB transient (+%.2f MiB in the arenas) for the enlarged "
                  "images",
                  double(st.guardBandBytes) / (1 << 20), double(st.guardBandBytesAliased) / (1 << 20));
    st.notes.push_back(note);
  }

  // Everything prepare() knows about the frame: plan, graph, memory. Timings come later.
  Stats frameInfo(const Slot& slot) const {
    Stats st;
    for (PassId p : plan.passes) st.plannedPasses.emplace_back(toString(p));
    const graph::CompiledGraph& c = executor.compiled();
    for (uint32_t p : c.culled) st.culledPasses.push_back(executor.graph().passes()[p].name);
    for (const graph::Executor::ResourceStat& r : executor.resourceStats())
      st.resources.push_back({r.name, r.bytes, r.arena == graph::kAll ? -1 : int32_t(r.arena),
                              r.offset, r.lifetime == graph::Lifetime::Persistent});
    st.transientBytesUnaliased = c.transientBytes;
    st.transientBytesAliased = executor.arenaBytes();
    st.readbackBytes = slot.readback.bytes();
    st.bytesAllocated = executor.arenaBytes() + store.bytes() + aoWhite.bytes() + noise.bytes() +
                        unusedDiffuse.bytes() + unusedHits.bytes() + unusedVelocity.bytes() +
                        unusedShadow.bytes() + unusedProbe.bytes() +
                        (usesProbe() ? probe.bytes() : 0);
    for (const Slot& s : slots)
      st.bytesAllocated += s.camera.bytes() + s.lights.bytes() + s.drawLights.bytes() +
                           s.readback.bytes() + s.upload.bytes();
    st.sceneBytes = scene->bytes();
    st.triangles = scene->triangles;
    st.drawsSkipped = plan.skippedDraws;
    st.notes = plan.notes;
    for (const std::string& p : st.culledPasses)
      st.notes.push_back("culled: " + p + " (nothing this frame reads needs its output)");
    st.counters["lights"] = double(packed.lights.size());
    if (plan.has(PassId::GBuffer)) {
      double bpp = 0;
      const FrameOutputs& o = slot.outputs;
      for (graph::ImageRef r : {o.depth, o.gbuffer0, o.gbuffer1, o.gbuffer2})
        bpp += vk::formatBytes(executor.graph().resource(r).image.format);
      st.counters["gbuffer_bytes_per_pixel"] = bpp;
    }
    if (usesProbe()) {
      st.counters["ssr_probe_bytes"] = double(probe.bytes());
      st.counters["ssr_probe_ms"] = probeMs;
      char note[200];
      const glm::vec3 at = glm::vec3(probeParams.position);
      std::snprintf(note, sizeof note,
                    "ssr probe: 6 faces of %ux%u RGBA16F (%.0f KiB) rendered once from (%g, %g, "
                    "%g) in %.1f ms of GPU time",
                    probeKey->size, probeKey->size, double(probe.bytes()) / 1024.0,
                    double(at.x) + 0.0, double(at.y) + 0.0, double(at.z) + 0.0, probeMs);
      st.notes.push_back(note);
    }
    st.pipelinesBuilt = executor.counters().builtThisFrame;
    return st;
  }

  // The frame as a graph, in the slot: imports, the passes (frame/frame_builder.cpp), and the
  // read-back (render) or the host target (record).
  void buildGraph(Slot& slot, const SceneFeatures& features, const Camera& camera,
                  const HostTarget* target, HostWrite how, VkImageView view, uint64_t frame) {
    slot.graph = std::make_unique<graph::FrameGraph>();
    graph::FrameGraph& g = *slot.graph;
    const FrameImports in = imports(g, slot, frame);
    FrameParams p;
    p.directionalLights = packed.directionalCount;
    p.lights = uint32_t(packed.lights.size());
    p.zNear = camera.zNear;
    p.zFar = camera.zFar;
    p.ortho = camera.orthographic;
    p.raster = RasterVariants::of(features);
    p.translucentOrder = &translucentOrder;
    p.shadowMaps = &shadows.maps;
    p.shadowMapCount = &shadows.count;
    p.probe = probeParams;
    slot.outputs = buildFrame(g, plan, settings, in, p);
    if (target) {
      addHostTarget(g, slot.outputs.ldr, *target, how, view);
      return;
    }
    slot.readbackLayout = readbackLayout(g, plan, slot.outputs, settings);
    ensure(slot.readback, "frame.readback", std::max<uint64_t>(slot.readbackLayout.size, 256),
           VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::Readback);
    addReadback(g, slot.readbackLayout, slot.outputs,
                g.importBuffer(slot.readback, graph::FinalState{VK_IMAGE_LAYOUT_UNDEFINED,
                                                                VK_PIPELINE_STAGE_2_HOST_BIT,
                                                                VK_ACCESS_2_HOST_READ_BIT}));
  }

  bool usesProbe() const {
    return plan.has(PassId::Reflections) && settings.ssr.fallback == SsrFallback::Probe &&
           probeKey.has_value();
  }

  // The SSR probe this frame reads: rendered when the plan first needs it, or when the scene's
  // geometry, the probe's placement or size or the settings it is lit with changed (not when the
  // camera or a draw moves). The old one is retired (a frame in flight may read it). Its renders
  // run on a renderer of their own and wait for the GPU (frame/probe.cpp).
  void ensureProbe(const Scene& sc, const Camera& camera) {
    if (!plan.has(PassId::Reflections) || settings.ssr.fallback != SsrFallback::Probe) return;
    const SsrSettings& r = settings.ssr;
    const glm::vec3 named = r.probeAt == ProbeAt::Position
                                ? glm::vec3(r.probePosition[0], r.probePosition[1], r.probePosition[2])
                                : glm::vec3(0.0f);
    const ProbeKey key{scene->uploadId(), r.probeAt, named, r.probeSize, probeSettings(settings)};
    if (probeKey && *probeKey == key) return;
    // Where it stands, and the box of everything drawn (the march's extent).
    Bounds box = collectDrawnBoxes();
    const glm::vec3 at = r.probeAt == ProbeAt::Position              ? named
                         : r.probeAt == ProbeAt::Centre && !box.empty() ? 0.5f * (box.min + box.max)
                                                                        : camera.position();
    box.extend(at);
    const float diagonal = std::max(glm::length(box.max - box.min), 1e-6f);
    // The faces' near plane: the camera's, or for an orthographic camera (whose near plane
    // may be 0) a ten-thousandth of the scene.
    const ProbeFaces faces = renderProbe(context, settings, sc, at,
                                         camera.orthographic ? 1e-4f * diagonal : camera.zNear);
    const uint32_t n = faces.size;
    vk::Image next(device, {"ssr.probe", VK_FORMAT_R16G16B16A16_SFLOAT, n, n, 1,
                            VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                            GLOAM_PROBE_FACES});
    const size_t count = faces.texels.size();
    vk::Buffer staging(device, "ssr.probe.staging", count * sizeof(uint16_t),
                       VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUsage::Upload);
    uint16_t* dst = static_cast<uint16_t*>(staging.mapped());
    for (size_t i = 0; i < count; ++i)
      dst[i] = uint16_t(glm::packHalf1x16(
          std::isfinite(faces.texels[i]) ? std::clamp(faces.texels[i], 0.0f, 65504.0f) : 0.0f));
    staging.flush();
    device.submitAndWait(
        [&](VkCommandBuffer cmd) {
          vk::BarrierBatch b;
          next.use(b, vk::Use::TransferDst);
          b.flush(cmd);
          VkBufferImageCopy region{};
          region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, GLOAM_PROBE_FACES};
          region.imageExtent = {n, n, 1};
          vkCmdCopyBufferToImage(cmd, staging.handle(), next.handle(),
                                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
        },
        "ssr probe upload");
    if (probe) retire.retire(serial, std::move(probe));
    probe = std::move(next);
    probeKey = key;
    probeMs = faces.ms;
    // How far a ray marches through the probe: across the drawn bounds and the probe's place.
    probeParams.position = glm::vec4(at, diagonal);
    // Padded, so that a ray along a face of the box (a floor at its bottom) stays inside it.
    probeParams.boxMin = glm::vec4(box.min - 1e-3f * diagonal, 0.0f);
    probeParams.boxMax = glm::vec4(box.max + 1e-3f * diagonal, 0.0f);
  }

  // Everything before recording: plan, uploads, the frame graph, and what the executor makes
  // for it. Throws gloam::Error; nothing has been recorded then.
  void prepare(const Scene& sc, const Camera& camera, const HostTarget* target,
               HostWrite how = HostWrite::Copy) {
    validate(settings, limits.maxImageDimension2D);
    checkCamera(camera);
    SceneFeatures features = sc.features();
    // Planned once here so that bad settings fail before anything is staged, and again below
    // once the world step knows whether a draw moves (VelocitySource::Auto).
    plan = planFrame(features, settings, limits);
    Slot& slot = slots[current];
    // A host that waited for its own fence may still find the timeline a moment behind (the
    // order of a submission's fence and semaphore signals is not defined): grant it a short
    // grace, then refuse to overwrite what a frame in flight reads.
    if (slot.serial > completedSerial()) waitFor(slot.serial, 100'000'000ull);
    const uint64_t done = completedSerial();
    if (slot.serial > done)
      throw Error("Renderer: frame slot " + std::to_string(current) + " is busy: frame " +
                  std::to_string(slot.serial) +
                  " recorded into it has not completed (signal its FrameSignal and wait for it "
                  "before recording another frame)");
    harvest(slot);
    retire.collect(done);
    const uint64_t frame = serial + 1;
    slot.bytesUploaded = 0;
    updateScene(slot, sc);
    // From here the scene's mirror expects this frame's copies to run: a frame that fails
    // before it is recorded leaves the GPU copy stale, so the scene is uploaded afresh.
    try {
      features.moving = scene->dynamic();
      plan = planFrame(features, settings, limits);
      ensureProbe(sc, camera);
      prepareGraph(slot, sc, camera, target, how, features, frame);
    } catch (...) {
      scene->invalidate();
      // The temporal state already names this frame as the history's source; the frame
      // will not write it, so the next frame must not reproject from it.
      historyValid = false;
      throw;
    }
  }

  void prepareGraph(Slot& slot, const Scene& sc, const Camera& camera, const HostTarget* target,
                    HostWrite how, const SceneFeatures& features, uint64_t frame) {
    uploadLights(slot, sc, camera);
    updateCamera(slot, camera, temporalFrame(sc, camera, features));
    planTranslucency(slot, camera);

    const VkImageView view = target && how == HostWrite::Draw
                                 ? hostViews.get(target->image, target->format, retire, frame)
                                 : VK_NULL_HANDLE;
    FrameKey key{settings,
                 features,
                 sc.geometryId(),
                 packed.directionalCount,
                 uint32_t(packed.lights.size()),
                 camera.zNear,
                 camera.zFar,
                 camera.orthographic,
                 usesProbe() ? probe.uid() : 0,
                 slot.lights.handle(),
                 slot.drawLights.handle(),
                 scene->uploadId(),
                 scene->dynamic(),
                 scene->dynamic() ? slot.upload.handle() : VK_NULL_HANDLE,
                 target != nullptr,
                 target ? *target : HostTarget{},
                 how,
                 view};
    const bool rebuilt = !slot.graph || !(slot.key == key);
    if (rebuilt) buildGraph(slot, features, camera, target, how, view, frame);
    slot.key = std::move(key);
    executor.prepare(*slot.graph, current, frame);
    serial = frame;
    slot.serial = frame;
    slot.harvested = false;
    // What the frame planned and allocated changes only with its graph.
    if (executor.structureChanged() || rebuilt || slot.info.plannedPasses.empty()) {
      slot.info = frameInfo(slot);
      guardBandBytes(slot.info, features);
    } else
      slot.info.pipelinesBuilt.clear();
    slot.info.bytesUploaded = slot.bytesUploaded;
    // Which lights got shadow maps can change with the camera, without a new graph.
    std::erase_if(slot.info.notes,
                  [](const std::string& n) { return n.rfind("shadow: ", 0) == 0; });
    slot.info.notes.insert(slot.info.notes.end(), shadows.notes.begin(), shadows.notes.end());
    slot.info.shadowedLights = shadows.sceneLights;
    slot.info.shadowCascadeSplits = shadows.splits;
  }

  void recordInto(VkCommandBuffer cmd) {
    Slot& slot = slots[current];
    slot.timestamps->reset(cmd);
    executor.record(cmd, slot.timestamps.get());
    current = (current + 1) % uint32_t(slots.size());
  }
};

Renderer::Renderer(std::shared_ptr<Context> context, const Settings& settings,
                   const RendererOptions& options)
    : impl_(std::make_unique<Impl>(std::move(context), settings, options)) {}

Renderer::~Renderer() {
  // A destructor cannot report failure; the resources are released all the same.
  if (impl_) impl_->waitIdle();
}

void Renderer::resetHistory() {
  impl_->resetRequested = true;
}

void Renderer::setSettings(const Settings& settings) {
  validate(settings, impl_->limits.maxImageDimension2D);
  impl_->settings = settings;
}

const Settings& Renderer::settings() const {
  return impl_->settings;
}
const FramePlan& Renderer::plan() const {
  return impl_->plan;
}

FrameSignal Renderer::record(VkCommandBuffer cmd, const Scene& scene, const Camera& camera,
                             const HostTarget& target) {
  Impl& r = *impl_;
  const HostWrite how = checkHostTarget(r.device, target, r.settings.width, r.settings.height);
  r.prepare(scene, camera, &target, how);
  r.recordInto(cmd);
  return {r.timeline, r.serial};
}

Frame Renderer::render(const Scene& scene, const Camera& camera) {
  Impl& r = *impl_;
  r.prepare(scene, camera, nullptr);
  Impl::Slot& slot = r.slots[r.current];
  if (!slot.cmd)
    slot.cmd = r.device.allocateCommandBuffer("frame.slot" + std::to_string(r.current));
  vk::check(vkResetCommandBuffer(slot.cmd, 0), "vkResetCommandBuffer", "frame");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  vk::check(vkBeginCommandBuffer(slot.cmd, &begin), "vkBeginCommandBuffer", "frame");
  r.recordInto(slot.cmd);
  vk::check(vkEndCommandBuffer(slot.cmd), "vkEndCommandBuffer", "frame");
  VkCommandBufferSubmitInfo cmdInfo{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cmdInfo.commandBuffer = slot.cmd;
  VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  signal.semaphore = r.timeline;
  signal.value = r.serial;
  signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  submit.commandBufferInfoCount = 1;
  submit.pCommandBufferInfos = &cmdInfo;
  submit.signalSemaphoreInfoCount = 1;
  submit.pSignalSemaphoreInfos = &signal;
  vk::check(vkQueueSubmit2(r.device.queue(), 1, &submit, VK_NULL_HANDLE), "vkQueueSubmit2",
            "frame");
  VkSemaphoreWaitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO};
  wait.semaphoreCount = 1;
  wait.pSemaphores = &r.timeline;
  wait.pValues = &r.serial;
  vk::check(vkWaitSemaphores(r.device.handle(), &wait, UINT64_MAX), "vkWaitSemaphores", "frame");
  slot.readback.invalidate();

  DecodeInputs d{static_cast<const uint8_t*>(slot.readback.mapped()),
                 slot.readbackLayout,
                 slot.outputs,
                 r.executor.graph(),
                 r.settings,
                 r.plan,
                 camera,
                 r.packed.directionalCount};
  Frame f = decodeFrame(d);
  r.harvest(slot);
  f.stats = r.completed;
  addTileCounters(f.stats, f.tiles);
  r.completed = f.stats;
  return f;
}

Stats Renderer::lastStats() const {
  Impl& r = *impl_;
  for (Impl::Slot& s : r.slots) r.harvest(s);
  return r.completed;
}

std::string Renderer::frameGraphDot() const {
  return graph::toDot(impl_->executor.graph(), impl_->executor.compiled());
}

}  // namespace gloam
