// Renderer: plans a frame, allocates what the plan needs, records the passes in pipeline
// order (DESIGN.md §1) and reads back the outputs. The one place that orders passes.
#include "gloam/renderer.hpp"

#include <array>
#include <cstring>
#include <optional>

#include "frame/readback.h"
#include "gloam/error.hpp"
#include "passes/gbuffer_pass.h"
#include "passes/preview_shade_pass.h"
#include "scene/gpu_scene.h"
#include "shared/depth.h"
#include "shared/gpu_types.h"
#include "vk/device.h"
#include "vk/timestamps.h"

namespace gloam {

namespace {

VkImageUsageFlags usageFor(ImageId id) {
  const VkImageUsageFlags readable = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  switch (id) {
    case ImageId::Depth: return readable | VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
    case ImageId::Hdr:
      return readable | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_STORAGE_BIT;
    default: return readable | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
  }
}

// Where each read-back image lands in the host-visible buffer.
struct ReadbackSlot {
  ImageId image;
  VkDeviceSize offset;
  VkDeviceSize bytes;
};

}  // namespace

struct Renderer::Impl {
  std::shared_ptr<Context> context;
  vk::Device& device;
  Settings settings;
  FramePlan plan;
  bool haveFrameImages = false;

  std::array<vk::Image, size_t(ImageId::Count)> images;
  std::unique_ptr<GpuScene> scene;
  vk::DescriptorPool pool;
  vk::Buffer cameraBuffer;
  vk::Buffer readbackBuffer;
  VkDeviceSize emissiveOffset = 0;  // emissive copy of hdr, taken before shading
  std::vector<ReadbackSlot> slots;
  vk::Timestamps timestamps;

  // Pipelines, rebuilt when the variant they were built for changes.
  struct PipelineKey {
    bool mask = false;
    bool hdr32 = false;
    bool operator==(const PipelineKey&) const = default;
  };
  std::optional<PipelineKey> pipelineKey;
  GBufferPass gbuffer;
  PreviewShadePass preview;
  VkDescriptorSet frameSet = VK_NULL_HANDLE;

  Impl(std::shared_ptr<Context> ctx, const Settings& s)
      : context(std::move(ctx)),
        device(context->device()),
        settings(s),
        pool(device, "renderer.pool", 16),
        cameraBuffer(device, "frame.camera", sizeof(shared::GpuCamera),
                     VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true),
        timestamps(device, 32) {
    validate(settings, device.properties().limits.maxImageDimension2D);
  }

  vk::Image& image(ImageId id) { return images[size_t(id)]; }

