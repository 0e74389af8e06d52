#include "passes/ssr_pass.h"

#include "gloam_spv.h"
#include "graph/executor.h"
#include "shared/gpu_types.h"

namespace gloam {

namespace {
shared::GpuSsrPush push(uint32_t w, uint32_t h, uint32_t mips, const SsrSettings& s,
                        const ProbeParams& probe = {}) {
  shared::GpuSsrPush p{};
  p.params = glm::vec4(s.maxDistance, s.thickness, s.roughnessCutoff, 0.0f);
  p.extent = glm::uvec4(w, h, mips, 0);
  p.probe = probe.position;
  p.probeBoxMin = probe.boxMin;
  p.probeBoxMax = probe.boxMax;
  return p;
}
}  // namespace

SsrPass::Outputs SsrPass::addTrace(graph::FrameGraph& g, const Inputs& in, const Settings& st) {
  Outputs out;
  const SsrSettings& s = st.ssr;
  const uint32_t w = st.width, h = st.height;
  graph::BufferRef list, args;  // the compacted trace's pixel list and dispatch (s.compact)
  g.addPass("reflections/clear", [&](graph::PassBuilder& b) {
    out.reflection = b.createImage({"frame.reflection", VK_FORMAT_R16G16B16A16_SFLOAT, w, h});
    b.use(out.reflection, vk::Use::TransferDst);
    if (s.compact) {
      list = b.createBuffer({"frame.reflection_list", 4 * (1 + uint64_t(w) * h)});
      args = b.createBuffer({"frame.reflection_dispatch", 16});
      b.use(list, vk::Use::TransferDst);
      b.use(args, vk::Use::TransferDst);
    }
    if (s.readHits) {
      out.hits = b.createImage({"frame.reflection_hits", VK_FORMAT_R32G32B32A32_SFLOAT, w, h});
      b.use(out.hits, vk::Use::TransferDst);
    }
    const graph::ImageRef reflection = out.reflection, hits = out.hits;
    const graph::BufferRef listRef = list, argsRef = args;
    b.execute([=](graph::PassContext& c) {
      if (listRef) graph::clearList(c, listRef, argsRef);
      const VkImageSubresourceRange color{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
      const VkClearColorValue none{{0.0f, 0.0f, 0.0f, 0.0f}};
      vkCmdClearColorImage(c.cmd(), c.imageHandle(reflection), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                           &none, 1, &color);
      if (hits) {
        const VkClearColorValue noHit{{-1.0f, -1.0f, 0.0f, 0.0f}};
        vkCmdClearColorImage(c.cmd(), c.imageHandle(hits), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                             &noHit, 1, &color);
      }
    });
  });
  // The compacted trace's list: the pixels the trace would march (shaders/ssr_classify.comp).
  if (s.compact) {
    g.addPass("reflections/classify", [&](graph::PassBuilder& b) {
      b.sampled(0, in.depth);
      b.sampled(1, in.gbuffer2);
      b.storage(2, list, vk::Use::StorageBufferReadWriteCompute);
      b.storage(3, args, vk::Use::StorageBufferReadWriteCompute);
      const graph::ProgramRef prog =
          b.program({"ssr.classify", spv::ssr_classify_comp, {}, sizeof(shared::GpuSsrPush)});
      graph::dispatch8x8(b, prog, push(w, h, 0, s), w, h);
    });
  }
  // Floor (gloam bench --floor, engine/src/bench/floor_bench.cpp, docs/benchmarks.md): depth,
  // normal, roughness taps, log2(size) + 4 pyramid taps, 1 HDR and 1 noise tap, RGBA16F stored.
  g.addPass("reflections/trace", [&](graph::PassBuilder& b) {
    b.uniform(0, in.camera);
    b.sampled(1, in.depth);
    b.sampled(2, in.gbuffer1);
    b.sampled(3, in.gbuffer2);
    b.sampled(4, in.reflected);
    b.sampled(5, in.pyramidClosest);
    b.sampled(6, in.noise);
    b.storage(7, out.reflection, vk::Use::StorageWriteCompute, {}, graph::Coverage::Partial);
    b.storage(8, s.readHits ? out.hits : in.unusedHits, vk::Use::StorageWriteCompute, {},
              graph::Coverage::Partial);
    if (s.compact) {
      b.storage(15, list, vk::Use::StorageBufferReadCompute);
      b.use(args, vk::Use::IndirectRead);
    }
    // The second depth layer: a hit lies between the front and the back depth.
    const bool back = bool(in.depthBack);
    if (back) b.sampled(9, in.depthBack);
    b.sampled(10, in.probe);
    const spv::Blob blob = back ? (s.compact ? spv::ssr_comp_SSR_COMPACT_DEPTH_BACK
                                             : spv::ssr_comp_DEPTH_BACK)
                                : (s.compact ? spv::ssr_comp_SSR_COMPACT : spv::ssr_comp);
    const graph::ProgramRef prog = b.program({std::string("ssr.") + (s.hiz ? "hiz" : "linear") +
                                                  (back ? ".back" : "") +
                                                  (s.compact ? ".compact" : ""),
                                              blob,
                                              {{0, s.hiz ? 1u : 0u},
                                               {1, s.hiz ? s.maxIterations : s.steps},
                                               {2, s.steps},
                                               {3, s.recover},
                                               {4, s.readHits ? 1u : 0u},
                                               {5, uint32_t(s.fallback)},
                                               {6, in.pyramidClosestBase}},
                                              sizeof(shared::GpuSsrPush)});
    const shared::GpuSsrPush p =
        push(w, h, g.resource(in.pyramidClosest).image.mips - in.pyramidClosestBase, s, st.probe);
    if (s.compact)
      graph::dispatchIndirect(b, prog, p, args);
    else
      graph::dispatch8x8(b, prog, p, w, h);
  });
  out.list = list;
  out.dispatch = args;
  return out;
}

void SsrPass::addComposite(graph::FrameGraph& g, const Inputs& in, graph::ImageRef reflection,
                           graph::ImageRef hdr, const Settings& st, bool hdr32,
                           const Outputs* traced) {
  // Floor (gloam bench --floor): 1 HDR + 1 reflection tap, RGBA16F stored (24 B/px).
  g.addPass("composite", [&](graph::PassBuilder& b) {
    b.uniform(0, in.camera);
    b.sampled(1, in.depth);
    b.sampled(2, in.gbuffer0);
    b.sampled(3, in.gbuffer1);
    b.sampled(4, in.gbuffer2);
    b.sampled(5, reflection);
    b.storage(6, hdr, vk::Use::StorageReadWriteCompute);
    const bool listed = traced && traced->list;
    if (listed) {
      b.storage(15, traced->list, vk::Use::StorageBufferReadCompute);
      b.use(traced->dispatch, vk::Use::IndirectRead);
    }
    const spv::Blob blob = listed ? (hdr32 ? spv::ssr_composite_comp_SSR_COMPACT_HDR32
                                           : spv::ssr_composite_comp_SSR_COMPACT)
                                  : (hdr32 ? spv::ssr_composite_comp_HDR32 : spv::ssr_composite_comp);
    const graph::ProgramRef prog = b.program(
        {std::string("ssr_composite") + (listed ? ".compact" : ""), blob, {}, sizeof(shared::GpuSsrPush)});
    const uint32_t w = st.width, h = st.height;
    const shared::GpuSsrPush p = push(w, h, 0, st.ssr);
    if (listed)
      graph::dispatchIndirect(b, prog, p, traced->dispatch);
    else
      graph::dispatch8x8(b, prog, p, w, h);
  });
}

}  // namespace gloam
