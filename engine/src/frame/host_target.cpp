#include "frame/host_target.h"

#include <string>

#include "gloam/error.hpp"
#include "graph/executor.h"
#include "passes/present_pass.h"
#include "vk/check.h"
#include "vk/device.h"

namespace gloam {

namespace {

bool isRgba8(VkFormat f) {
  return f == VK_FORMAT_R8G8B8A8_UNORM || f == VK_FORMAT_R8G8B8A8_SRGB;
}
bool isSrgb(VkFormat f) {
  return f == VK_FORMAT_R8G8B8A8_SRGB || f == VK_FORMAT_B8G8R8A8_SRGB;
}
bool supported(VkFormat f) {
  return isRgba8(f) || f == VK_FORMAT_B8G8R8A8_UNORM || f == VK_FORMAT_B8G8R8A8_SRGB;
}

}  // namespace

HostWrite checkHostTarget(vk::Device& device, const HostTarget& t, uint32_t width,
                          uint32_t height) {
  const std::string what = "Renderer::record: host target format " + std::to_string(int(t.format));
  if (!t.image || t.width == 0 || t.height == 0)
    throw Error("Renderer::record: the host target needs an image and a size");
  if (!supported(t.format))
    throw Error(what +
                " is not supported (R8G8B8A8 or B8G8R8A8, UNORM or SRGB: Gloam writes 8-bit "
                "display images)");
  const uint32_t maxDim = device.properties().limits.maxImageDimension2D;
  if (t.width > maxDim || t.height > maxDim)
    throw Error("Renderer::record: host target " + std::to_string(t.width) + "x" +
                std::to_string(t.height) + " exceeds the device limit " + std::to_string(maxDim));
  const bool sameSize = t.width == width && t.height == height;
  if (sameSize && isRgba8(t.format) && (t.usage & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
    return HostWrite::Copy;
  if (!(t.usage & VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT))
    throw Error(what + (sameSize ? "" : " at another size") +
                " is drawn into: it needs VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT in HostTarget::usage"
                " (a same-size R8G8B8A8 target with TRANSFER_DST usage is copied instead)");
  VkFormatProperties props;
  vkGetPhysicalDeviceFormatProperties(device.physical(), t.format, &props);
  if (!(props.optimalTilingFeatures & VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT))
    throw Error(what + " cannot be a colour attachment on this device");
  return HostWrite::Draw;
}

HostViews::~HostViews() {
  for (const Entry& e : entries_) {
    vkDestroyImageView(device_.handle(), e.view, nullptr);
    device_.objectDestroyed();
  }
}

VkImageView HostViews::get(VkImage image, VkFormat format, vk::RetireQueue& retire,
                           uint64_t serial) {
  for (Entry& e : entries_)
    if (e.image == image && e.format == format) {
      e.lastUsed = serial;
      return e.view;
    }
  // A swapchain has two to four images; more distinct images than that means old ones are
  // gone: the least recently used view is retired after its last frame.
  constexpr size_t kKept = 8;
  if (entries_.size() >= kKept) {
    auto oldest = entries_.begin();
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if (it->lastUsed < oldest->lastUsed) oldest = it;
    struct Retired {
      vk::Device* device;
      VkImageView view;
      Retired(vk::Device* d, VkImageView v) : device(d), view(v) {}
      Retired(Retired&& o) noexcept : device(o.device), view(std::exchange(o.view, nullptr)) {}
      ~Retired() {
        if (view) {
          vkDestroyImageView(device->handle(), view, nullptr);
          device->objectDestroyed();
        }
      }
    };
    retire.retire(oldest->lastUsed, Retired(&device_, oldest->view));
    entries_.erase(oldest);
  }
  VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vi.image = image;
  vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
  vi.format = format;
  vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkImageView view = VK_NULL_HANDLE;
  vk::check(vkCreateImageView(device_.handle(), &vi, nullptr, &view), "vkCreateImageView",
            "host.target.view");
  device_.objectCreated();
  device_.name(view, VK_OBJECT_TYPE_IMAGE_VIEW, "host.target.view");
  entries_.push_back({image, format, view, serial});
  return view;
}

void addHostTarget(graph::FrameGraph& g, graph::ImageRef ldr, const HostTarget& t, HostWrite how,
                   VkImageView view) {
  vk::SyncState before(1, 1);
  before.setAll({t.layoutBefore, t.stageBefore, t.accessBefore, 0, 0, 0});
  const graph::ImageRef host =
      g.importRawImage(t.image, how == HostWrite::Draw ? view : VK_NULL_HANDLE,
                       {"host.target", t.format, t.width, t.height}, before,
                       {t.layoutAfter, t.stageAfter, t.accessAfter});
  if (how == HostWrite::Draw) {
    PresentPass::add(g, ldr, host, !isSrgb(t.format));
    return;
  }
  g.addPass("host_target", [&](graph::PassBuilder& b) {
    b.use(ldr, vk::Use::TransferSrc);
    b.use(host, vk::Use::TransferDst);
    const uint32_t w = t.width, h = t.height;
    b.execute([=](graph::PassContext& c) {
      VkImageCopy region{};
      region.srcSubresource = region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      region.extent = {w, h, 1};
      vkCmdCopyImage(c.cmd(), c.imageHandle(ldr), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                     c.imageHandle(host), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    });
  });
}

}  // namespace gloam
