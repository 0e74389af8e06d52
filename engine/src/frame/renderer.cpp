// Renderer: plans a frame, allocates what the plan needs, records the passes in pipeline
// order (DESIGN.md §1) and reads back the outputs. The one place that orders passes.
#include "gloam/renderer.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <optional>

#include "frame/lights.h"
#include "frame/readback.h"
#include "gloam/error.hpp"
#include "passes/debug_view_pass.h"
#include "passes/depth_pyramid_pass.h"
#include "passes/forward_pass.h"
#include "passes/gbuffer_pass.h"
#include "passes/light_culling_pass.h"
#include "passes/shading_pass.h"
#include "passes/ssao_pass.h"
#include "passes/ssr_pass.h"
#include "passes/tonemap_pass.h"
#include "passes/translucent_pass.h"
#include "scene/gpu_scene.h"
#include "shared/depth.h"
#include "shared/gpu_types.h"
#include "vk/check.h"
#include "vk/device.h"
#include "vk/timestamps.h"

namespace gloam {

namespace {

VkImageUsageFlags usageFor(ImageId id) {
  const VkImageUsageFlags readable = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  switch (id) {
    case ImageId::Depth:
      return readable | VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
    case ImageId::Hdr:
      return readable | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_STORAGE_BIT;
    case ImageId::PyramidClosest:
    case ImageId::PyramidFarthest:
    case ImageId::Diffuse:
      return VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_STORAGE_BIT;
    case ImageId::Reflection:
    case ImageId::ReflectionHits:  // cleared before the trace, which writes only reflectors
      return VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
             VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    case ImageId::Emissive:
      return VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    case ImageId::Ldr:
    case ImageId::AoRaw:
    case ImageId::Ao:
      return VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
             VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    default:
      return readable | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
  }
}

// Where each read-back image lands in the host-visible buffer.
struct ReadbackSlot {
  ImageId image;
  VkDeviceSize offset;
};

VkDeviceSize align256(VkDeviceSize v) {
  return (v + 255) / 256 * 256;
}

glm::vec3 vec3Of(const float (&v)[3]) {
  return {v[0], v[1], v[2]};
}

}  // namespace

struct Renderer::Impl {
  std::shared_ptr<Context> context;
  vk::Device& device;
  Settings settings;
  FramePlan plan;

  std::array<vk::Image, size_t(ImageId::Count)> images;
  vk::Image aoWhite;       // the AO input when SSAO is off: 1x1, value 1
  vk::Image ssaoNoise;     // the 4x4 noise tile, uploaded once when SSAO first runs
  vk::Image ssrDummyHits;  // bound when the reflection hits are not read back
  vk::Image dummyDiffuse;  // bound when shading writes no diffuse image
  std::unique_ptr<GpuScene> scene;
  vk::Buffer cameraBuffer;
  vk::Buffer lightsBuffer;
  vk::Buffer tilesBuffer;
  vk::Buffer readbackBuffer;
  std::vector<ReadbackSlot> slots;
  VkDeviceSize emissiveOffset = 0, tilesOffset = 0, tilesReadBytes = 0;
  PackedLights packed;
  vk::Timestamps timestamps;

  // Pipelines, rebuilt when the variant they were built for changes.
  struct PipelineKey {
    bool mask = false;
    bool hdr32 = false;
    GBufferPrecision gbuffer = GBufferPrecision::Compact;
    uint32_t tileSize = 16;
    bool tiled = false;
    LightingMode mode = LightingMode::Tiled;
    bool ssao = false;
    uint32_t ssaoRays = 0, ssaoSteps = 0;
    bool ssaoNoise = false, ssaoBlur = false, ssaoRange = false, ssaoBlurNormals = false;
    SsaoResolution ssaoResolution = SsaoResolution::Full;
    bool translucent = false;
    bool ssr = false, ssrHiz = false;
    uint32_t ssrIterations = 0, ssrSteps = 0, ssrRecover = 0;
    bool ssrReadHits = false;
    bool ssrDiffuseOnly = false;
    bool debugView = false;
    bool operator==(const PipelineKey&) const = default;
  };
  std::optional<PipelineKey> pipelineKey;
  vk::DescriptorPool pool;
  GBufferPass gbuffer;
  ForwardPass forward;
  DepthPyramidPass pyramid;
  LightCullingPass culling;
  ShadingPass shading;
  TonemapPass tonemap;
  DebugViewPass debugView;
  SsaoPass ssao;
  TranslucentPass translucent;
  SsrPass ssr;
  VkDescriptorSet translucentSet = VK_NULL_HANDLE;
  vk::Buffer drawLightsBuffer;
  std::vector<TranslucentPass::DrawOrder> translucentOrder;
  VkDescriptorSet gbufferSet = VK_NULL_HANDLE;
  VkDescriptorSet forwardSet = VK_NULL_HANDLE;

  Impl(std::shared_ptr<Context> ctx, const Settings& s)
      : context(std::move(ctx)),
        device(context->device()),
        settings(s),
        cameraBuffer(device, "frame.camera", sizeof(shared::GpuCamera),
                     VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true),
        timestamps(device, 32) {
    validate(settings, device.properties().limits.maxImageDimension2D);
    aoWhite = vk::Image(device, {"frame.ao_white", VK_FORMAT_R8_UNORM, 1, 1, 1,
                                 VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT});
    device.submitAndWait(
        [&](VkCommandBuffer cmd) {
          vk::BarrierBatch b;
          aoWhite.use(b, vk::Use::TransferDst);
          b.flush(cmd);
          VkClearColorValue one{{1.0f, 1.0f, 1.0f, 1.0f}};
          VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
          vkCmdClearColorImage(cmd, aoWhite.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &one, 1,
                               &range);
          aoWhite.use(b, vk::Use::SampledCompute);
          b.flush(cmd);
        },
        "clear ao_white");
  }

  vk::Image& image(ImageId id) { return images[size_t(id)]; }

