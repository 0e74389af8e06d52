#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace gloam::vk {

// A small allocator of our own (Debian 12 has no Vulkan Memory Allocator package):
// few large VkDeviceMemory blocks per memory type, first-fit sub-allocation with
// coalescing free ranges; resources bigger than half a block get a dedicated allocation.
struct Allocation {
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize offset = 0;
  VkDeviceSize size = 0;
  void* mapped = nullptr;  // host-visible memory stays persistently mapped
  int32_t block = -1;      // index into the allocator's blocks, -1: none
  bool valid() const { return memory != VK_NULL_HANDLE; }
};

class Allocator {
 public:
  static constexpr VkDeviceSize kBlockSize = 64ull << 20;

  Allocator(VkDevice device, VkPhysicalDevice physicalDevice);
  ~Allocator();
  Allocator(const Allocator&) = delete;
  Allocator& operator=(const Allocator&) = delete;

  Allocation allocate(const VkMemoryRequirements& req, VkMemoryPropertyFlags required,
                      const std::string& name);
  void free(Allocation& allocation);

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
  uint32_t findType(uint32_t typeBits, VkMemoryPropertyFlags required) const;
  int32_t newBlock(uint32_t typeIndex, VkDeviceSize size, bool dedicated, const std::string& name);

  VkDevice device_;
  VkPhysicalDeviceMemoryProperties props_{};
  std::vector<Block> blocks_;
  uint64_t inUse_ = 0;
  uint64_t reserved_ = 0;
};

}  // namespace gloam::vk
