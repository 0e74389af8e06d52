#pragma once
#include <array>

#include "gloam/scene.hpp"
#include "gloam/settings.hpp"
#include "scene/gpu_scene.h"
#include "vk/program.h"
#include "vk/resources.h"

namespace gloam {

// Raster pass: opaque and alpha-masked draws into the compact G-buffer (docs/gbuffer.md),
// reversed-Z depth (clear 0, GREATER), emissive into the HDR target.
struct GBufferPass {
  struct Inputs {
    const GpuScene& scene;
    VkDescriptorSet frameSet;  // set 0: camera UBO, materials SSBO
  };
  struct Outputs {
    vk::Image& depth;
    vk::Image& gbuffer0;
    vk::Image& gbuffer1;
    vk::Image& gbuffer2;
    vk::Image& hdr;
  };

  static constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
  // UNORM holding sRGB-encoded values, coded in the shaders (shared/color.h).
  static constexpr VkFormat kGBuffer0Format = VK_FORMAT_R8G8B8A8_UNORM;
  static constexpr VkFormat kGBuffer1Format = VK_FORMAT_R16G16_SNORM;
  static constexpr VkFormat kGBuffer2Format = VK_FORMAT_R8G8B8A8_UNORM;
  // The high-precision layout (docs/gbuffer.md): 16-bit base colour and material, the
  // octahedral normal as two floats. The shaders are the same: fragment outputs and sampled
  // reads do not depend on the format.
  static constexpr VkFormat kHighGBuffer0Format = VK_FORMAT_R16G16B16A16_UNORM;
  static constexpr VkFormat kHighGBuffer1Format = VK_FORMAT_R32G32_SFLOAT;
  static constexpr VkFormat kHighGBuffer2Format = VK_FORMAT_R16G16B16A16_UNORM;
  struct Layout {
    std::array<VkFormat, 3> formats;
    std::array<uint32_t, 3> bytes;  // per pixel, each image
  };
  static Layout layout(GBufferPrecision p);

  // Builds the opaque pipeline, and the alpha-mask variant only when the scene has masked
  // draws (a specialization constant turns the discard on).
  static GBufferPass create(vk::Device& device, const SceneFeatures& features, VkFormat hdrFormat,
                            GBufferPrecision precision = GBufferPrecision::Compact);
  static vk::SetLayout frameSetLayout();
  // Reversed-Z depth attachment, cleared to 0 (the far plane).
  static VkRenderingAttachmentInfo depthAttachment(const vk::Image& depth);

  void record(vk::Device& device, VkCommandBuffer cmd, const Inputs& in, const Outputs& out) const;

  vk::Program opaque;
  vk::Program mask;
};

}  // namespace gloam
