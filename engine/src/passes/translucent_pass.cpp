#include "passes/translucent_pass.h"

#include <algorithm>
#include <numeric>

#include "gloam_spv.h"
#include "passes/scene_raster.h"
#include "shared/brdf.h"

namespace gloam {

vk::SetLayout TranslucentPass::frameSetLayout() {
  const VkShaderStageFlags both = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  const VkShaderStageFlags fs = VK_SHADER_STAGE_FRAGMENT_BIT;
  return {{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, both},
          {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, fs},
          {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, fs},
          {3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, fs}};
}

TranslucentPass TranslucentPass::create(vk::Device& device, VkFormat hdrFormat) {
  vk::GraphicsProgramDesc desc =
      sceneRasterDesc("translucent", spv::translucent_frag, frameSetLayout(), {hdrFormat});
  desc.depthWrite = false;
  desc.premultipliedBlend = true;
  desc.fragmentSpec = {};
  TranslucentPass pass;
  pass.program = vk::Program(device, desc);
  return pass;
}

std::vector<TranslucentPass::DrawOrder> TranslucentPass::order(const GpuScene& scene,
                                                               const PackedLights& lights,
                                                               glm::vec3 cameraPos, uint32_t k,
                                                               std::vector<uint32_t>& lightList) {
  std::vector<DrawOrder> out;
  std::vector<float> distance2;
  std::vector<std::pair<float, uint32_t>> scored;
  for (uint32_t d = 0; d < scene.draws.size(); ++d) {
    const GpuScene::DrawRange& r = scene.draws[d];
    if (r.alphaMode != AlphaMode::Blend) continue;
    scored.clear();
    for (uint32_t i = 0; i < lights.lights.size(); ++i) {
      const shared::GpuLight& l = lights.lights[i];
      const glm::vec3 ci(l.colorIntensity);
      const float peak = std::max({ci.x, ci.y, ci.z});
      float score = 0.0f;
      if (i < lights.directionalCount) {
        score = peak;
      } else {
        const glm::vec3 p(l.positionRange);
        const glm::vec3 q = glm::clamp(p, r.boundsMin, r.boundsMax);
        const float dist2 = glm::dot(p - q, p - q);
        const float range = l.positionRange.w;
        if (dist2 < range * range) score = peak * shared::lightDistanceAttenuation(dist2, range);
      }
      if (score > 0.0f) scored.push_back({score, i});
    }
    const size_t keep = std::min<size_t>(k, scored.size());
    std::partial_sort(scored.begin(), scored.begin() + ptrdiff_t(keep), scored.end(),
                      [](const auto& a, const auto& b) { return a.first > b.first; });
    DrawOrder o{d, uint32_t(lightList.size()), uint32_t(keep)};
    for (size_t i = 0; i < keep; ++i) lightList.push_back(scored[i].second);
    out.push_back(o);
    const glm::vec3 c = 0.5f * (r.boundsMin + r.boundsMax) - cameraPos;
    distance2.push_back(glm::dot(c, c));
  }
  // Back to front: the farthest bounds centre first.
  std::vector<size_t> idx(out.size());
  std::iota(idx.begin(), idx.end(), size_t(0));
  std::stable_sort(idx.begin(), idx.end(),
                   [&](size_t a, size_t b) { return distance2[a] > distance2[b]; });
  std::vector<DrawOrder> sorted;
  for (size_t i : idx) sorted.push_back(out[i]);
  return sorted;
}

void TranslucentPass::record(VkCommandBuffer cmd, const Inputs& in, const Outputs& out,
                             const std::vector<DrawOrder>& draws) const {
  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color.imageView = out.hdr.view();
  color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  depth.imageView = out.depth.view();
  depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL;
  depth.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
  depth.storeOp = VK_ATTACHMENT_STORE_OP_NONE;  // tested, never written
  const uint32_t w = out.hdr.width(), h = out.hdr.height();
  beginRendering(cmd, w, h, &color, 1, &depth);
  bindSceneGeometry(cmd, in.scene, w, h);
  program.bind(cmd);
  program.bindSet(cmd, 0, in.frameSet);
  for (const DrawOrder& o : draws) {
    const GpuScene::DrawRange& d = in.scene.draws[o.draw];
    program.bindSet(cmd, 1, in.scene.materialSets[d.material]);
    shared::GpuDrawPush push = drawPush(d);
    push.lightListOffset = o.lightOffset;
    push.lightCount = o.lightCount;
    drawRange(cmd, program, d, push);
  }
  vkCmdEndRendering(cmd);
}

}  // namespace gloam
