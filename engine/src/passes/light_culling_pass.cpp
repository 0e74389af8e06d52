#include "passes/light_culling_pass.h"

#include "gloam_spv.h"
#include "graph/executor.h"
#include "passes/depth_pyramid_pass.h"
#include "shared/gpu_types.h"

namespace gloam {

uint32_t LightCullingPass::pyramidLevelFor(uint32_t tileSize) {
  uint32_t level = 0;
  while ((2u << level) < tileSize) ++level;
  return level;  // 8 -> 2, 16 -> 3, 32 -> 4
}

uint64_t LightCullingPass::tileBufferBytes(uint32_t w, uint32_t h, uint32_t tileSize,
                                           uint32_t capacity, CullingMode mode) {
  const uint64_t tiles = uint64_t((w + tileSize - 1) / tileSize) * ((h + tileSize - 1) / tileSize);
  const uint64_t masks = mode != CullingMode::Bounds ? tiles : 0;
  return 4ull * (GLOAM_TILE_HEADER_UINTS + tiles + tiles * capacity + masks);
}

graph::BufferRef LightCullingPass::add(graph::FrameGraph& g, const Inputs& in, const Settings& s) {
  graph::BufferRef tiles;
  g.addPass("light_culling/reset", [&](graph::PassBuilder& b) {
    tiles = b.createBuffer(
        {"frame.tile_lists", tileBufferBytes(s.width, s.height, s.tileSize, s.capacity, s.mode)});
    // Only the header needs zeroing; the cull pass writes every count and list.
    b.use(tiles, vk::Use::TransferDst);
    b.execute([=](graph::PassContext& c) {
      vkCmdFillBuffer(c.cmd(), c.buffer(tiles), 0, 4 * GLOAM_TILE_HEADER_UINTS, 0);
    });
  });
  // Floor (gloam bench --floor, engine/src/bench/floor_bench.cpp, docs/benchmarks.md): per tile the
  // closest and farthest pyramid texel and one sphere-box test per local light (the mask
  // mode's per-pixel depth reads are not in it).
  const bool mask = s.mode != CullingMode::Bounds;  // mask or boxes: both bin every pixel
  // Bounds: one invocation per tile (lists in light order), up to the serial limit
  // (GLOAM_CULL_SERIAL_MAX_LIGHTS); a work group per tile for the mask, the boxes, and beyond.
  const bool groups = mask || s.lightCount - s.directionalCount > GLOAM_CULL_SERIAL_MAX_LIGHTS;
  g.addPass("light_culling/cull", [&](graph::PassBuilder& b) {
    b.uniform(0, in.camera);
    b.storage(1, in.lights, vk::Use::StorageBufferReadCompute);
    b.storage(2, tiles, vk::Use::StorageBufferReadWriteCompute);
    b.sampled(3, in.pyramidClosest, DepthPyramidPass::closestLevels(in.pyramidClosestBase));
    b.sampled(4, in.pyramidFarthest);
    // The mask bins every pixel's depth: the pyramid's bounds alone cannot say where between
    // them the tile's surfaces are.
    if (mask) b.sampled(5, in.depth);
    const graph::ProgramRef prog = b.program(
        {"light_culling." +
             (mask     ? std::string(toString(s.mode)) + ".tile"
              : groups ? std::string("groups.tile")
                       : std::string("tile")) +
             std::to_string(s.tileSize),
         s.mode == CullingMode::Boxes  ? spv::light_culling_comp_CULL_BOXES
         : s.mode == CullingMode::Mask ? spv::light_culling_comp_CULL_MASK
         : groups                      ? spv::light_culling_comp_CULL_GROUPS
                                       : spv::light_culling_comp,
         {{0, s.tileSize}},
         sizeof(shared::GpuCullPush)});
    const uint32_t tx = (s.width + s.tileSize - 1) / s.tileSize;
    const uint32_t ty = (s.height + s.tileSize - 1) / s.tileSize;
    const uint32_t mips = g.resource(in.pyramidFarthest).image.mips;  // the pyramid's levels
    uint32_t level = pyramidLevelFor(s.tileSize);
    uint32_t wholeImage = 0;
    if (level >= mips) {
      // The image is smaller than one pyramid texel per tile: the last (1x1) mip bounds it.
      level = mips - 1;
      wholeImage = 1;
    }
    shared::GpuCullPush push{};
    push.extent = glm::uvec4(s.width, s.height, tx, ty);
    push.lights = glm::uvec4(s.directionalCount, s.lightCount, s.capacity, level);
    push.pyramid = glm::uvec4(DepthPyramidPass::levelSize(s.width, level),
                              DepthPyramidPass::levelSize(s.height, level), wholeImage, 0);
    // One invocation per tile in groups of 8 x 8 tiles, or a group per tile.
    const uint32_t gx = groups ? tx : (tx + 7) / 8, gy = groups ? ty : (ty + 7) / 8;
    b.execute([=](graph::PassContext& c) {
      c.bind(prog);
      c.push(prog, push);
      c.dispatch(gx, gy);
    });
  });
  return tiles;
}

}  // namespace gloam
