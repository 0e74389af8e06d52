#include "vk/sync.h"

#include <algorithm>

namespace gloam::vk {

namespace {
constexpr VkPipelineStageFlags2 kGraphicsShaders =
    VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
constexpr VkAccessFlags2 kWriteBits =
    VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT;
}  // namespace

UseInfo useInfo(Use use) {
  using T = UseTarget;
  switch (use) {
    case Use::Undefined:
      return {VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED, false,
              T::Both};
    case Use::TransferSrc:
      return {VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
              VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, false, T::Both};
    case Use::TransferDst:
      // Every transfer stage (copy, blit, clear, fill): a mip chain is blitted after its upload.
      return {VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
              VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, true, T::Both};
    case Use::ColorAttachment:
      return {VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
              VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
              VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, true, T::Image};
    case Use::DepthAttachment:
      return {VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                  VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
              VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                  VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
              VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, true, T::Image};
    case Use::DepthTestReadOnly:
      return {VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                  VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
              VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT,
              VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL, false, T::Image};
    case Use::SampledCompute:
      return {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
              VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, false, T::Image};
    case Use::SampledFragment:
      return {VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
              VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, false, T::Image};
    case Use::StorageReadCompute:
      return {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT,
              VK_IMAGE_LAYOUT_GENERAL, false, T::Image};
    case Use::StorageWriteCompute:
      return {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
              VK_IMAGE_LAYOUT_GENERAL, true, T::Image};
    case Use::StorageReadWriteCompute:
      return {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
              VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
              VK_IMAGE_LAYOUT_GENERAL, true, T::Image};
    case Use::UniformCompute:
      return {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_UNIFORM_READ_BIT,
              VK_IMAGE_LAYOUT_UNDEFINED, false, T::Buffer};
    case Use::UniformGraphics:
      return {kGraphicsShaders, VK_ACCESS_2_UNIFORM_READ_BIT, VK_IMAGE_LAYOUT_UNDEFINED, false,
              T::Buffer};
    case Use::StorageBufferReadCompute:
      return {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT,
              VK_IMAGE_LAYOUT_UNDEFINED, false, T::Buffer};
    case Use::StorageBufferWriteCompute:
      return {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
              VK_IMAGE_LAYOUT_UNDEFINED, true, T::Buffer};
    case Use::StorageBufferReadWriteCompute:
      return {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
              VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
              VK_IMAGE_LAYOUT_UNDEFINED, true, T::Buffer};
    case Use::StorageBufferReadGraphics:
      return {kGraphicsShaders, VK_ACCESS_2_SHADER_STORAGE_READ_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
              false, T::Buffer};
    case Use::TexelBufferReadCompute:
      // A uniform texel buffer is read through the sampler path: a sampled read (the spec's
      // VK_ACCESS_2_SHADER_SAMPLED_READ_BIT covers uniform texel buffers).
      return {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
              VK_IMAGE_LAYOUT_UNDEFINED, false, T::Buffer};
    case Use::VertexInput:
      return {VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT | VK_PIPELINE_STAGE_2_INDEX_INPUT_BIT,
              VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT | VK_ACCESS_2_INDEX_READ_BIT,
              VK_IMAGE_LAYOUT_UNDEFINED, false, T::Buffer};
    case Use::HostRead:
      return {VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
              false, T::Buffer};
    case Use::IndirectRead:
      return {VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT, VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT,
              VK_IMAGE_LAYOUT_UNDEFINED, false, T::Buffer};
    case Use::Count:
      break;
  }
  return {VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT,
          VK_IMAGE_LAYOUT_GENERAL, false, T::Both};
}

std::string_view toString(Use use) {
  switch (use) {
    case Use::Undefined:
      return "Undefined";
    case Use::TransferSrc:
      return "TransferSrc";
    case Use::TransferDst:
      return "TransferDst";
    case Use::ColorAttachment:
      return "ColorAttachment";
    case Use::DepthAttachment:
      return "DepthAttachment";
    case Use::DepthTestReadOnly:
      return "DepthTestReadOnly";
    case Use::SampledCompute:
      return "SampledCompute";
    case Use::SampledFragment:
      return "SampledFragment";
    case Use::StorageReadCompute:
      return "StorageReadCompute";
    case Use::StorageWriteCompute:
      return "StorageWriteCompute";
    case Use::StorageReadWriteCompute:
      return "StorageReadWriteCompute";
    case Use::UniformCompute:
      return "UniformCompute";
    case Use::UniformGraphics:
      return "UniformGraphics";
    case Use::StorageBufferReadCompute:
      return "StorageBufferReadCompute";
    case Use::StorageBufferWriteCompute:
      return "StorageBufferWriteCompute";
    case Use::StorageBufferReadWriteCompute:
      return "StorageBufferReadWriteCompute";
    case Use::StorageBufferReadGraphics:
      return "StorageBufferReadGraphics";
    case Use::TexelBufferReadCompute:
      return "TexelBufferReadCompute";
    case Use::VertexInput:
      return "VertexInput";
    case Use::HostRead:
      return "HostRead";
    case Use::IndirectRead:
      return "IndirectRead";
    case Use::Count:
      break;
  }
  return "?";
}

bool isGraphicsUse(Use use) {
  switch (use) {
    case Use::ColorAttachment:
    case Use::DepthAttachment:
    case Use::DepthTestReadOnly:
    case Use::SampledFragment:
    case Use::UniformGraphics:
    case Use::StorageBufferReadGraphics:
    case Use::VertexInput:
      return true;
    default:
      return false;
  }
}

std::optional<ImageBarrierMasks> transition(ImageSyncState& s, Use next, bool buffer) {
  UseInfo u = useInfo(next);
  if (buffer) u.layout = VK_IMAGE_LAYOUT_UNDEFINED;
  if (next == Use::Undefined) {
    // Discard: the next real use transitions from UNDEFINED but must still wait for
    // everything that touched the old contents.
    s.layout = VK_IMAGE_LAYOUT_UNDEFINED;
    return std::nullopt;
  }
  const bool layoutChange = s.layout != u.layout;
  if (u.writes || layoutChange) {
    ImageBarrierMasks m{};
    m.srcStage = s.writeStages | s.readStages;
    m.srcAccess = s.writeAccess;
    if (m.srcStage == 0) m.srcStage = VK_PIPELINE_STAGE_2_NONE;
    m.dstStage = u.stage;
    m.dstAccess = u.access;
    m.oldLayout = s.layout;
    m.newLayout = u.layout;
    s.layout = u.layout;
    if (u.writes) {
      s.writeStages = u.stage;
      s.writeAccess = u.access & kWriteBits;
      s.readStages = 0;
      s.visibleAccess = 0;
      s.visibleStages = 0;
    } else {
      // The layout transition is itself a write, already visible to this read.
      s.writeStages = u.stage;
      s.writeAccess = 0;
      s.readStages = u.stage;
      s.visibleAccess = u.access;
      s.visibleStages = u.stage;
    }
    // A first use of a fresh resource (nothing to wait for, no layout change) needs nothing.
    if (m.oldLayout == m.newLayout && m.srcStage == VK_PIPELINE_STAGE_2_NONE) return std::nullopt;
    return m;
  }
  // Read after write (or after other reads) in the same layout.
  s.readStages |= u.stage;
  const bool visible =
      (s.visibleAccess & u.access) == u.access && (s.visibleStages & u.stage) == u.stage;
  if (s.writeStages == 0 || visible) return std::nullopt;
  ImageBarrierMasks m{};
  m.srcStage = s.writeStages;
  m.srcAccess = s.writeAccess;
  m.dstStage = u.stage;
  m.dstAccess = u.access;
  m.oldLayout = m.newLayout = s.layout;
  s.visibleAccess |= u.access;
  s.visibleStages |= u.stage;
  return m;
}

SyncState::SyncState(uint32_t mips, uint32_t layers, bool buffer)
    : mips_(std::max(1u, mips)),
      layers_(std::max(1u, layers)),
      buffer_(buffer),
      sub_(size_t(mips_) * layers_) {}

SubRange SyncState::resolve(SubRange r) const {
  r.baseMip = std::min(r.baseMip, mips_ - 1);
  r.baseLayer = std::min(r.baseLayer, layers_ - 1);
  r.mipCount = std::min(r.mipCount, mips_ - r.baseMip);
  r.layerCount = std::min(r.layerCount, layers_ - r.baseLayer);
  return r;
}

void SyncState::use(Use next, SubRange range, std::vector<RangeBarrier>& out) {
  const SubRange r = resolve(range);
  const size_t first = out.size();
  for (uint32_t l = r.baseLayer; l < r.baseLayer + r.layerCount; ++l) {
    std::optional<RangeBarrier> run;
    for (uint32_t m = r.baseMip; m < r.baseMip + r.mipCount; ++m) {
      const auto masks = transition(sub_[size_t(l) * mips_ + m], next, buffer_);
      if (masks && run && run->masks == *masks && run->baseMip + run->mipCount == m) {
        ++run->mipCount;
        continue;
      }
      if (run) out.push_back(*run);
      run.reset();
      if (masks) run = RangeBarrier{*masks, m, 1, l, 1};
    }
    if (run) out.push_back(*run);
  }
  // Merge barriers of consecutive layers that cover the same mips with the same masks.
  for (size_t i = out.size(); i-- > first + 1;) {
    RangeBarrier& a = out[i - 1];
    const RangeBarrier& b = out[i];
    if (a.masks == b.masks && a.baseMip == b.baseMip && a.mipCount == b.mipCount &&
        a.baseLayer + a.layerCount == b.baseLayer) {
      a.layerCount += b.layerCount;
      out.erase(out.begin() + ptrdiff_t(i));
    }
  }
}

void SyncState::assume(Use u) {
  UseInfo info = useInfo(u);
  ImageSyncState s{};
  s.layout = buffer_ ? VK_IMAGE_LAYOUT_UNDEFINED : info.layout;
  s.writeStages = info.stage;
  s.readStages = info.stage;
  s.visibleAccess = info.access;
  s.visibleStages = info.stage;
  std::fill(sub_.begin(), sub_.end(), s);
}

void SyncState::setAll(const ImageSyncState& s) {
  std::fill(sub_.begin(), sub_.end(), s);
}

void SyncState::discard() {
  for (ImageSyncState& s : sub_) s.layout = VK_IMAGE_LAYOUT_UNDEFINED;
}

void SyncState::discardAfter(VkPipelineStageFlags2 stages, VkAccessFlags2 writes) {
  for (ImageSyncState& s : sub_) {
    s = ImageSyncState{};
    s.writeStages = stages;
    s.writeAccess = writes;
  }
}

void SyncState::finish(VkImageLayout layout, VkPipelineStageFlags2 stage, VkAccessFlags2 access,
                       std::vector<RangeBarrier>& out) {
  if (buffer_) layout = VK_IMAGE_LAYOUT_UNDEFINED;
  const size_t first = out.size();
  for (uint32_t l = 0; l < layers_; ++l) {
    for (uint32_t m = 0; m < mips_; ++m) {
      ImageSyncState& s = sub_[size_t(l) * mips_ + m];
      ImageBarrierMasks b{
          s.writeStages | s.readStages, stage, s.writeAccess, access, s.layout, layout};
      if (b.srcStage == 0) b.srcStage = VK_PIPELINE_STAGE_2_NONE;
      const bool needed = b.oldLayout != b.newLayout || b.srcStage != VK_PIPELINE_STAGE_2_NONE;
      s = ImageSyncState{layout, stage, 0, stage, access, stage};
      if (!needed) continue;
      if (out.size() > first) {
        RangeBarrier& last = out.back();
        if (last.masks == b && last.baseLayer == l && last.baseMip + last.mipCount == m) {
          ++last.mipCount;
          continue;
        }
      }
      out.push_back({b, m, 1, l, 1});
    }
  }
}

VkPipelineStageFlags2 SyncState::pendingStages() const {
  VkPipelineStageFlags2 f = 0;
  for (const ImageSyncState& s : sub_) f |= s.writeStages | s.readStages;
  return f;
}

VkAccessFlags2 SyncState::pendingWrites() const {
  VkAccessFlags2 f = 0;
  for (const ImageSyncState& s : sub_) f |= s.writeAccess;
  return f;
}

void BarrierBatch::add(VkImage image, VkImageAspectFlags aspect, const ImageBarrierMasks& m) {
  add(image, aspect, RangeBarrier{m, 0, VK_REMAINING_MIP_LEVELS, 0, VK_REMAINING_ARRAY_LAYERS});
}

void BarrierBatch::add(VkImage image, VkImageAspectFlags aspect, const RangeBarrier& r) {
  const ImageBarrierMasks& m = r.masks;
  VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  b.srcStageMask = m.srcStage;
  b.srcAccessMask = m.srcAccess;
  b.dstStageMask = m.dstStage;
  b.dstAccessMask = m.dstAccess;
  b.oldLayout = m.oldLayout;
  b.newLayout = m.newLayout;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {aspect, r.baseMip, r.mipCount, r.baseLayer, r.layerCount};
  images_.push_back(b);
}

void BarrierBatch::addBuffer(VkBuffer buffer, const ImageBarrierMasks& m) {
  addBuffer(buffer, m.srcStage, m.srcAccess, m.dstStage, m.dstAccess);
}

void BarrierBatch::addBuffer(VkBuffer buffer, VkPipelineStageFlags2 srcStage,
                             VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                             VkAccessFlags2 dstAccess) {
  VkBufferMemoryBarrier2 b{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
  b.srcStageMask = srcStage;
  b.srcAccessMask = srcAccess;
  b.dstStageMask = dstStage;
  b.dstAccessMask = dstAccess;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.buffer = buffer;
  b.offset = 0;
  b.size = VK_WHOLE_SIZE;
  buffers_.push_back(b);
}

void BarrierBatch::addMemory(VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                             VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess) {
  VkMemoryBarrier2 b{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
  b.srcStageMask = srcStage;
  b.srcAccessMask = srcAccess;
  b.dstStageMask = dstStage;
  b.dstAccessMask = dstAccess;
  memory_.push_back(b);
}

void BarrierBatch::flush(VkCommandBuffer cmd) {
  if (empty()) return;
  VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dep.memoryBarrierCount = uint32_t(memory_.size());
  dep.pMemoryBarriers = memory_.data();
  dep.imageMemoryBarrierCount = uint32_t(images_.size());
  dep.pImageMemoryBarriers = images_.data();
  dep.bufferMemoryBarrierCount = uint32_t(buffers_.size());
  dep.pBufferMemoryBarriers = buffers_.data();
  vkCmdPipelineBarrier2(cmd, &dep);
  images_.clear();
  buffers_.clear();
  memory_.clear();
}

}  // namespace gloam::vk
