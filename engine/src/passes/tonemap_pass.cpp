#include "passes/tonemap_pass.h"

#include "gloam_spv.h"
#include "graph/executor.h"
#include "shared/gpu_types.h"

namespace gloam {

graph::ImageRef TonemapPass::add(graph::FrameGraph& g, graph::ImageRef hdr, uint32_t w, uint32_t h,
                                 float exposure) {
  graph::ImageRef ldr;
  // Floor (gloam bench --floor, engine/src/bench/floor_bench.cpp, docs/benchmarks.md): 1 HDR tap,
  // RGBA8 stored.
  g.addPass("tonemap", [&](graph::PassBuilder& b) {
    ldr = b.createImage({"frame.ldr", VK_FORMAT_R8G8B8A8_UNORM, w, h});
    b.sampled(0, hdr);
    b.storage(1, ldr, vk::Use::StorageWriteCompute);
    const graph::ProgramRef prog =
        b.program({"tonemap", spv::tonemap_comp, {}, sizeof(shared::GpuTonemapPush)});
    shared::GpuTonemapPush push{};
    push.params = glm::vec4(exposure, 0, 0, 0);
    push.extent = glm::uvec4(w, h, 0, 0);
    graph::dispatch8x8(b, prog, push, w, h);
  });
  return ldr;
}

}  // namespace gloam
