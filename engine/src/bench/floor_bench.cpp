#include "bench/floor_bench.h"

#include <bit>
#include <cmath>
#include <cstring>

#include "bench/floor_kernels.h"
#include "gloam_spv.h"
#include "graph/executor.h"
#include "passes/gbuffer_pass.h"
#include "passes/depth_pyramid_pass.h"
#include "passes/light_culling_pass.h"
#include "passes/ssao_pass.h"
#include "vk/device.h"
#include "vk/resources.h"
#include "vk/retire.h"
#include "vk/timestamps.h"

namespace gloam::floors {

namespace {

// The inputs of one floor: created and filled by a pass `floor_inputs/<pass>`, outside the
// floor's timing scope, so the floor reads defined content. Images are copied (every mip)
// from `noise`, not cleared: a GPU may keep a cleared image compressed and read it almost for
// free, which would make the floor too low.
class Inputs {
 public:
  Inputs(graph::FrameGraph& g, vk::Buffer& noise) : g_(g), noise_(noise) {}
  graph::ImageRef image(const std::string& name, VkFormat f, uint32_t w, uint32_t h,
                        uint32_t mips = 1) {
    images_.push_back({"floor." + name, f, w, h, mips});
    refs_.emplace_back();
    return {uint32_t(refs_.size() - 1)};  // an index, resolved by commit()
  }
  graph::BufferRef buffer(const std::string& name, uint64_t bytes) {
    buffers_.push_back({"floor." + name, bytes});
    return {uint32_t(buffers_.size() - 1)};
  }
  // Declares the pass; afterwards operator() maps the indices above to graph resources.
  void commit(const std::string& pass) {
    const graph::BufferRef noise = g_.importBuffer(noise_);
    g_.addPass("floor_inputs/" + pass, [&](graph::PassBuilder& b) {
      b.use(noise, vk::Use::TransferSrc);
      std::vector<std::pair<graph::ImageRef, graph::ImageInfo>> images;
      for (size_t i = 0; i < images_.size(); ++i) {
        refs_[i] = b.createImage(images_[i]);
        b.use(refs_[i], vk::Use::TransferDst);
        images.push_back({refs_[i], images_[i]});
      }
      for (const graph::BufferInfo& info : buffers_) {
        bufferRefs_.push_back(b.createBuffer(info));
        b.use(bufferRefs_.back(), vk::Use::TransferDst);
      }
      const std::vector<graph::BufferRef> buffers = bufferRefs_;
      b.execute([images, buffers, noise](graph::PassContext& c) {
        for (const auto& [r, info] : images) {
          std::vector<VkBufferImageCopy> regions(info.mips);
          for (uint32_t m = 0; m < info.mips; ++m) {
            regions[m].imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, m, 0, 1};
            regions[m].imageExtent = {std::max(1u, info.width >> m), std::max(1u, info.height >> m),
                                      1};
          }
          vkCmdCopyBufferToImage(c.cmd(), c.buffer(noise), c.imageHandle(r),
                                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, info.mips, regions.data());
        }
        // Lights and spheres: 0.5 in every component (position, range, colour).
        uint32_t half = 0;
        const float h = 0.5f;
        std::memcpy(&half, &h, 4);
        for (graph::BufferRef r : buffers)
          vkCmdFillBuffer(c.cmd(), c.buffer(r), 0, VK_WHOLE_SIZE, half);
      });
    });
  }
  graph::ImageRef operator()(graph::ImageRef index) const { return refs_[index.id]; }
  graph::BufferRef operator()(graph::BufferRef index) const { return bufferRefs_[index.id]; }
  // Bytes of the image (one mip) or buffer an index names.
  uint64_t bytes(graph::ImageRef index, uint32_t mip = 0, uint32_t w = 0, uint32_t h = 0) const {
    const graph::ImageInfo& i = images_[index.id];
    const uint64_t tw = w ? w : std::max(1u, i.width >> mip),
                   th = h ? h : std::max(1u, i.height >> mip);
    return tw * th * vk::formatBytes(i.format);
  }
  uint64_t bytes(graph::BufferRef index) const { return buffers_[index.id].size; }

 private:
  graph::FrameGraph& g_;
  vk::Buffer& noise_;
  std::vector<graph::ImageInfo> images_;
  std::vector<graph::BufferInfo> buffers_;
  std::vector<graph::ImageRef> refs_;
  std::vector<graph::BufferRef> bufferRefs_;
};

uint32_t log2Ceil(uint32_t v) {
  return uint32_t(std::bit_width(std::max(1u, v) - 1));
}

}  // namespace

