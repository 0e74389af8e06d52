#include "passes/shadow_pass.h"

#include "gloam_spv.h"
#include "graph/executor.h"

namespace gloam {

graph::ImageRef ShadowPass::add(graph::FrameGraph& g, const Inputs& in, const Settings& s) {
  graph::ImageRef atlas;
  g.addPass("shadows", [&](graph::PassBuilder& b) {
    atlas = b.createImage({"frame.shadow_atlas", kFormat, s.atlasWidth, s.atlasHeight});
    b.depth(atlas, graph::LoadOp::Clear, true, 0.0f);  // reversed-Z: 0 is farthest from the light
    useSceneGeometry(b, in.scene);
    graph::GraphicsProgram p;
    p.name = "shadows.depth";
    p.vertex = spv::shadow_vert;
    p.fragment = spv::shadow_frag;
    p.pushBytes = sizeof(shared::GpuShadowPush);
    p.pushStages = VK_SHADER_STAGE_VERTEX_BIT;
    p.vertexLayout.bindings = {{0, sizeof(shared::GpuVertex), VK_VERTEX_INPUT_RATE_VERTEX}};
    p.vertexLayout.attributes = {
        {0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(shared::GpuVertex, positionU)}};
    const graph::ProgramRef prog = b.program(p);
    const GpuScene* scene = in.scene.scene;
    const auto* maps = in.maps;
    const uint32_t* count = in.count;
    const uint32_t size = s.mapSize;
    b.execute([=](graph::PassContext& c) {
      const vk::Program& program = c.program(prog);
      VkCommandBuffer cmd = c.cmd();
      c.bind(prog);
      VkDeviceSize offset = 0;
      VkBuffer vb = scene->vertices.handle();
      vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
      vkCmdBindIndexBuffer(cmd, scene->indices.handle(), 0, VK_INDEX_TYPE_UINT32);
      // Both faces: thin and open meshes cast from either side (the receiver bias handles
      // the self-shadowing this would otherwise add).
      vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
      vkCmdSetFrontFace(cmd, VK_FRONT_FACE_COUNTER_CLOCKWISE);
      for (uint32_t m = 0; m < *count; ++m) {
        const shared::GpuShadowMap& map = (*maps)[m];
        const VkViewport vp{map.rect.x, map.rect.y, float(size), float(size), 0.0f, 1.0f};
        const VkRect2D scissor{{int32_t(map.rect.x), int32_t(map.rect.y)}, {size, size}};
        vkCmdSetViewport(cmd, 0, 1, &vp);
        vkCmdSetScissor(cmd, 0, 1, &scissor);
        shared::GpuShadowPush push{};
        push.viewProj = map.viewProj;
        for (const GpuScene::DrawRange& d : scene->draws) {
          if (d.alphaMode == AlphaMode::Blend) continue;  // translucent: casts no shadow
          push.instance = glm::uvec4(d.instance, 0, 0, 0);
          program.push(cmd, &push, sizeof(push));
          vkCmdDrawIndexed(cmd, d.indexCount, 1, d.firstIndex, d.vertexOffset, 0);
        }
      }
    });
  });
  return atlas;
}

}  // namespace gloam