  void prepare(const Scene& sc) {
    validate(settings, device.properties().limits.maxImageDimension2D);
    const SceneFeatures features = sc.features();
    FramePlan next = planFrame(features, settings);

    if (!scene || scene->geometryId != sc.geometryId()) {
      scene.reset();
      scene = GpuScene::upload(device, sc);
      frameSet = VK_NULL_HANDLE;
    }

    PipelineKey key{features.maskDraws > 0, settings.hdr32};
    if (!pipelineKey || !(*pipelineKey == key)) {
      vkDeviceWaitIdle(device.handle());
      pool = vk::DescriptorPool(device, "renderer.pool", 16);
      frameSet = VK_NULL_HANDLE;
      gbuffer = GBufferPass::create(device, features, next.image(ImageId::Hdr)->format);
      preview = PreviewShadePass::create(device, settings.hdr32, pool);
      pipelineKey = key;
      haveFrameImages = false;
    }

    // Images only for the plan; reallocated when their size or format changes.
    bool imagesChanged = !haveFrameImages;
    for (const ImagePlan& ip : next.images) {
      vk::Image& img = image(ip.id);
      if (img && img.width() == ip.width && img.height() == ip.height &&
          img.format() == ip.format)
        continue;
      img = vk::Image(device, {"frame." + std::string(toString(ip.id)), ip.format, ip.width,
                               ip.height, 1, usageFor(ip.id)});
      imagesChanged = true;
    }
    for (size_t i = 0; i < images.size(); ++i) {
      if (!next.image(ImageId(i)) && images[i]) {
        images[i] = vk::Image();
        imagesChanged = true;
      }
    }
    plan = std::move(next);
    if (imagesChanged) {
      preview.bindImages(device, {image(ImageId::Depth), image(ImageId::GBuffer0),
                                  image(ImageId::GBuffer1)},
                         {image(ImageId::Hdr)});
      allocateReadback();
      haveFrameImages = true;
    }
    if (!frameSet) {
      frameSet = pool.allocate(gbuffer.opaque.setLayout(0), "gbuffer.frame.set");
      vk::DescriptorWriter(frameSet)
          .buffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cameraBuffer.handle())
          .buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, scene->materials.handle())
          .commit(device.handle());
    }
  }

  void allocateReadback() {
    slots.clear();
    VkDeviceSize offset = 0;
    for (const ImagePlan& ip : plan.images) {
      slots.push_back({ip.id, offset, ip.bytes()});
      offset += (ip.bytes() + 255) / 256 * 256;
    }
    emissiveOffset = offset;
    offset += plan.image(ImageId::Hdr)->bytes();
    readbackBuffer = vk::Buffer(device, "frame.readback", offset,
                                VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
  }

  void copyToReadback(VkCommandBuffer cmd, vk::Image& img, VkDeviceSize offset) {
    VkBufferImageCopy region{};
    region.bufferOffset = offset;
    region.imageSubresource = {img.aspect(), 0, 0, 1};
    region.imageExtent = {img.width(), img.height(), 1};
    vkCmdCopyImageToBuffer(cmd, img.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                           readbackBuffer.handle(), 1, &region);
  }

  void updateCamera(const Camera& camera) {
    shared::GpuCamera c{};
    const float aspect = float(settings.width) / float(settings.height);
    c.view = camera.view();
    c.proj = camera.projection(aspect);
    c.viewProj = c.proj * c.view;
    c.invViewProj = glm::inverse(c.viewProj);
    c.position = glm::vec4(camera.position(), 1.0f);
    glm::vec2 ab = shared::reversedZTerms(camera.zNear, camera.zFar);
    c.depthParams = glm::vec4(camera.zNear, camera.zFar, ab.x, ab.y);
    c.viewport = glm::vec4(settings.width, settings.height, 1.0f / settings.width,
                           1.0f / settings.height);
    std::memcpy(cameraBuffer.mapped(), &c, sizeof(c));
  }

  PreviewShadePass::Settings previewLight(const Scene& sc) const {
    PreviewShadePass::Settings s;
    for (const Light& l : sc.lights) {
      if (l.type == LightType::Directional) {
        s.lightDirection = l.direction;
        s.lightColor = l.color * l.intensity;
        break;
      }
    }
    return s;
  }

  // The frame, in pipeline order. Only the passes in the plan are recorded.
  void recordFrame(VkCommandBuffer cmd, const Scene& sc, bool wantEmissive) {
    vk::BarrierBatch barriers;
    timestamps.reset(cmd);
    vk::Image& depth = image(ImageId::Depth);
    vk::Image& gb0 = image(ImageId::GBuffer0);
    vk::Image& gb1 = image(ImageId::GBuffer1);
    vk::Image& gb2 = image(ImageId::GBuffer2);
    vk::Image& hdr = image(ImageId::Hdr);

    // G-buffer: rasterize opaque and masked surfaces once; every later pass reads it
    // instead of re-running geometry (the point of deferred shading).
    if (plan.has(PassId::GBuffer)) {
      for (vk::Image* img : {&gb0, &gb1, &gb2, &hdr}) {
        img->use(barriers, vk::Use::Undefined);
        img->use(barriers, vk::Use::ColorAttachment);
      }
      depth.use(barriers, vk::Use::Undefined);
      depth.use(barriers, vk::Use::DepthAttachment);
      barriers.flush(cmd);
      vk::PassScope scope(device, cmd, &timestamps, "gbuffer");
      gbuffer.record(device, cmd, {*scene, frameSet}, {depth, gb0, gb1, gb2, hdr});
    }

    // Emissive AOV: the HDR target holds only emissive until shading adds light to it.
    if (wantEmissive) {
      hdr.use(barriers, vk::Use::TransferSrc);
      barriers.flush(cmd);
      copyToReadback(cmd, hdr, emissiveOffset);
    }

    // Preview shading: a stand-in beauty until ShadingPass exists.
    if (plan.has(PassId::PreviewShade)) {
      depth.use(barriers, vk::Use::SampledCompute);
      gb0.use(barriers, vk::Use::SampledCompute);
      gb1.use(barriers, vk::Use::SampledCompute);
      hdr.use(barriers, vk::Use::StorageReadWriteCompute);
      barriers.flush(cmd);
      vk::PassScope scope(device, cmd, &timestamps, "preview_shade");
      preview.record(cmd, {depth, gb0, gb1}, {hdr}, previewLight(sc));
    }

    // Read back every planned image for the CPU (AOVs, beauty, tests).
    for (const ReadbackSlot& slot : slots) image(slot.image).use(barriers, vk::Use::TransferSrc);
    barriers.flush(cmd);
    for (const ReadbackSlot& slot : slots) copyToReadback(cmd, image(slot.image), slot.offset);
    barriers.addBuffer(readbackBuffer.handle(), VK_PIPELINE_STAGE_2_COPY_BIT,
                       VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                       VK_ACCESS_2_HOST_READ_BIT);
    barriers.flush(cmd);
  }

  const uint8_t* slotData(ImageId id) const {
    for (const ReadbackSlot& s : slots)
      if (s.image == id) return static_cast<const uint8_t*>(readbackBuffer.mapped()) + s.offset;
    return nullptr;
  }

  Frame decode(const Camera& camera, bool wantEmissive) {
    Frame f;
    f.width = settings.width;
    f.height = settings.height;
    const uint32_t w = f.width, h = f.height;
    const bool is32 = settings.hdr32;
    f.beauty = readback::hdr(slotData(ImageId::Hdr), is32, w, h, "", {"R", "G", "B", "A"});
    f.ldrRgba8 = readback::toLdr(f.beauty);
    auto gb0 = slotData(ImageId::GBuffer0);
    auto gb2 = slotData(ImageId::GBuffer2);
    auto depth = reinterpret_cast<const float*>(slotData(ImageId::Depth));
    if (plan.aovs.has(Aov::Albedo)) f.aovs[Aov::Albedo] = readback::albedo(gb0, w, h);
    if (plan.aovs.has(Aov::Normal))
      f.aovs[Aov::Normal] = readback::normal(
          reinterpret_cast<const int16_t*>(slotData(ImageId::GBuffer1)), depth, w, h);
    if (plan.aovs.has(Aov::Depth))
      f.aovs[Aov::Depth] = readback::depth(depth, w, h, camera.zNear, camera.zFar);
    if (plan.aovs.has(Aov::Roughness)) f.aovs[Aov::Roughness] = readback::roughness(gb2, w, h);
    if (plan.aovs.has(Aov::Metallic)) f.aovs[Aov::Metallic] = readback::metallic(gb2, w, h);
    if (wantEmissive) {
      const uint8_t* base = static_cast<const uint8_t*>(readbackBuffer.mapped());
      f.aovs[Aov::Emissive] =
          readback::hdr(base + emissiveOffset, is32, w, h, "emissive", {"R", "G", "B"});
    }
    return f;
  }
};

