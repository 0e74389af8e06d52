#include "passes/shading_pass.h"

#include "gloam_spv.h"
#include "graph/executor.h"
#include "shared/gpu_types.h"

namespace gloam {

ShadingPass::Outputs ShadingPass::add(graph::FrameGraph& g, const Inputs& in, const Settings& s) {
  Outputs out;
  graph::ImageRef& diffuse = out.diffuse;
  // Floor (gloam bench --floor, engine/src/bench/floor_bench.cpp, docs/benchmarks.md): decode
  // depth, gbuffer0..2 and AO, then lights-per-tile-mean + directional Lambert evaluations.
  g.addPass("shading", [&](graph::PassBuilder& b) {
    if (s.writeDiffuse)
      diffuse = b.createImage({"frame.diffuse", VK_FORMAT_R16G16B16A16_SFLOAT, s.width, s.height});
    if (s.writeShadow)
      out.shadow = b.createImage({"frame.shadow", VK_FORMAT_R16_SFLOAT, s.width, s.height});
    b.uniform(0, in.camera);
    b.storage(1, in.lights, vk::Use::StorageBufferReadCompute);
    b.storage(2, s.tiled ? in.tiles : in.lights, vk::Use::StorageBufferReadCompute);
    // The same buffers as texels (kTexelReads): on llvmpipe a storage-buffer load runs lane by
    // lane behind per-lane branches, a texel fetch is one gather (docs/benchmarks.md).
    b.texels(13, in.lights, VK_FORMAT_R32G32B32A32_SFLOAT);
    b.texels(14, s.tiled ? in.tiles : in.lights, VK_FORMAT_R32_UINT);
    b.sampled(3, in.depth);
    b.sampled(4, in.gbuffer0);
    b.sampled(5, in.gbuffer1);
    b.sampled(6, in.gbuffer2);
    b.sampled(7, in.ao);
    b.storage(8, in.hdr, vk::Use::StorageReadWriteCompute);
    b.storage(9, s.writeDiffuse ? diffuse : in.unusedDiffuse, vk::Use::StorageWriteCompute);
    b.sampled(10, in.shadowAtlas);
    b.sampled(11, in.noise);
    b.storage(12, s.writeShadow ? out.shadow : in.unusedShadow, vk::Use::StorageWriteCompute);
    const graph::ProgramRef prog =
        b.program({std::string(s.tiled ? "shading.tiled" : "shading.deferred") +
                       (s.contactSteps ? ".contact" + std::to_string(s.contactSteps) : "") +
                       (s.writeShadow ? ".shadow_aov" : "") + (s.shadows ? ".shadows" : "") +
                       (s.texelReads ? "" : ".ssbo"),
                   s.hdr32 ? spv::shading_comp_HDR32 : spv::shading_comp,
                   {{0, s.tileSize},
                    {1, s.tiled ? 1u : 0u},
                    {2, s.writeDiffuse ? 1u : 0u},
                    {3, s.contactSteps},
                    {4, s.writeShadow ? 1u : 0u},
                    {5, s.shadows ? 1u : 0u},
                    {6, s.texelReads ? 1u : 0u}},
                   sizeof(shared::GpuShadingPush)});
    shared::GpuShadingPush push{};
    push.extent = glm::uvec4(s.width, s.height, (s.width + s.tileSize - 1) / s.tileSize,
                             (s.height + s.tileSize - 1) / s.tileSize);
    push.lights = glm::uvec4(s.directionalCount, s.lightCount, s.capacity, 0);
    const uint32_t w = s.width, h = s.height;
    graph::dispatch8x8(b, prog, push, w, h);
  });
  return out;
}

}  // namespace gloam
