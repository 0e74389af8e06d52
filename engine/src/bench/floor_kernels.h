#pragma once
// Floor kernels: for each pass of the frame, a minimal compute kernel with the same image
// traffic (formats, sizes, bytes read and written per pixel) and the same sample or light
// count, and nothing else (shaders/floor/). `gloam bench --floor` times them beside the real
// passes (engine/src/bench/floor_bench.h); docs/benchmarks.md ("Floors") tabulates what
// each floor is. Every kernel writes its result to a storage image, so no work can be
// dropped; tests/gpu/floor_test.cpp checks the results against a CPU computation.
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "gloam/scene.hpp"
#include "graph/frame_graph.h"

namespace gloam::vk {
class Buffer;
}

namespace gloam::floors {

// One gathered input of floor_taps.comp: `taps` fetches of mip `mip` of `image` in the
// window shared/floor.h describes (scale 1: centred on the output texel; 2: the 2x2 block).
struct Gather {
  graph::ImageRef image;
  uint32_t taps = 1;
  uint32_t scale = 1;
  uint32_t stride = 1;
  uint32_t mip = 0;
};
struct Target {
  graph::ImageRef image;
  uint32_t mip = 0;
  uint32_t width = 0, height = 0;  // the texels written; 0: the whole mip
};

// At most this many gathered inputs (the shader's bindings 0-5).
inline constexpr size_t kMaxGathers = 6;

// A pass `name` running floor_taps.comp over out0's extent: per texel the mean
// of each input's taps (all channels added), summed, stored to out0 and to out1 if given.
// The variant follows out0's format: R16F, R32F, RGBA16F or RGBA8.
void addTaps(graph::FrameGraph& g, const std::string& name, const std::vector<Gather>& inputs,
             Target out0, Target out1 = {});

// One draw of the G-buffer's raster floor: an index range of the floor's own buffers and its
// clip-from-object matrix; culled as the real pass culls it.
struct RasterDraw {
  glm::mat4 clipFromObject{1.0f};
  uint32_t firstIndex = 0, indexCount = 0;
  int32_t vertexOffset = 0;
  bool doubleSided = false, mirrored = false;
};
// The G-buffer's raster floor (floor_raster.vert/.frag): `draws` from `vertices` (vec4
// positions) and `indices` into a D32 depth and the G-buffer's colour formats, reversed-Z
// depth test, constant colours.
// Returns the depth it drew (D32).
graph::ImageRef addGBufferRaster(graph::FrameGraph& g, const std::string& name, uint32_t w,
                                 uint32_t h, VkFormat hdrFormat, vk::Buffer& vertices,
                                 vk::Buffer& indices, const std::vector<RasterDraw>& draws);
// The raster floor's geometry for a scene seen through `viewProj`: every mesh's positions and
// indices, and a draw per opaque or masked draw (the G-buffer pass's; blended and transmitting
// ones are the translucent pass's). Draws naming a missing mesh or material, or an empty mesh, are left out.
struct RasterGeometry {
  std::vector<glm::vec4> positions;
  std::vector<uint32_t> indices;
  std::vector<RasterDraw> draws;
  uint64_t triangles = 0;    // over the draws
  uint64_t vertexBytes = 0;  // positions and indices the draws read, once each
};
RasterGeometry rasterGeometry(const Scene& scene, const glm::mat4& viewProj);

// The G-buffer floor: writes depth (R32F, the D32 buffer's 4 bytes), gbuffer0 (RGBA8),
// gbuffer1 (RG16_SNORM), gbuffer2 (RGBA8) and hdr (the HDR format) once per pixel.
struct GBufferImages {
  graph::ImageRef depth, gbuffer0, gbuffer1, gbuffer2, hdr;
};
GBufferImages addGBuffer(graph::FrameGraph& g, const std::string& name, uint32_t w, uint32_t h,
                         VkFormat hdrFormat);

// The shading floor: decodes depth, gbuffer0..2 and ao, evaluates `lights` lights (2 vec4
// each in `lightData`: position + range, colour) and adds them to `hdr` (read and written).
struct ShadingInputs {
  graph::BufferRef lightData;
  graph::ImageRef depth, gbuffer0, gbuffer1, gbuffer2, ao, hdr;
};
void addShading(graph::FrameGraph& g, const std::string& name, const ShadingInputs& in,
                uint32_t lights);

// The SSAO blur's floor (floor_blur.comp): per 8x8 group the 11x11 texels of raw AO, depth
// and normal its windows touch, staged in shared memory once; per pixel the mean of its 16
// AO taps (offsets -2..+1, clamped to the image) plus the centre's depth and both normal
// channels, written to `out` (R16F, the images' size).
void addBlur(graph::FrameGraph& g, const std::string& name, graph::ImageRef aoRaw,
             graph::ImageRef depth, graph::ImageRef gbuffer1, graph::ImageRef out);

// The light-culling floor: per tile of a tilesX x tilesY grid, the closest and farthest
// texel at `level` of the pyramid, then `lights` sphere-box tests (1 vec4 each in
// `spheres`); returns the R32_UINT image of the counts.
graph::ImageRef addCulling(graph::FrameGraph& g, const std::string& name, graph::BufferRef spheres,
                           uint32_t lights, graph::ImageRef closest, graph::ImageRef farthest,
                           uint32_t level, uint32_t tilesX, uint32_t tilesY);

// The tap window of one input, as the shader walks it (for CPU checks): texel coordinates
// before clamping.
struct TapWindow {
  int side, baseX, baseY;
};
TapWindow tapWindow(const Gather& in, int x, int y);

}  // namespace gloam::floors
