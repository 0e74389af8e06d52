#include "vk/sync.h"

namespace gloam::vk {

UseInfo useInfo(Use use) {
  switch (use) {
    case Use::Undefined:
      return {VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED, false};
    case Use::TransferSrc:
      return {VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
              VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, false};
    case Use::TransferDst:
      // Every transfer stage (copy, blit, clear): a mip chain is blitted after its upload.
      return {VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
              VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, true};
    case Use::ColorAttachment:
      return {VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
              VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
              VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, true};
    case Use::DepthAttachment:
      return {VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                  VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
              VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                  VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
              VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, true};
    case Use::DepthTestReadOnly:
      return {VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                  VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
              VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT,
              VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL, false};
    case Use::SampledCompute:
      return {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
              VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, false};
    case Use::SampledFragment:
      return {VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
              VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, false};
    case Use::StorageReadCompute:
      return {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT,
              VK_IMAGE_LAYOUT_GENERAL, false};
    case Use::StorageWriteCompute:
      return {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
              VK_IMAGE_LAYOUT_GENERAL, true};
    case Use::StorageReadWriteCompute:
      return {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
              VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
              VK_IMAGE_LAYOUT_GENERAL, true};
    case Use::SampledStorageCompute:
      return {VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
              VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
              VK_IMAGE_LAYOUT_GENERAL, true};
    case Use::Count:
      break;
  }
  return {VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT,
          VK_IMAGE_LAYOUT_GENERAL, false};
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
    case Use::SampledStorageCompute:
      return "SampledStorageCompute";
    case Use::Count:
      break;
  }
  return "?";
}

std::optional<ImageBarrierMasks> transition(ImageSyncState& s, Use next) {
  const UseInfo u = useInfo(next);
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
      s.writeAccess =
          u.access &
          (VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
           VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT);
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
    // A first use of a fresh image (nothing to wait for, no layout change) needs nothing.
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

void BarrierBatch::add(VkImage image, VkImageAspectFlags aspect, const ImageBarrierMasks& m) {
  VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  b.srcStageMask = m.srcStage;
  b.srcAccessMask = m.srcAccess;
  b.dstStageMask = m.dstStage;
  b.dstAccessMask = m.dstAccess;
  b.oldLayout = m.oldLayout;
  b.newLayout = m.newLayout;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {aspect, 0, VK_REMAINING_MIP_LEVELS, 0, VK_REMAINING_ARRAY_LAYERS};
  images_.push_back(b);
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

void BarrierBatch::flush(VkCommandBuffer cmd) {
  if (empty()) return;
  VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dep.imageMemoryBarrierCount = uint32_t(images_.size());
  dep.pImageMemoryBarriers = images_.data();
  dep.bufferMemoryBarrierCount = uint32_t(buffers_.size());
  dep.pBufferMemoryBarriers = buffers_.data();
  vkCmdPipelineBarrier2(cmd, &dep);
  images_.clear();
  buffers_.clear();
}

}  // namespace gloam::vk
