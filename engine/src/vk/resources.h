#pragma once
#include <vulkan/vulkan.h>

#include <string>
#include <vector>

#include "vk/memory.h"
#include "vk/sync.h"

namespace gloam::vk {

class Device;

struct ImageDesc {
  std::string name;
  VkFormat format = VK_FORMAT_UNDEFINED;
  uint32_t width = 1, height = 1, mipLevels = 1;
  VkImageUsageFlags usage = 0;
};

// A 2D image with its view and memory, and the synchronization state of its last use.
class Image {
 public:
  Image() = default;
  Image(Device& device, const ImageDesc& desc);
  ~Image();
  Image(Image&& o) noexcept { *this = std::move(o); }
  Image& operator=(Image&& o) noexcept;

  VkImage handle() const { return image_; }
  VkImageView view() const { return view_; }  // all mips
  VkImageView mipView(uint32_t level) const { return mipViews_.at(level); }
  uint32_t mipLevels() const { return desc_.mipLevels; }
  VkFormat format() const { return desc_.format; }
  uint32_t width() const { return desc_.width; }
  uint32_t height() const { return desc_.height; }
  const std::string& name() const { return desc_.name; }
  VkImageAspectFlags aspect() const;
  uint64_t bytes() const { return alloc_.size; }
  explicit operator bool() const { return image_ != VK_NULL_HANDLE; }

  // Adds the barrier needed before `next` (if any) to `batch` and records the use.
  void use(BarrierBatch& batch, Use next);
  // Records that barriers written by hand (a per-mip blit chain) left the whole image in
  // `use`, so the next use() starts from there.
  void assume(Use use);
  const ImageSyncState& syncState() const { return sync_; }

 private:
  void destroy();
  Device* device_ = nullptr;
  ImageDesc desc_;
  VkImage image_ = VK_NULL_HANDLE;
  VkImageView view_ = VK_NULL_HANDLE;
  std::vector<VkImageView> mipViews_;  // one per level, for storage writes of a mip chain
  Allocation alloc_;
  ImageSyncState sync_;
};

// A buffer in device-local or (persistently mapped) host-visible memory.
class Buffer {
 public:
  Buffer() = default;
  Buffer(Device& device, const std::string& name, VkDeviceSize size, VkBufferUsageFlags usage,
         bool hostVisible);
  ~Buffer();
  Buffer(Buffer&& o) noexcept { *this = std::move(o); }
  Buffer& operator=(Buffer&& o) noexcept;

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  void* mapped() const { return alloc_.mapped; }
  uint64_t bytes() const { return alloc_.size; }
  explicit operator bool() const { return buffer_ != VK_NULL_HANDLE; }

 private:
  void destroy();
  Device* device_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  Allocation alloc_;
};

bool isDepthFormat(VkFormat f);
uint32_t formatBytes(VkFormat f);

// Uploads `bytes` into a device-local buffer through a staging buffer (one submit).
Buffer uploadBuffer(Device& device, const std::string& name, const void* data, size_t bytes,
                    VkBufferUsageFlags usage);

}  // namespace gloam::vk
