#version 460
// ShadingPass, shading/classify (FramePlan::shadingTileClasses): sorts the tiles into those
// whose light list holds a light and those whose list is empty, for the two indirect
// dispatches of the shading pass. llvmpipe runs a loop's body at least once for every SIMD
// row, so a tile with no light still paid for one light evaluation (the whole BRDF, its
// texel reads and the list's) in the single pipeline; the empty tiles' pipeline has no
// light loop (docs/lighting.md, "Empty tiles").
// One work group walks every tile (at most maxComputeWorkGroupCount[1] of them, planFrame),
// so its counters live in shared memory and need no clear beforehand. Output: two
// vkCmdDispatchIndirect argument triples (lit at word 0, empty at word 4: x the 8x8 groups
// per tile, y listed tiles, z 1: a tile's groups run one after another, which measured 30 %
// faster than the other order, docs/lighting.md), then the lists, each tile x | y << 16, in
// tile order: the lit tiles from word 8, the empty ones from word 8 + tiles.
#extension GL_GOOGLE_include_directive : require
#include "shared/gpu_types.h"

layout(constant_id = 0) const uint kTileSize = 16;
layout(local_size_x = 64) in;

layout(set = 0, binding = 0, std430) readonly buffer Tiles {
  uint header[GLOAM_TILE_HEADER_UINTS];
  uint data[];  // data[tile] = the tile's light count, then the lists
};
layout(set = 0, binding = 1, std430) writeonly buffer Classes {
  uint args[GLOAM_TILE_CLASS_HEADER_UINTS];
  uint list[];
};
layout(push_constant, std430) uniform Push { GpuShadingPush pc; };

shared uint litCount;
shared uint emptyCount;

void main() {
  if (gl_LocalInvocationIndex == 0u) {
    litCount = 0u;
    emptyCount = 0u;
  }
  barrier();
  const uint tilesX = pc.extent.z;
  const uint tiles = tilesX * pc.extent.w;
  for (uint t = gl_LocalInvocationIndex; t < tiles; t += 64u) {
    const uint packed = (t % tilesX) | ((t / tilesX) << 16u);
    if (data[t] > 0u)
      list[atomicAdd(litCount, 1u)] = packed;
    else
      list[tiles + atomicAdd(emptyCount, 1u)] = packed;
  }
  barrier();
  if (gl_LocalInvocationIndex == 0u) {
    const uint groupsPerTile = (kTileSize / 8u) * (kTileSize / 8u);
    args[0] = groupsPerTile;
    args[1] = litCount;
    args[2] = 1u;
    args[3] = 0u;
    args[4] = groupsPerTile;
    args[5] = emptyCount;
    args[6] = 1u;
    args[7] = 0u;
  }
}
