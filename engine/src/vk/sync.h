#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace gloam::vk {

// How a pass uses an image or a buffer. Passes name their uses; this table turns them into
// synchronization2 stage/access/layout, so no pass writes barrier masks by hand. The frame
// graph (graph/frame_graph.h) derives every barrier of a frame from these uses.
enum class Use {
  Undefined,  // contents may be discarded
  // Images and buffers.
  TransferSrc,
  TransferDst,
  // Images.
  ColorAttachment,    // raster write (blending reads too)
  DepthAttachment,    // depth test + write
  DepthTestReadOnly,  // depth test, no write (translucent pass)
  SampledCompute,     // texelFetch / texture() in a compute shader
  SampledFragment,
  StorageReadCompute,
  StorageWriteCompute,
  StorageReadWriteCompute,
  // Buffers.
  UniformCompute,
  UniformGraphics,  // vertex and fragment shaders
  StorageBufferReadCompute,
  StorageBufferWriteCompute,
  StorageBufferReadWriteCompute,
  StorageBufferReadGraphics,  // vertex and fragment shaders
  TexelBufferReadCompute,     // texelFetch of a uniform texel buffer in a compute shader
  VertexInput,                // vertex and index buffers
  HostRead,                   // mapped and read on the host after the frame
  IndirectRead,               // vkCmdDispatchIndirect's arguments
  Count
};

enum class UseTarget : uint8_t { Image, Buffer, Both };

struct UseInfo {
  VkPipelineStageFlags2 stage;
  VkAccessFlags2 access;
  VkImageLayout layout;  // images only
  bool writes;
  UseTarget target;
};

UseInfo useInfo(Use use);
std::string_view toString(Use use);
// True for the uses a descriptor binding or attachment of a graphics pipeline makes.
bool isGraphicsUse(Use use);

// The last uses of one subresource (or buffer) since its last write, enough to derive the
// next barrier.
struct ImageSyncState {
  VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkPipelineStageFlags2 writeStages = 0;  // stages of the last write (or layout transition)
  VkAccessFlags2 writeAccess = 0;         // accesses of that write, to make available
  VkPipelineStageFlags2 readStages = 0;   // reads since that write (for write-after-read)
  VkAccessFlags2 visibleAccess = 0;       // read accesses the last write was made visible to
  VkPipelineStageFlags2 visibleStages = 0;
  bool operator==(const ImageSyncState&) const = default;
};

struct ImageBarrierMasks {
  VkPipelineStageFlags2 srcStage, dstStage;
  VkAccessFlags2 srcAccess, dstAccess;
  VkImageLayout oldLayout, newLayout;
  bool operator==(const ImageBarrierMasks&) const = default;
};

// Pure: the barrier (if any) needed before `next`, and the state after it.
// Read-after-read in the same layout needs none once the write is visible to that stage;
// write-after-read needs an execution dependency only; every write or layout change waits
// for the previous write and all reads since. `buffer`: layouts do not exist.
std::optional<ImageBarrierMasks> transition(ImageSyncState& state, Use next, bool buffer = false);

inline constexpr uint32_t kAll = ~0u;

// A range of mips and array layers; kAll counts run to the end.
struct SubRange {
  uint32_t baseMip = 0, mipCount = kAll, baseLayer = 0, layerCount = kAll;
  static SubRange mip(uint32_t m) { return {m, 1, 0, kAll}; }
  bool operator==(const SubRange&) const = default;
};

// One barrier on a concrete subresource range.
struct RangeBarrier {
  ImageBarrierMasks masks;
  uint32_t baseMip = 0, mipCount = 1, baseLayer = 0, layerCount = 1;
};

// The synchronization state of one image (a state per mip and layer) or buffer (one state).
class SyncState {
 public:
  SyncState() = default;
  SyncState(uint32_t mips, uint32_t layers, bool buffer = false);
  static SyncState forBuffer() { return SyncState(1, 1, true); }

  // Appends the barriers that `next` on `range` needs and records the use. Subresources with
  // equal barriers are merged into one barrier per run of mips (per layer run).
  void use(Use next, SubRange range, std::vector<RangeBarrier>& out);
  // Every subresource as if its last use were `use` (a write already visible to it).
  void assume(Use use);
  // Every subresource in `s` (an external image's state as its owner describes it).
  void setAll(const ImageSyncState& s);
  // Every subresource discarded (next use transitions from UNDEFINED), pending work kept.
  void discard();
  // Every subresource discarded, waiting for `stages` and making `writes` available: the
  // work of another resource that used this memory before (a layout transition happens
  // after the availability operations of its own barrier only).
  void discardAfter(VkPipelineStageFlags2 stages, VkAccessFlags2 writes);
  // Barriers that leave every subresource in `layout` for `stage`/`access` (an import handed
  // back to its owner), appended to `out`; the state then records that use.
  void finish(VkImageLayout layout, VkPipelineStageFlags2 stage, VkAccessFlags2 access,
              std::vector<RangeBarrier>& out);

  uint32_t mips() const { return mips_; }
  uint32_t layers() const { return layers_; }
  bool buffer() const { return buffer_; }
  const ImageSyncState& at(uint32_t mip, uint32_t layer) const {
    return sub_[size_t(layer) * mips_ + mip];
  }
  // Union over subresources of the stages of the last uses and of the write accesses not yet
  // made available: what a resource aliasing this one's memory must wait for.
  VkPipelineStageFlags2 pendingStages() const;
  VkAccessFlags2 pendingWrites() const;
  SubRange resolve(SubRange r) const;  // kAll counts made concrete, clamped
  bool operator==(const SyncState&) const = default;

 private:
  uint32_t mips_ = 1, layers_ = 1;
  bool buffer_ = false;
  std::vector<ImageSyncState> sub_ = std::vector<ImageSyncState>(1);
};

// Collects barriers and emits them in one vkCmdPipelineBarrier2.
class BarrierBatch {
 public:
  void add(VkImage image, VkImageAspectFlags aspect, const ImageBarrierMasks& masks);
  void add(VkImage image, VkImageAspectFlags aspect, const RangeBarrier& barrier);
  void addBuffer(VkBuffer buffer, const ImageBarrierMasks& masks);
  void addBuffer(VkBuffer buffer, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                 VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess);
  // A global memory barrier (a resource taking over memory another one aliased).
  void addMemory(VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                 VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess);
  void flush(VkCommandBuffer cmd);
  bool empty() const { return images_.empty() && buffers_.empty() && memory_.empty(); }

 private:
  std::vector<VkImageMemoryBarrier2> images_;
  std::vector<VkBufferMemoryBarrier2> buffers_;
  std::vector<VkMemoryBarrier2> memory_;
};

}  // namespace gloam::vk
