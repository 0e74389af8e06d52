#pragma once
#include "gloam/scene.hpp"
#include "scene/gpu_scene.h"
#include "vk/program.h"
#include "vk/resources.h"

namespace gloam {

// Raster baseline: every fragment of every opaque/masked draw evaluates every light with
// the shared BRDF, straight into HDR (no G-buffer). The conventional O(N L R) method the
// deferred modes are measured against.
struct ForwardPass {
  struct Inputs {
    const GpuScene& scene;
    VkDescriptorSet frameSet;  // set 0: camera UBO, materials, lights
  };
  struct Outputs {
    vk::Image& depth;
    vk::Image& hdr;
  };

  static vk::SetLayout frameSetLayout();
  // `matchCompactGBuffer`: round material inputs as the compact G-buffer stores them (the
  // forward/deferred comparison then measures lighting alone); off for the high-precision
  // layout, whose forward frame is the unquantized reference.
  static ForwardPass create(vk::Device& device, const SceneFeatures& features, VkFormat hdrFormat,
                            bool matchCompactGBuffer = true);
  // `sky`: the clear colour where nothing is drawn (ShadingPass writes the same).
  void record(VkCommandBuffer cmd, const Inputs& in, const Outputs& out, glm::vec3 sky) const;

  vk::Program opaque;
  vk::Program mask;
};

}  // namespace gloam
