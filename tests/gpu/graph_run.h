#pragma once
// GPU tests that run passes outside the Renderer build a small frame graph of their own:
// uploads from a host buffer, the passes under test, copies back into a host buffer. The
// graph derives every barrier; runGraph() records it, submits and waits.
#include <cstring>

#include "graph/executor.h"
#include "vk/device.h"
#include "vk/resources.h"

namespace gloam::test {

// Copies `bytes` at `offset` of `staging` into mip 0 of `image` (a pass "upload/<name>").
inline void addUpload(graph::FrameGraph& g, graph::ImageRef image, graph::BufferRef staging,
                      uint64_t offset) {
  g.addPass("upload/" + g.resource(image).name(), [&](graph::PassBuilder& b) {
    b.use(staging, vk::Use::TransferSrc);
    b.use(image, vk::Use::TransferDst);
    const graph::ImageInfo info = g.resource(image).image;
    b.execute([=](graph::PassContext& c) {
      const vk::Image& img = c.image(image);
      VkBufferImageCopy r{};
      r.bufferOffset = offset;
      r.imageSubresource = {img.aspect(), 0, 0, 1};
      r.imageExtent = {info.width, info.height, 1};
      vkCmdCopyBufferToImage(c.cmd(), c.buffer(staging), img.handle(),
                             VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &r);
    });
  });
}

// Copies `mip` of `image` (its top-left w x h texels; 0: the whole mip) to `offset` of
// `readback` (host-readable after runGraph).
inline void addDownload(graph::FrameGraph& g, graph::ImageRef image, uint32_t mip,
                        graph::BufferRef readback, uint64_t offset, uint32_t w = 0,
                        uint32_t h = 0) {
  g.addPass("download/" + g.resource(image).name() + "/mip" + std::to_string(mip),
            [&](graph::PassBuilder& b) {
              b.use(image, vk::Use::TransferSrc, vk::SubRange::mip(mip));
              b.use(readback, vk::Use::TransferDst, graph::Coverage::Partial);
              b.sideEffect();
              const graph::ImageInfo info = g.resource(image).image;
              b.execute([=](graph::PassContext& c) {
                const vk::Image& img = c.image(image);
                VkBufferImageCopy r{};
                r.bufferOffset = offset;
                r.imageSubresource = {img.aspect(), mip, 0, 1};
                r.imageExtent = {w ? w : std::max(1u, info.width >> mip),
                                 h ? h : std::max(1u, info.height >> mip), 1};
                vkCmdCopyImageToBuffer(c.cmd(), img.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                       c.buffer(readback), 1, &r);
              });
            });
}

// A host-read buffer import: left visible to the host after the frame.
inline graph::BufferRef importReadback(graph::FrameGraph& g, vk::Buffer& buffer) {
  return g.importBuffer(buffer,
                        graph::FinalState{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_HOST_BIT,
                                          VK_ACCESS_2_HOST_READ_BIT});
}

// Compiles, realizes and records `g` with a private executor, submits and waits.
inline void runGraph(vk::Device& device, graph::FrameGraph g, const std::string& name) {
  // g lives until the frame is recorded and has completed.
  vk::RetireQueue retire;
  graph::Executor exec(device, retire);
  exec.prepare(g, 0, 1);
  device.submitAndWait([&](VkCommandBuffer cmd) { exec.record(cmd, nullptr); }, name);
}

}  // namespace gloam::test