// One floor: its own graph, executor and timestamps (a graph per floor keeps each floor in a
// timing scope of its own: scopes follow the key before the first '/', here "floor"). The
// executor, and with it the floor's memory, lives only while run() runs that floor, so the
// floors of a large frame never hold their images all at once.
struct FloorBench::Graph {
  explicit Graph(vk::Device& device) : timestamps(device, 8) {}
  vk::RetireQueue retire;
  graph::FrameGraph graph;
  std::unique_ptr<graph::Executor> executor;
  vk::Timestamps timestamps;
  uint64_t serial = 0;
};

double lightEvaluationsPerPixel(const Frame& frame, bool tiled, uint32_t localLights,
                                uint32_t directionalLights) {
  const ImageData* depth = frame.find(Aov::Depth);
  if (!depth || depth->pixels.empty()) return -1.0;
  const TileLists& t = frame.tiles;
  tiled = tiled && !t.counts.empty() && t.tileSize > 0;
  double sum = 0.0;
  for (uint32_t y = 0; y < depth->height; ++y)
    for (uint32_t x = 0; x < depth->width; ++x) {
      if (!(depth->at(x, y, 0) > 0.0f)) continue;
      sum += directionalLights +
             (tiled ? t.counts[size_t(y / t.tileSize) * t.tilesX + x / t.tileSize] : localLights);
    }
  return sum / (double(depth->width) * depth->height);
}

std::string noFloorReason(const std::string& pass) {
  if (pass == "readback") return "a transfer of the AOVs to the host: its copy is its floor";
  if (pass == "translucent")
    return "raster over the blended draws only: its coverage is the scene's, not the screen's";
  if (pass == "gbuffer" || pass == "depth_pyramid" || pass == "light_culling" || pass == "ssao" ||
      pass == "ssao_blur" || pass == "shading" || pass == "reflections" || pass == "composite" ||
      pass == "tonemap")
    return "";
  return "no floor kernel yet";
}

