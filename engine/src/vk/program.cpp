#include "vk/program.h"

#include <utility>

#include "gloam/error.hpp"
#include "vk/check.h"
#include "vk/device.h"

namespace gloam::vk {

VkShaderModule createShaderModule(Device& device, spv::Blob blob, const std::string& name) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = blob.bytes;
  info.pCode = blob.words;
  VkShaderModule m = VK_NULL_HANDLE;
  check(vkCreateShaderModule(device.handle(), &info, nullptr, &m), "vkCreateShaderModule", name);
  device.name(m, VK_OBJECT_TYPE_SHADER_MODULE, name);
  return m;
}

namespace {
struct SpecData {
  std::vector<VkSpecializationMapEntry> entries;
  std::vector<uint32_t> values;
  VkSpecializationInfo info{};
  explicit SpecData(const std::vector<SpecConstant>& spec) {
    for (const SpecConstant& s : spec) {
      entries.push_back({s.id, uint32_t(values.size() * 4), 4});
      values.push_back(s.value);
    }
    info.mapEntryCount = uint32_t(entries.size());
    info.pMapEntries = entries.data();
    info.dataSize = values.size() * 4;
    info.pData = values.data();
  }
  const VkSpecializationInfo* get() const { return entries.empty() ? nullptr : &info; }
};

struct ModuleGuard {
  VkDevice d;
  VkShaderModule m;
  ~ModuleGuard() {
    if (m) vkDestroyShaderModule(d, m, nullptr);
  }
};
}  // namespace

bool operator==(const Binding& a, const Binding& b) {
  return a.binding == b.binding && a.type == b.type && a.stages == b.stages;
}

SetLayoutCache::~SetLayoutCache() {
  for (auto& [layout, handle] : layouts_) {
    vkDestroyDescriptorSetLayout(device_->handle(), handle, nullptr);
    device_->objectDestroyed();
  }
}

VkDescriptorSetLayout SetLayoutCache::get(const SetLayout& layout, const std::string& name) {
  for (const auto& [l, handle] : layouts_)
    if (l == layout) return handle;
  std::vector<VkDescriptorSetLayoutBinding> bindings;
  for (const Binding& b : layout) bindings.push_back({b.binding, b.type, 1, b.stages, nullptr});
  VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  info.bindingCount = uint32_t(bindings.size());
  info.pBindings = bindings.data();
  VkDescriptorSetLayout handle = VK_NULL_HANDLE;
  check(vkCreateDescriptorSetLayout(device_->handle(), &info, nullptr, &handle),
        "vkCreateDescriptorSetLayout", name);
  device_->objectCreated();
  device_->name(handle, VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT, name);
  layouts_.emplace_back(layout, handle);
  return handle;
}

void Program::createLayout(const std::vector<SetLayout>& sets, SetLayoutCache& layouts,
                           uint32_t pushBytes, VkShaderStageFlags pushStages) {
  for (size_t s = 0; s < sets.size(); ++s)
    setLayouts_.push_back(layouts.get(sets[s], name_ + ".set" + std::to_string(s)));
  VkPushConstantRange range{pushStages, 0, pushBytes};
  VkPipelineLayoutCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  info.setLayoutCount = uint32_t(setLayouts_.size());
  info.pSetLayouts = setLayouts_.data();
  info.pushConstantRangeCount = pushBytes ? 1 : 0;
  info.pPushConstantRanges = &range;
  check(vkCreatePipelineLayout(device_->handle(), &info, nullptr, &layout_),
        "vkCreatePipelineLayout", name_);
  device_->objectCreated();
  device_->name(layout_, VK_OBJECT_TYPE_PIPELINE_LAYOUT, name_ + ".layout");
  pushStages_ = pushStages;
}