Renderer::Renderer(std::shared_ptr<Context> context, const Settings& settings)
    : impl_(std::make_unique<Impl>(std::move(context), settings)) {}

Renderer::~Renderer() {
  if (impl_) vkDeviceWaitIdle(impl_->device.handle());
}

void Renderer::setSettings(const Settings& settings) {
  validate(settings, impl_->device.properties().limits.maxImageDimension2D);
  impl_->settings = settings;
}

const Settings& Renderer::settings() const { return impl_->settings; }
const FramePlan& Renderer::plan() const { return impl_->plan; }

Frame Renderer::render(const Scene& scene, const Camera& camera) {
  Impl& r = *impl_;
  if (!(camera.zNear > 0.0f) || !(camera.yfov > 0.0f && camera.yfov < 3.14159f))
    throw Error("camera '" + camera.name + "': zNear must be > 0 and yfov in (0, pi)");
  if (camera.zFar > 0.0f && camera.zFar <= camera.zNear)
    throw Error("camera '" + camera.name + "': zFar must exceed zNear (or be 0 for infinite)");
  r.prepare(scene);
  r.updateCamera(camera);
  const bool wantEmissive = r.plan.aovs.has(Aov::Emissive);
  r.device.submitAndWait([&](VkCommandBuffer cmd) { r.recordFrame(cmd, scene, wantEmissive); },
                         "frame");
  Frame f = r.decode(camera, wantEmissive);
  f.stats.passes = r.timestamps.read(&f.stats.frameMs);
  for (PassId p : r.plan.passes) f.stats.plannedPasses.emplace_back(toString(p));
  for (const vk::Image& img : r.images) f.stats.bytesAllocated += img.bytes();
  f.stats.bytesAllocated += r.readbackBuffer.bytes() + r.cameraBuffer.bytes();
  f.stats.sceneBytes = r.scene->bytes();
  f.stats.triangles = r.scene->triangles;
  f.stats.drawsSkipped = r.plan.skippedDraws;
  f.stats.notes = r.plan.notes;
  f.stats.counters["gbuffer_bytes_per_pixel"] = 16;
  return f;
}

}  // namespace gloam