FloorBench::FloorBench(vk::Device& device, const FloorFrame& f) : device_(device) {
  const Settings& s = f.settings;
  const uint32_t w = s.width, h = s.height;
  // The inputs' content: the largest input (an RGBA32F HDR target, or the pyramid base) in
  // 16-bit words that are half floats in [0.25, 1), so that every format reads finite,
  // normal, varied values (pairs of them are small normal 32-bit floats).
  {
    const uint64_t texels = std::max(
        uint64_t(w) * h, uint64_t(DepthPyramidPass::baseSize(w)) * DepthPyramidPass::baseSize(h));
    noise_ =
        std::make_unique<vk::Buffer>(device, "floor.noise", texels * 16,
                                     VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUsage::Upload);
    auto* words = static_cast<uint16_t*>(noise_->mapped());
    uint32_t state = 0x9e3779b9u;
    for (uint64_t i = 0; i < texels * 8; ++i) {
      state = state * 1664525u + 1013904223u;        // an LCG: deterministic, fast
      words[i] = uint16_t(0x3400u + (state >> 21));  // exponent -2 or -1, any mantissa
    }
    noise_->flush();
  }
  const VkFormat hdrFormat =
      s.hdr32 ? VK_FORMAT_R32G32B32A32_SFLOAT : VK_FORMAT_R16G16B16A16_SFLOAT;
  const uint32_t levels = std::max(1u, f.plan.pyramidLevels);
  const uint32_t pw = DepthPyramidPass::baseSize(w), ph = DepthPyramidPass::baseSize(h);
  auto add = [&](PassId id, const std::string& definition, auto&& build) {
    if (!f.plan.has(id)) return;
    const std::string pass(toString(id));
    auto gr = std::make_unique<Graph>(device);
    Inputs in(gr->graph, *noise_);
    uint64_t bytes = 0, ops = 0;
    build(gr->graph, in, bytes, ops);
    floors_.push_back({pass, definition, bytes, ops});
    graphs_.push_back(std::move(gr));
  };

  // G-buffer: with the scene, its draws rastered with positions only and constant colours
  // (the same triangles, depth test and attachments); else the bandwidth floor of its
  // attachments, 24 B/px written (depth as R32F).
  RasterGeometry raster;
  if (f.scene && f.plan.has(PassId::GBuffer)) raster = rasterGeometry(*f.scene, f.viewProj);
  if (!raster.draws.empty()) {
    rasterVertices_ = std::make_unique<vk::Buffer>(
        vk::uploadBuffer(device, "floor.raster_vertices", raster.positions.data(),
                         raster.positions.size() * 16, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT));
    rasterIndices_ = std::make_unique<vk::Buffer>(
        vk::uploadBuffer(device, "floor.raster_indices", raster.indices.data(),
                         raster.indices.size() * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT));
    add(PassId::GBuffer,
        "the frame's " + std::to_string(raster.draws.size()) + " opaque/masked draws (" +
            std::to_string(raster.triangles) +
            " triangles), position-only vertices, one matrix each, constant depth-tested "
            "writes of depth + gbuffer0..2 + hdr",
        [&](graph::FrameGraph& g, Inputs&, uint64_t& bytes, uint64_t& ops) {
          addGBufferRaster(g, "floor/gbuffer", w, h, hdrFormat, *rasterVertices_,
                           *rasterIndices_, raster.draws);
          bytes = uint64_t(w) * h * (16 + vk::formatBytes(hdrFormat)) + raster.vertexBytes;
          ops = uint64_t(w) * h * 5 + raster.triangles * 3;
        });
  } else {
    add(PassId::GBuffer, "write depth + gbuffer0..2 + hdr once per pixel (24 B/px, no geometry)",
        [&](graph::FrameGraph& g, Inputs&, uint64_t& bytes, uint64_t& ops) {
          addGBuffer(g, "floor/gbuffer", w, h, hdrFormat);
          bytes = uint64_t(w) * h * (16 + vk::formatBytes(hdrFormat));
          ops = uint64_t(w) * h * 5;
        });
  }

  // Depth pyramid: per level the 2x2 texels below of both chains (the depth at mip 0), two
  // R32F writes: the real 2x2 reduction without its sky test.
  add(PassId::DepthPyramid,
      std::string("per level: 2x2 taps of both chains below, 2 x R32F written") +
          (f.plan.pyramidFullRes ? "; the depth copied to a full-resolution R32F (Hi-Z)" : ""),
      [&](graph::FrameGraph& g, Inputs& in, uint64_t& bytes, uint64_t& ops) {
        const graph::ImageRef depth = in.image("depth", VK_FORMAT_R32_SFLOAT, w, h);
        const graph::ImageRef closest =
            in.image("pyramid_closest", VK_FORMAT_R32_SFLOAT, pw, ph, levels);
        const graph::ImageRef farthest =
            in.image("pyramid_farthest", VK_FORMAT_R32_SFLOAT, pw, ph, levels);
        // The Hi-Z march's full-resolution copy (FramePlan::pyramidFullRes): the real pass
        // stores it from mip 0's dispatch; here a copy of its own (one tap, one store).
        const graph::ImageRef copy =
            f.plan.pyramidFullRes ? in.image("pyramid_closest_full", VK_FORMAT_R32_SFLOAT, w, h)
                                  : graph::ImageRef{};
        in.commit("depth_pyramid");
        bytes = in.bytes(depth);
        for (uint32_t l = 0; l < levels; ++l) {
          const uint32_t dw = DepthPyramidPass::levelSize(w, l),
                         dh = DepthPyramidPass::levelSize(h, l);
          std::vector<Gather> src;
          if (l == 0)
            src = {{in(depth), 4, 2, 1, 0}};
          else
            src = {{in(closest), 4, 2, 1, l - 1}, {in(farthest), 4, 2, 1, l - 1}};
          addTaps(g, "floor/depth_pyramid/mip" + std::to_string(l), src, {in(closest), l, dw, dh},
                  {in(farthest), l, dw, dh});
          bytes += 2 * in.bytes(closest, 0, dw, dh) * (l == 0 ? 1 : 2);
          ops += uint64_t(dw) * dh * (l == 0 ? 4 + 2 : 8 + 2);
        }
        if (f.plan.pyramidFullRes) {
          addTaps(g, "floor/depth_pyramid/copy", {{in(depth), 1, 1, 1, 0}}, {in(copy), 0, w, h});
          bytes += in.bytes(copy);
          ops += uint64_t(w) * h;
        }
      });

  // Light culling: per tile the depth bounds (2 texel reads) and one sphere test per light.
  add(PassId::LightCulling,
      "per tile: closest + farthest pyramid texel, one sphere-box test per local light, a count "
      "written",
      [&](graph::FrameGraph& g, Inputs& in, uint64_t& bytes, uint64_t& ops) {
        // Point and spot lights: the tile lists never hold a directional light.
        const uint32_t local = f.lights - std::min(f.lights, f.directionalLights);
        const uint32_t n = std::max(1u, local);
        const graph::ImageRef closest =
            in.image("pyramid_closest", VK_FORMAT_R32_SFLOAT, pw, ph, levels);
        const graph::ImageRef farthest =
            in.image("pyramid_farthest", VK_FORMAT_R32_SFLOAT, pw, ph, levels);
        const graph::BufferRef spheres = in.buffer("spheres", 16ull * n);
        in.commit("light_culling");
        const uint32_t tx = (w + s.tileSize - 1) / s.tileSize,
                       ty = (h + s.tileSize - 1) / s.tileSize;
        const uint32_t level = std::min(LightCullingPass::pyramidLevelFor(s.tileSize), levels - 1);
        addCulling(g, "floor/light_culling", in(spheres), local, in(closest), in(farthest), level,
                   tx, ty);
        bytes = uint64_t(tx) * ty * (4 + 4 + 4) + in.bytes(spheres);
        ops = uint64_t(tx) * ty * (2 + local + 1);
      });

  const SsaoSettings& ao = s.ssao;
  const uint32_t aw = SsaoPass::rawSize(w, ao.resolution), ah = SsaoPass::rawSize(h, ao.resolution);
  const uint32_t aoScale = ao.resolution == SsaoResolution::Half ? 2 : 1;
  // SSAO: rays x steps depth taps (+ the centre), the normal, the noise tile; R16F written.
  add(PassId::Ssao,
      "rays x steps + 1 depth taps, 1 normal tap, 1 noise tap, R16F written (" +
          std::to_string(ao.rays) + "x" + std::to_string(ao.steps) + ")",
      [&](graph::FrameGraph& g, Inputs& in, uint64_t& bytes, uint64_t& ops) {
        const graph::ImageRef depth = in.image("depth", VK_FORMAT_R32_SFLOAT, w, h);
        const graph::ImageRef normals = in.image("gbuffer1", VK_FORMAT_R16G16_SNORM, w, h);
        const graph::ImageRef noise = in.image("noise", VK_FORMAT_R8G8B8A8_UNORM, 4, 4);
        const graph::ImageRef out = in.image("ao_raw", VK_FORMAT_R16_SFLOAT, aw, ah);
        in.commit("ssao");
        addTaps(g, "floor/ssao",
                {{in(depth), ao.rays * ao.steps + 1, aoScale, 2},
                 {in(normals), 1, aoScale, 1},
                 {in(noise), 1, 1, 1}},
                {in(out)});
        bytes = in.bytes(depth) + in.bytes(normals) + in.bytes(out);
        ops = uint64_t(aw) * ah * (ao.rays * ao.steps + 1 + 1 + 1 + 1);
      });
  // The bilateral blur: the 4x4 window of raw AO, the centre depth and normal, staged through
  // shared memory as the real pass does (on llvmpipe 16 image fetches per pixel cost more
  // than the staged pass: a gathering floor measured 0.8x of the real blur).
  add(PassId::SsaoBlur,
      "11x11 texels of AO + depth + normal staged per 8x8 group, 16 shared AO taps per pixel, "
      "R16F written",
      [&](graph::FrameGraph& g, Inputs& in, uint64_t& bytes, uint64_t& ops) {
        const graph::ImageRef raw = in.image("ao_raw", VK_FORMAT_R16_SFLOAT, aw, ah);
        const graph::ImageRef depth = in.image("depth", VK_FORMAT_R32_SFLOAT, w, h);
        const graph::ImageRef normals = in.image("gbuffer1", VK_FORMAT_R16G16_SNORM, w, h);
        const graph::ImageRef out = in.image("ao", VK_FORMAT_R16_SFLOAT, w, h);
        in.commit("ssao_blur");
        addBlur(g, "floor/ssao_blur", in(raw), in(depth), in(normals), in(out));
        bytes = in.bytes(raw) + in.bytes(depth) + in.bytes(normals) + in.bytes(out);
        ops = uint64_t(w) * h * (16 + 1 + 1 + 1);
      });
  // Shading: the G-buffer decode and the frame's light evaluations per pixel with Lambert: the
  // mean over all pixels of the pixel's tile list plus the directional lights (the sky shades
  // none), or without the depth, the tile lists' mean plus the directional lights.
  uint32_t shaded = f.lights;
  if (f.lightsPerPixel >= 0.0)
    shaded = uint32_t(std::lround(f.lightsPerPixel));
  else if (f.plan.tiledShading)
    shaded = uint32_t(std::lround(f.lightsPerTileMean)) + f.directionalLights;
  add(PassId::Shading,
      "decode depth + gbuffer0..2 + AO, " + std::to_string(shaded) +
          " light evaluations (the frame's per-pixel mean; Lambert + range window), hdr read + "
          "written",
      [&](graph::FrameGraph& g, Inputs& in, uint64_t& bytes, uint64_t& ops) {
        const graph::BufferRef lights = in.buffer("lights", 32ull * std::max(1u, shaded));
        ShadingInputs si;
        const graph::ImageRef depth = in.image("depth", VK_FORMAT_R32_SFLOAT, w, h);
        const graph::ImageRef g0 = in.image("gbuffer0", VK_FORMAT_R8G8B8A8_UNORM, w, h);
        const graph::ImageRef g1 = in.image("gbuffer1", VK_FORMAT_R16G16_SNORM, w, h);
        const graph::ImageRef g2 = in.image("gbuffer2", VK_FORMAT_R8G8B8A8_UNORM, w, h);
        const graph::ImageRef aoImage = in.image("ao", VK_FORMAT_R16_SFLOAT, w, h);
        const graph::ImageRef hdr = in.image("hdr", hdrFormat, w, h);
        in.commit("shading");
        addShading(g, "floor/shading",
                   {in(lights), in(depth), in(g0), in(g1), in(g2), in(aoImage), in(hdr)}, shaded);
        bytes = in.bytes(depth) + in.bytes(g0) + in.bytes(g1) + in.bytes(g2) + in.bytes(aoImage) +
                2 * in.bytes(hdr) + in.bytes(lights);
        ops = uint64_t(w) * h * (5 + 2 + shaded);
      });
  // Reflections: decode, one pyramid tap per level a Hi-Z walk descends (log2 of the size)
  // plus four refinement taps, one HDR tap at the hit; RGBA16F written.
  const uint32_t walk = log2Ceil(std::max(w, h)) + 4;
  add(PassId::Reflections,
      "depth + normal + roughness taps, " + std::to_string(walk) +
          " pyramid taps (log2 size + 4), 1 HDR tap, 1 noise tap, RGBA16F written",
      [&](graph::FrameGraph& g, Inputs& in, uint64_t& bytes, uint64_t& ops) {
        const graph::ImageRef depth = in.image("depth", VK_FORMAT_R32_SFLOAT, w, h);
        const graph::ImageRef g1 = in.image("gbuffer1", VK_FORMAT_R16G16_SNORM, w, h);
        const graph::ImageRef g2 = in.image("gbuffer2", VK_FORMAT_R8G8B8A8_UNORM, w, h);
        const graph::ImageRef pyramid = in.image("pyramid_closest", VK_FORMAT_R32_SFLOAT, pw, ph);
        const graph::ImageRef hdr = in.image("hdr", hdrFormat, w, h);
        const graph::ImageRef noise = in.image("noise", VK_FORMAT_R8G8B8A8_UNORM, 4, 4);
        const graph::ImageRef out = in.image("reflection", VK_FORMAT_R16G16B16A16_SFLOAT, w, h);
        in.commit("reflections");
        addTaps(g, "floor/reflections",
                {{in(depth), 1, 1, 1},
                 {in(g1), 1, 1, 1},
                 {in(g2), 1, 1, 1},
                 {in(pyramid), walk, 2, 4},
                 {in(hdr), 1, 1, 1},
                 {in(noise), 1, 1, 1}},
                {in(out)});
        bytes = in.bytes(depth) + in.bytes(g1) + in.bytes(g2) + in.bytes(hdr) + in.bytes(out);
        ops = uint64_t(w) * h * (3 + walk + 1 + 1 + 1);
      });
  // Composite: hdr += reflection; the 24 B/px (RGBA16F) of reading both and writing hdr.
  add(PassId::Composite, "1 HDR + 1 reflection tap, RGBA16F written (24 B/px)",
      [&](graph::FrameGraph& g, Inputs& in, uint64_t& bytes, uint64_t& ops) {
        const graph::ImageRef hdr = in.image("hdr", VK_FORMAT_R16G16B16A16_SFLOAT, w, h);
        const graph::ImageRef refl = in.image("reflection", VK_FORMAT_R16G16B16A16_SFLOAT, w, h);
        const graph::ImageRef out = in.image("hdr_out", VK_FORMAT_R16G16B16A16_SFLOAT, w, h);
        in.commit("composite");
        addTaps(g, "floor/composite", {{in(hdr), 1, 1, 1}, {in(refl), 1, 1, 1}}, {in(out)});
        bytes = 3 * in.bytes(hdr);
        ops = uint64_t(w) * h * 3;
      });
  // Tonemap: one HDR tap, RGBA8 written.
  add(PassId::Tonemap, "1 HDR tap, RGBA8 written",
      [&](graph::FrameGraph& g, Inputs& in, uint64_t& bytes, uint64_t& ops) {
        const graph::ImageRef hdr = in.image("hdr", hdrFormat, w, h);
        const graph::ImageRef ldr = in.image("ldr", VK_FORMAT_R8G8B8A8_UNORM, w, h);
        in.commit("tonemap");
        addTaps(g, "floor/tonemap", {{in(hdr), 1, 1, 1}}, {in(ldr)});
        bytes = in.bytes(hdr) + in.bytes(ldr);
        ops = uint64_t(w) * h * 2;
      });
}

