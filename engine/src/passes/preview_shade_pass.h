#pragma once
#include <glm/glm.hpp>

#include "vk/program.h"
#include "vk/resources.h"

namespace gloam {

// Placeholder beauty until the Lighting issue's ShadingPass: emissive + albedo x (ambient +
// one directional light x N.L). Named "preview_shade" in stats so nobody mistakes it for
// real shading.
struct PreviewShadePass {
  struct Inputs {
    vk::Image& depth;
    vk::Image& gbuffer0;
    vk::Image& gbuffer1;
  };
  struct Outputs {
    vk::Image& hdr;  // holds emissive on entry, the preview colour on exit
  };
  struct Settings {
    glm::vec3 lightDirection{-0.4f, -1.0f, -0.3f};  // direction light travels
    glm::vec3 lightColor{3.0f};
    glm::vec3 ambient{0.15f, 0.17f, 0.2f};
  };

  static PreviewShadePass create(vk::Device& device, bool hdr32, vk::DescriptorPool& pool);
  // Points the descriptor set at the current images (after they are (re)allocated).
  void bindImages(vk::Device& device, const Inputs& in, const Outputs& out);
  void record(VkCommandBuffer cmd, const Inputs& in, const Outputs& out,
              const Settings& settings) const;

  vk::Program program;
  VkDescriptorSet set = VK_NULL_HANDLE;
};

}  // namespace gloam
