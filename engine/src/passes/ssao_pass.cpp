#include "passes/ssao_pass.h"

#include <cmath>

#include "gloam_spv.h"
#include "graph/executor.h"
#include "passes/depth_pyramid_pass.h"
#include "shared/gpu_types.h"

namespace gloam {

std::array<uint8_t, 64> SsaoPass::noiseTile() {
  static constexpr uint8_t kBayer[16] = {0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5};
  std::array<uint8_t, 64> t{};
  for (uint32_t i = 0; i < 16; ++i) {
    const double rotation = (kBayer[i] + 0.5) / 16.0;
    const double offset = std::fmod(0.5 + i * 0.6180339887498949, 1.0) * 0.9 + 0.05;
    t[i * 4 + 0] = uint8_t(std::lround(rotation * 255.0));
    t[i * 4 + 1] = uint8_t(std::lround(offset * 255.0));
    t[i * 4 + 2] = 0;
    t[i * 4 + 3] = 255;
  }
  return t;
}

uint32_t SsaoPass::rawSize(uint32_t size, SsaoResolution r) {
  return r == SsaoResolution::Half ? (size + 1) / 2 : size;  // the depth pyramid's mip 0
}

namespace {
shared::GpuSsaoPush push(uint32_t w, uint32_t h, uint32_t w2, uint32_t h2, const SsaoSettings& s) {
  shared::GpuSsaoPush p{};
  p.params = glm::vec4(s.radius, s.range, s.bias, 0.0f);
  p.extent = glm::uvec4(w, h, w2, h2);
  return p;
}

// Bindings 0-3 both shaders share: camera, depth, normals, and the third input.
void commonInputs(graph::PassBuilder& b, const SsaoPass::Inputs& in, graph::ImageRef third) {
  b.uniform(0, in.camera);
  b.sampled(1, in.depth);
  b.sampled(2, in.gbuffer1);
  b.sampled(3, third);
}
}  // namespace

graph::ImageRef SsaoPass::addAo(graph::FrameGraph& g, const Inputs& in, const Settings& st) {
  graph::ImageRef aoRaw;
  // Floor (gloam bench --floor, engine/src/bench/floor_bench.cpp, docs/benchmarks.md): rays x steps
  // + 1 depth taps, 1 normal and 1 noise tap, R16F stored.
  g.addPass("ssao", [&](graph::PassBuilder& b) {
    const SsaoSettings& s = st.ssao;
    const bool half = s.resolution == SsaoResolution::Half;
    const uint32_t aw = rawSize(st.width, s.resolution), ah = rawSize(st.height, s.resolution);
    aoRaw = b.createImage({"frame.ao_raw", VK_FORMAT_R16_SFLOAT, aw, ah});
    commonInputs(b, in, in.noise);
    b.storage(4, aoRaw, vk::Use::StorageWriteCompute);
    if (half) {
      b.sampled(5, in.pyramidClosest, DepthPyramidPass::closestLevels(in.pyramidClosestBase));
      b.sampled(6, in.pyramidFarthest);
    }
    // The second depth layer (full resolution only: planFrame does not plan it for half).
    const bool back = !half && in.depthBack;
    if (back) b.sampled(5, in.depthBack);
    const graph::ProgramRef prog =
        b.program({std::string(half ? "ssao.half." : back ? "ssao.back." : "ssao.") +
                       std::to_string(s.rays) + "x" + std::to_string(s.steps),
                   half ? spv::ssao_comp_SSAO_HALF : back ? spv::ssao_comp_DEPTH_BACK : spv::ssao_comp,
                   {{0, s.rays}, {1, s.steps}, {2, s.noise ? 1u : 0u}, {3, s.rangeCheck ? 1u : 0u}},
                   sizeof(shared::GpuSsaoPush)});
    // Half resolution: extent = (AO size, full size); one invocation per half-size texel.
    const shared::GpuSsaoPush p = push(aw, ah, half ? st.width : 0, half ? st.height : 0, s);
    graph::dispatch8x8(b, prog, p, aw, ah);
  });
  return aoRaw;
}

graph::ImageRef SsaoPass::addAoResolved(graph::FrameGraph& g, const Inputs& in,
                                        const Settings& st, const TemporalPass::Inputs& tin,
                                        const TemporalPass::History& h,
                                        const TemporalPass::Settings& ts,
                                        TemporalPass::BlurTiles& tiles, graph::ImageRef* raw) {
  TemporalPass::addTileClear(g, ts, tiles);
  graph::ImageRef out;
  // Floor (gloam bench --floor): that of "ssao" (the resolve's taps are not in it).
  g.addPass("ssao", [&](graph::PassBuilder& b) {
    const SsaoSettings& s = st.ssao;
    const uint32_t w = st.width, h2 = st.height;
    out = b.createImage({"frame.ao_temporal", TemporalPass::kAoFormat, w, h2});
    tiles.ao = b.createImage({"frame.ao", VK_FORMAT_R16_SFLOAT, w, h2});
    commonInputs(b, in, in.noise);
    b.storage(4, out, vk::Use::StorageWriteCompute);
    b.sampled(7, tin.velocity);
    b.sampled(8, h.ao);
    b.sampled(9, h.depth);
    b.sampled(10, h.normal);
    b.storage(11, tiles.ao, vk::Use::StorageWriteCompute);
    b.storage(12, tiles.list, vk::Use::StorageBufferReadWriteCompute);
    b.storage(13, tiles.dispatch, vk::Use::StorageBufferReadWriteCompute);
    b.storage(14, tiles.flags, vk::Use::StorageBufferReadWriteCompute);
    if (raw) {
      *raw = b.createImage({"frame.ao_raw", VK_FORMAT_R16_SFLOAT, w, h2});
      b.storage(15, *raw, vk::Use::StorageWriteCompute);
    }
    const graph::ProgramRef prog = b.program(
        {"ssao." + std::to_string(s.rays) + "x" + std::to_string(s.steps) + ".temporal." +
             (ts.velocityTarget ? "velocity" : "depth") + ".tiles" +
             std::to_string(tiles.shrinkAge) + (raw ? ".raw" : ""),
         raw ? spv::ssao_comp_SSAO_TEMPORAL_RAW : spv::ssao_comp_SSAO_TEMPORAL,
         {{0, s.rays},
          {1, s.steps},
          {2, s.noise ? 1u : 0u},
          {3, s.rangeCheck ? 1u : 0u},
          {4, ts.velocityTarget ? 1u : 0u},
          {5, tiles.shrinkAge}},
         sizeof(shared::GpuSsaoTemporalPush)});
    const shared::GpuSsaoPush sp = push(w, h2, 0, 0, s);
    const shared::GpuTemporalPush tp = TemporalPass::push(ts);
    shared::GpuSsaoTemporalPush p{};
    p.params = sp.params;
    p.extent = sp.extent;
    p.temporal = tp.params;
    graph::dispatch8x8(b, prog, p, w, h2);
  });
  TemporalPass::addAoStore(g, out, h);
  return out;
}

graph::ImageRef SsaoPass::addBlur(graph::FrameGraph& g, const Inputs& in, graph::ImageRef aoRaw,
                                  const Settings& st, const Listed* listed) {
  graph::ImageRef ao;
  // Floor (gloam bench --floor): 16 raw-AO taps (the 4x4 window), the centre depth and normal, R16F
  // stored.
  g.addPass("ssao_blur", [&](graph::PassBuilder& b) {
    const SsaoSettings& s = st.ssao;
    const bool half = s.resolution == SsaoResolution::Half;
    const uint32_t w = st.width, h = st.height;
    commonInputs(b, in, aoRaw);
    if (listed) {
      ao = listed->ao;
      b.storage(4, ao, vk::Use::StorageWriteCompute, {}, graph::Coverage::Partial);
      b.storage(12, listed->tiles, vk::Use::StorageBufferReadCompute);
      b.use(listed->dispatch, vk::Use::IndirectRead);
    } else {
      ao = b.createImage({"frame.ao", VK_FORMAT_R16_SFLOAT, w, h});
      b.storage(4, ao, vk::Use::StorageWriteCompute);
    }
    const graph::ProgramRef prog = b.program(
        {std::string(half ? "ssao_blur.half_upsample" : "ssao_blur") +
             (st.shrinkAge ? ".shrink" + std::to_string(st.shrinkAge) : "") +
             (listed ? ".tiles" : ""),
         half ? spv::ssao_blur_comp_SSAO_HALF : listed ? spv::ssao_blur_comp_BLUR_TILES : spv::ssao_blur_comp,
         {{0, s.blurNormals ? 1u : 0u}, {1, st.shrinkAge}},
         sizeof(shared::GpuSsaoPush)});
    const shared::GpuSsaoPush p =
        push(w, h, half ? rawSize(w, s.resolution) : 0, half ? rawSize(h, s.resolution) : 0, s);
    if (listed)
      graph::dispatchIndirect(b, prog, p, listed->dispatch);
    else
      graph::dispatch8x8(b, prog, p, w, h);
  });
  return ao;
}

}  // namespace gloam
