#include "vk/memory.h"

#include <algorithm>

#include "gloam/error.hpp"
#include "vk/check.h"

namespace gloam::vk {

namespace {
VkDeviceSize alignUp(VkDeviceSize v, VkDeviceSize a) {
  return (v + a - 1) / a * a;
}
}  // namespace

int32_t chooseMemoryType(const VkPhysicalDeviceMemoryProperties& props, uint32_t typeBits,
                         MemoryUsage usage) {
  int32_t best = -1;
  int bestScore = 0;
  for (uint32_t i = 0; i < props.memoryTypeCount; ++i) {
    if (!(typeBits & (1u << i))) continue;
    const VkMemoryPropertyFlags f = props.memoryTypes[i].propertyFlags;
    if (f & (VK_MEMORY_PROPERTY_LAZILY_ALLOCATED_BIT | VK_MEMORY_PROPERTY_PROTECTED_BIT)) continue;
    const bool local = f & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
    const bool visible = f & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
    const bool coherent = f & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    const bool cached = f & VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
    int score = 1;
    switch (usage) {
      case MemoryUsage::GpuOnly:
        score += (local ? 100 : 0) + (visible ? 0 : 10);
        break;
      case MemoryUsage::Upload:
        if (!visible) continue;
        score += (local ? 100 : 0) + (coherent ? 20 : 0) + (cached ? 0 : 5);
        break;
      case MemoryUsage::Readback:
        if (!visible) continue;
        score += (cached ? 100 : 0) + (coherent ? 20 : 0) + (local ? 0 : 5);
        break;
    }
    if (score > bestScore) {
      best = int32_t(i);
      bestScore = score;
    }
  }
  return best;
}

Allocator::Allocator(VkDevice device, VkPhysicalDevice physicalDevice) : device_(device) {
  vkGetPhysicalDeviceMemoryProperties(physicalDevice, &props_);
  VkPhysicalDeviceProperties p;
  vkGetPhysicalDeviceProperties(physicalDevice, &p);
  atom_ = std::max<VkDeviceSize>(1, p.limits.nonCoherentAtomSize);
}

Allocator::~Allocator() {
  for (Block& b : blocks_) {
    if (b.memory) vkFreeMemory(device_, b.memory, nullptr);
  }
}

uint32_t Allocator::deviceMemoryCount() const {
  return uint32_t(std::count_if(blocks_.begin(), blocks_.end(),
                                [](const Block& b) { return b.memory != VK_NULL_HANDLE; }));
}

uint32_t Allocator::findType(uint32_t typeBits, MemoryUsage usage) const {
  const int32_t t = chooseMemoryType(props_, typeBits, usage);
  if (t < 0)
    throw Error("no host-visible Vulkan memory type among type bits 0x" + std::to_string(typeBits));
  return uint32_t(t);
}

VkMappedMemoryRange Allocator::atomRange(const Allocation& a) const {
  const Block& b = blocks_[size_t(a.block)];
  VkMappedMemoryRange r{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE};
  r.memory = a.memory;
  r.offset = a.offset / atom_ * atom_;
  const VkDeviceSize end = std::min(b.size, alignUp(a.offset + a.size, atom_));
  r.size = end - r.offset;
  return r;
}

void Allocator::flush(const Allocation& a) const {
  if (!a.valid() || a.coherent || !a.mapped) return;
  const VkMappedMemoryRange r = atomRange(a);
  check(vkFlushMappedMemoryRanges(device_, 1, &r), "vkFlushMappedMemoryRanges", "allocator");
}

void Allocator::invalidate(const Allocation& a) const {
  if (!a.valid() || a.coherent || !a.mapped) return;
  const VkMappedMemoryRange r = atomRange(a);
  check(vkInvalidateMappedMemoryRanges(device_, 1, &r), "vkInvalidateMappedMemoryRanges",
        "allocator");
}

int32_t Allocator::newBlock(uint32_t typeIndex, VkDeviceSize size, bool dedicated,
                            const std::string& name) {
  VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  info.allocationSize = size;
  info.memoryTypeIndex = typeIndex;
  Block b;
  check(vkAllocateMemory(device_, &info, nullptr, &b.memory), "vkAllocateMemory", name);
  b.typeIndex = typeIndex;
  b.size = size;
  b.dedicated = dedicated;
  b.free.push_back({0, size});
  if (props_.memoryTypes[typeIndex].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) {
    VkResult r = vkMapMemory(device_, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped);
    if (r != VK_SUCCESS) vkFreeMemory(device_, b.memory, nullptr);
    check(r, "vkMapMemory", name);
  }
  reserved_ += size;
  // Reuse an empty slot so block indices of live allocations stay stable.
  for (size_t i = 0; i < blocks_.size(); ++i) {
    if (!blocks_[i].memory) {
      blocks_[i] = std::move(b);
      return int32_t(i);
    }
  }
  blocks_.push_back(std::move(b));
  return int32_t(blocks_.size() - 1);
}

Allocation Allocator::allocate(const VkMemoryRequirements& req, MemoryUsage usage,
                               const std::string& name) {
  if (req.size == 0) throw Error("zero-sized allocation for '" + name + "'");
  const uint32_t type = findType(req.memoryTypeBits, usage);
  const VkMemoryPropertyFlags flags = props_.memoryTypes[type].propertyFlags;
  const bool coherent = !(flags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) ||
                        (flags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  VkDeviceSize align = std::max<VkDeviceSize>(req.alignment, 256);
  auto take = [&](int32_t bi) -> Allocation {
    Block& b = blocks_[size_t(bi)];
    for (size_t i = 0; i < b.free.size(); ++i) {
      Range& r = b.free[i];
      VkDeviceSize start = alignUp(r.offset, align);
      if (start + req.size > r.offset + r.size) continue;
      VkDeviceSize end = start + alignUp(req.size, 256);
      end = std::min(end, r.offset + r.size);
      Range before{r.offset, start - r.offset}, after{end, r.offset + r.size - end};
      b.free.erase(b.free.begin() + ptrdiff_t(i));
      if (after.size) b.free.insert(b.free.begin() + ptrdiff_t(i), after);
      if (before.size) b.free.insert(b.free.begin() + ptrdiff_t(i), before);
      inUse_ += end - start;
      Allocation a;
      a.memory = b.memory;
      a.offset = start;
      a.size = end - start;
      a.block = bi;
      a.mapped = b.mapped ? static_cast<char*>(b.mapped) + start : nullptr;
      a.coherent = coherent;
      return a;
    }
    return {};
  };
  if (req.size > kBlockSize / 2) {
    return take(newBlock(type, alignUp(req.size, 256), true, name));
  }
  for (size_t i = 0; i < blocks_.size(); ++i) {
    if (blocks_[i].memory && !blocks_[i].dedicated && blocks_[i].typeIndex == type) {
      Allocation a = take(int32_t(i));
      if (a.valid()) return a;
    }
  }
  return take(newBlock(type, kBlockSize, false, name));
}

void Allocator::free(Allocation& a) {
  if (!a.valid()) return;
  Block& b = blocks_[size_t(a.block)];
  inUse_ -= a.size;
  if (b.dedicated) {
    vkFreeMemory(device_, b.memory, nullptr);
    reserved_ -= b.size;
    b = Block{};
    a = {};
    return;
  }
  auto it = std::lower_bound(b.free.begin(), b.free.end(), a.offset,
                             [](const Range& r, VkDeviceSize off) { return r.offset < off; });
  it = b.free.insert(it, {a.offset, a.size});
  // Coalesce with neighbours.
  if (it + 1 != b.free.end() && it->offset + it->size == (it + 1)->offset) {
    it->size += (it + 1)->size;
    b.free.erase(it + 1);
  }
  if (it != b.free.begin() && (it - 1)->offset + (it - 1)->size == it->offset) {
    (it - 1)->size += it->size;
    b.free.erase(it);
  }
  a = {};
}

}  // namespace gloam::vk
