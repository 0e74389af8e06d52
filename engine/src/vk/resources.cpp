#include "vk/resources.h"

#include <atomic>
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
    case VK_FORMAT_B8G8R8A8_UNORM:
    case VK_FORMAT_B8G8R8A8_SRGB:
    case VK_FORMAT_R16G16_SNORM:
    case VK_FORMAT_R16G16_SFLOAT:
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_R32_UINT:
    case VK_FORMAT_D32_SFLOAT:
    case VK_FORMAT_B10G11R11_UFLOAT_PACK32:
    case VK_FORMAT_A2B10G10R10_UNORM_PACK32:
      return 4;
    case VK_FORMAT_R16G16B16A16_SFLOAT:
    case VK_FORMAT_R16G16B16A16_UNORM:
    case VK_FORMAT_R32G32_SFLOAT:
      return 8;
    case VK_FORMAT_R32G32B32A32_SFLOAT:
      return 16;
    default:
      throw Error("formatBytes: unhandled VkFormat " + std::to_string(int(f)));
  }
}

namespace {
VkImageCreateInfo imageInfo(const ImageDesc& desc) {
  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = desc.format;
  info.extent = {desc.width, desc.height, 1};
  info.mipLevels = desc.mipLevels;
  info.arrayLayers = desc.layers;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = desc.usage;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  return info;
}

VkBufferCreateInfo bufferInfo(VkDeviceSize size, VkBufferUsageFlags usage) {
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  return info;
}
}  // namespace

VkMemoryRequirements Image::requirements(Device& device, const ImageDesc& desc) {
  const VkImageCreateInfo info = imageInfo(desc);
  VkDeviceImageMemoryRequirements q{VK_STRUCTURE_TYPE_DEVICE_IMAGE_MEMORY_REQUIREMENTS};
  q.pCreateInfo = &info;
  VkMemoryRequirements2 r{VK_STRUCTURE_TYPE_MEMORY_REQUIREMENTS_2};
  vkGetDeviceImageMemoryRequirements(device.handle(), &q, &r);
  return r.memoryRequirements;
}

uint64_t nextResourceUid() {
  static std::atomic<uint64_t> next{0};
  return ++next;
}

void Image::create(Device& device, const ImageDesc& desc) {
  uid_ = nextResourceUid();
  if (desc.width == 0 || desc.height == 0)
    throw Error("image '" + desc.name + "': zero size " + std::to_string(desc.width) + "x" +
                std::to_string(desc.height));
  const uint32_t maxDim = device.properties().limits.maxImageDimension2D;
  if (desc.width > maxDim || desc.height > maxDim)
    throw Error("image '" + desc.name + "': " + std::to_string(desc.width) + "x" +
                std::to_string(desc.height) + " exceeds the device limit " +
                std::to_string(maxDim));
  const VkImageCreateInfo info = imageInfo(desc);
  check(vkCreateImage(device.handle(), &info, nullptr, &image_), "vkCreateImage", desc.name);
  device.objectCreated();
  device.name(image_, VK_OBJECT_TYPE_IMAGE, desc.name);
  sync_ = SyncState(desc.mipLevels, desc.layers);
}

Image::Image(Device& device, const ImageDesc& desc) : device_(&device), desc_(desc) {
  create(device, desc);
  try {
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(device.handle(), image_, &req);
    alloc_ = device.allocator().allocate(req, MemoryUsage::GpuOnly, desc.name);
    check(vkBindImageMemory(device.handle(), image_, alloc_.memory, alloc_.offset),
          "vkBindImageMemory", desc.name);
    createViews();
  } catch (...) {
    destroy();
    throw;
  }
}

Image::Image(Device& device, const ImageDesc& desc, const Placement& placement)
    : device_(&device), desc_(desc), ownsMemory_(false) {
  create(device, desc);
  try {
    check(vkBindImageMemory(device.handle(), image_, placement.memory, placement.offset),
          "vkBindImageMemory", desc.name);
    createViews();
  } catch (...) {
    destroy();
    throw;
  }
}

