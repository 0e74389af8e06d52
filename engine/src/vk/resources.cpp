#include "vk/resources.h"

#include <cstring>
#include <utility>

#include "gloam/error.hpp"
#include "vk/check.h"
#include "vk/device.h"

namespace gloam::vk {

bool isDepthFormat(VkFormat f) {
  return f == VK_FORMAT_D32_SFLOAT || f == VK_FORMAT_D16_UNORM ||
         f == VK_FORMAT_D24_UNORM_S8_UINT || f == VK_FORMAT_D32_SFLOAT_S8_UINT;
}

uint32_t formatBytes(VkFormat f) {
  switch (f) {
    case VK_FORMAT_R8_UNORM:
      return 1;
    case VK_FORMAT_R16_SFLOAT:
      return 2;
    case VK_FORMAT_R8G8B8A8_UNORM:
    case VK_FORMAT_R8G8B8A8_SRGB:
    case VK_FORMAT_R16G16_SNORM:
    case VK_FORMAT_R16G16_SFLOAT:
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_R32_UINT:
    case VK_FORMAT_D32_SFLOAT:
    case VK_FORMAT_B10G11R11_UFLOAT_PACK32:
    case VK_FORMAT_A2B10G10R10_UNORM_PACK32:
      return 4;
    case VK_FORMAT_R16G16B16A16_SFLOAT:
    case VK_FORMAT_R32G32_SFLOAT:
      return 8;
    case VK_FORMAT_R32G32B32A32_SFLOAT:
      return 16;
    default:
      throw Error("formatBytes: unhandled VkFormat " + std::to_string(int(f)));
  }
}

Image::Image(Device& device, const ImageDesc& desc) : device_(&device), desc_(desc) {
  if (desc.width == 0 || desc.height == 0)
    throw Error("image '" + desc.name + "': zero size " + std::to_string(desc.width) + "x" +
                std::to_string(desc.height));
  const uint32_t maxDim = device.properties().limits.maxImageDimension2D;
  if (desc.width > maxDim || desc.height > maxDim)
    throw Error("image '" + desc.name + "': " + std::to_string(desc.width) + "x" +
                std::to_string(desc.height) + " exceeds the device limit " +
                std::to_string(maxDim));
  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = desc.format;
  info.extent = {desc.width, desc.height, 1};
  info.mipLevels = desc.mipLevels;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = desc.usage;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkDevice d = device.handle();
  check(vkCreateImage(d, &info, nullptr, &image_), "vkCreateImage", desc.name);
  device.objectCreated();
  device.name(image_, VK_OBJECT_TYPE_IMAGE, desc.name);
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(d, image_, &req);
  try {
    alloc_ = device.allocator().allocate(req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, desc.name);
    check(vkBindImageMemory(d, image_, alloc_.memory, alloc_.offset), "vkBindImageMemory",
          desc.name);
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = image_;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = desc.format;
    vi.subresourceRange = {aspect(), 0, desc.mipLevels, 0, 1};
    check(vkCreateImageView(d, &vi, nullptr, &view_), "vkCreateImageView", desc.name);
    device.objectCreated();
    device.name(view_, VK_OBJECT_TYPE_IMAGE_VIEW, desc.name + ".view");
    if (desc.mipLevels > 1) {
      for (uint32_t m = 0; m < desc.mipLevels; ++m) {
        vi.subresourceRange = {aspect(), m, 1, 0, 1};
        VkImageView v = VK_NULL_HANDLE;
        check(vkCreateImageView(d, &vi, nullptr, &v), "vkCreateImageView", desc.name);
        device.objectCreated();
        mipViews_.push_back(v);
        device.name(v, VK_OBJECT_TYPE_IMAGE_VIEW, desc.name + ".mip" + std::to_string(m));
      }
    } else {
      mipViews_.push_back(view_);
    }
  } catch (...) {
    destroy();
    throw;
  }
}

Image::~Image() {
  destroy();
}

Image& Image::operator=(Image&& o) noexcept {
  if (this != &o) {
    destroy();
    device_ = std::exchange(o.device_, nullptr);
    desc_ = std::move(o.desc_);
    image_ = std::exchange(o.image_, VK_NULL_HANDLE);
    view_ = std::exchange(o.view_, VK_NULL_HANDLE);
    mipViews_ = std::move(o.mipViews_);
    o.mipViews_.clear();
    alloc_ = std::exchange(o.alloc_, {});
    sync_ = o.sync_;
  }
  return *this;
}

void Image::destroy() {
  if (!device_) return;
  for (VkImageView v : mipViews_)
    if (v != view_) {
      vkDestroyImageView(device_->handle(), v, nullptr);
      device_->objectDestroyed();
    }
  mipViews_.clear();
  if (view_) {
    vkDestroyImageView(device_->handle(), view_, nullptr);
    device_->objectDestroyed();
  }
  if (image_) {
    vkDestroyImage(device_->handle(), image_, nullptr);
    device_->objectDestroyed();
  }
  device_->allocator().free(alloc_);
  view_ = VK_NULL_HANDLE;
  image_ = VK_NULL_HANDLE;
  device_ = nullptr;
}

VkImageAspectFlags Image::aspect() const {
  return isDepthFormat(desc_.format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
}

void Image::assume(Use u) {
  const UseInfo info = useInfo(u);
  sync_ = ImageSyncState{};
  sync_.layout = info.layout;
  sync_.writeStages = info.stage;
  sync_.readStages = info.stage;
  sync_.visibleAccess = info.access;
  sync_.visibleStages = info.stage;
}

void Image::use(BarrierBatch& batch, Use next) {
  if (auto m = transition(sync_, next)) batch.add(image_, aspect(), *m);
}

Buffer::Buffer(Device& device, const std::string& name, VkDeviceSize size, VkBufferUsageFlags usage,
               bool hostVisible)
    : device_(&device), size_(size) {
  if (size == 0) throw Error("buffer '" + name + "': zero size");
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  check(vkCreateBuffer(device.handle(), &info, nullptr, &buffer_), "vkCreateBuffer", name);
  device.objectCreated();
  device.name(buffer_, VK_OBJECT_TYPE_BUFFER, name);
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device.handle(), buffer_, &req);
  try {
    VkMemoryPropertyFlags props =
        hostVisible ? (VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT)
                    : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
    alloc_ = device.allocator().allocate(req, props, name);
    check(vkBindBufferMemory(device.handle(), buffer_, alloc_.memory, alloc_.offset),
          "vkBindBufferMemory", name);
  } catch (...) {
    destroy();
    throw;
  }
}

Buffer::~Buffer() {
  destroy();
}

Buffer& Buffer::operator=(Buffer&& o) noexcept {
  if (this != &o) {
    destroy();
    device_ = std::exchange(o.device_, nullptr);
    buffer_ = std::exchange(o.buffer_, VK_NULL_HANDLE);
    size_ = o.size_;
    alloc_ = std::exchange(o.alloc_, {});
  }
  return *this;
}

void Buffer::destroy() {
  if (!device_) return;
  if (buffer_) {
    vkDestroyBuffer(device_->handle(), buffer_, nullptr);
    device_->objectDestroyed();
  }
  device_->allocator().free(alloc_);
  buffer_ = VK_NULL_HANDLE;
  device_ = nullptr;
}

Buffer uploadBuffer(Device& device, const std::string& name, const void* data, size_t bytes,
                    VkBufferUsageFlags usage) {
  Buffer staging(device, name + ".staging", bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  std::memcpy(staging.mapped(), data, bytes);
  Buffer dst(device, name, bytes, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
  device.submitAndWait(
      [&](VkCommandBuffer cmd) {
        VkBufferCopy region{0, 0, bytes};
        vkCmdCopyBuffer(cmd, staging.handle(), dst.handle(), 1, &region);
      },
      "upload " + name);
  return dst;
}

}  // namespace gloam::vk
