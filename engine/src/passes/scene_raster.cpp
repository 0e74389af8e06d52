#include "passes/scene_raster.h"

#include "gloam_spv.h"
#include "graph/executor.h"
#include "shared/gpu_types.h"

namespace gloam {

vk::SetLayout materialSetLayout() {
  vk::SetLayout set;
  for (uint32_t b = 0; b < GLOAM_TEXTURE_SLOTS; ++b)
    set.push_back({b, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT});
  return set;
}

graph::GraphicsProgram sceneRasterProgram(const std::string& name, spv::Blob fragment) {
  graph::GraphicsProgram p;
  p.name = name;
  p.vertex = spv::gbuffer_vert;
  p.fragment = fragment;
  p.extraSets = {materialSetLayout()};
  p.pushBytes = sizeof(shared::GpuDrawPush);
  p.vertexLayout.bindings = {{0, sizeof(shared::GpuVertex), VK_VERTEX_INPUT_RATE_VERTEX}};
  p.vertexLayout.attributes = {
      {0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(shared::GpuVertex, positionU)},
      {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(shared::GpuVertex, normalV)},
      {2, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(shared::GpuVertex, tangent)},
      {3, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(shared::GpuVertex, uv1)},
      {4, 0, VK_FORMAT_R16G16B16A16_UNORM, offsetof(shared::GpuVertex, color)}};
  p.fragmentSpec = {{0, 0}, {1, 1}};
  return p;
}

RasterVariants RasterVariants::of(const SceneFeatures& f) {
  RasterVariants v;
  // The textured opaque pipeline stays unless every opaque draw can take the untextured one
  // (a scene with no draws at all keeps it: the pass then matches an empty frame's).
  v.opaque = !(f.opaqueDraws > 0 && f.untexturedOpaqueDraws == f.opaqueDraws);
  v.opaqueUntextured = f.untexturedOpaqueDraws > 0;
  v.mask = f.maskDraws > f.untexturedMaskDraws;
  v.maskUntextured = f.untexturedMaskDraws > 0;
  return v;
}

void declareSceneDraws(graph::PassBuilder& b, graph::GraphicsProgram p, const std::string& maskName,
                       const RasterVariants& variants, const GpuScene* scene, uint32_t w, uint32_t h) {
  const std::string opaqueName = p.name;
  const bool built[2][2] = {{variants.opaque, variants.opaqueUntextured},
                            {variants.mask, variants.maskUntextured}};
  graph::ProgramRef refs[2][2];
  for (int m = 0; m < 2; ++m)
    for (int u = 0; u < 2; ++u) {
      if (!built[m][u]) continue;
      graph::GraphicsProgram v = p;
      v.name = (m ? maskName : opaqueName) + (u ? ".untextured" : "");
      v.fragmentSpec[0].value = m ? 1u : 0u;
      if (u) v.fragmentSpec.push_back({8, 0u});
      refs[m][u] = b.program(v);
    }
  b.execute([=](graph::PassContext& c) {
    ScenePrograms programs;
    for (int m = 0; m < 2; ++m)
      for (int u = 0; u < 2; ++u)
        if (refs[m][u].index != graph::kAll) programs.program[m][u] = &c.program(refs[m][u]);
    drawScene(c.cmd(), *scene, programs, c.set(), w, h);
  });
}

void useSceneGeometry(graph::PassBuilder& b, const SceneBuffers& s) {
  b.use(s.vertices, vk::Use::VertexInput);
  b.use(s.indices, vk::Use::VertexInput);
  b.storage(GLOAM_BINDING_INSTANCES, s.instances, vk::Use::StorageBufferReadCompute);  // its graphics twin in a raster pass
}

shared::GpuDrawPush drawPush(const GpuScene& scene, const GpuScene::DrawRange& d) {
  shared::GpuDrawPush push{};
  push.instance = d.instance;
  push.materialIndex = d.material;
  const shared::GpuMaterial& m = scene.material(d.material);
  push.baseColorFactor = m.baseColorFactor;
  push.emissive = glm::vec4(glm::vec3(m.emissive), m.transmission.x);
  push.metallic = m.metallic;
  push.roughness = m.roughness;
  push.alphaCutoff = m.alphaCutoff;
  push.flags = m.flags;
  return push;
}

void setScreenRaster(VkCommandBuffer cmd, uint32_t w, uint32_t h) {
  const VkViewport vp{0.0f, 0.0f, float(w), float(h), 0.0f, 1.0f};
  const VkRect2D scissor{{0, 0}, {w, h}};
  vkCmdSetViewport(cmd, 0, 1, &vp);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
  vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
  vkCmdSetFrontFace(cmd, VK_FRONT_FACE_COUNTER_CLOCKWISE);
}

void bindSceneGeometry(VkCommandBuffer cmd, const GpuScene& scene, uint32_t w, uint32_t h) {
  VkViewport vp{0.0f, 0.0f, float(w), float(h), 0.0f, 1.0f};
  VkRect2D scissor{{0, 0}, {w, h}};
  vkCmdSetViewport(cmd, 0, 1, &vp);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
  // World triangles are counter-clockwise from outside; the projection flips y for Vulkan,
  // which keeps them counter-clockwise in framebuffer space.
  vkCmdSetFrontFace(cmd, VK_FRONT_FACE_COUNTER_CLOCKWISE);
  VkDeviceSize offset = 0;
  VkBuffer vb = scene.vertices.handle();
  vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
  vkCmdBindIndexBuffer(cmd, scene.indices.handle(), 0, VK_INDEX_TYPE_UINT32);
}

void drawRange(VkCommandBuffer cmd, const vk::Program& program, const GpuScene::DrawRange& d,
               const shared::GpuDrawPush& push, bool backFaces) {
  vkCmdSetCullMode(cmd, d.doubleSided ? VK_CULL_MODE_NONE
                        : backFaces   ? VK_CULL_MODE_FRONT_BIT
                                      : VK_CULL_MODE_BACK_BIT);
  // A mirroring transform turns counter-clockwise triangles clockwise on screen.
  vkCmdSetFrontFace(cmd, d.mirrored ? VK_FRONT_FACE_CLOCKWISE : VK_FRONT_FACE_COUNTER_CLOCKWISE);
  program.push(cmd, &push, sizeof(push));
  vkCmdDrawIndexed(cmd, d.indexCount, 1, d.firstIndex, d.vertexOffset, 0);
}

void drawScene(VkCommandBuffer cmd, const GpuScene& scene, const ScenePrograms& programs,
               VkDescriptorSet frameSet, uint32_t w, uint32_t h, bool backFaces) {
  bindSceneGeometry(cmd, scene, w, h);
  const vk::Program* bound = nullptr;
  for (const GpuScene::DrawRange& d : scene.draws) {
    if (d.alphaMode == AlphaMode::Blend) continue;  // the translucent pass's job
    const auto& kind = programs.program[d.alphaMode == AlphaMode::Mask ? 1 : 0];
    const vk::Program* program = !d.textured && kind[1] ? kind[1] : kind[0];
    if (!program) continue;  // planFrame did not ask for this variant
    if (program != bound) {
      program->bind(cmd);
      program->bindSet(cmd, 0, frameSet);
      bound = program;
    }
    program->bindSet(cmd, 1, scene.materialSets[d.material]);
    drawRange(cmd, *program, d, drawPush(scene, d), backFaces);
  }
}

}  // namespace gloam
