#include "passes/present_pass.h"

#include "gloam_spv.h"
#include "graph/executor.h"
#include "passes/scene_raster.h"
#include "shared/gpu_types.h"

namespace gloam {

void PresentPass::add(graph::FrameGraph& g, graph::ImageRef ldr, graph::ImageRef target,
                      bool unorm) {
  g.addPass("host_target", [&](graph::PassBuilder& b) {
    b.color(target, graph::LoadOp::DontCare);  // every pixel is written
    b.sampled(0, ldr);
    graph::GraphicsProgram p;
    p.name = "present";
    p.vertex = spv::present_vert;
    p.fragment = spv::present_frag;
    p.pushBytes = sizeof(shared::GpuPresentPush);
    p.pushStages = VK_SHADER_STAGE_FRAGMENT_BIT;
    const graph::ProgramRef prog = b.program(p);
    const graph::ImageInfo& src = g.resource(ldr).image;
    const graph::ImageInfo& dst = g.resource(target).image;
    shared::GpuPresentPush push{};
    push.size = glm::uvec4(src.width, src.height, dst.width, dst.height);
    push.flags = glm::uvec4(unorm ? 1u : 0u, 0, 0, 0);
    const uint32_t w = dst.width, h = dst.height;
    b.execute([=](graph::PassContext& c) {
      setScreenRaster(c.cmd(), w, h);
      c.bind(prog);
      c.push(prog, push);
      vkCmdDraw(c.cmd(), 3, 1, 0, 0);
    });
  });
}

}  // namespace gloam
