#include "passes/temporal_pass.h"

#include "gloam_spv.h"
#include "graph/executor.h"
#include "shared/gpu_types.h"

namespace gloam {

shared::GpuTemporalPush TemporalPass::push(const Settings& s) {
  shared::GpuTemporalPush p{};
  const TemporalSettings& t = s.temporal;
  p.params = glm::vec4(float(t.maxHistory), t.depthTolerance, t.normalTolerance,
                       s.roughnessCutoff);
  p.extent = glm::uvec4(s.width, s.height, 0, 0);
  return p;
}

namespace {

// Bindings 0-7 and 16 both resolves share (shaders/temporal.comp): the frame's geometry and
// motion, the new frame's value, its history, the previous frame's depth and normals, and the
// resolved output.
void resolveInputs(graph::PassBuilder& b, const TemporalPass::Inputs& in, graph::ImageRef current,
                   graph::ImageRef history, const TemporalPass::History& h, graph::ImageRef out,
                   graph::Coverage coverage = graph::Coverage::Full) {
  b.uniform(0, in.camera);
  b.sampled(1, in.depth);
  b.sampled(2, in.gbuffer1);
  b.sampled(3, in.velocity);
  b.sampled(4, current);
  b.sampled(5, history);
  b.sampled(6, h.depth);
  b.sampled(16, h.normal);
  b.storage(7, out, vk::Use::StorageWriteCompute, {}, coverage);
}

// Whole-image copies from this frame into the history the next frame reads (colour, or the
// depth aspect of a depth image).
void addStore(graph::FrameGraph& g, const std::string& name,
              std::initializer_list<std::pair<graph::ImageRef, graph::ImageRef>> copies) {
  g.addPass(name, [&](graph::PassBuilder& b) {
    std::vector<std::pair<graph::ImageRef, graph::ImageRef>> list(copies);
    for (const auto& [src, dst] : list) {
      b.use(src, vk::Use::TransferSrc);
      b.use(dst, vk::Use::TransferDst);
    }
    b.execute([list](graph::PassContext& c) {
      for (const auto& [src, dst] : list) {
        const vk::Image& img = c.image(src);
        VkImageCopy copy{};
        const VkImageAspectFlags aspect =
            vk::isDepthFormat(img.format()) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
        copy.srcSubresource = copy.dstSubresource = {aspect, 0, 0, 1};
        copy.extent = {img.width(), img.height(), 1};
        vkCmdCopyImage(c.cmd(), c.imageHandle(src), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                       c.imageHandle(dst), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
      }
    });
  });
}

}  // namespace

graph::ImageRef TemporalPass::addAo(graph::FrameGraph& g, const Inputs& in, graph::ImageRef ao,
                                    const History& h, const Settings& s, BlurTiles* tiles) {
  graph::ImageRef out;
  if (tiles) addTileClear(g, s, *tiles);
  g.addPass("ao_temporal/resolve", [&](graph::PassBuilder& b) {
    out = b.createImage({"frame.ao_temporal", kAoFormat, s.width, s.height});
    resolveInputs(b, in, ao, h.ao, h, out);
    if (tiles) {
      tiles->ao = b.createImage({"frame.ao", VK_FORMAT_R16_SFLOAT, s.width, s.height});
      b.storage(11, tiles->ao, vk::Use::StorageWriteCompute);
      b.storage(12, tiles->list, vk::Use::StorageBufferReadWriteCompute);
      b.storage(13, tiles->dispatch, vk::Use::StorageBufferReadWriteCompute);
      b.storage(14, tiles->flags, vk::Use::StorageBufferReadWriteCompute);
    }
    const std::string name = std::string(s.velocityTarget ? "temporal.ao.velocity"
                                                          : "temporal.ao.depth") +
                             (tiles ? ".tiles" + std::to_string(tiles->shrinkAge) : "");
    const graph::ProgramRef prog =
        b.program({name,
                   tiles ? spv::temporal_comp_TEMPORAL_AO_TILES : spv::temporal_comp,
                   {{0, s.velocityTarget ? 1u : 0u}, {1, 0u}, {2, tiles ? tiles->shrinkAge : 0u}},
                   sizeof(shared::GpuTemporalPush)});
    graph::dispatch8x8(b, prog, push(s), s.width, s.height);
  });
  addAoStore(g, out, h);
  return out;
}

void TemporalPass::addTileClear(graph::FrameGraph& g, const Settings& s, BlurTiles& tiles) {
  g.addPass("ao_temporal/clear", [&](graph::PassBuilder& b) {
    const uint64_t groups = uint64_t((s.width + 7) / 8) * ((s.height + 7) / 8);
    tiles.list = b.createBuffer({"frame.ao_blur_tiles", 4 * (1 + groups)});
    tiles.dispatch = b.createBuffer({"frame.ao_blur_dispatch", 16});
    tiles.flags = b.createBuffer({"frame.ao_blur_tile_flags", 4 * groups});
    b.use(tiles.list, vk::Use::TransferDst);
    b.use(tiles.dispatch, vk::Use::TransferDst);
    b.use(tiles.flags, vk::Use::TransferDst);
    const graph::BufferRef list = tiles.list, args = tiles.dispatch, flags = tiles.flags;
    b.execute([=](graph::PassContext& c) {
      graph::clearList(c, list, args);
      vkCmdFillBuffer(c.cmd(), c.buffer(flags), 0, VK_WHOLE_SIZE, 0);
    });
  });
}

void TemporalPass::addAoStore(graph::FrameGraph& g, graph::ImageRef resolved, const History& h) {
  addStore(g, "ao_temporal/store", {{resolved, h.ao}});
}

graph::ImageRef TemporalPass::addSsr(graph::FrameGraph& g, const Inputs& in,
                                     graph::ImageRef reflection, const History& h,
                                     const Settings& s, graph::ImageRef* ageOut,
                                     graph::BufferRef list, graph::BufferRef dispatch) {
  graph::ImageRef out, age;
  const bool listed = list && dispatch;
  // The outputs belong to the first pass that writes them: the clear, when there is one.
  const auto create = [&](graph::PassBuilder& b) {
    out = b.createImage({"frame.reflection_temporal", kSsrFormat, s.width, s.height});
    age = b.createImage({"frame.reflection_age", kAgeFormat, s.width, s.height});
  };
  if (listed)
    g.addPass("ssr_temporal/clear", [&](graph::PassBuilder& b) {
      create(b);
      b.use(out, vk::Use::TransferDst);
      b.use(age, vk::Use::TransferDst);
      const graph::ImageRef outRef = out, ageRef = age;
      b.execute([=](graph::PassContext& c) {
        const VkImageSubresourceRange color{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        const VkClearColorValue zero{{0.0f, 0.0f, 0.0f, 0.0f}};
        for (const graph::ImageRef img : {outRef, ageRef})
          vkCmdClearColorImage(c.cmd(), c.imageHandle(img), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                               &zero, 1, &color);
      });
    });
  g.addPass("ssr_temporal/resolve", [&](graph::PassBuilder& b) {
    if (!listed) create(b);
    const graph::Coverage coverage = listed ? graph::Coverage::Partial : graph::Coverage::Full;
    resolveInputs(b, in, reflection, h.ssr, h, out, coverage);
    b.sampled(8, h.ssrAge);
    b.storage(9, age, vk::Use::StorageWriteCompute, {}, coverage);
    b.sampled(10, in.gbuffer2);
    if (listed) {
      b.storage(15, list, vk::Use::StorageBufferReadCompute);
      b.use(dispatch, vk::Use::IndirectRead);
    }
    const bool clamp = s.temporal.clampSsr;
    const graph::ProgramRef prog = b.program(
        {std::string("temporal.ssr.") + (s.velocityTarget ? "velocity" : "depth") +
             (clamp ? ".clamp" : "") + (listed ? ".compact" : ""),
         listed ? spv::temporal_comp_TEMPORAL_SSR_COMPACT : spv::temporal_comp_TEMPORAL_SSR,
         {{0, s.velocityTarget ? 1u : 0u}, {1, clamp ? 1u : 0u}},
         sizeof(shared::GpuTemporalPush)});
    if (listed)
      graph::dispatchIndirect(b, prog, push(s), dispatch);
    else
      graph::dispatch8x8(b, prog, push(s), s.width, s.height);
  });
  addStore(g, "ssr_temporal/store", {{out, h.ssr}, {age, h.ssrAge}});
  if (ageOut) *ageOut = age;
  return out;
}

void TemporalPass::addGeometryStore(graph::FrameGraph& g, const Inputs& in,
                                    const History& h) {
  addStore(g, "history/store", {{in.depth, h.depth}, {in.gbuffer1, h.normal}});
}

}  // namespace gloam
