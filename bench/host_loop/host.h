#pragma once
// The host side of the frame-loop benchmarks (host_loop.cpp, frame_loop.cpp): a Vulkan 1.3
// instance and device with the features Gloam needs, a command pool, and per frame in flight
// a command buffer, a fence (created signalled) and an RGBA8 target image.
#include <vulkan/vulkan.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

namespace bench {

[[noreturn]] inline void die(const char* what) {
  std::fprintf(stderr, "bench host: %s\n", what);
  std::exit(1);
}
#define CHECK(x) \
  if ((x) != VK_SUCCESS) die(#x)

struct Host {
  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  uint32_t family = 0;
  VkCommandPool pool = VK_NULL_HANDLE;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
  VkImage target = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;

  void create(uint32_t w, uint32_t h) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.apiVersion = VK_API_VERSION_1_3;
    VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ici.pApplicationInfo = &app;
    // BENCH_VALIDATION=1: the validation layer, printing to stdout (debugging, not timing).
    const char* layer = "VK_LAYER_KHRONOS_validation";
    if (std::getenv("BENCH_VALIDATION")) {
      ici.enabledLayerCount = 1;
      ici.ppEnabledLayerNames = &layer;
    }
    CHECK(vkCreateInstance(&ici, nullptr, &instance));
    uint32_t n = 1;
    vkEnumeratePhysicalDevices(instance, &n, &physical);
    if (n == 0) die("no Vulkan device");
    vkGetPhysicalDeviceQueueFamilyProperties(physical, &n, nullptr);
    std::vector<VkQueueFamilyProperties> fam(n);
    vkGetPhysicalDeviceQueueFamilyProperties(physical, &n, fam.data());
    while (family < n && !(fam[family].queueFlags & VK_QUEUE_GRAPHICS_BIT)) ++family;
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    f13.dynamicRendering = f13.synchronization2 = f13.maintenance4 = VK_TRUE;
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    f12.timelineSemaphore = VK_TRUE;
    f12.pNext = &f13;
    float prio = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueFamilyIndex = family;
    qci.queueCount = 1;
    qci.pQueuePriorities = &prio;
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.pNext = &f12;
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    CHECK(vkCreateDevice(physical, &dci, nullptr, &device));
    vkGetDeviceQueue(device, family, 0, &queue);
    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pci.queueFamilyIndex = family;
    CHECK(vkCreateCommandPool(device, &pci, nullptr, &pool));
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    makeFrame(cmd, fence, target, memory, w, h, fci.flags);
  }
  // One frame's command buffer, fence (with `fenceFlags`) and RGBA8 target with its memory.
  void makeFrame(VkCommandBuffer& c, VkFence& f, VkImage& image, VkDeviceMemory& mem, uint32_t w,
                 uint32_t h, VkFenceCreateFlags fenceFlags) {
    VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cai.commandPool = pool;
    cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cai.commandBufferCount = 1;
    CHECK(vkAllocateCommandBuffers(device, &cai, &c));
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fci.flags = fenceFlags;
    CHECK(vkCreateFence(device, &fci, nullptr, &f));
    VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ii.imageType = VK_IMAGE_TYPE_2D;
    ii.format = VK_FORMAT_R8G8B8A8_UNORM;
    ii.extent = {w, h, 1};
    ii.mipLevels = ii.arrayLayers = 1;
    ii.samples = VK_SAMPLE_COUNT_1_BIT;
    ii.usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    CHECK(vkCreateImage(device, &ii, nullptr, &image));
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(device, image, &req);
    VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    mai.allocationSize = req.size;
    while (!(req.memoryTypeBits & (1u << mai.memoryTypeIndex))) ++mai.memoryTypeIndex;
    CHECK(vkAllocateMemory(device, &mai, nullptr, &mem));
    CHECK(vkBindImageMemory(device, image, mem, 0));
  }
  // Frames in flight: per frame a command buffer, a fence (signalled) and a target image.
  struct Slot {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    VkImage target = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
  };
  std::vector<Slot> slots;
  void createSlots(uint32_t n, uint32_t w, uint32_t h) {
    slots.resize(n);
    for (Slot& sl : slots)
      makeFrame(sl.cmd, sl.fence, sl.target, sl.memory, w, h, VK_FENCE_CREATE_SIGNALED_BIT);
  }
  void destroy() {
    for (Slot& sl : slots) {
      vkDestroyImage(device, sl.target, nullptr);
      vkFreeMemory(device, sl.memory, nullptr);
      vkDestroyFence(device, sl.fence, nullptr);
    }
    vkDestroyImage(device, target, nullptr);
    vkFreeMemory(device, memory, nullptr);
    vkDestroyFence(device, fence, nullptr);
    vkDestroyCommandPool(device, pool, nullptr);
    vkDestroyDevice(device, nullptr);
    vkDestroyInstance(instance, nullptr);
  }
};


}  // namespace bench
