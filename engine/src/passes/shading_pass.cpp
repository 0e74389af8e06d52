#include "passes/shading_pass.h"

#include "gloam_spv.h"
#include "graph/executor.h"
#include "shared/gpu_types.h"

namespace gloam {

ShadingPass::Outputs ShadingPass::add(graph::FrameGraph& g, const Inputs& in, const Settings& s) {
  Outputs out;
  graph::ImageRef& diffuse = out.diffuse;
  const bool classes = s.tiled && s.tileClasses;
  shared::GpuShadingPush push{};
  push.extent = glm::uvec4(s.width, s.height, (s.width + s.tileSize - 1) / s.tileSize,
                           (s.height + s.tileSize - 1) / s.tileSize);
  push.lights = glm::uvec4(s.directionalCount, s.lightCount, s.capacity, 0);
  const uint64_t tiles = uint64_t(push.extent.z) * push.extent.w;

  // Tile classes (FramePlan::shadingTileClasses): the tiles whose list holds a light, and
  // those whose list is empty, each listed for an indirect dispatch of its own pipeline.
  graph::BufferRef classList;
  if (classes) {
    g.addPass("shading/classify", [&](graph::PassBuilder& b) {
      classList = b.createBuffer(
          {"frame.shading_tiles", 4 * (GLOAM_TILE_CLASS_HEADER_UINTS + 2 * tiles)});
      b.storage(0, in.tiles, vk::Use::StorageBufferReadCompute);
      b.storage(1, classList, vk::Use::StorageBufferWriteCompute);
      const graph::ProgramRef prog = b.program({"shading.classify", spv::shading_classify_comp,
                                                {{0, s.tileSize}},
                                                sizeof(shared::GpuShadingPush)});
      b.execute([=](graph::PassContext& c) {
        c.bind(prog);
        c.push(prog, push);
        c.dispatch(1, 1);  // one group walks every tile (shading_classify.comp)
      });
    });
  }

  // tileClass: 0 every pixel, 1 the tiles with a light, 2 the empty tiles (shading.comp).
  auto shade = [&](graph::PassBuilder& b, uint32_t tileClass) {
    if (tileClass < 2) {
      if (s.writeDiffuse)
        diffuse =
            b.createImage({"frame.diffuse", VK_FORMAT_R16G16B16A16_SFLOAT, s.width, s.height});
      if (s.writeShadow)
        out.shadow = b.createImage({"frame.shadow", VK_FORMAT_R16_SFLOAT, s.width, s.height});
    }
    // The empty tiles' dispatch keeps what the first one wrote elsewhere.
    const graph::Coverage coverage = tileClass == 2 ? graph::Coverage::Partial
                                                    : graph::Coverage::Full;
    b.uniform(0, in.camera);
    b.storage(1, in.lights, vk::Use::StorageBufferReadCompute);
    b.storage(2, s.tiled ? in.tiles : in.lights, vk::Use::StorageBufferReadCompute);
    // The same buffers as texels (kTexelReads): on llvmpipe a storage-buffer load runs lane by
    // lane behind per-lane branches, a texel fetch is one gather (docs/benchmarks.md).
    b.texels(13, in.lights, VK_FORMAT_R32G32B32A32_SFLOAT);
    b.texels(14, s.tiled ? in.tiles : in.lights, VK_FORMAT_R32_UINT);
    b.texels(15, classes ? classList : s.tiled ? in.tiles : in.lights, VK_FORMAT_R32_UINT);
    if (classes) b.use(classList, vk::Use::IndirectRead);
    b.sampled(3, in.depth);
    b.sampled(4, in.gbuffer0);
    b.sampled(5, in.gbuffer1);
    b.sampled(6, in.gbuffer2);
    b.sampled(7, in.ao);
    b.storage(8, in.hdr, vk::Use::StorageReadWriteCompute);
    b.storage(9, s.writeDiffuse ? diffuse : in.unusedDiffuse, vk::Use::StorageWriteCompute, {},
              coverage);
    b.sampled(10, in.shadowAtlas);
    b.sampled(11, in.noise);
    b.storage(12, s.writeShadow ? out.shadow : in.unusedShadow, vk::Use::StorageWriteCompute, {},
              coverage);
    const bool directional = s.directionalCount > 0;
    const graph::ProgramRef prog =
        b.program({std::string(s.tiled ? "shading.tiled" : "shading.deferred") +
                       (tileClass == 1 ? ".lit" : tileClass == 2 ? ".empty" : "") +
                       (directional ? "" : ".nodirectional") +
                       (s.contactSteps ? ".contact" + std::to_string(s.contactSteps) : "") +
                       (s.writeShadow ? ".shadow_aov" : "") + (s.shadows ? ".shadows" : "") +
                       (s.shadowedLocal ? ".shadowed_local" : "") +
                       (s.texelReads ? "" : ".ssbo"),
                   s.hdr32 ? spv::shading_comp_HDR32 : spv::shading_comp,
                   {{0, s.tileSize},
                    {1, s.tiled ? 1u : 0u},
                    {2, s.writeDiffuse ? 1u : 0u},
                    {3, s.contactSteps},
                    {4, s.writeShadow ? 1u : 0u},
                    {5, s.shadows ? 1u : 0u},
                    {6, s.texelReads ? 1u : 0u},
                    {7, tileClass},
                    {8, directional ? 1u : 0u},
                    {9, s.shadowedLocal ? 1u : 0u}},
                   sizeof(shared::GpuShadingPush)});
    if (tileClass == 0) {
      graph::dispatch8x8(b, prog, push, s.width, s.height);
      return;
    }
    const graph::BufferRef args = classList;
    const VkDeviceSize offset = tileClass == 1 ? 0 : 16;  // the classify pass's two triples
    b.execute([=](graph::PassContext& c) {
      c.bind(prog);
      c.push(prog, push);
      vkCmdDispatchIndirect(c.cmd(), c.buffer(args), offset);
    });
  };
  // Floor (gloam bench --floor, engine/src/bench/floor_bench.cpp, docs/benchmarks.md): decode
  // depth, gbuffer0..2 and AO, then lights-per-tile-mean + directional Lambert evaluations.
  if (!classes) {
    g.addPass("shading", [&](graph::PassBuilder& b) { shade(b, 0); });
  } else {
    g.addPass("shading/lit", [&](graph::PassBuilder& b) { shade(b, 1); });
    g.addPass("shading/empty", [&](graph::PassBuilder& b) { shade(b, 2); });
  }
  return out;
}

}  // namespace gloam
