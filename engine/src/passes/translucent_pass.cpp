#include "passes/translucent_pass.h"

#include <algorithm>
#include <numeric>

#include "gloam_spv.h"
#include "graph/executor.h"
#include "passes/scene_raster.h"
#include "shared/brdf.h"

namespace gloam {

std::vector<TranslucentPass::DrawOrder> TranslucentPass::order(const GpuScene& scene,
                                                               const PackedLights& lights,
                                                               const Camera& camera, uint32_t k,
                                                               std::vector<uint32_t>& lightList) {
  std::vector<DrawOrder> out;
  std::vector<float> distance2;  // the sort key: squared distance, or depth (orthographic)
  const glm::vec3 cameraPos = camera.position(), forward = camera.forward();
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
    distance2.push_back(camera.orthographic ? glm::dot(c, forward) : glm::dot(c, c));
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

void TranslucentPass::add(graph::FrameGraph& g, const Inputs& in) {
  g.addPass("translucent", [&](graph::PassBuilder& b) {
    b.color(in.hdr, graph::LoadOp::Load);
    b.depth(in.depth, graph::LoadOp::Load, false);  // tested, never written
    b.uniform(0, in.camera);
    b.storage(1, in.scene.materials, vk::Use::StorageBufferReadCompute);
    b.storage(2, in.lights, vk::Use::StorageBufferReadCompute);
    b.storage(3, in.drawLights, vk::Use::StorageBufferReadCompute);
    b.sampled(4, in.shadowAtlas);
    b.sampled(5, in.refraction);
    useSceneGeometry(b, in.scene);
    graph::GraphicsProgram p = sceneRasterProgram("translucent", spv::translucent_frag);
    p.premultipliedBlend = true;
    p.fragmentSpec = {{0, in.refractionLevels}};
    const graph::ProgramRef prog = b.program(p);
    const graph::Resource& hdr = g.resource(in.hdr);
    const uint32_t w = hdr.image.width, h = hdr.image.height;
    const GpuScene* scene = in.scene.scene;
    const std::vector<DrawOrder>* order = in.order;
    b.execute([=](graph::PassContext& c) {
      const vk::Program& program = c.program(prog);
      bindSceneGeometry(c.cmd(), *scene, w, h);
      c.bind(prog);
      for (const DrawOrder& o : *order) {
        const GpuScene::DrawRange& d = scene->draws[o.draw];
        program.bindSet(c.cmd(), 1, scene->materialSets[d.material]);
        shared::GpuDrawPush push = drawPush(*scene, d);
        push.lightListOffset = o.lightOffset;
        push.lightCount = o.lightCount;
        drawRange(c.cmd(), program, d, push);
      }
    });
  });
}

}  // namespace gloam
