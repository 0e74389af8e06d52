#pragma once
#include <vulkan/vulkan.h>

#include <optional>
#include <string_view>
#include <vector>

namespace gloam::vk {

// How a pass uses an image. Passes name their uses; this table turns them into
// synchronization2 stage/access/layout, so no pass writes barrier masks by hand.
enum class Use {
  Undefined,  // contents may be discarded
  TransferSrc,
  TransferDst,
  ColorAttachment,    // raster write (blending reads too)
  DepthAttachment,    // depth test + write
  DepthTestReadOnly,  // depth test, no write (translucent pass)
  SampledCompute,     // texelFetch / texture() in a compute shader
  SampledFragment,
  StorageReadCompute,
  StorageWriteCompute,
  StorageReadWriteCompute,
  SampledStorageCompute,  // one mip sampled while another is written (pyramid builds)
  Count
};

struct UseInfo {
  VkPipelineStageFlags2 stage;
  VkAccessFlags2 access;
  VkImageLayout layout;
  bool writes;
};

UseInfo useInfo(Use use);
std::string_view toString(Use use);

// The last uses of one image since its last write, enough to derive the next barrier.
struct ImageSyncState {
  VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkPipelineStageFlags2 writeStages = 0;  // stages of the last write (or layout transition)
  VkAccessFlags2 writeAccess = 0;         // accesses of that write, to make available
  VkPipelineStageFlags2 readStages = 0;   // reads since that write (for write-after-read)
  VkAccessFlags2 visibleAccess = 0;       // read accesses the last write was made visible to
  VkPipelineStageFlags2 visibleStages = 0;
};

struct ImageBarrierMasks {
  VkPipelineStageFlags2 srcStage, dstStage;
  VkAccessFlags2 srcAccess, dstAccess;
  VkImageLayout oldLayout, newLayout;
};

// Pure: the barrier (if any) needed before `next`, and the state after it.
// Read-after-read in the same layout needs none once the write is visible to that stage;
// write-after-read needs an execution dependency only; every write or layout change waits
// for the previous write and all reads since.
std::optional<ImageBarrierMasks> transition(ImageSyncState& state, Use next);

// Collects image barriers and emits them in one vkCmdPipelineBarrier2.
class BarrierBatch {
 public:
  void add(VkImage image, VkImageAspectFlags aspect, const ImageBarrierMasks& masks);
  void addBuffer(VkBuffer buffer, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                 VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess);
  void flush(VkCommandBuffer cmd);
  bool empty() const { return images_.empty() && buffers_.empty(); }

 private:
  std::vector<VkImageMemoryBarrier2> images_;
  std::vector<VkBufferMemoryBarrier2> buffers_;
};

}  // namespace gloam::vk