Program::Program(Device& device, const ComputeProgramDesc& desc, SetLayoutCache& layouts)
    : device_(&device), name_(desc.name) {
  try {
    createLayout(desc.sets, layouts, desc.pushBytes, VK_SHADER_STAGE_COMPUTE_BIT);
    ModuleGuard module{device.handle(), createShaderModule(device, desc.shader, desc.name)};
    SpecData spec(desc.spec);
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = module.m;
    info.stage.pName = "main";
    info.stage.pSpecializationInfo = spec.get();
    info.layout = layout_;
    check(vkCreateComputePipelines(device.handle(), device.pipelineCache(), 1, &info, nullptr,
                                   &pipeline_),
          "vkCreateComputePipelines", desc.name);
    device.objectCreated();
    device.pipelineCreated();
    device.name(pipeline_, VK_OBJECT_TYPE_PIPELINE, desc.name);
    bindPoint_ = VK_PIPELINE_BIND_POINT_COMPUTE;
  } catch (...) {
    destroy();
    throw;
  }
}

Program::Program(Device& device, const GraphicsProgramDesc& desc, SetLayoutCache& layouts)
    : device_(&device), name_(desc.name) {
  try {
    createLayout(desc.sets, layouts, desc.pushBytes, desc.pushStages);
    ModuleGuard vs{device.handle(), createShaderModule(device, desc.vertex, desc.name + ".vert")};
    ModuleGuard fs{device.handle(), createShaderModule(device, desc.fragment, desc.name + ".frag")};
    SpecData spec(desc.fragmentSpec);
    VkPipelineShaderStageCreateInfo stages[2] = {
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
    stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    stages[0].module = vs.m;
    stages[0].pName = "main";
    stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[1].module = fs.m;
    stages[1].pName = "main";
    stages[1].pSpecializationInfo = spec.get();

    VkPipelineVertexInputStateCreateInfo vi{
        VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vi.vertexBindingDescriptionCount = uint32_t(desc.vertexLayout.bindings.size());
    vi.pVertexBindingDescriptions = desc.vertexLayout.bindings.data();
    vi.vertexAttributeDescriptionCount = uint32_t(desc.vertexLayout.attributes.size());
    vi.pVertexAttributeDescriptions = desc.vertexLayout.attributes.data();
    VkPipelineInputAssemblyStateCreateInfo ia{
        VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    vp.viewportCount = 1;
    vp.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo rs{
        VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.polygonMode = VK_POLYGON_MODE_FILL;
    rs.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo ms{
        VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo ds{
        VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    ds.depthTestEnable = desc.depthFormat != VK_FORMAT_UNDEFINED;
    ds.depthWriteEnable = desc.depthWrite;
    ds.depthCompareOp = desc.depthCompare;
    std::vector<VkPipelineColorBlendAttachmentState> blends(desc.colorFormats.size());
    for (auto& b : blends) {
      b.colorWriteMask = 0xF;
      if (desc.premultipliedBlend) {
        b.blendEnable = VK_TRUE;
        b.srcColorBlendFactor = b.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
        b.dstColorBlendFactor = b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
        b.colorBlendOp = b.alphaBlendOp = VK_BLEND_OP_ADD;
      } else if (desc.additiveBlend) {
        b.blendEnable = VK_TRUE;
        b.srcColorBlendFactor = b.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
        b.srcAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;  // the destination's alpha stays
        b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
        b.colorBlendOp = b.alphaBlendOp = VK_BLEND_OP_ADD;
      }
    }
    VkPipelineColorBlendStateCreateInfo cb{
        VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = uint32_t(blends.size());
    cb.pAttachments = blends.data();
    VkDynamicState dyn[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR,
                            VK_DYNAMIC_STATE_CULL_MODE, VK_DYNAMIC_STATE_FRONT_FACE};
    VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dy.dynamicStateCount = 4;
    dy.pDynamicStates = dyn;
    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = uint32_t(desc.colorFormats.size());
    rendering.pColorAttachmentFormats = desc.colorFormats.data();
    rendering.depthAttachmentFormat = desc.depthFormat;

    VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    info.pNext = &rendering;
    info.stageCount = 2;
    info.pStages = stages;
    info.pVertexInputState = &vi;
    info.pInputAssemblyState = &ia;
    info.pViewportState = &vp;
    info.pRasterizationState = &rs;
    info.pMultisampleState = &ms;
    info.pDepthStencilState = &ds;
    info.pColorBlendState = &cb;
    info.pDynamicState = &dy;
    info.layout = layout_;
    check(vkCreateGraphicsPipelines(device.handle(), device.pipelineCache(), 1, &info, nullptr,
                                    &pipeline_),
          "vkCreateGraphicsPipelines", desc.name);
    device.objectCreated();
    device.pipelineCreated();
    device.name(pipeline_, VK_OBJECT_TYPE_PIPELINE, desc.name);
    bindPoint_ = VK_PIPELINE_BIND_POINT_GRAPHICS;
  } catch (...) {
    destroy();
    throw;
  }
}

Program::~Program() {
  destroy();
}

Program& Program::operator=(Program&& o) noexcept {
  if (this != &o) {
    destroy();
    device_ = std::exchange(o.device_, nullptr);
    name_ = std::move(o.name_);
    setLayouts_ = std::move(o.setLayouts_);
    o.setLayouts_.clear();
    layout_ = std::exchange(o.layout_, VK_NULL_HANDLE);
    pipeline_ = std::exchange(o.pipeline_, VK_NULL_HANDLE);
    bindPoint_ = o.bindPoint_;
    pushStages_ = o.pushStages_;
  }
  return *this;
}

void Program::destroy() {
  if (!device_) return;
  VkDevice d = device_->handle();
  if (pipeline_) {
    vkDestroyPipeline(d, pipeline_, nullptr);
    device_->objectDestroyed();
  }
  if (layout_) {
    vkDestroyPipelineLayout(d, layout_, nullptr);
    device_->objectDestroyed();
  }
  setLayouts_.clear();
  pipeline_ = VK_NULL_HANDLE;
  layout_ = VK_NULL_HANDLE;
  device_ = nullptr;
}

void Program::push(VkCommandBuffer cmd, const void* data, uint32_t bytes) const {
  vkCmdPushConstants(cmd, layout_, pushStages_, 0, bytes, data);
}

void Program::bindSet(VkCommandBuffer cmd, uint32_t index, VkDescriptorSet set) const {
  vkCmdBindDescriptorSets(cmd, bindPoint_, layout_, index, 1, &set, 0, nullptr);
}

DescriptorPool::DescriptorPool(Device& device, const std::string& name, uint32_t maxSets,
                               bool freeSets)
    : device_(&device) {
  VkDescriptorPoolSize sizes[] = {
      {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, maxSets * 2},
      {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, maxSets * 4},
      {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, maxSets * 8},  // a material set: 6 slots
      {VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, maxSets * 8},
      {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, maxSets * 4},
      {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, maxSets * 2},
  };
  VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  info.flags = freeSets ? VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT : 0;
  info.maxSets = maxSets;
  info.poolSizeCount = uint32_t(std::size(sizes));
  info.pPoolSizes = sizes;
  check(vkCreateDescriptorPool(device.handle(), &info, nullptr, &pool_), "vkCreateDescriptorPool",
        name);
  device.objectCreated();
  device.name(pool_, VK_OBJECT_TYPE_DESCRIPTOR_POOL, name);
}

DescriptorPool::~DescriptorPool() {
  if (device_ && pool_) {
    vkDestroyDescriptorPool(device_->handle(), pool_, nullptr);
    device_->objectDestroyed();
  }
}

DescriptorPool& DescriptorPool::operator=(DescriptorPool&& o) noexcept {
  if (this != &o) {
    if (device_ && pool_) {
      vkDestroyDescriptorPool(device_->handle(), pool_, nullptr);
      device_->objectDestroyed();
    }
    device_ = std::exchange(o.device_, nullptr);
    pool_ = std::exchange(o.pool_, VK_NULL_HANDLE);
  }
  return *this;
}

VkDescriptorSet DescriptorPool::tryAllocate(VkDescriptorSetLayout layout, const std::string& name) {
  VkDescriptorSetAllocateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  info.descriptorPool = pool_;
  info.descriptorSetCount = 1;
  info.pSetLayouts = &layout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  const VkResult r = vkAllocateDescriptorSets(device_->handle(), &info, &set);
  if (r == VK_ERROR_OUT_OF_POOL_MEMORY || r == VK_ERROR_FRAGMENTED_POOL) return VK_NULL_HANDLE;
  check(r, "vkAllocateDescriptorSets", name);
  device_->objectCreated();
  device_->name(set, VK_OBJECT_TYPE_DESCRIPTOR_SET, name);
  return set;
}

VkDescriptorSet DescriptorPool::allocate(VkDescriptorSetLayout layout, const std::string& name) {
  VkDescriptorSet set = tryAllocate(layout, name);
  if (!set) throw Error("descriptor pool exhausted allocating '" + name + "'");
  return set;
}

void DescriptorPool::free(VkDescriptorSet set) {
  check(vkFreeDescriptorSets(device_->handle(), pool_, 1, &set), "vkFreeDescriptorSets",
        "descriptor pool");
  device_->objectDestroyed();
}

DescriptorWriter& DescriptorWriter::image(uint32_t binding, VkDescriptorType type, VkImageView view,
                                          VkImageLayout layout, VkSampler sampler) {
  images_.push_back({sampler, view, layout});
  pending_.push_back({binding, type, true, images_.size() - 1});
  return *this;
}

DescriptorWriter& DescriptorWriter::buffer(uint32_t binding, VkDescriptorType type, VkBuffer buffer,
                                           VkDeviceSize range) {
  buffers_.push_back({buffer, 0, range});
  pending_.push_back({binding, type, false, buffers_.size() - 1});
  return *this;
}

DescriptorWriter& DescriptorWriter::texelBuffer(uint32_t binding, VkBufferView view) {
  texelViews_.push_back(view);
  pending_.push_back({binding, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, false,
                      texelViews_.size() - 1});
  return *this;
}

void DescriptorWriter::commit(Device& device) {
  std::vector<VkWriteDescriptorSet> writes;
  for (const Pending& p : pending_) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = set_;
    w.dstBinding = p.binding;
    w.descriptorCount = 1;
    w.descriptorType = p.type;
    if (p.isImage)
      w.pImageInfo = &images_[p.index];
    else if (p.type == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER)
      w.pTexelBufferView = &texelViews_[p.index];
    else
      w.pBufferInfo = &buffers_[p.index];
    writes.push_back(w);
  }
  vkUpdateDescriptorSets(device.handle(), uint32_t(writes.size()), writes.data(), 0, nullptr);
  device.descriptorsWritten(writes.size());
}

namespace {
template <class T>
void appendBytes(std::string& key, const T& v) {
  key.append(reinterpret_cast<const char*>(&v), sizeof v);
}
void appendSets(std::string& key, const std::vector<SetLayout>& sets, uint32_t push) {
  appendBytes(key, push);
  for (const SetLayout& set : sets) {
    appendBytes(key, uint32_t(set.size()));
    for (const Binding& b : set) {
      appendBytes(key, b.binding);
      appendBytes(key, b.type);
      appendBytes(key, b.stages);
    }
  }
}
void appendSpec(std::string& key, const std::vector<SpecConstant>& spec) {
  appendBytes(key, uint32_t(spec.size()));
  for (const SpecConstant& c : spec) {
    appendBytes(key, c.id);
    appendBytes(key, c.value);
  }
}
}  // namespace

std::string programKey(const ComputeProgramDesc& d) {
  std::string key = "C" + d.name + '\0';
  appendBytes(key, d.shader.words);
  appendSets(key, d.sets, d.pushBytes);
  appendSpec(key, d.spec);
  return key;
}

std::string programKey(const GraphicsProgramDesc& d) {
  std::string key = "G" + d.name + '\0';
  appendBytes(key, d.vertex.words);
  appendBytes(key, d.fragment.words);
  appendSets(key, d.sets, d.pushBytes);
  appendBytes(key, d.pushStages);
  appendSpec(key, d.fragmentSpec);
  for (const auto& b : d.vertexLayout.bindings) appendBytes(key, b);
  for (const auto& a : d.vertexLayout.attributes) appendBytes(key, a);
  appendBytes(key, uint32_t(d.colorFormats.size()));
  for (VkFormat f : d.colorFormats) appendBytes(key, f);
  appendBytes(key, d.depthFormat);
  appendBytes(key, d.depthCompare);
  appendBytes(key, d.depthWrite);
  appendBytes(key, d.premultipliedBlend);
  appendBytes(key, d.additiveBlend);
  return key;
}

}  // namespace gloam::vk
