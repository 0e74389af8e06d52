#pragma once
#include <vulkan/vulkan.h>

#include <string>
#include <vector>

#include "gloam_spv.h"

namespace gloam::vk {

class Device;

struct Binding {
  uint32_t binding;
  VkDescriptorType type;
  VkShaderStageFlags stages;
};
using SetLayout = std::vector<Binding>;

// Specialization constants carry quality knobs and feature switches (DESIGN.md §5.4).
struct SpecConstant {
  uint32_t id;
  uint32_t value;
};

struct ComputeProgramDesc {
  std::string name;
  spv::Blob shader;
  std::vector<SetLayout> sets;
  uint32_t pushBytes = 0;
  std::vector<SpecConstant> spec;
};

struct VertexLayout {
  std::vector<VkVertexInputBindingDescription> bindings;
  std::vector<VkVertexInputAttributeDescription> attributes;
};

struct GraphicsProgramDesc {
  std::string name;
  spv::Blob vertex;
  spv::Blob fragment;
  std::vector<SetLayout> sets;
  uint32_t pushBytes = 0;
  VkShaderStageFlags pushStages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  std::vector<SpecConstant> fragmentSpec;
  VertexLayout vertexLayout;
  std::vector<VkFormat> colorFormats;
  VkFormat depthFormat = VK_FORMAT_UNDEFINED;
  VkCompareOp depthCompare = VK_COMPARE_OP_GREATER;  // reversed-Z
  bool depthWrite = true;
  // Premultiplied-alpha blending on every colour attachment: dst = src + (1 - src.a) dst.
  bool premultipliedBlend = false;
  bool additiveBlend = false;  // ONE, ONE (light volumes); premultipliedBlend wins if both
  // Cull mode and front face are dynamic state, so one pipeline serves single- and
  // double-sided materials.
};

// Descriptor set layouts by content, created once and kept for the cache's lifetime:
// a descriptor set may only be updated while the layout it was allocated with exists, so
// layouts must outlive the pipelines that retire and the sets that stay cached.
class SetLayoutCache {
 public:
  explicit SetLayoutCache(Device& device) : device_(&device) {}
  ~SetLayoutCache();
  SetLayoutCache(const SetLayoutCache&) = delete;
  SetLayoutCache& operator=(const SetLayoutCache&) = delete;
  VkDescriptorSetLayout get(const SetLayout& layout, const std::string& name);

 private:
  Device* device_;
  std::vector<std::pair<SetLayout, VkDescriptorSetLayout>> layouts_;
};
bool operator==(const Binding& a, const Binding& b);

// A pipeline with its pipeline layout (set layouts come from a SetLayoutCache). Move-only.
class Program {
 public:
  Program() = default;
  Program(Device& device, const ComputeProgramDesc& desc, SetLayoutCache& layouts);
  Program(Device& device, const GraphicsProgramDesc& desc, SetLayoutCache& layouts);
  ~Program();
  Program(Program&& o) noexcept { *this = std::move(o); }
  Program& operator=(Program&& o) noexcept;

  VkPipeline pipeline() const { return pipeline_; }
  VkPipelineLayout layout() const { return layout_; }
  VkDescriptorSetLayout setLayout(uint32_t set) const { return setLayouts_.at(set); }
  VkPipelineBindPoint bindPoint() const { return bindPoint_; }
  const std::string& name() const { return name_; }
  explicit operator bool() const { return pipeline_ != VK_NULL_HANDLE; }

  void bind(VkCommandBuffer cmd) const { vkCmdBindPipeline(cmd, bindPoint_, pipeline_); }
  void push(VkCommandBuffer cmd, const void* data, uint32_t bytes) const;
  void bindSet(VkCommandBuffer cmd, uint32_t index, VkDescriptorSet set) const;

 private:
  void createLayout(const std::vector<SetLayout>& sets, SetLayoutCache& layouts, uint32_t pushBytes,
                    VkShaderStageFlags pushStages);
  void destroy();
  Device* device_ = nullptr;
  std::string name_;
  std::vector<VkDescriptorSetLayout> setLayouts_;  // not owned
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkPipelineBindPoint bindPoint_ = VK_PIPELINE_BIND_POINT_COMPUTE;
  VkShaderStageFlags pushStages_ = 0;
};

// The identity of a pipeline: everything its creation reads, as bytes (the shader by the
// address of its embedded words). Equal keys give equal pipelines.
std::string programKey(const ComputeProgramDesc& desc);
std::string programKey(const GraphicsProgramDesc& desc);

// A descriptor pool that sets are allocated from for its owner's lifetime (sets are
// rewritten when images are reallocated, never freed one by one).
class DescriptorPool {
 public:
  DescriptorPool() = default;
  DescriptorPool(Device& device, const std::string& name, uint32_t maxSets, bool freeSets = false);
  ~DescriptorPool();
  DescriptorPool(DescriptorPool&& o) noexcept { *this = std::move(o); }
  DescriptorPool& operator=(DescriptorPool&& o) noexcept;
  // VK_NULL_HANDLE when the pool is full (the caller grows), throws on any other error.
  VkDescriptorSet tryAllocate(VkDescriptorSetLayout layout, const std::string& name);
  VkDescriptorSet allocate(VkDescriptorSetLayout layout, const std::string& name);
  void free(VkDescriptorSet set);
  VkDescriptorPool handle() const { return pool_; }

 private:
  Device* device_ = nullptr;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
};

// Batches descriptor writes for one set; commit() counts them on the device
// (Device::descriptorWrites, the steady-state test's counter).
class DescriptorWriter {
 public:
  explicit DescriptorWriter(VkDescriptorSet set) : set_(set) {}
  DescriptorWriter& image(uint32_t binding, VkDescriptorType type, VkImageView view,
                          VkImageLayout layout, VkSampler sampler = VK_NULL_HANDLE);
  DescriptorWriter& buffer(uint32_t binding, VkDescriptorType type, VkBuffer buffer,
                           VkDeviceSize range = VK_WHOLE_SIZE);
  DescriptorWriter& texelBuffer(uint32_t binding, VkBufferView view);  // uniform texel buffer
  void commit(Device& device);

 private:
  VkDescriptorSet set_;
  std::vector<VkDescriptorImageInfo> images_;
  std::vector<VkDescriptorBufferInfo> buffers_;
  std::vector<VkBufferView> texelViews_;
  struct Pending {
    uint32_t binding;
    VkDescriptorType type;
    bool isImage;  // else a buffer, or a texel buffer's view (type UNIFORM_TEXEL_BUFFER)
    size_t index;
  };
  std::vector<Pending> pending_;
};

VkShaderModule createShaderModule(Device& device, spv::Blob blob, const std::string& name);

}  // namespace gloam::vk
