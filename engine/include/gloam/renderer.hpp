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
// (docs/embedding.md). Gloam transitions it from layoutBefore to TRANSFER_DST, copies
// (same size, RGBA8 UNORM or SRGB: the bytes are already sRGB-encoded) or blits (other
// sizes; UNORM targets) the frame in, and leaves it in layoutAfter. The stage/access
// pairs say what the host did before and does after, so the barriers wait for exactly that.
struct HostTarget {
  VkImage image = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
  uint32_t width = 0, height = 0;
  VkImageLayout layoutBefore = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImageLayout layoutAfter = VK_IMAGE_LAYOUT_GENERAL;
  VkPipelineStageFlags2 stageBefore = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  VkAccessFlags2 accessBefore = VK_ACCESS_2_MEMORY_WRITE_BIT;
  VkPipelineStageFlags2 stageAfter = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  VkAccessFlags2 accessAfter = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
};

// Renders scenes with one Context. Owns the frame's images (allocated for the current
// plan only) and the uploaded scene (cached by Scene::geometryId()).
class Renderer {
 public:
  Renderer(std::shared_ptr<Context> context, const Settings& settings);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Records, submits and waits for one frame, then reads back beauty, the requested AOVs
  // and the GPU timings. Throws gloam::Error on invalid input.
  Frame render(const Scene& scene, const Camera& camera);

  // Records one frame into the host's command buffer (which must be recording, on the
  // context's queue family) and writes it into `target`. Scene uploads and pipeline builds
  // happen before anything is recorded; invalid input throws then, never mid-recording.
  // Nothing is read back: the host submits, synchronizes and reads its own image.
  void record(VkCommandBuffer cmd, const Scene& scene, const Camera& camera,
              const HostTarget& target);

  // The Stats of the last frame render() or record() recorded: per-pass GPU ms and frame ms
  // from its timestamp queries, planned passes, bytes allocated, notes. For a host using
  // record(), call it only after the submission holding that frame has completed (it reads
  // the queries, waiting for them). Tile-list counters need the read-back of render() and
  // are absent after record(). Empty before the first frame.
  Stats lastStats() const;

  // Changes size, preset, AOVs or view; images are reallocated on the next frame if needed.
  void setSettings(const Settings& settings);
  const Settings& settings() const;
  const FramePlan& plan() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gloam