  void uploadNoise() {
    const std::array<uint8_t, 64> tile = SsaoPass::noiseTile();
    ssaoNoise = vk::Image(device, {"ssao.noise_tile", VK_FORMAT_R8G8B8A8_UNORM,
                                   GLOAM_SSAO_NOISE_SIZE, GLOAM_SSAO_NOISE_SIZE, 1,
                                   VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT});
    vk::Buffer staging(device, "ssao.noise_tile.staging", tile.size(),
                       VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
    std::memcpy(staging.mapped(), tile.data(), tile.size());
    device.submitAndWait(
        [&](VkCommandBuffer cmd) {
          vk::BarrierBatch b;
          ssaoNoise.use(b, vk::Use::TransferDst);
          b.flush(cmd);
          VkBufferImageCopy region{};
          region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
          region.imageExtent = {GLOAM_SSAO_NOISE_SIZE, GLOAM_SSAO_NOISE_SIZE, 1};
          vkCmdCopyBufferToImage(cmd, staging.handle(), ssaoNoise.handle(),
                                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
          ssaoNoise.use(b, vk::Use::SampledCompute);
          b.flush(cmd);
        },
        "upload ssao noise tile");
  }

  // The AO the shading pass multiplies into ambient: blurred, raw, or 1.
  vk::Image& aoInput() {
    if (plan.has(PassId::SsaoBlur)) return image(ImageId::Ao);
    if (plan.has(PassId::Ssao)) return image(ImageId::AoRaw);
    return aoWhite;
  }

  vk::Image& diffuseTarget() {
    return plan.image(ImageId::Diffuse) ? image(ImageId::Diffuse) : dummyDiffuse;
  }

  void buildPipelines(const SceneFeatures& features) {
    const SsaoSettings& a = settings.ssao;
    PipelineKey key{features.maskDraws > 0,
                    settings.hdr32,
                    settings.gbuffer,
                    settings.tileSize,
                    plan.tiledShading,
                    settings.mode,
                    plan.has(PassId::Ssao),
                    a.rays,
                    a.steps,
                    a.noise,
                    plan.has(PassId::SsaoBlur),
                    a.rangeCheck,
                    a.blurNormals,
                    a.resolution,
                    plan.has(PassId::Translucent),
                    plan.has(PassId::Reflections),
                    settings.ssr.hiz,
                    settings.ssr.maxIterations,
                    settings.ssr.steps,
                    settings.ssr.recover,
                    settings.ssr.readHits,
                    plan.image(ImageId::Diffuse) != nullptr,
                    plan.has(PassId::View)};
    if (pipelineKey && *pipelineKey == key) return;
    vk::check(vkDeviceWaitIdle(device.handle()), "vkDeviceWaitIdle", "renderer");
    pool = vk::DescriptorPool(device, "renderer.pool", 16);
    const VkFormat hdrFormat = plan.image(ImageId::Hdr)->format;
    gbuffer = {};
    forward = {};
    if (plan.has(PassId::GBuffer)) {
      gbuffer = GBufferPass::create(device, features, hdrFormat, settings.gbuffer);
      gbufferSet = pool.allocate(gbuffer.opaque.setLayout(0), "gbuffer.frame.set");
      shading = ShadingPass::create(device, plan.tiledShading, settings.tileSize, settings.hdr32,
                                    plan.image(ImageId::Diffuse) != nullptr, pool);
      if (!dummyDiffuse)
        dummyDiffuse = vk::Image(device, {"shading.unused_diffuse", VK_FORMAT_R16G16B16A16_SFLOAT,
                                          1, 1, 1, VK_IMAGE_USAGE_STORAGE_BIT});
    }
    if (plan.has(PassId::Forward)) {
      forward = ForwardPass::create(device, features, hdrFormat,
                                    settings.gbuffer == GBufferPrecision::Compact);
      forwardSet = pool.allocate(forward.opaque.setLayout(0), "forward.frame.set");
    }
    if (plan.has(PassId::DepthPyramid)) pyramid = DepthPyramidPass::create(device);
    if (plan.has(PassId::LightCulling))
      culling = LightCullingPass::create(device, settings.tileSize, pool);
    if (plan.has(PassId::Ssao)) {
      SsaoSettings a2 = a;
      a2.blur = plan.has(PassId::SsaoBlur);
      ssao = SsaoPass::create(device, a2, pool);
      if (!ssaoNoise) uploadNoise();
    }
    if (plan.has(PassId::Reflections)) {
      SsrSettings r = settings.ssr;
      r.readHits = plan.image(ImageId::ReflectionHits) != nullptr;
      ssr = SsrPass::create(device, r, settings.hdr32, pool);
      if (!ssrDummyHits)
        ssrDummyHits = vk::Image(device, {"ssr.unused_hits", VK_FORMAT_R32G32B32A32_SFLOAT, 1, 1, 1,
                                          VK_IMAGE_USAGE_STORAGE_BIT});
      if (!ssaoNoise) uploadNoise();
    }
    if (plan.has(PassId::Translucent)) {
      translucent = TranslucentPass::create(device, hdrFormat);
      translucentSet = pool.allocate(translucent.program.setLayout(0), "translucent.frame.set");
    }
    tonemap = {};
    debugView = {};
    if (plan.has(PassId::Tonemap)) tonemap = TonemapPass::create(device, pool);
    if (plan.has(PassId::View)) debugView = DebugViewPass::create(device, pool);
    pipelineKey = key;
  }

  void allocateImages() {
    for (const ImagePlan& ip : plan.images) {
      vk::Image& img = image(ip.id);
      if (img && img.width() == ip.width && img.height() == ip.height &&
          img.format() == ip.format && img.mipLevels() == ip.mipLevels)
        continue;
      img = vk::Image(device, {"frame." + std::string(toString(ip.id)), ip.format, ip.width,
                               ip.height, ip.mipLevels, usageFor(ip.id)});
    }
    // Images only for the plan: anything the new plan does not need is released.
    for (size_t i = 0; i < images.size(); ++i)
      if (!plan.image(ImageId(i)) && images[i]) images[i] = vk::Image();
    if (plan.tileBufferBytes > 0) {
      if (!tilesBuffer || tilesBuffer.size() != plan.tileBufferBytes)
        tilesBuffer =
            vk::Buffer(device, "frame.tile_lists", plan.tileBufferBytes,
                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT |
                           VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                       false);
    } else {
      tilesBuffer = vk::Buffer();
    }
  }

  // The images decode() reads for the requested AOVs: beauty and the display image always,
  // the rest only when an AOV needs them (a beauty-only frame copies two images back).
  bool decodeReads(ImageId id) const {
    const AovSet& a = plan.aovs;
    switch (id) {
      case ImageId::Hdr:
      case ImageId::Ldr:
      case ImageId::ReflectionHits:  // planned only when asked for (SsrSettings::readHits)
        return true;
      case ImageId::Depth:
        return a.has(Aov::Depth) || a.has(Aov::Normal);  // normals are 0 where depth is sky
      case ImageId::GBuffer0:
        return a.has(Aov::Albedo);
      case ImageId::GBuffer1:
        return a.has(Aov::Normal);
      case ImageId::GBuffer2:
        return a.has(Aov::Roughness) || a.has(Aov::Metallic);
      case ImageId::Reflection:
        return a.has(Aov::Reflection);
      case ImageId::AoRaw:
        return a.has(Aov::AoRaw) || (a.has(Aov::Ao) && !plan.has(PassId::SsaoBlur));
      case ImageId::Ao:
        return a.has(Aov::Ao);
      default:  // the pyramid and intermediates (diffuse, emissive copy): never an AOV
        return false;
    }
  }

  void allocateReadback() {
    slots.clear();
    VkDeviceSize offset = 0;
    for (const ImagePlan& ip : plan.images) {
      if (!decodeReads(ip.id)) continue;
      slots.push_back({ip.id, offset});
      offset += align256(ip.bytes());
    }
    emissiveOffset = offset;
    if (plan.aovs.has(Aov::Emissive)) offset += align256(plan.image(ImageId::Hdr)->bytes());
    tilesOffset = offset;
    tilesReadBytes = 0;
    if (plan.tileBufferBytes > 0) {
      const uint32_t tiles = tileCountX() * tileCountY();
      tilesReadBytes =
          settings.readTileLists ? plan.tileBufferBytes : 4ull * (GLOAM_TILE_HEADER_UINTS + tiles);
      offset += align256(tilesReadBytes);
    }
    if (!readbackBuffer || readbackBuffer.size() < offset || readbackBuffer.size() > 2 * offset)
      readbackBuffer =
          vk::Buffer(device, "frame.readback", offset, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
  }

  uint32_t tileCountX() const {
    return (settings.width + settings.tileSize - 1) / settings.tileSize;
  }
  uint32_t tileCountY() const {
    return (settings.height + settings.tileSize - 1) / settings.tileSize;
  }

  void uploadLights(const Scene& sc) {
    packed = packLights(sc.lights, settings.lightCutoff);
    const size_t bytes = std::max<size_t>(1, packed.lights.size()) * sizeof(shared::GpuLight);
    if (!lightsBuffer || lightsBuffer.size() < bytes)
      lightsBuffer =
          vk::Buffer(device, "frame.lights", bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    if (!packed.lights.empty())
      std::memcpy(lightsBuffer.mapped(), packed.lights.data(),
                  packed.lights.size() * sizeof(shared::GpuLight));
  }

  // The translucent draws' order and light lists, from this frame's camera and lights.
  void planTranslucency(const Camera& camera) {
    translucentOrder.clear();
    if (!plan.has(PassId::Translucent)) return;
    std::vector<uint32_t> list;
    translucentOrder =
        TranslucentPass::order(*scene, packed, camera.position(), settings.translucentLights, list);
    const size_t bytes = std::max<size_t>(1, list.size()) * sizeof(uint32_t);
    if (!drawLightsBuffer || drawLightsBuffer.size() < bytes)
      drawLightsBuffer = vk::Buffer(device, "translucent.draw_lights", bytes,
                                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    if (!list.empty()) std::memcpy(drawLightsBuffer.mapped(), list.data(), list.size() * 4);
  }

  // Descriptor sets point at this frame's images and buffers (cheap; the GPU is idle).
  void bindDescriptors() {
    if (plan.has(PassId::GBuffer)) {
      vk::DescriptorWriter(gbufferSet)
          .buffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cameraBuffer.handle())
          .buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, scene->materials.handle())
          .commit(device.handle());
      VkBuffer tiles = tilesBuffer ? tilesBuffer.handle() : lightsBuffer.handle();
      shading.bind(
          device,
          {cameraBuffer.handle(), lightsBuffer.handle(), tiles, image(ImageId::Depth),
           image(ImageId::GBuffer0), image(ImageId::GBuffer1), image(ImageId::GBuffer2), aoInput()},
          {image(ImageId::Hdr), diffuseTarget()});
    }
    if (plan.has(PassId::Forward)) {
      vk::DescriptorWriter(forwardSet)
          .buffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cameraBuffer.handle())
          .buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, scene->materials.handle())
          .buffer(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, lightsBuffer.handle())
          .commit(device.handle());
    }
    if (plan.has(PassId::DepthPyramid))
      pyramid.bindImages(device, {image(ImageId::Depth)},
                         {image(ImageId::PyramidClosest), image(ImageId::PyramidFarthest)});
    if (plan.has(PassId::LightCulling))
      culling.bind(device,
                   {cameraBuffer.handle(), lightsBuffer.handle(), image(ImageId::PyramidClosest),
                    image(ImageId::PyramidFarthest)},
                   {tilesBuffer.handle()});
    if (plan.has(PassId::Ssao)) {
      vk::Image& aoRaw = image(ImageId::AoRaw);
      const bool half = settings.ssao.resolution == SsaoResolution::Half;
      vk::Image* closest = half ? &image(ImageId::PyramidClosest) : nullptr;
      vk::Image* farthest = half ? &image(ImageId::PyramidFarthest) : nullptr;
      ssao.bind(device,
                {cameraBuffer.handle(), image(ImageId::Depth), image(ImageId::GBuffer1), ssaoNoise,
                 closest, farthest},
                {aoRaw, plan.has(PassId::SsaoBlur) ? image(ImageId::Ao) : aoRaw});
    }
    if (plan.has(PassId::Reflections))
      ssr.bind(
          device,
          {cameraBuffer.handle(), image(ImageId::Depth), image(ImageId::GBuffer0),
           image(ImageId::GBuffer1), image(ImageId::GBuffer2), image(ImageId::PyramidClosest),
           ssaoNoise, plan.image(ImageId::Diffuse) ? diffuseTarget() : image(ImageId::Hdr)},
          {image(ImageId::Reflection), image(ImageId::Hdr),
           plan.image(ImageId::ReflectionHits) ? image(ImageId::ReflectionHits) : ssrDummyHits});
    if (plan.has(PassId::Translucent))
      vk::DescriptorWriter(translucentSet)
          .buffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cameraBuffer.handle())
          .buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, scene->materials.handle())
          .buffer(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, lightsBuffer.handle())
          .buffer(3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, drawLightsBuffer.handle())
          .commit(device.handle());
    if (plan.has(PassId::Tonemap)) tonemap.bind(device, image(ImageId::Hdr), image(ImageId::Ldr));
    if (plan.has(PassId::View))
      debugView.bind(device,
                     {viewSource(), image(ImageId::Depth),
                      tilesBuffer ? tilesBuffer.handle() : lightsBuffer.handle()},
                     {image(ImageId::Ldr)});
  }

