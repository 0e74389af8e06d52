// LD_PRELOAD interposer: counts the Vulkan objects a process creates and the descriptors it
// writes, then forwards to the loader. gloam_host_loop reads the counts through
// vkcount_read() (looked up with dlsym, so the program runs without the interposer too).
#include <dlfcn.h>
#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>

namespace {
std::atomic<uint64_t> objects{0}, pipelines{0}, writes{0}, memory{0};
template <class F>
F next(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}
}  // namespace

extern "C" {

void vkcount_read(uint64_t* out) {
  out[0] = objects, out[1] = pipelines, out[2] = writes, out[3] = memory;
}

#define COUNT_CREATE(fn, Info, Handle)                                                         \
  VKAPI_ATTR VkResult VKAPI_CALL fn(VkDevice d, const Info* i, const VkAllocationCallbacks* a, \
                                    Handle* h) {                                               \
    static auto f = next<PFN_##fn>(#fn);                                                       \
    ++objects;                                                                                 \
    return f(d, i, a, h);                                                                      \
  }
COUNT_CREATE(vkCreateImage, VkImageCreateInfo, VkImage)
COUNT_CREATE(vkCreateImageView, VkImageViewCreateInfo, VkImageView)
COUNT_CREATE(vkCreateBuffer, VkBufferCreateInfo, VkBuffer)
COUNT_CREATE(vkCreateDescriptorPool, VkDescriptorPoolCreateInfo, VkDescriptorPool)
COUNT_CREATE(vkCreateDescriptorSetLayout, VkDescriptorSetLayoutCreateInfo, VkDescriptorSetLayout)
COUNT_CREATE(vkCreatePipelineLayout, VkPipelineLayoutCreateInfo, VkPipelineLayout)
COUNT_CREATE(vkCreateSampler, VkSamplerCreateInfo, VkSampler)
COUNT_CREATE(vkCreateQueryPool, VkQueryPoolCreateInfo, VkQueryPool)
COUNT_CREATE(vkCreateFence, VkFenceCreateInfo, VkFence)
COUNT_CREATE(vkCreateSemaphore, VkSemaphoreCreateInfo, VkSemaphore)
COUNT_CREATE(vkCreateShaderModule, VkShaderModuleCreateInfo, VkShaderModule)

VKAPI_ATTR VkResult VKAPI_CALL vkAllocateMemory(VkDevice d, const VkMemoryAllocateInfo* i,
                                                const VkAllocationCallbacks* a, VkDeviceMemory* m) {
  static auto f = next<PFN_vkAllocateMemory>("vkAllocateMemory");
  ++objects, ++memory;
  return f(d, i, a, m);
}
VKAPI_ATTR VkResult VKAPI_CALL vkAllocateDescriptorSets(VkDevice d,
                                                        const VkDescriptorSetAllocateInfo* i,
                                                        VkDescriptorSet* s) {
  static auto f = next<PFN_vkAllocateDescriptorSets>("vkAllocateDescriptorSets");
  objects += i->descriptorSetCount;
  return f(d, i, s);
}
VKAPI_ATTR VkResult VKAPI_CALL vkAllocateCommandBuffers(VkDevice d,
                                                        const VkCommandBufferAllocateInfo* i,
                                                        VkCommandBuffer* c) {
  static auto f = next<PFN_vkAllocateCommandBuffers>("vkAllocateCommandBuffers");
  objects += i->commandBufferCount;
  return f(d, i, c);
}
VKAPI_ATTR VkResult VKAPI_CALL vkCreateComputePipelines(VkDevice d, VkPipelineCache c, uint32_t n,
                                                        const VkComputePipelineCreateInfo* i,
                                                        const VkAllocationCallbacks* a,
                                                        VkPipeline* p) {
  static auto f = next<PFN_vkCreateComputePipelines>("vkCreateComputePipelines");
  objects += n, pipelines += n;
  return f(d, c, n, i, a, p);
}
VKAPI_ATTR VkResult VKAPI_CALL vkCreateGraphicsPipelines(VkDevice d, VkPipelineCache c, uint32_t n,
                                                         const VkGraphicsPipelineCreateInfo* i,
                                                         const VkAllocationCallbacks* a,
                                                         VkPipeline* p) {
  static auto f = next<PFN_vkCreateGraphicsPipelines>("vkCreateGraphicsPipelines");
  objects += n, pipelines += n;
  return f(d, c, n, i, a, p);
}
VKAPI_ATTR void VKAPI_CALL vkUpdateDescriptorSets(VkDevice d, uint32_t n,
                                                  const VkWriteDescriptorSet* w, uint32_t nc,
                                                  const VkCopyDescriptorSet* c) {
  static auto f = next<PFN_vkUpdateDescriptorSets>("vkUpdateDescriptorSets");
  writes += n;
  f(d, n, w, nc, c);
}
}
