#include "passes/light_volume_pass.h"

#include "gloam_spv.h"
#include "graph/executor.h"
#include "passes/scene_raster.h"
#include "shared/gpu_types.h"

namespace gloam {

void LightVolumePass::add(graph::FrameGraph& g, const Inputs& in, const Settings& s) {
  g.addPass("light_volumes", [&](graph::PassBuilder& b) {
    b.color(in.hdr, graph::LoadOp::Load);
    b.uniform(0, in.camera);
    b.storage(1, in.lights, vk::Use::StorageBufferReadCompute);  // its graphics twin here
    b.sampled(2, in.depth);
    b.sampled(3, in.gbuffer0);
    b.sampled(4, in.gbuffer1);
    b.sampled(5, in.gbuffer2);
    graph::GraphicsProgram p;
    p.name = "light_volumes";
    p.vertex = spv::light_volume_vert;
    p.fragment = spv::light_volume_frag;
    p.pushBytes = sizeof(shared::GpuVolumePush);
    p.additiveBlend = true;
    const graph::ProgramRef prog = b.program(p);
    shared::GpuVolumePush push{};
    const uint32_t first = s.directionalCount, count = s.lightCount - s.directionalCount;
    push.lights = glm::uvec4(first, count, s.width, s.height);
    const uint32_t w = s.width, h = s.height;
    b.execute([=](graph::PassContext& c) {
      setScreenRaster(c.cmd(), w, h);
      c.bind(prog);
      c.push(prog, push);
      if (count > 0) vkCmdDraw(c.cmd(), 6, count, 0, first);
    });
  });
}

}  // namespace gloam
