#pragma once
#include <vulkan/vulkan.h>

#include <memory>

#include "context.hpp"
#include "frame.hpp"
#include "frame_plan.hpp"
#include "scene.hpp"
#include "settings.hpp"

namespace gloam {

// A host application's image that Renderer::record() writes the tonemapped frame into
// (docs/embedding.md). Formats: R8G8B8A8 or B8G8R8A8, UNORM or SRGB; every target receives
// the frame correctly encoded (an _SRGB target holds the same sRGB bytes the PNG does, a
// UNORM target holds them as its values). A same-size R8G8B8A8 target with TRANSFER_DST
// usage is a copy; any other (BGRA order, another size: filtered in linear light) is drawn
// by a small fragment pass and needs COLOR_ATTACHMENT usage. Anything else is a
// gloam::Error naming the format or usage. Gloam transitions the image from layoutBefore,
// writes it, and leaves it in layoutAfter; the stage/access pairs say what the host did
// before and does after, so the barriers wait for exactly that.
struct HostTarget {
  VkImage image = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
  uint32_t width = 0, height = 0;
  VkImageUsageFlags usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT;  // as the host created the image
  VkImageLayout layoutBefore = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImageLayout layoutAfter = VK_IMAGE_LAYOUT_GENERAL;
  VkPipelineStageFlags2 stageBefore = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  VkAccessFlags2 accessBefore = VK_ACCESS_2_MEMORY_WRITE_BIT;
  VkPipelineStageFlags2 stageAfter = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  VkAccessFlags2 accessAfter = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
};

// What the host's submission of a frame recorded with Renderer::record() must signal: the
// Renderer's timeline semaphore to `value` (a VkSemaphoreSubmitInfo in vkQueueSubmit2's
// signal list). It tells Gloam the frame completed, so its resources can be reused and what
// it retired destroyed (docs/embedding.md).
struct FrameSignal {
  VkSemaphore semaphore = VK_NULL_HANDLE;
  uint64_t value = 0;
};

// How a Renderer runs alongside its host.
struct RendererOptions {
  // Frames that may be in flight (1..8): the host records frame k+1 into the next slot while
  // the GPU runs frame k. Each slot has its own per-frame buffers, descriptor sets and
  // timestamp queries; the frame's images are shared (the GPU runs the frames in order).
  uint32_t framesInFlight = 2;
  // Plan as if the device's texel-buffer views held at most this many texels (0: the
  // device's maxTexelBufferElements; a larger value is capped at it). Tests use it to run
  // the storage-buffer path a device with small views takes; an application may use it to
  // render what such a device renders.
  uint32_t maxTexelBufferElements = 0;
};

// Renders scenes with one Context. Owns the frame's images (allocated for the current
// plan only) and the uploaded scene (cached by Scene::geometryId()).
class Renderer {
 public:
  Renderer(std::shared_ptr<Context> context, const Settings& settings,
           const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Records, submits and waits for one frame, then reads back beauty, the requested AOVs
  // and the GPU timings. Throws gloam::Error on invalid input.
  Frame render(const Scene& scene, const Camera& camera);

  // Records one frame into the host's command buffer (which must be recording, on the
  // context's queue family) and writes it into `target`. Scene uploads and pipeline builds
  // happen before anything is recorded; invalid input throws then, never mid-recording.
  // Nothing is read back: the host submits, signals the returned FrameSignal, and reads its
  // own image. Recording while the previous frame recorded into the same frame slot has not
  // completed (its signal not reached) throws gloam::Error.
  FrameSignal record(VkCommandBuffer cmd, const Scene& scene, const Camera& camera,
                     const HostTarget& target);

  // The Stats of the newest completed frame render() or record() recorded: per-pass GPU ms
  // and frame ms from its timestamp queries, planned and culled passes, bytes per resource,
  // notes. Never waits: a frame whose signal the GPU has not reached yet is not reported.
  // Tile-list counters need the read-back of render() and are absent after record(). Empty
  // before the first completed frame.
  Stats lastStats() const;

  // The last prepared frame's graph in Graphviz DOT (gloam render --graph): passes in order
  // (culled ones greyed), resources with lifetimes and arena offsets, every read and write.
  std::string frameGraphDot() const;

  // Temporal reuse (Settings::temporal, docs/temporal.md): the next frame starts without
  // history, as after a camera cut. A resize or any other settings change resets it too; so
  // does a frame whose camera jumped (more than 25 % of the view distance or 30 degrees).
  void resetHistory();

  // Changes size, knobs, AOVs or view; the next frame reallocates only the images whose
  // description changed and rebuilds only the pipelines whose specialisation changed.
  void setSettings(const Settings& settings);
  const Settings& settings() const;
  const FramePlan& plan() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gloam
