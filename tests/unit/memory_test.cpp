// Memory types chosen by score, on the memory-property tables of three kinds of device.
// The tables are typical of what vulkaninfo reports (the order of types varies by driver,
// which is why the choice must score, not take the first type with the needed flags).
#include <gtest/gtest.h>

#include "vk/memory.h"

using gloam::vk::chooseMemoryType;
using gloam::vk::MemoryUsage;

namespace {
constexpr VkMemoryPropertyFlags L = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
constexpr VkMemoryPropertyFlags V = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
constexpr VkMemoryPropertyFlags C = VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
constexpr VkMemoryPropertyFlags H = VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
constexpr VkMemoryPropertyFlags Z = VK_MEMORY_PROPERTY_LAZILY_ALLOCATED_BIT;

VkPhysicalDeviceMemoryProperties table(std::initializer_list<VkMemoryPropertyFlags> types) {
  VkPhysicalDeviceMemoryProperties p{};
  for (VkMemoryPropertyFlags f : types) {
    p.memoryTypes[p.memoryTypeCount].propertyFlags = f;
    p.memoryTypes[p.memoryTypeCount].heapIndex = (f & L) ? 0 : 1;
    ++p.memoryTypeCount;
  }
  p.memoryHeapCount = 2;
  return p;
}
}  // namespace

TEST(MemoryTypes, DiscreteGpuSeparatesVramBarAndHostMemory) {
  // A discrete GPU: host memory first, plain VRAM, host cached, the 256 MiB BAR window.
  const auto p = table({V | C, L, V | C | H, L | V | C});
  EXPECT_EQ(chooseMemoryType(p, ~0u, MemoryUsage::GpuOnly), 1);   // VRAM, not the BAR
  EXPECT_EQ(chooseMemoryType(p, ~0u, MemoryUsage::Upload), 3);    // the BAR window
  EXPECT_EQ(chooseMemoryType(p, ~0u, MemoryUsage::Readback), 2);  // cached host memory
  // A resource that may only live in host memory still gets a type for each usage.
  EXPECT_EQ(chooseMemoryType(p, 0b0101, MemoryUsage::GpuOnly), 0);
  EXPECT_EQ(chooseMemoryType(p, 0b0010, MemoryUsage::Upload), -1);  // VRAM only: not mappable
}

TEST(MemoryTypes, IntegratedGpuPrefersUncachedForUploadsAndCachedForReadback) {
  const auto p = table({L, L | V | C | H, L | V | C, L | Z});
  EXPECT_EQ(chooseMemoryType(p, ~0u, MemoryUsage::GpuOnly), 0);
  EXPECT_EQ(chooseMemoryType(p, ~0u, MemoryUsage::Upload), 2);  // write-combined
  EXPECT_EQ(chooseMemoryType(p, ~0u, MemoryUsage::Readback), 1);
  EXPECT_EQ(chooseMemoryType(p, 0b1000, MemoryUsage::GpuOnly), -1);  // lazily allocated only
}

TEST(MemoryTypes, LavapipeHasOneTypeForEverything) {
  const auto p = table({L | V | C | H});
  for (MemoryUsage u : {MemoryUsage::GpuOnly, MemoryUsage::Upload, MemoryUsage::Readback})
    EXPECT_EQ(chooseMemoryType(p, ~0u, u), 0);
}

TEST(MemoryTypes, NonCoherentReadbackIsChosenWhenItIsTheOnlyCachedType) {
  // Some mobile drivers: cached memory without HOST_COHERENT (the allocator then
  // invalidates mapped ranges before the host reads).
  const auto p = table({L, V | C, V | H});
  EXPECT_EQ(chooseMemoryType(p, ~0u, MemoryUsage::Readback), 2);
  EXPECT_EQ(chooseMemoryType(p, ~0u, MemoryUsage::Upload), 1);
}
