#include "passes/shading_pass.h"

#include "gloam_spv.h"
#include "graph/executor.h"
#include "shared/gpu_types.h"

namespace gloam {

uint64_t ShadingPass::tileClassWords(uint32_t w, uint32_t h, uint32_t tileSize) {
  const uint64_t tiles = uint64_t((w + tileSize - 1) / tileSize) * ((h + tileSize - 1) / tileSize);
  return GLOAM_TILE_CLASS_HEADER_UINTS + 2 * tiles;
}

namespace {
// Which pixels a shading dispatch covers (shading.comp's kTileClass).
enum class TileClass : uint32_t {
  Every = 0,  // every pixel, 8x8 groups
  Lit = 1,    // the listed tiles whose list holds a light
  Empty = 2,  // the listed tiles whose list is empty: no light loop
};
}  // namespace

ShadingPass::Outputs ShadingPass::add(graph::FrameGraph& g, const Inputs& in, const Settings& s) {
  Outputs out;
  graph::ImageRef& diffuse = out.diffuse;
  const bool classes = s.tiled && s.tileClasses;
  shared::GpuShadingPush push{};
  push.extent = glm::uvec4(s.width, s.height, (s.width + s.tileSize - 1) / s.tileSize,
                           (s.height + s.tileSize - 1) / s.tileSize);
  push.lights = glm::uvec4(s.directionalCount, s.lightCount, s.capacity, 0);

  // Tile classes (FramePlan::shadingTileClasses): the tiles whose list holds a light, and
  // those whose list is empty, each listed for an indirect dispatch of its own pipeline.
  graph::BufferRef classList;
  if (classes) {
    g.addPass("shading/classify", [&](graph::PassBuilder& b) {
      classList = b.createBuffer(
          {"frame.shading_tiles", 4 * tileClassWords(s.width, s.height, s.tileSize)});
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

  auto shade = [&](graph::PassBuilder& b, TileClass tileClass) {
    if (tileClass != TileClass::Empty) {
      if (s.writeDiffuse)
        diffuse =
            b.createImage({"frame.diffuse", VK_FORMAT_R16G16B16A16_SFLOAT, s.width, s.height});
      if (s.writeShadow)
        out.shadow = b.createImage({"frame.shadow", VK_FORMAT_R16_SFLOAT, s.width, s.height});
    }
    // The empty tiles' dispatch keeps what the first one wrote elsewhere.
    const graph::Coverage coverage =
        tileClass == TileClass::Empty ? graph::Coverage::Partial : graph::Coverage::Full;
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
                       (tileClass == TileClass::Lit     ? ".lit"
                        : tileClass == TileClass::Empty ? ".empty"
                                                        : "") +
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
                    {7, uint32_t(tileClass)},
                    {8, directional ? 1u : 0u},
                    {9, s.shadowedLocal ? 1u : 0u}},
                   sizeof(shared::GpuShadingPush)});
    if (tileClass == TileClass::Every) {
      graph::dispatch8x8(b, prog, push, s.width, s.height);
      return;
    }
    const graph::BufferRef args = classList;
    // The classify pass's two triples: the lit tiles' at byte 0, the empty tiles' at 16.
    const VkDeviceSize offset = tileClass == TileClass::Lit ? 0 : 16;
    b.execute([=](graph::PassContext& c) {
      c.bind(prog);
      c.push(prog, push);
      vkCmdDispatchIndirect(c.cmd(), c.buffer(args), offset);
    });
  };
  // Floor (gloam bench --floor, engine/src/bench/floor_bench.cpp, docs/benchmarks.md): decode
  // depth, gbuffer0..2 and AO, then lights-per-tile-mean + directional Lambert evaluations.
  if (!classes) {
    g.addPass("shading", [&](graph::PassBuilder& b) { shade(b, TileClass::Every); });
  } else {
    g.addPass("shading/lit", [&](graph::PassBuilder& b) { shade(b, TileClass::Lit); });
    g.addPass("shading/empty", [&](graph::PassBuilder& b) { shade(b, TileClass::Empty); });
  }
  return out;
}

}  // namespace gloam
