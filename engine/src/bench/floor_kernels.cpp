#include "bench/floor_kernels.h"

#include "gloam/error.hpp"
#include "gloam_spv.h"
#include "graph/executor.h"
#include "passes/gbuffer_pass.h"
#include "passes/scene_raster.h"
#include "vk/resources.h"
#include "shared/floor.h"

namespace gloam::floors {

namespace {

spv::Blob tapsVariant(VkFormat f, std::string& suffix) {
  switch (f) {
    case VK_FORMAT_R16_SFLOAT:
      suffix = "r16f";
      return spv::floor_taps_comp;
    case VK_FORMAT_R32_SFLOAT:
      suffix = "r32f";
      return spv::floor_taps_comp_FLOOR_R32F;
    case VK_FORMAT_R16G16B16A16_SFLOAT:
      suffix = "rgba16f";
      return spv::floor_taps_comp_FLOOR_RGBA16F;
    case VK_FORMAT_R8G8B8A8_UNORM:
      suffix = "rgba8";
      return spv::floor_taps_comp_FLOOR_RGBA8;
    default:
      throw Error("floor_taps: no variant for output format " + std::to_string(int(f)));
  }
}

uint32_t mipSize(uint32_t size, uint32_t mip) {
  return std::max(1u, size >> mip);
}

}  // namespace

TapWindow tapWindow(const Gather& in, int x, int y) {
  int side = 1;
  while (side * side < int(in.taps)) ++side;
  if (in.scale == 1) return {side, x - side / 2 * int(in.stride), y - side / 2 * int(in.stride)};
  return {side, x * int(in.scale), y * int(in.scale)};
}

void addTaps(graph::FrameGraph& g, const std::string& name, const std::vector<Gather>& inputs,
             Target out0, Target out1) {
  if (inputs.empty() || inputs.size() > kMaxGathers)
    throw Error("floor_taps '" + name + "': 1.." + std::to_string(kMaxGathers) + " inputs");
  g.addPass(name, [&](graph::PassBuilder& b) {
    shared::GpuFloorPush push{};
    std::vector<vk::SpecConstant> spec;
    for (uint32_t i = 0; i < kMaxGathers; ++i) {
      // Unused bindings see the first input again, with no taps.
      const Gather in =
          i < inputs.size() ? inputs[i] : Gather{inputs[0].image, 0, 1, 1, inputs[0].mip};
      b.sampled(i, in.image, vk::SubRange::mip(in.mip));
      spec.push_back({i, in.taps});
      (i < 4 ? push.scaleA : push.scaleB)[int(i % 4)] = in.scale;
      (i < 4 ? push.strideA : push.strideB)[int(i % 4)] = in.stride;
    }
    const graph::ImageInfo info = g.resource(out0.image).image;
    std::string suffix;
    const spv::Blob shader = tapsVariant(info.format, suffix);
    b.storage(6, out0.image, vk::Use::StorageWriteCompute, vk::SubRange::mip(out0.mip));
    // Without a second output, binding 7 is out0 again and is never written.
    const Target second = out1.image ? out1 : out0;
    b.storage(7, second.image, vk::Use::StorageWriteCompute, vk::SubRange::mip(second.mip));
    spec.push_back({6, out1.image ? 2u : 1u});
    std::string key = "floor_taps." + suffix;
    for (uint32_t i = 0; i < kMaxGathers; ++i)
      key += "." + std::to_string(i < inputs.size() ? inputs[i].taps : 0);
    const graph::ProgramRef prog =
        b.program({key + (out1.image ? ".x2" : ""), shader, spec, sizeof(shared::GpuFloorPush)});
    const uint32_t w = out0.width ? out0.width : mipSize(info.width, out0.mip);
    const uint32_t h = out0.height ? out0.height : mipSize(info.height, out0.mip);
    push.extent = glm::uvec4(w, h, 0, 0);
    b.sideEffect();
    graph::dispatch8x8(b, prog, push, w, h);
  });
}

GBufferImages addGBuffer(graph::FrameGraph& g, const std::string& name, uint32_t w, uint32_t h,
                         VkFormat hdrFormat) {
  GBufferImages out;
  g.addPass(name, [&](graph::PassBuilder& b) {
    out.depth = b.createImage({"floor.depth", VK_FORMAT_R32_SFLOAT, w, h});
    out.gbuffer0 = b.createImage({"floor.gbuffer0", VK_FORMAT_R8G8B8A8_UNORM, w, h});
    out.gbuffer1 = b.createImage({"floor.gbuffer1", VK_FORMAT_R16G16_SNORM, w, h});
    out.gbuffer2 = b.createImage({"floor.gbuffer2", VK_FORMAT_R8G8B8A8_UNORM, w, h});
    out.hdr = b.createImage({"floor.hdr", hdrFormat, w, h});
    uint32_t i = 0;
    for (graph::ImageRef r : {out.depth, out.gbuffer0, out.gbuffer1, out.gbuffer2, out.hdr})
      b.storage(i++, r, vk::Use::StorageWriteCompute);
    const bool hdr32 = hdrFormat == VK_FORMAT_R32G32B32A32_SFLOAT;
    const graph::ProgramRef prog =
        b.program({hdr32 ? "floor_gbuffer.hdr32" : "floor_gbuffer",
                   hdr32 ? spv::floor_gbuffer_comp_HDR32 : spv::floor_gbuffer_comp,
                   {},
                   sizeof(shared::GpuFloorPush)});
    shared::GpuFloorPush push{};
    push.extent = glm::uvec4(w, h, 0, 0);
    b.sideEffect();
    graph::dispatch8x8(b, prog, push, w, h);
  });
  return out;
}

RasterGeometry rasterGeometry(const Scene& scene, const glm::mat4& viewProj) {
  RasterGeometry r;
  std::vector<std::pair<uint32_t, uint32_t>> meshAt;  // first index, vertex offset
  for (const Mesh& m : scene.meshes) {
    meshAt.push_back({uint32_t(r.indices.size()), uint32_t(r.positions.size())});
    for (const Vertex& v : m.vertices) r.positions.push_back(glm::vec4(v.position, 1.0f));
    r.indices.insert(r.indices.end(), m.indices.begin(), m.indices.end());
  }
  for (const Draw& d : scene.draws) {
    if (d.mesh >= scene.meshes.size() || d.material >= scene.materials.size()) continue;
    const Material& mat = scene.materials[d.material];
    // Blended and transmitting surfaces are the translucent pass's (GpuScene draws them there).
    if (mat.alphaMode == AlphaMode::Blend || scene.transmits(d.material)) continue;
    const Mesh& m = scene.meshes[d.mesh];
    if (m.indices.empty()) continue;
    r.draws.push_back({viewProj * d.transform, meshAt[d.mesh].first, uint32_t(m.indices.size()),
                       int32_t(meshAt[d.mesh].second), mat.doubleSided,
                       glm::determinant(glm::mat3(d.transform)) < 0.0f});
    r.triangles += m.indices.size() / 3;
    r.vertexBytes += m.vertices.size() * 16 + m.indices.size() * 4;
  }
  return r;
}

graph::ImageRef addGBufferRaster(graph::FrameGraph& g, const std::string& name, uint32_t w,
                                 uint32_t h, VkFormat hdrFormat, vk::Buffer& vertices,
                                 vk::Buffer& indices, const std::vector<RasterDraw>& draws) {
  const graph::BufferRef vb = g.importBuffer(vertices), ib = g.importBuffer(indices);
  graph::ImageRef depth;
  g.addPass(name, [&](graph::PassBuilder& b) {
    depth = b.createImage({"floor.depth", GBufferPass::kDepthFormat, w, h});
    for (auto [n, format] : {std::pair{"floor.gbuffer0", GBufferPass::kGBuffer0Format},
                             {"floor.gbuffer1", GBufferPass::kGBuffer1Format},
                             {"floor.gbuffer2", GBufferPass::kGBuffer2Format},
                             {"floor.hdr", hdrFormat}})
      b.color(b.createImage({n, format, w, h}), graph::LoadOp::Clear);
    b.depth(depth, graph::LoadOp::Clear, true, 0.0f);  // reversed-Z: 0 is the far plane
    b.use(vb, vk::Use::VertexInput);
    b.use(ib, vk::Use::VertexInput);
    b.sideEffect();
    graph::GraphicsProgram p;
    p.name = "floor_raster";
    p.vertex = spv::floor_raster_vert;
    p.fragment = spv::floor_raster_frag;
    p.pushBytes = sizeof(glm::mat4);
    p.pushStages = VK_SHADER_STAGE_VERTEX_BIT;
    p.vertexLayout.bindings = {{0, 16, VK_VERTEX_INPUT_RATE_VERTEX}};
    p.vertexLayout.attributes = {{0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 0}};
    const graph::ProgramRef prog = b.program(p);
    b.execute([=, draws = draws](graph::PassContext& c) {
      VkCommandBuffer cmd = c.cmd();
      setScreenRaster(cmd, w, h);
      c.bind(prog);
      const VkDeviceSize offset = 0;
      const VkBuffer v = c.buffer(vb);
      vkCmdBindVertexBuffers(cmd, 0, 1, &v, &offset);
      vkCmdBindIndexBuffer(cmd, c.buffer(ib), 0, VK_INDEX_TYPE_UINT32);
      for (const RasterDraw& d : draws) {
        // As the real pass culls: back faces of single-sided draws, mirrored draws clockwise.
        vkCmdSetCullMode(cmd, d.doubleSided ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT);
        vkCmdSetFrontFace(cmd, d.mirrored ? VK_FRONT_FACE_CLOCKWISE
                                          : VK_FRONT_FACE_COUNTER_CLOCKWISE);
        c.push(prog, d.clipFromObject);
        vkCmdDrawIndexed(cmd, d.indexCount, 1, d.firstIndex, d.vertexOffset, 0);
      }
    });
  });
  return depth;
}

void addShading(graph::FrameGraph& g, const std::string& name, const ShadingInputs& in,
                uint32_t lights) {
  g.addPass(name, [&](graph::PassBuilder& b) {
    b.texels(0, in.lightData, VK_FORMAT_R32G32B32A32_SFLOAT);
    b.sampled(1, in.depth);
    b.sampled(2, in.gbuffer0);
    b.sampled(3, in.gbuffer1);
    b.sampled(4, in.gbuffer2);
    b.sampled(5, in.ao);
    b.storage(6, in.hdr, vk::Use::StorageReadWriteCompute);
    const graph::ImageInfo info = g.resource(in.hdr).image;
    const bool hdr32 = info.format == VK_FORMAT_R32G32B32A32_SFLOAT;
    const graph::ProgramRef prog = b.program(
        {std::string(hdr32 ? "floor_shading.hdr32." : "floor_shading.") + std::to_string(lights),
         hdr32 ? spv::floor_shading_comp_HDR32 : spv::floor_shading_comp,
         {{0, lights}},
         sizeof(shared::GpuFloorPush)});
    shared::GpuFloorPush push{};
    push.extent = glm::uvec4(info.width, info.height, lights, 0);
    b.sideEffect();
    graph::dispatch8x8(b, prog, push, info.width, info.height);
  });
}

void addBlur(graph::FrameGraph& g, const std::string& name, graph::ImageRef aoRaw,
             graph::ImageRef depth, graph::ImageRef gbuffer1, graph::ImageRef out) {
  g.addPass(name, [&](graph::PassBuilder& b) {
    b.sampled(0, aoRaw);
    b.sampled(1, depth);
    b.sampled(2, gbuffer1);
    b.storage(3, out, vk::Use::StorageWriteCompute);
    const graph::ImageInfo info = g.resource(out).image;
    const graph::ProgramRef prog =
        b.program({"floor_blur", spv::floor_blur_comp, {}, sizeof(shared::GpuFloorPush)});
    shared::GpuFloorPush push{};
    push.extent = glm::uvec4(info.width, info.height, 0, 0);
    b.sideEffect();
    graph::dispatch8x8(b, prog, push, info.width, info.height);
  });
}

graph::ImageRef addCulling(graph::FrameGraph& g, const std::string& name, graph::BufferRef spheres,
                           uint32_t lights, graph::ImageRef closest, graph::ImageRef farthest,
                           uint32_t level, uint32_t tilesX, uint32_t tilesY) {
  graph::ImageRef counts;
  g.addPass(name, [&](graph::PassBuilder& b) {
    counts = b.createImage({"floor.tile_counts", VK_FORMAT_R32_UINT, tilesX, tilesY});
    b.storage(0, spheres, vk::Use::StorageBufferReadCompute);
    b.sampled(1, closest);
    b.sampled(2, farthest);
    b.storage(3, counts, vk::Use::StorageWriteCompute);
    const graph::ProgramRef prog =
        b.program({"floor_culling", spv::floor_culling_comp, {}, sizeof(shared::GpuFloorPush)});
    shared::GpuFloorPush push{};
    push.extent = glm::uvec4(tilesX, tilesY, lights, level);
    b.sideEffect();
    graph::dispatch8x8(b, prog, push, tilesX, tilesY);
  });
  return counts;
}

}  // namespace gloam::floors