  // The image a debug view reads (the plan guarantees it exists).
  vk::Image& viewSource() {
    switch (settings.view) {
      case View::Albedo:
        return image(ImageId::GBuffer0);
      case View::Normal:
        return image(ImageId::GBuffer1);
      case View::Roughness:
      case View::Metallic:
        return image(ImageId::GBuffer2);
      case View::Ao:
        return aoInput();
      case View::AoRaw:
        return image(ImageId::AoRaw);
      case View::Reflection:
      case View::ReflectionWeight:
        return image(ImageId::Reflection);
      case View::Emissive:
        return image(ImageId::Emissive);
      default:
        return image(ImageId::Depth);  // the depth and lights views read depth (or nothing)
    }
  }

  // `readback`: render() reads the frame back; record() does not, so it allocates no
  // read-back buffer.
  void prepare(const Scene& sc, const Camera& camera, bool readback = true) {
    validate(settings, device.properties().limits.maxImageDimension2D);
    const SceneFeatures features = sc.features();
    plan = planFrame(features, settings);
    if (plan.tileBufferBytes > device.properties().limits.maxStorageBufferRange)
      throw Error("tile light lists need " + std::to_string(plan.tileBufferBytes) +
                  " bytes, over this device's maxStorageBufferRange");
    if (!scene || scene->geometryId != sc.geometryId()) {
      scene.reset();
      scene = GpuScene::upload(device, sc);
    }
    uploadLights(sc);
    updateCamera(camera);
    buildPipelines(features);
    allocateImages();
    if (readback) allocateReadback();
    planTranslucency(camera);
    bindDescriptors();
  }