void Image::createViews() {
  // An image only copied to and from (a frame graph's read-back copy) has no views.
  const VkImageUsageFlags viewUsage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_STORAGE_BIT |
                                      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
                                      VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
  if (!(desc_.usage & viewUsage)) return;
  VkDevice d = device_->handle();
  VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vi.image = image_;
  vi.viewType = desc_.layers > 1 ? VK_IMAGE_VIEW_TYPE_2D_ARRAY : VK_IMAGE_VIEW_TYPE_2D;
  vi.format = desc_.format;
  vi.subresourceRange = {aspect(), 0, desc_.mipLevels, 0, desc_.layers};
  check(vkCreateImageView(d, &vi, nullptr, &view_), "vkCreateImageView", desc_.name);
  device_->objectCreated();
  device_->name(view_, VK_OBJECT_TYPE_IMAGE_VIEW, desc_.name + ".view");
  if (desc_.mipLevels > 1) {
    for (uint32_t m = 0; m < desc_.mipLevels; ++m) {
      vi.subresourceRange = {aspect(), m, 1, 0, desc_.layers};
      VkImageView v = VK_NULL_HANDLE;
      check(vkCreateImageView(d, &vi, nullptr, &v), "vkCreateImageView", desc_.name);
      device_->objectCreated();
      mipViews_.push_back(v);
      device_->name(v, VK_OBJECT_TYPE_IMAGE_VIEW, desc_.name + ".mip" + std::to_string(m));
    }
    if (desc_.usage & VK_IMAGE_USAGE_STORAGE_BIT) {
      for (uint32_t m = 1; m < desc_.mipLevels; ++m) {
        vi.subresourceRange = {aspect(), m, desc_.mipLevels - m, 0, desc_.layers};
        VkImageView v = VK_NULL_HANDLE;
        check(vkCreateImageView(d, &vi, nullptr, &v), "vkCreateImageView", desc_.name);
        device_->objectCreated();
        tailViews_.push_back(v);
        device_->name(v, VK_OBJECT_TYPE_IMAGE_VIEW, desc_.name + ".from_mip" + std::to_string(m));
      }
    }
  } else {
    mipViews_.push_back(view_);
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
    tailViews_ = std::move(o.tailViews_);
    o.tailViews_.clear();
    alloc_ = std::exchange(o.alloc_, {});
    ownsMemory_ = o.ownsMemory_;
    sync_ = o.sync_;
    uid_ = std::exchange(o.uid_, 0);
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
  for (VkImageView v : tailViews_) {
    vkDestroyImageView(device_->handle(), v, nullptr);
    device_->objectDestroyed();
  }
  tailViews_.clear();
  if (view_) {
    vkDestroyImageView(device_->handle(), view_, nullptr);
    device_->objectDestroyed();
  }
  if (image_) {
    vkDestroyImage(device_->handle(), image_, nullptr);
    device_->objectDestroyed();
  }
  if (ownsMemory_) device_->allocator().free(alloc_);
  view_ = VK_NULL_HANDLE;
  image_ = VK_NULL_HANDLE;
  device_ = nullptr;
}

VkImageAspectFlags Image::aspect() const {
  return isDepthFormat(desc_.format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
}

void Image::assume(Use u) {
  sync_.assume(u);
}

void Image::use(BarrierBatch& batch, Use next, SubRange range) {
  std::vector<RangeBarrier> barriers;
  sync_.use(next, range, barriers);
  for (const RangeBarrier& b : barriers) batch.add(image_, aspect(), b);
}

VkMemoryRequirements Buffer::requirements(Device& device, VkDeviceSize size,
                                          VkBufferUsageFlags usage) {
  const VkBufferCreateInfo info = bufferInfo(size, usage);
  VkDeviceBufferMemoryRequirements q{VK_STRUCTURE_TYPE_DEVICE_BUFFER_MEMORY_REQUIREMENTS};
  q.pCreateInfo = &info;
  VkMemoryRequirements2 r{VK_STRUCTURE_TYPE_MEMORY_REQUIREMENTS_2};
  vkGetDeviceBufferMemoryRequirements(device.handle(), &q, &r);
  return r.memoryRequirements;
}

void Buffer::create(Device& device, const std::string& name, VkDeviceSize size,
                    VkBufferUsageFlags usage) {
  if (size == 0) throw Error("buffer '" + name + "': zero size");
  uid_ = nextResourceUid();
  name_ = name;
  const VkBufferCreateInfo info = bufferInfo(size, usage);
  check(vkCreateBuffer(device.handle(), &info, nullptr, &buffer_), "vkCreateBuffer", name);
  device.objectCreated();
  device.name(buffer_, VK_OBJECT_TYPE_BUFFER, name);
}

Buffer::Buffer(Device& device, const std::string& name, VkDeviceSize size, VkBufferUsageFlags usage,
               MemoryUsage memory)
    : device_(&device), size_(size) {
  create(device, name, size, usage);
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device.handle(), buffer_, &req);
  try {
    alloc_ = device.allocator().allocate(req, memory, name);
    check(vkBindBufferMemory(device.handle(), buffer_, alloc_.memory, alloc_.offset),
          "vkBindBufferMemory", name);
  } catch (...) {
    destroy();
    throw;
  }
}

Buffer::Buffer(Device& device, const std::string& name, VkDeviceSize size, VkBufferUsageFlags usage,
               const Placement& placement)
    : device_(&device), size_(size), ownsMemory_(false) {
  create(device, name, size, usage);
  try {
    check(vkBindBufferMemory(device.handle(), buffer_, placement.memory, placement.offset),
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
    name_ = std::move(o.name_);
    alloc_ = std::exchange(o.alloc_, {});
    ownsMemory_ = o.ownsMemory_;
    sync_ = o.sync_;
    uid_ = std::exchange(o.uid_, 0);
    texelViews_ = std::exchange(o.texelViews_, {});
  }
  return *this;
}

VkDeviceSize Buffer::texelCount(VkFormat format) const {
  const VkDeviceSize texel = formatBytes(format);
  const VkDeviceSize limit = device_ ? device_->properties().limits.maxTexelBufferElements : 0;
  return std::min<VkDeviceSize>(size_ / texel, limit);
}

VkBufferView Buffer::texelView(VkFormat format) {
  for (const auto& [f, view] : texelViews_)
    if (f == format) return view;
  const VkDeviceSize texels = texelCount(format);
  if (texels == 0)
    throw Error("buffer '" + name_ + "': too small for one texel of its texel buffer view");
  VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
  info.buffer = buffer_;
  info.format = format;
  info.offset = 0;
  info.range = texels * formatBytes(format);
  VkBufferView view = VK_NULL_HANDLE;
  const std::string name = name_ + ".texels" + std::to_string(texelViews_.size());
  check(vkCreateBufferView(device_->handle(), &info, nullptr, &view), "vkCreateBufferView", name);
  device_->objectCreated();
  device_->name(view, VK_OBJECT_TYPE_BUFFER_VIEW, name);
  texelViews_.emplace_back(format, view);
  return view;
}

void Buffer::destroy() {
  if (!device_) return;
  for (const auto& [f, view] : texelViews_) {
    vkDestroyBufferView(device_->handle(), view, nullptr);
    device_->objectDestroyed();
  }
  texelViews_.clear();
  if (buffer_) {
    vkDestroyBuffer(device_->handle(), buffer_, nullptr);
    device_->objectDestroyed();
  }
  if (ownsMemory_) device_->allocator().free(alloc_);
  buffer_ = VK_NULL_HANDLE;
  device_ = nullptr;
}

void Buffer::flush() const {
  if (device_) device_->allocator().flush(alloc_);
}

void Buffer::invalidate() const {
  if (device_) device_->allocator().invalidate(alloc_);
}

Buffer uploadBuffer(Device& device, const std::string& name, const void* data, size_t bytes,
                    VkBufferUsageFlags usage) {
  Buffer staging(device, name + ".staging", bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                 MemoryUsage::Upload);
  std::memcpy(staging.mapped(), data, bytes);
  staging.flush();
  Buffer dst(device, name, bytes, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::GpuOnly);
  device.submitAndWait(
      [&](VkCommandBuffer cmd) {
        VkBufferCopy region{0, 0, bytes};
        vkCmdCopyBuffer(cmd, staging.handle(), dst.handle(), 1, &region);
      },
      "upload " + name);
  // The copy is the buffer's last write: a frame graph's first read waits for it.
  std::vector<RangeBarrier> none;
  dst.syncState().use(Use::TransferDst, {}, none);
  return dst;
}

}  // namespace gloam::vk
