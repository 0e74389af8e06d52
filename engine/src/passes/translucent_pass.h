#pragma once
#include <vector>

#include "frame/lights.h"
#include "scene/gpu_scene.h"
#include "vk/program.h"
#include "vk/resources.h"

namespace gloam {

// Raster forward pass for BLEND materials over the shaded opaque image: sorted back to
// front by the distance of each draw's bounds centre, depth-tested against the opaque
// depth without writing it, premultiplied-alpha blended into HDR, each draw lit by at most
// K lights chosen on the CPU (the restricted light set) plus ambient.
// Limits (docs/lighting.md): per-draw sorting cannot order intersecting or interleaved
// surfaces, nor the triangles within one mesh; no SSAO or SSR on translucent surfaces.
struct TranslucentPass {
  struct Inputs {
    const GpuScene& scene;
    VkDescriptorSet frameSet;  // camera, materials, lights, per-draw light lists
  };
  struct Outputs {
    vk::Image& depth;  // opaque depth, read only
    vk::Image& hdr;    // shaded opaque colour, blended onto
  };
  struct DrawOrder {
    uint32_t draw;         // index into GpuScene::draws
    uint32_t lightOffset;  // into the light-list buffer
    uint32_t lightCount;
  };

  static vk::SetLayout frameSetLayout();
  static TranslucentPass create(vk::Device& device, VkFormat hdrFormat);

  // Back-to-front order of the BLEND draws and each one's lights (appended to `lightList`):
  // the K lights with the largest estimated contribution at the closest point of the
  // draw's bounds (peak colour x intensity x distance falloff; directional lights by
  // illuminance). K >= the number of lights keeps every light that can reach the draw.
  static std::vector<DrawOrder> order(const GpuScene& scene, const PackedLights& lights,
                                      glm::vec3 cameraPos, uint32_t k,
                                      std::vector<uint32_t>& lightList);

  void record(VkCommandBuffer cmd, const Inputs& in, const Outputs& out,
              const std::vector<DrawOrder>& draws) const;

  vk::Program program;
};

}  // namespace gloam