  bool recorded = false;  // record() has recorded a frame (lastStats() may read its queries)
  float cameraNear = 0.05f, cameraFar = 0.0f;  // this frame's camera planes (debug views)

  void updateCamera(const Camera& camera) {
    cameraNear = camera.zNear;
    cameraFar = camera.zFar;
    shared::GpuCamera c{};
    const float aspect = float(settings.width) / float(settings.height);
    c.view = camera.view();
    c.proj = camera.projection(aspect);
    c.viewProj = c.proj * c.view;
    c.invViewProj = glm::inverse(c.viewProj);
    c.position = glm::vec4(camera.position(), 1.0f);
    glm::vec2 ab = shared::reversedZTerms(camera.zNear, camera.zFar);
    c.depthParams = glm::vec4(camera.zNear, camera.zFar, ab.x, ab.y);
    c.viewport =
        glm::vec4(settings.width, settings.height, 1.0f / settings.width, 1.0f / settings.height);
    c.ambientSky = glm::vec4(vec3Of(settings.ambientSky), 0.0f);
    c.ambientGround = glm::vec4(vec3Of(settings.ambientGround), 0.0f);
    c.lightCounts = glm::uvec4(packed.directionalCount, uint32_t(packed.lights.size()), 0, 0);
    std::memcpy(cameraBuffer.mapped(), &c, sizeof(c));
  }

  void copyToReadback(VkCommandBuffer cmd, vk::Image& img, VkDeviceSize offset) {
    VkBufferImageCopy region{};
    region.bufferOffset = offset;
    region.imageSubresource = {img.aspect(), 0, 0, 1};
    region.imageExtent = {img.width(), img.height(), 1};
    vkCmdCopyImageToBuffer(cmd, img.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                           readbackBuffer.handle(), 1, &region);
  }

