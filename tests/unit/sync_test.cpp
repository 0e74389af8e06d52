// The Use table and the barrier logic derived from it. Synchronization validation in
// layer 1.3.239 misses some compute-to-compute write-after-write hazards (DESIGN.md §2),
// so the rules are checked here directly.
#include <gtest/gtest.h>

#include "vk/sync.h"

using namespace gloam::vk;

TEST(UseTable, WritesHaveWriteAccessAndReadsDoNot) {
  const VkAccessFlags2 writeBits =
      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT;
  for (int i = 1; i < int(Use::Count); ++i) {
    UseInfo u = useInfo(Use(i));
    SCOPED_TRACE(std::string(toString(Use(i))));
    EXPECT_NE(u.stage, VK_PIPELINE_STAGE_2_NONE);
    EXPECT_NE(u.access, VK_ACCESS_2_NONE);
    // Image uses name a layout; buffer uses have none.
    EXPECT_EQ(u.layout == VK_IMAGE_LAYOUT_UNDEFINED, u.target == UseTarget::Buffer);
    EXPECT_EQ(u.writes, (u.access & writeBits) != 0);
  }
}

TEST(UseTable, LayoutsAreTheOnesTheSpecRequires) {
  EXPECT_EQ(useInfo(Use::ColorAttachment).layout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
  EXPECT_EQ(useInfo(Use::DepthAttachment).layout, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL);
  EXPECT_EQ(useInfo(Use::DepthTestReadOnly).layout, VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL);
  EXPECT_EQ(useInfo(Use::SampledCompute).layout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  EXPECT_EQ(useInfo(Use::StorageWriteCompute).layout, VK_IMAGE_LAYOUT_GENERAL);
  EXPECT_EQ(useInfo(Use::TransferSrc).layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  EXPECT_EQ(useInfo(Use::TransferDst).layout, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  EXPECT_EQ(useInfo(Use::SampledCompute).stage, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
  EXPECT_EQ(useInfo(Use::SampledFragment).stage, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT);
}

TEST(Barriers, FirstUseTransitionsFromUndefinedWithoutWaiting) {
  ImageSyncState s;
  auto b = transition(s, Use::ColorAttachment);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->oldLayout, VK_IMAGE_LAYOUT_UNDEFINED);
  EXPECT_EQ(b->newLayout, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
  EXPECT_EQ(b->srcStage, VK_PIPELINE_STAGE_2_NONE);
  EXPECT_EQ(b->srcAccess, VK_ACCESS_2_NONE);
}

TEST(Barriers, ReadAfterWriteMakesTheWriteVisible) {
  ImageSyncState s;
  transition(s, Use::ColorAttachment);
  auto b = transition(s, Use::SampledCompute);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->srcStage, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT);
  EXPECT_EQ(b->srcAccess, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  EXPECT_EQ(b->dstStage, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
  EXPECT_EQ(b->dstAccess, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  EXPECT_EQ(b->newLayout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
}

TEST(Barriers, ReadAfterReadInSameLayoutAndStageNeedsNothing) {
  ImageSyncState s;
  transition(s, Use::StorageWriteCompute);
  EXPECT_TRUE(transition(s, Use::SampledCompute));
  EXPECT_FALSE(transition(s, Use::SampledCompute));
}

TEST(Barriers, ReadInANewStageAfterAReadStillWaitsForTheWrite) {
  ImageSyncState s;
  transition(s, Use::StorageWriteCompute);
  transition(s, Use::SampledCompute);
  auto b = transition(s, Use::SampledFragment);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->srcStage & VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
            VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
  EXPECT_EQ(b->dstStage, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT);
}

TEST(Barriers, WriteAfterReadWaitsForAllReads) {
  ImageSyncState s;
  transition(s, Use::StorageWriteCompute);
  transition(s, Use::StorageReadCompute);
  auto b = transition(s, Use::StorageWriteCompute);
  ASSERT_TRUE(b);  // same layout, but the write must not overtake the read
  EXPECT_EQ(b->srcStage & VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
            VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
  EXPECT_EQ(b->dstAccess, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
}

TEST(Barriers, WriteAfterWriteComputeToCompute) {
  // The hazard class layer 1.3.239 may miss: two dispatches writing one storage image.
  ImageSyncState s;
  transition(s, Use::StorageWriteCompute);
  auto b = transition(s, Use::StorageWriteCompute);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->srcStage, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
  EXPECT_EQ(b->srcAccess, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  EXPECT_EQ(b->dstAccess, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
}

TEST(Barriers, ReadWriteThenTransferWaitsForBothAndChangesLayout) {
  ImageSyncState s;
  transition(s, Use::ColorAttachment);
  transition(s, Use::TransferSrc);  // emissive copy
  auto b = transition(s, Use::StorageReadWriteCompute);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->oldLayout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  EXPECT_EQ(b->newLayout, VK_IMAGE_LAYOUT_GENERAL);
  EXPECT_TRUE(b->srcStage & VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT);
}

TEST(Barriers, DiscardForgetsContentsButNotPendingWork) {
  ImageSyncState s;
  transition(s, Use::SampledCompute);
  transition(s, Use::Undefined);
  auto b = transition(s, Use::ColorAttachment);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->oldLayout, VK_IMAGE_LAYOUT_UNDEFINED);
  // The previous frame's read must finish before this frame overwrites the image.
  EXPECT_TRUE(b->srcStage & VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
}
