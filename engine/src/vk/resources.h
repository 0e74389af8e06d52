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
  uint32_t layers = 1;
};

// Where a resource lives when it does not own its memory: a frame graph places transient
// resources whose lifetimes do not overlap at overlapping offsets of one arena (aliasing).
struct Placement {
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize offset = 0;
};

// A 2D image (or 2D array) with its views and memory, and the synchronization state of
// every subresource.
class Image {
 public:
  Image() = default;
  Image(Device& device, const ImageDesc& desc);                              // owns its memory
  Image(Device& device, const ImageDesc& desc, const Placement& placement);  // aliased memory
  ~Image();
  Image(Image&& o) noexcept { *this = std::move(o); }
  Image& operator=(Image&& o) noexcept;

  // The memory an image of this description needs (no image is created).
  static VkMemoryRequirements requirements(Device& device, const ImageDesc& desc);

  VkImage handle() const { return image_; }
  // Unique per created image in the process: Vulkan handles of destroyed objects are reused
  // by new ones, so caches keyed by what a descriptor holds use this (graph/executor.cpp).
  uint64_t uid() const { return uid_; }
  VkImageView view() const { return view_; }  // all mips and layers
  VkImageView mipView(uint32_t level) const { return mipViews_.at(level); }
  // Mips `base` to the last (base 0: view()). Made for storage images with a mip chain only
  // (a frame graph's chains: a pass may read a chain without its first mips).
  VkImageView tailView(uint32_t base) const { return base == 0 ? view_ : tailViews_.at(base - 1); }
  uint32_t mipLevels() const { return desc_.mipLevels; }
  uint32_t layers() const { return desc_.layers; }
  VkFormat format() const { return desc_.format; }
  uint32_t width() const { return desc_.width; }
  uint32_t height() const { return desc_.height; }
  VkImageUsageFlags usage() const { return desc_.usage; }
  const std::string& name() const { return desc_.name; }
  VkImageAspectFlags aspect() const;
  uint64_t bytes() const { return ownsMemory_ ? alloc_.size : 0; }  // memory this image owns
  explicit operator bool() const { return image_ != VK_NULL_HANDLE; }

  // Adds the barriers needed before `next` on `range` (if any) to `batch`, records the use.
  void use(BarrierBatch& batch, Use next, SubRange range = {});
  // Records that the whole image was left in `use` by work this layer did not track.
  void assume(Use use);
  const SyncState& syncState() const { return sync_; }
  void setSyncState(const SyncState& s) { sync_ = s; }

 private:
  void create(Device& device, const ImageDesc& desc);
  void createViews();
  void destroy();
  Device* device_ = nullptr;
  ImageDesc desc_;
  VkImage image_ = VK_NULL_HANDLE;
  VkImageView view_ = VK_NULL_HANDLE;
  std::vector<VkImageView> mipViews_;  // one per level, for storage writes of a mip chain
  std::vector<VkImageView> tailViews_;  // mips k..last for k >= 1 (tailView)
  Allocation alloc_;
  bool ownsMemory_ = true;
  SyncState sync_;
  uint64_t uid_ = 0;
};

// A buffer in device-local or (persistently mapped) host-visible memory.
class Buffer {
 public:
  Buffer() = default;
  Buffer(Device& device, const std::string& name, VkDeviceSize size, VkBufferUsageFlags usage,
         MemoryUsage memory);
  Buffer(Device& device, const std::string& name, VkDeviceSize size, VkBufferUsageFlags usage,
         const Placement& placement);  // aliased memory
  ~Buffer();
  Buffer(Buffer&& o) noexcept { *this = std::move(o); }
  Buffer& operator=(Buffer&& o) noexcept;

  static VkMemoryRequirements requirements(Device& device, VkDeviceSize size,
                                           VkBufferUsageFlags usage);

  VkBuffer handle() const { return buffer_; }
  uint64_t uid() const { return uid_; }  // unique per created buffer (as Image::uid)
  VkDeviceSize size() const { return size_; }
  const std::string& name() const { return name_; }
  void* mapped() const { return alloc_.mapped; }
  uint64_t bytes() const { return ownsMemory_ ? alloc_.size : 0; }
  explicit operator bool() const { return buffer_ != VK_NULL_HANDLE; }
  // For memory without HOST_COHERENT: after host writes, before the GPU reads (flush), and
  // after the GPU wrote, before the host reads (invalidate). No-ops on coherent memory.
  void flush() const;
  void invalidate() const;

  SyncState& syncState() { return sync_; }
  const SyncState& syncState() const { return sync_; }

  // A view of the buffer as `format` texels, for a uniform texel buffer descriptor (the
  // buffer needs VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT). Made on first use and kept as
  // long as the buffer; it covers the whole buffer, or the first maxTexelBufferElements
  // texels of a larger one.
  VkBufferView texelView(VkFormat format);

 private:
  // How many `format` texels texelView(format) covers.
  VkDeviceSize texelCount(VkFormat format) const;
  void create(Device& device, const std::string& name, VkDeviceSize size, VkBufferUsageFlags usage);
  void destroy();
  Device* device_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  std::string name_;
  Allocation alloc_;
  bool ownsMemory_ = true;
  SyncState sync_ = SyncState::forBuffer();
  uint64_t uid_ = 0;
  std::vector<std::pair<VkFormat, VkBufferView>> texelViews_;
};

// A fresh process-wide id for a created image or buffer.
uint64_t nextResourceUid();

bool isDepthFormat(VkFormat f);
uint32_t formatBytes(VkFormat f);

// Uploads `bytes` into a device-local buffer through a staging buffer (one submit).
Buffer uploadBuffer(Device& device, const std::string& name, const void* data, size_t bytes,
                    VkBufferUsageFlags usage);

}  // namespace gloam::vk
