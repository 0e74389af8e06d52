#pragma once
// Renderer::record's write into a host's image (docs/embedding.md): which formats and usages
// are accepted and how each is written, the views Gloam makes of host images, and the pass.
#include <vector>

#include "gloam/renderer.hpp"
#include "graph/frame_graph.h"
#include "vk/retire.h"

namespace gloam {

namespace vk {
class Device;
}

enum class HostWrite {
  Copy,  // same size, R8G8B8A8: the sRGB-encoded bytes are the target's bytes
  Draw,  // PresentPass: another order or size
};

// How `t` is written for a frame of `width` x `height`; throws gloam::Error naming the format
// or the missing usage when it cannot be (and the device's support for the format).
HostWrite checkHostTarget(vk::Device& device, const HostTarget& t, uint32_t width,
                          uint32_t height);

// The colour-attachment views Gloam makes of host images, a few kept (a swapchain's images
// come round again); one pushed out is retired after the frames that used it.
class HostViews {
 public:
  explicit HostViews(vk::Device& device) : device_(device) {}
  ~HostViews();
  HostViews(const HostViews&) = delete;
  HostViews& operator=(const HostViews&) = delete;
  VkImageView get(VkImage image, VkFormat format, vk::RetireQueue& retire, uint64_t serial);

 private:
  struct Entry {
    VkImage image;
    VkFormat format;
    VkImageView view;
    uint64_t lastUsed;
  };
  vk::Device& device_;
  std::vector<Entry> entries_;
};

// The "host_target" pass: the display image into the host's image (copy or PresentPass),
// which enters in the host's layoutBefore and leaves in its layoutAfter.
void addHostTarget(graph::FrameGraph& g, graph::ImageRef ldr, const HostTarget& t, HostWrite how,
                   VkImageView view);

}  // namespace gloam