FloorBench::~FloorBench() = default;

std::map<std::string, std::vector<double>> FloorBench::run(uint32_t repeats) {
  std::map<std::string, std::vector<double>> out;
  for (size_t i = 0; i < graphs_.size(); ++i) {
    Graph& gr = *graphs_[i];
    gr.executor = std::make_unique<graph::Executor>(device_, gr.retire);
    for (uint32_t r = 0; r <= repeats; ++r) {  // run 0: the warm-up
      gr.executor->prepare(gr.graph, 0, ++gr.serial);
      device_.submitAndWait(
          [&](VkCommandBuffer cmd) {
            gr.timestamps.reset(cmd);
            gr.executor->record(cmd, &gr.timestamps);
          },
          "floor/" + floors_[i].pass);
      gr.retire.collect(gr.serial);
      if (r == 0) continue;
      double frameMs = 0.0;
      for (const PassTiming& t : gr.timestamps.read(&frameMs))
        if (t.name == "floor") out[floors_[i].pass].push_back(t.ms);
    }
    gr.executor.reset();  // every submission above has completed
    gr.retire.clear();
  }
  return out;
}

double FloorBench::measureBandwidth(vk::Device& device, uint64_t bytes) {
  vk::RetireQueue retire;
  graph::FrameGraph g;
  graph::BufferRef src, dst;
  g.addPass("bandwidth_fill", [&](graph::PassBuilder& b) {
    src = b.createBuffer({"floor.bandwidth_src", bytes});
    b.use(src, vk::Use::TransferDst);
    b.execute([=](graph::PassContext& c) {
      vkCmdFillBuffer(c.cmd(), c.buffer(src), 0, VK_WHOLE_SIZE, 1u);
    });
  });
  g.addPass("bandwidth", [&](graph::PassBuilder& b) {
    dst = b.createBuffer({"floor.bandwidth_dst", bytes});
    b.use(src, vk::Use::TransferSrc);
    b.use(dst, vk::Use::TransferDst);
    b.sideEffect();
    b.execute([=](graph::PassContext& c) {
      const VkBufferCopy region{0, 0, bytes};
      vkCmdCopyBuffer(c.cmd(), c.buffer(src), c.buffer(dst), 1, &region);
    });
  });
  graph::Executor exec(device, retire);
  vk::Timestamps ts(device, 4);
  double best = 0.0;
  for (uint64_t r = 1; r <= 3; ++r) {
    exec.prepare(g, 0, r);
    device.submitAndWait(
        [&](VkCommandBuffer cmd) {
          ts.reset(cmd);
          exec.record(cmd, &ts);
        },
        "floor/bandwidth");
    double frameMs = 0.0;
    for (const PassTiming& t : ts.read(&frameMs))
      if (t.name == "bandwidth" && t.ms > 0.0)
        best = std::max(best, 2.0 * double(bytes) / (t.ms * 1e6));
  }
  return best;
}

}  // namespace gloam::floors
