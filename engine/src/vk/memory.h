#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace gloam::vk {

// What a resource's memory is for; the allocator picks the memory type by score
// (chooseMemoryType), so one engine runs well on discrete, integrated and software GPUs.
enum class MemoryUsage {
  GpuOnly,   // written and read by the GPU: device-local, not host-visible where possible
  Upload,    // small, written by the host every frame, read by the GPU: device-local and
             // host-visible (resizable BAR, integrated) where it exists, else host memory
  Readback,  // written by the GPU, read by the host: host-cached where it exists
};

// Pure: the best memory type among `typeBits` for `usage`, or -1 when no type allowed by
// `typeBits` is host-visible although the usage needs it. Scores (higher wins, ties to the
// lower index): GpuOnly prefers DEVICE_LOCAL and avoids HOST_VISIBLE (a discrete GPU's
// 256 MiB BAR heap is for uploads); Upload needs HOST_VISIBLE and prefers DEVICE_LOCAL, then
// HOST_COHERENT, then uncached (write-combined) memory; Readback needs HOST_VISIBLE and
// prefers HOST_CACHED, then HOST_COHERENT, and avoids DEVICE_LOCAL (reads over the BAR are
// slow). Lazily allocated and protected types are never chosen.
int32_t chooseMemoryType(const VkPhysicalDeviceMemoryProperties& props, uint32_t typeBits,
                         MemoryUsage usage);

// A small allocator of our own (Debian 12 has no Vulkan Memory Allocator package):
// few large VkDeviceMemory blocks per memory type, first-fit sub-allocation with
// coalescing free ranges; resources bigger than half a block get a dedicated allocation.
struct Allocation {
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize offset = 0;
  VkDeviceSize size = 0;
  void* mapped = nullptr;  // host-visible memory stays persistently mapped
  int32_t block = -1;      // index into the allocator's blocks, -1: none
  bool coherent = true;    // host-visible without HOST_COHERENT needs flush / invalidate
  bool valid() const { return memory != VK_NULL_HANDLE; }
};

class Allocator {
 public:
  static constexpr VkDeviceSize kBlockSize = 64ull << 20;

  Allocator(VkDevice device, VkPhysicalDevice physicalDevice);
  ~Allocator();
  Allocator(const Allocator&) = delete;
  Allocator& operator=(const Allocator&) = delete;

  Allocation allocate(const VkMemoryRequirements& req, MemoryUsage usage, const std::string& name);
  void free(Allocation& allocation);
  // Host writes made visible to the device / device writes to the host, for memory without
  // HOST_COHERENT (no-ops otherwise).
  void flush(const Allocation& a) const;
  void invalidate(const Allocation& a) const;
  const VkPhysicalDeviceMemoryProperties& properties() const { return props_; }

  uint64_t bytesInUse() const { return inUse_; }        // sub-allocated bytes
  uint64_t bytesReserved() const { return reserved_; }  // VkDeviceMemory held
  uint32_t deviceMemoryCount() const;

 private:
  struct Range {
    VkDeviceSize offset, size;
  };
  struct Block {
    VkDeviceMemory memory = VK_NULL_HANDLE;
    uint32_t typeIndex = 0;
    VkDeviceSize size = 0;
    void* mapped = nullptr;
    bool dedicated = false;
    std::vector<Range> free;  // sorted by offset
  };
  uint32_t findType(uint32_t typeBits, MemoryUsage usage) const;
  VkMappedMemoryRange atomRange(const Allocation& a) const;
  int32_t newBlock(uint32_t typeIndex, VkDeviceSize size, bool dedicated, const std::string& name);

  VkDevice device_;
  VkPhysicalDeviceMemoryProperties props_{};
  VkDeviceSize atom_ = 1;  // nonCoherentAtomSize
  std::vector<Block> blocks_;
  uint64_t inUse_ = 0;
  uint64_t reserved_ = 0;
};

}  // namespace gloam::vk