  // The frame, in pipeline order. Only the passes in the plan are recorded.
  void recordFrame(VkCommandBuffer cmd, bool readback = true) {
    vk::BarrierBatch barriers;
    timestamps.reset(cmd);
    const uint32_t w = settings.width, h = settings.height;
    vk::Image& depth = image(ImageId::Depth);
    vk::Image& hdr = image(ImageId::Hdr);

    // Forward baseline: one raster pass lights every fragment with every light.
    if (plan.has(PassId::Forward)) {
      hdr.use(barriers, vk::Use::Undefined);
      hdr.use(barriers, vk::Use::ColorAttachment);
      depth.use(barriers, vk::Use::Undefined);
      depth.use(barriers, vk::Use::DepthAttachment);
      barriers.flush(cmd);
      vk::PassScope scope(device, cmd, &timestamps, "forward");
      forward.record(cmd, {*scene, forwardSet}, {depth, hdr}, vec3Of(settings.ambientSky));
    }

    // G-buffer: rasterize opaque and masked surfaces once; every later pass reads it
    // instead of re-running geometry (the point of deferred shading).
    if (plan.has(PassId::GBuffer)) {
      for (ImageId id : {ImageId::GBuffer0, ImageId::GBuffer1, ImageId::GBuffer2, ImageId::Hdr}) {
        image(id).use(barriers, vk::Use::Undefined);
        image(id).use(barriers, vk::Use::ColorAttachment);
      }
      depth.use(barriers, vk::Use::Undefined);
      depth.use(barriers, vk::Use::DepthAttachment);
      barriers.flush(cmd);
      vk::PassScope scope(device, cmd, &timestamps, "gbuffer");
      gbuffer.record(device, cmd, {*scene, gbufferSet},
                     {depth, image(ImageId::GBuffer0), image(ImageId::GBuffer1),
                      image(ImageId::GBuffer2), hdr});
    }

    // Emissive AOV: the HDR target holds only emissive until shading adds light to it.
    if (readback && plan.aovs.has(Aov::Emissive)) {
      hdr.use(barriers, vk::Use::TransferSrc);
      barriers.flush(cmd);
      copyToReadback(cmd, hdr, emissiveOffset);
    }
    // The emissive debug view keeps that state of the HDR target on the GPU.
    if (plan.image(ImageId::Emissive)) {
      vk::Image& emissive = image(ImageId::Emissive);
      hdr.use(barriers, vk::Use::TransferSrc);
      emissive.use(barriers, vk::Use::Undefined);
      emissive.use(barriers, vk::Use::TransferDst);
      barriers.flush(cmd);
      VkImageCopy copy{};
      copy.srcSubresource = copy.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      copy.extent = {w, h, 1};
      vkCmdCopyImage(cmd, hdr.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, emissive.handle(),
                     VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
    }

    // Depth pyramid: per-tile depth bounds for culling, without reading every pixel per tile.
    if (plan.has(PassId::DepthPyramid)) {
      vk::PassScope scope(device, cmd, &timestamps, "depth_pyramid");
      pyramid.record(device, cmd, {depth},
                     {image(ImageId::PyramidClosest), image(ImageId::PyramidFarthest)});
    }

    // Light culling: each tile keeps only the lights that can reach its depth range, so
    // shading cost follows lights per tile instead of lights in the scene.
    const LightCullingPass::Settings cull{settings.tileSize, settings.tileCapacity};
    if (plan.has(PassId::LightCulling)) {
      vk::PassScope scope(device, cmd, &timestamps, "light_culling");
      image(ImageId::PyramidClosest).use(barriers, vk::Use::SampledCompute);
      image(ImageId::PyramidFarthest).use(barriers, vk::Use::SampledCompute);
      // The previous frame's read-back of the lists must finish before they are reset.
      barriers.addBuffer(tilesBuffer.handle(),
                         VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                         VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                         VK_ACCESS_2_TRANSFER_WRITE_BIT);
      barriers.flush(cmd);
      vkCmdFillBuffer(cmd, tilesBuffer.handle(), 0, 4 * GLOAM_TILE_HEADER_UINTS, 0);
      barriers.addBuffer(
          tilesBuffer.handle(), VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
          VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
          VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
      barriers.flush(cmd);
      culling.record(cmd,
                     {cameraBuffer.handle(), lightsBuffer.handle(), image(ImageId::PyramidClosest),
                      image(ImageId::PyramidFarthest)},
                     w, h, packed.directionalCount, uint32_t(packed.lights.size()), cull);
      // The reset and both barriers are inside the timed scope: on lavapipe, timing only the
      // dispatch reported ~0.05 ms while the frame gained ~20 ms between the depth pyramid
      // and culling at 4096 lights; with the scope around the whole pass the time lands here.
      barriers.addBuffer(tilesBuffer.handle(), VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                         VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                         VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_COPY_BIT,
                         VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
      barriers.flush(cmd);
    }

    // SSAO: how much ambient light reaches each pixel, from the depth buffer alone.
    if (plan.has(PassId::Ssao)) {
      image(ImageId::Depth).use(barriers, vk::Use::SampledCompute);
      image(ImageId::GBuffer1).use(barriers, vk::Use::SampledCompute);
      if (settings.ssao.resolution == SsaoResolution::Half) {
        image(ImageId::PyramidClosest).use(barriers, vk::Use::SampledCompute);
        image(ImageId::PyramidFarthest).use(barriers, vk::Use::SampledCompute);
      }
      image(ImageId::AoRaw).use(barriers, vk::Use::Undefined);
      image(ImageId::AoRaw).use(barriers, vk::Use::StorageWriteCompute);
      barriers.flush(cmd);
      vk::PassScope scope(device, cmd, &timestamps, "ssao");
      ssao.recordAo(cmd, w, h, settings.ssao);
    }
    // Blur: average the 16 direction sets of the noise tile without crossing silhouettes.
    if (plan.has(PassId::SsaoBlur)) {
      image(ImageId::AoRaw).use(barriers, vk::Use::SampledCompute);
      image(ImageId::Ao).use(barriers, vk::Use::Undefined);
      image(ImageId::Ao).use(barriers, vk::Use::StorageWriteCompute);
      barriers.flush(cmd);
      vk::PassScope scope(device, cmd, &timestamps, "ssao_blur");
      ssao.recordBlur(cmd, w, h, settings.ssao);
    }

    // Shading: every pixel loops over its tile's lights (or every light, untiled).
    if (plan.has(PassId::Shading)) {
      if (&aoInput() != &aoWhite) aoInput().use(barriers, vk::Use::SampledCompute);
      for (ImageId id : {ImageId::Depth, ImageId::GBuffer0, ImageId::GBuffer1, ImageId::GBuffer2})
        image(id).use(barriers, vk::Use::SampledCompute);
      hdr.use(barriers, vk::Use::StorageReadWriteCompute);
      diffuseTarget().use(barriers, vk::Use::Undefined);
      diffuseTarget().use(barriers, vk::Use::StorageWriteCompute);
      barriers.flush(cmd);
      vk::PassScope scope(device, cmd, &timestamps, "shading");
      shading.record(cmd, w, h, packed.directionalCount, uint32_t(packed.lights.size()),
                     settings.tileCapacity);
    }

    // Reflections: march the lit image through the Hi-Z pyramid for smooth surfaces.
    if (plan.has(PassId::Reflections)) {
      for (ImageId id : {ImageId::Depth, ImageId::GBuffer0, ImageId::GBuffer1, ImageId::GBuffer2,
                         ImageId::PyramidClosest, ImageId::Hdr})
        image(id).use(barriers, vk::Use::SampledCompute);
      if (plan.image(ImageId::Diffuse))
        image(ImageId::Diffuse).use(barriers, vk::Use::SampledCompute);
      // Most pixels reflect nothing: clearing the outputs (a fill) is cheaper than a store
      // from every invocation, so the trace writes only pixels below the roughness cutoff.
      vk::Image& reflection = image(ImageId::Reflection);
      vk::Image* hitsImage =
          plan.image(ImageId::ReflectionHits) ? &image(ImageId::ReflectionHits) : nullptr;
      reflection.use(barriers, vk::Use::Undefined);
      reflection.use(barriers, vk::Use::TransferDst);
      if (hitsImage) {
        hitsImage->use(barriers, vk::Use::Undefined);
        hitsImage->use(barriers, vk::Use::TransferDst);
      }
      barriers.flush(cmd);
      vk::PassScope scope(device, cmd, &timestamps, "reflections");
      const VkImageSubresourceRange color{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
      const VkClearColorValue none{{0.0f, 0.0f, 0.0f, 0.0f}};
      vkCmdClearColorImage(cmd, reflection.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &none, 1,
                           &color);
      reflection.use(barriers, vk::Use::StorageWriteCompute);
      if (hitsImage) {
        const VkClearColorValue noHit{{-1.0f, -1.0f, 0.0f, 0.0f}};
        vkCmdClearColorImage(cmd, hitsImage->handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &noHit,
                             1, &color);
        hitsImage->use(barriers, vk::Use::StorageWriteCompute);
      } else {
        ssrDummyHits.use(barriers, vk::Use::Undefined);
        ssrDummyHits.use(barriers, vk::Use::StorageWriteCompute);
      }
      barriers.flush(cmd);
      ssr.recordTrace(cmd, w, h, plan.image(ImageId::PyramidClosest)->mipLevels, settings.ssr);
    }
    // Composite: add the reflections, weighted by Fresnel, to the lit image.
    if (plan.has(PassId::Composite)) {
      image(ImageId::Reflection).use(barriers, vk::Use::SampledCompute);
      hdr.use(barriers, vk::Use::StorageReadWriteCompute);
      barriers.flush(cmd);
      vk::PassScope scope(device, cmd, &timestamps, "composite");
      ssr.recordComposite(cmd, w, h, settings.ssr);
    }

    // Translucency: blended surfaces the G-buffer cannot hold, back to front, over the
    // lit opaque image, depth-tested against it.
    if (plan.has(PassId::Translucent)) {
      depth.use(barriers, vk::Use::DepthTestReadOnly);
      hdr.use(barriers, vk::Use::ColorAttachment);
      barriers.flush(cmd);
      vk::PassScope scope(device, cmd, &timestamps, "translucent");
      translucent.record(cmd, {*scene, translucentSet}, {depth, hdr}, translucentOrder);
    }

    // Tonemap: the display image (PNG); the EXR keeps linear HDR.
    if (plan.has(PassId::Tonemap)) {
      hdr.use(barriers, vk::Use::SampledCompute);
      image(ImageId::Ldr).use(barriers, vk::Use::Undefined);
      image(ImageId::Ldr).use(barriers, vk::Use::StorageWriteCompute);
      barriers.flush(cmd);
      vk::PassScope scope(device, cmd, &timestamps, "tonemap");
      tonemap.record(cmd, w, h, settings.exposure);
    }
    // Debug view: one AOV made visible in the display image instead of the beauty.
    if (plan.has(PassId::View)) {
      viewSource().use(barriers, vk::Use::SampledCompute);
      depth.use(barriers, vk::Use::SampledCompute);
      image(ImageId::Ldr).use(barriers, vk::Use::Undefined);
      image(ImageId::Ldr).use(barriers, vk::Use::StorageWriteCompute);
      barriers.flush(cmd);
      vk::PassScope scope(device, cmd, &timestamps, "debug_view");
      DebugViewPass::Params vp;
      vp.view = settings.view;
      vp.exposure = settings.exposure;
      vp.zNear = cameraNear, vp.zFar = cameraFar;
      vp.tiled = plan.has(PassId::LightCulling);
      vp.tileSize = settings.tileSize;
      vp.tilesX = tileCountX();
      vp.capacity = settings.tileCapacity;
      vp.fullScale = std::max(1u, std::min(settings.tileCapacity, packed.localCount()));
      debugView.record(cmd, w, h, vp);
    }

    if (!readback) return;
    // Read back every planned image for the CPU (AOVs, beauty, tests) and the tile counts.
    for (const ReadbackSlot& slot : slots) image(slot.image).use(barriers, vk::Use::TransferSrc);
    barriers.flush(cmd);
    for (const ReadbackSlot& slot : slots) copyToReadback(cmd, image(slot.image), slot.offset);
    if (tilesReadBytes > 0) {
      VkBufferCopy region{0, tilesOffset, tilesReadBytes};
      vkCmdCopyBuffer(cmd, tilesBuffer.handle(), readbackBuffer.handle(), 1, &region);
    }
    barriers.addBuffer(readbackBuffer.handle(), VK_PIPELINE_STAGE_2_COPY_BIT,
                       VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                       VK_ACCESS_2_HOST_READ_BIT);
    barriers.flush(cmd);
  }

  const uint8_t* mapped(VkDeviceSize offset) const {
    return static_cast<const uint8_t*>(readbackBuffer.mapped()) + offset;
  }
  const uint8_t* slotData(ImageId id) const {
    for (const ReadbackSlot& s : slots)
      if (s.image == id) return mapped(s.offset);
    return nullptr;
  }

  void decodeTiles(Frame& f) {
    if (tilesReadBytes == 0) return;
    TileLists& t = f.tiles;
    t.tileSize = settings.tileSize;
    t.tilesX = tileCountX();
    t.tilesY = tileCountY();
    t.capacity = settings.tileCapacity;
    t.directionalLights = packed.directionalCount;
    const uint32_t* words = reinterpret_cast<const uint32_t*>(mapped(tilesOffset));
    t.overflowTiles = words[0];
    t.droppedPairs = words[1];
    t.maxWanted = words[2];
    const size_t tiles = size_t(t.tilesX) * t.tilesY;
    const uint32_t* counts = words + GLOAM_TILE_HEADER_UINTS;
    t.counts.assign(counts, counts + tiles);
    if (settings.readTileLists)
      t.indices.assign(counts + tiles, counts + tiles + tiles * t.capacity);
  }

  Frame decode(const Camera& camera) {
    Frame f;
    f.width = settings.width;
    f.height = settings.height;
    const uint32_t w = f.width, h = f.height;
    const bool is32 = settings.hdr32;
    f.beauty = readback::hdr(slotData(ImageId::Hdr), is32, w, h, "", {"R", "G", "B", "A"});
    const uint8_t* ldr = slotData(ImageId::Ldr);
    f.ldrRgba8.assign(ldr, ldr + size_t(w) * h * 4);
    decodeTiles(f);
    auto depth = reinterpret_cast<const float*>(slotData(ImageId::Depth));
    auto gb0 = slotData(ImageId::GBuffer0);
    auto gb2 = slotData(ImageId::GBuffer2);
    const bool high = settings.gbuffer == GBufferPrecision::High;
    auto u16 = [](const uint8_t* p) { return reinterpret_cast<const uint16_t*>(p); };
    if (plan.aovs.has(Aov::Albedo))
      f.aovs[Aov::Albedo] = high ? readback::albedo16(u16(gb0), w, h) : readback::albedo(gb0, w, h);
    if (plan.aovs.has(Aov::Normal)) {
      const uint8_t* gb1 = slotData(ImageId::GBuffer1);
      f.aovs[Aov::Normal] =
          high ? readback::normalF32(reinterpret_cast<const float*>(gb1), depth, w, h)
               : readback::normal(reinterpret_cast<const int16_t*>(gb1), depth, w, h);
    }
    if (plan.aovs.has(Aov::Depth))
      f.aovs[Aov::Depth] = readback::depth(depth, w, h, camera.zNear, camera.zFar);
    if (plan.aovs.has(Aov::Roughness))
      f.aovs[Aov::Roughness] =
          high ? readback::roughness16(u16(gb2), w, h) : readback::roughness(gb2, w, h);
    if (plan.aovs.has(Aov::Metallic))
      f.aovs[Aov::Metallic] =
          high ? readback::metallic16(u16(gb2), w, h) : readback::metallic(gb2, w, h);
    if (plan.aovs.has(Aov::Emissive))
      f.aovs[Aov::Emissive] =
          readback::hdr(mapped(emissiveOffset), is32, w, h, "emissive", {"R", "G", "B"});
    if (plan.aovs.has(Aov::Lights)) f.aovs[Aov::Lights] = readback::tileLights(f.tiles, w, h);
    if (plan.image(ImageId::ReflectionHits))
      f.reflectionHits = readback::hdr(slotData(ImageId::ReflectionHits), true, w, h,
                                       "reflection_hits", {"X", "Y", "N"});
    if (plan.aovs.has(Aov::Reflection))
      f.aovs[Aov::Reflection] = readback::hdr(slotData(ImageId::Reflection), false, w, h,
                                              "reflection", {"R", "G", "B", "A"});
    if (plan.aovs.has(Aov::AoRaw)) {
      // At half resolution each raw texel covers 2x2 pixels of the AOV (nearest).
      const ImagePlan& raw = *plan.image(ImageId::AoRaw);
      ImageData half =
          readback::scalar16f(slotData(ImageId::AoRaw), raw.width, raw.height, "ao_raw");
      if (raw.width == w && raw.height == h) {
        f.aovs[Aov::AoRaw] = std::move(half);
      } else {
        ImageData full = half;
        full.width = w;
        full.height = h;
        full.pixels.resize(size_t(w) * h);
        for (uint32_t y = 0; y < h; ++y)
          for (uint32_t x = 0; x < w; ++x)
            full.pixels[size_t(y) * w + x] = half.pixels[size_t(y / 2) * raw.width + x / 2];
        f.aovs[Aov::AoRaw] = std::move(full);
      }
    }
    if (plan.aovs.has(Aov::Ao)) {
      const ImageId src = plan.has(PassId::SsaoBlur) ? ImageId::Ao : ImageId::AoRaw;
      f.aovs[Aov::Ao] = readback::scalar16f(slotData(src), w, h, "ao");
    }
    return f;
  }

  void fillStats(Frame& f) { f.stats = stats(f.tiles); }

  // The last frame's stats: timings from its timestamps, the plan, memory, tile counters
  // when the lists were read back.
  Stats stats(const TileLists& tiles) const {
    Stats st;
    st.passes = timestamps.read(&st.frameMs);
    for (PassId p : plan.passes) st.plannedPasses.emplace_back(toString(p));
    for (const vk::Image& img : images) st.bytesAllocated += img.bytes();
    st.bytesAllocated += drawLightsBuffer.bytes();
    st.bytesAllocated += tilesBuffer.bytes() + lightsBuffer.bytes() + readbackBuffer.bytes() +
                         cameraBuffer.bytes() + aoWhite.bytes();
    st.sceneBytes = scene->bytes();
    st.triangles = scene->triangles;
    st.drawsSkipped = plan.skippedDraws;
    st.notes = plan.notes;
    st.counters["lights"] = double(packed.lights.size());
    if (plan.has(PassId::GBuffer))
      st.counters["gbuffer_bytes_per_pixel"] =
          double(4 + plan.image(ImageId::GBuffer0)->bytesPerPixel +
                 plan.image(ImageId::GBuffer1)->bytesPerPixel +
                 plan.image(ImageId::GBuffer2)->bytesPerPixel);
    if (!tiles.counts.empty()) {
      double sum = 0;
      uint32_t mx = 0;
      for (uint32_t c : tiles.counts) {
        sum += c;
        mx = std::max(mx, c);
      }
      st.counters["lights_per_tile_mean"] = sum / double(tiles.counts.size());
      st.counters["lights_per_tile_max"] = mx;
      st.counters["tile_overflows"] = tiles.overflowTiles;
      st.counters["tile_dropped_lights"] = tiles.droppedPairs;
      if (tiles.overflowTiles > 0)
        st.notes.push_back(std::to_string(tiles.overflowTiles) + " tiles overflowed their " +
                           std::to_string(tiles.capacity) + "-light lists (" +
                           std::to_string(tiles.droppedPairs) +
                           " light-tile pairs dropped; raise the tile capacity)");
    }
    return st;
  }
};

Renderer::Renderer(std::shared_ptr<Context> context, const Settings& settings)
    : impl_(std::make_unique<Impl>(std::move(context), settings)) {}

Renderer::~Renderer() {
  // A destructor cannot report failure; the resources are released all the same.
  if (impl_) (void)vkDeviceWaitIdle(impl_->device.handle());
}

void Renderer::setSettings(const Settings& settings) {
  validate(settings, impl_->device.properties().limits.maxImageDimension2D);
  impl_->settings = settings;
}

const Settings& Renderer::settings() const {
  return impl_->settings;
}
const FramePlan& Renderer::plan() const {
  return impl_->plan;
}

namespace {
void checkCamera(const Camera& camera) {
  if (!(camera.zNear > 0.0f) || !(camera.yfov > 0.0f && camera.yfov < 3.14159f))
    throw Error("camera '" + camera.name + "': zNear must be > 0 and yfov in (0, pi)");
  if (camera.zFar > 0.0f && camera.zFar <= camera.zNear)
    throw Error("camera '" + camera.name + "': zFar must exceed zNear (or be 0 for infinite)");
}
}  // namespace

void Renderer::record(VkCommandBuffer cmd, const Scene& scene, const Camera& camera,
                      const HostTarget& target) {
  Impl& r = *impl_;
  checkCamera(camera);
  if (!target.image || target.width == 0 || target.height == 0)
    throw Error("Renderer::record: the host target needs an image and a size");
  const bool sameSize = target.width == r.settings.width && target.height == r.settings.height;
  const bool rgba8 =
      target.format == VK_FORMAT_R8G8B8A8_UNORM || target.format == VK_FORMAT_R8G8B8A8_SRGB;
  if (!sameSize && target.format != VK_FORMAT_R8G8B8A8_UNORM &&
      target.format != VK_FORMAT_B8G8R8A8_UNORM)
    throw Error(
        "Renderer::record: a host target of another size must be a UNORM format "
        "(the frame is blitted; an _SRGB target would be encoded twice)");
  r.prepare(scene, camera, false);
  r.recordFrame(cmd, false);
  r.recorded = true;
  vk::Image& ldr = r.image(ImageId::Ldr);
  vk::BarrierBatch batch;
  ldr.use(batch, vk::Use::TransferSrc);
  vk::ImageBarrierMasks in{target.stageBefore,  VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                           target.accessBefore, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                           target.layoutBefore, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL};
  batch.add(target.image, VK_IMAGE_ASPECT_COLOR_BIT, in);
  batch.flush(cmd);
  if (sameSize && rgba8) {
    // Same bytes either way: the tonemap already wrote sRGB-encoded values.
    VkImageCopy copy{};
    copy.srcSubresource = copy.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.extent = {target.width, target.height, 1};
    vkCmdCopyImage(cmd, ldr.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target.image,
                   VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
  } else {
    VkImageBlit blit{};
    blit.srcSubresource = blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.srcOffsets[1] = {int32_t(ldr.width()), int32_t(ldr.height()), 1};
    blit.dstOffsets[1] = {int32_t(target.width), int32_t(target.height), 1};
    vkCmdBlitImage(cmd, ldr.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target.image,
                   VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_LINEAR);
  }
  vk::ImageBarrierMasks out{VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, target.stageAfter,
                            VK_ACCESS_2_TRANSFER_WRITE_BIT,       target.accessAfter,
                            VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, target.layoutAfter};
  batch.add(target.image, VK_IMAGE_ASPECT_COLOR_BIT, out);
  batch.flush(cmd);
}

Frame Renderer::render(const Scene& scene, const Camera& camera) {
  Impl& r = *impl_;
  checkCamera(camera);
  r.prepare(scene, camera);
  r.device.submitAndWait([&](VkCommandBuffer cmd) { r.recordFrame(cmd); }, "frame");
  r.recorded = true;
  Frame f = r.decode(camera);
  r.fillStats(f);
  return f;
}

Stats Renderer::lastStats() const {
  if (!impl_->scene || !impl_->recorded) return {};
  return impl_->stats({});
}

}  // namespace gloam
