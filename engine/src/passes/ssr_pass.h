#pragma once
#include "gloam/settings.hpp"
#include "vk/program.h"
#include "vk/resources.h"

namespace gloam {

// ReflectionPass (shaders/ssr.comp: Hi-Z traversal or the linear baseline, best hit,
// fades) and CompositePass (shaders/ssr_composite.comp: hdr += reflection x Fresnel x
// weight). The mode, iteration cap, linear step count and occluder recovery are
// specialization constants.
struct SsrPass {
  struct Inputs {
    VkBuffer camera;
    vk::Image& depth;
    vk::Image& gbuffer0;
    vk::Image& gbuffer1;
    vk::Image& gbuffer2;
    vk::Image& pyramidClosest;
    vk::Image& noise;
    vk::Image& reflected;  // what a hit reflects: the HDR image, or its diffuse part
  };
  struct Outputs {
    vk::Image& reflection;  // RGBA16F: colour, weight
    vk::Image& hdr;         // read by the march, then composited into
    vk::Image& hits;        // RGBA32F hit pixel + iterations (SsrSettings::readHits), or any
                            // RGBA32F image when not written
  };

  static SsrPass create(vk::Device& device, const SsrSettings& s, bool hdr32,
                        vk::DescriptorPool& pool);
  void bind(vk::Device& device, const Inputs& in, const Outputs& out);
  void recordTrace(VkCommandBuffer cmd, uint32_t w, uint32_t h, uint32_t pyramidMips,
                   const SsrSettings& s) const;
  void recordComposite(VkCommandBuffer cmd, uint32_t w, uint32_t h, const SsrSettings& s) const;

  vk::Program trace;
  vk::Program composite;
  VkDescriptorSet traceSet = VK_NULL_HANDLE;
  VkDescriptorSet compositeSet = VK_NULL_HANDLE;
};

}  // namespace gloam
