// The frame graph's compile step, without a device: culling, lifetimes, aliasing, barriers
// (images per mip, buffers, memory changing hands), history across frames, and the errors a
// wrong declaration gets. The Use table's rules themselves are in sync_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>

#include "frame/frame_builder.h"
#include "gloam/error.hpp"
#include "graph/frame_graph.h"
#include "passes/depth_pyramid_pass.h"
#include "test_limits.h"

using namespace gloam;
using namespace gloam::graph;
using vk::Use;

namespace {

constexpr VkPipelineStageFlags2 kCompute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
constexpr VkPipelineStageFlags2 kTransfer = VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT;

ImageInfo image(const std::string& name, uint32_t w = 64, uint32_t h = 32, uint32_t mips = 1) {
  return {name, VK_FORMAT_R16G16B16A16_SFLOAT, w, h, mips};
}

const CompiledPass& passNamed(const FrameGraph& g, const CompiledGraph& c, const std::string& n) {
  for (const CompiledPass& p : c.passes)
    if (g.passes()[p.pass].name == n) return p;
  throw std::runtime_error("no alive pass " + n);
}

std::vector<CompiledBarrier> barriersOf(const CompiledPass& p, uint32_t resource) {
  std::vector<CompiledBarrier> out;
  for (const CompiledBarrier& b : p.barriers)
    if (b.resource == resource) out.push_back(b);
  return out;
}

// A -> X -> B -> Y -> C -> host buffer: the smallest chain with every kind of barrier.
struct Toy {
  FrameGraph g;
  ImageRef x, y;
  BufferRef host;
  Toy() {
    host = g.importBuffer({"host", 1024}, vk::SyncState::forBuffer());
    const_cast<Resource&>(g.resource(host)).final = FinalState{
        VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT};
    g.addPass("a", [&](PassBuilder& b) {
      x = b.createImage(image("x"));
      b.storage(0, x, Use::StorageWriteCompute);
    });
    g.addPass("b", [&](PassBuilder& b) {
      b.sampled(0, x);
      y = b.createImage(image("y"));
      b.storage(1, y, Use::StorageWriteCompute);
    });
    g.addPass("c", [&](PassBuilder& b) {
      b.use(y, Use::TransferSrc);
      b.use(host, Use::TransferDst);
    });
  }
};

}  // namespace

TEST(FrameGraph, ToyGraphOfThreePassesGivesTheExpectedBarriers) {
  Toy t;
  const CompiledGraph c = compile(t.g);
  ASSERT_EQ(c.passes.size(), 3u);
  EXPECT_TRUE(c.culled.empty());
  // a: x from UNDEFINED to GENERAL. Steady state: it waits for last frame's read of x in b.
  auto a = barriersOf(passNamed(t.g, c, "a"), t.x.id);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].barrier.masks.oldLayout, VK_IMAGE_LAYOUT_UNDEFINED);
  EXPECT_EQ(a[0].barrier.masks.newLayout, VK_IMAGE_LAYOUT_GENERAL);
  EXPECT_EQ(a[0].barrier.masks.srcStage, kCompute);
  EXPECT_EQ(a[0].barrier.masks.srcAccess, 0u);
  EXPECT_EQ(a[0].barrier.masks.dstAccess, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  // b: x's write made visible to sampling, with the layout change; y like x in a.
  auto bx = barriersOf(passNamed(t.g, c, "b"), t.x.id);
  ASSERT_EQ(bx.size(), 1u);
  EXPECT_EQ(bx[0].barrier.masks.srcAccess, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  EXPECT_EQ(bx[0].barrier.masks.dstAccess, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  EXPECT_EQ(bx[0].barrier.masks.newLayout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  auto by = barriersOf(passNamed(t.g, c, "b"), t.y.id);
  ASSERT_EQ(by.size(), 1u);
  EXPECT_EQ(by[0].barrier.masks.srcStage, kTransfer);  // last frame's copy out of y
  // c: y to TRANSFER_SRC after the write; the fresh host buffer needs nothing.
  auto cy = barriersOf(passNamed(t.g, c, "c"), t.y.id);
  ASSERT_EQ(cy.size(), 1u);
  EXPECT_EQ(cy[0].barrier.masks.srcStage, kCompute);
  EXPECT_EQ(cy[0].barrier.masks.dstAccess, VK_ACCESS_2_TRANSFER_READ_BIT);
  EXPECT_EQ(cy[0].barrier.masks.newLayout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  EXPECT_TRUE(barriersOf(passNamed(t.g, c, "c"), t.host.id).empty());
  // After the frame the host buffer is made visible to the host.
  ASSERT_EQ(c.epilogue.size(), 1u);
  EXPECT_EQ(c.epilogue[0].resource, t.host.id);
  EXPECT_EQ(c.epilogue[0].barrier.masks.srcAccess, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  EXPECT_EQ(c.epilogue[0].barrier.masks.dstStage, VK_PIPELINE_STAGE_2_HOST_BIT);
  // Usage comes from the uses.
  EXPECT_EQ(c.usage[t.x.id], VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT);
  EXPECT_EQ(c.usage[t.y.id], VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  // Compiling is a pure function of the declarations.
  const CompiledGraph again = compile(t.g);
  for (size_t i = 0; i < c.passes.size(); ++i) {
    ASSERT_EQ(again.passes[i].barriers.size(), c.passes[i].barriers.size());
    for (size_t j = 0; j < c.passes[i].barriers.size(); ++j)
      EXPECT_EQ(again.passes[i].barriers[j].barrier.masks, c.passes[i].barriers[j].barrier.masks);
  }
}

TEST(FrameGraph, APassWhoseOutputNobodyReadsIsCulled) {
  Toy t;
  ImageRef z, w;
  t.g.addPass("unread", [&](PassBuilder& b) {
    b.sampled(0, t.x);
    z = b.createImage(image("z"));
    b.storage(1, z, Use::StorageWriteCompute);
  });
  // A chain nobody reads is culled whole: the pass feeding the unread one too.
  t.g.addPass("feeds_dead", [&](PassBuilder& b) {
    w = b.createImage(image("w"));
    b.storage(0, w, Use::StorageWriteCompute);
  });
  t.g.addPass("dead_end", [&](PassBuilder& b) {
    b.sampled(0, w);
    b.storage(1, z, Use::StorageWriteCompute);
  });
  const CompiledGraph c = compile(t.g);
  std::vector<std::string> culled;
  for (uint32_t p : c.culled) culled.push_back(t.g.passes()[p].name);
  EXPECT_EQ(culled, (std::vector<std::string>{"unread", "feeds_dead", "dead_end"}));
  EXPECT_FALSE(c.lifetimes[z.id].used());
  EXPECT_EQ(c.placements[z.id].arena, kAll);  // no memory for it
  // Marking z an output (read after the frame) keeps its last producer and what feeds it;
  // "unread" stays culled: "dead_end" overwrites all of z after it.
  t.g.output(z);
  const CompiledGraph kept = compile(t.g);
  ASSERT_EQ(kept.culled.size(), 1u);
  EXPECT_EQ(t.g.passes()[kept.culled[0]].name, "unread");
  EXPECT_EQ(kept.lifetimes[z.id].last, kept.passes.size());
}

TEST(FrameGraph, AliasedResourcesNeverHaveOverlappingLifetimes) {
  // x and z never live at the same time: they share memory, and z's first use waits for
  // x's last through a global memory barrier.
  FrameGraph g;
  ImageRef x, y, z;
  g.addPass("a", [&](PassBuilder& b) {
    x = b.createImage(image("x"));
    b.storage(0, x, Use::StorageWriteCompute);
  });
  g.addPass("b", [&](PassBuilder& b) {
    b.sampled(0, x);
    y = b.createImage(image("y"));
    b.storage(1, y, Use::StorageWriteCompute);
  });
  g.addPass("c", [&](PassBuilder& b) {
    b.sampled(0, y);
    z = b.createImage(image("z"));
    b.storage(1, z, Use::StorageWriteCompute);
  });
  g.output(z);
  const CompiledGraph c = compile(g);
  ASSERT_TRUE(c.overlapsInMemory(x.id, z.id));
  EXPECT_FALSE(c.overlapsInMemory(x.id, y.id));
  EXPECT_EQ(c.aliasedBytes, c.transientBytes / 3 * 2);
  const auto handover = barriersOf(passNamed(g, c, "c"), kAll);
  ASSERT_EQ(handover.size(), 1u);
  EXPECT_EQ(handover[0].barrier.masks.srcStage, kCompute);  // x's sampling in b
  // Every real frame: memory overlap implies disjoint lifetimes, placements inside arenas.
  SceneFeatures f;
  f.opaqueDraws = 10, f.blendDraws = 2, f.maskDraws = 1, f.lights = f.localLights = 64;
  f.minRoughness = 0.05f;
  for (bool readback : {false, true})
    for (uint32_t view : {0u, 1u, 7u, 11u})
      for (SsaoResolution res : {SsaoResolution::Full, SsaoResolution::Half}) {
        Settings s;
        s.width = 321, s.height = 179;
        s.view = View(view);
        s.ssao.resolution = res;
        s.aovs = readback ? AovSet::all() : AovSet::of({Aov::Beauty});
        const PureFrame pf = describeFrame(f, s, test::lavapipeLimits(), readback);
        const CompiledGraph& cg = pf.compiled;
        SCOPED_TRACE("view " + std::to_string(view) + (readback ? " readback" : ""));
        const auto& res2 = pf.graph.resources();
        for (uint32_t a = 0; a < res2.size(); ++a) {
          if (cg.placements[a].arena == kAll) continue;
          EXPECT_LE(cg.placements[a].offset + cg.placements[a].size,
                    cg.arenas[cg.placements[a].arena].size);
          for (uint32_t b = a + 1; b < res2.size(); ++b) {
            if (!cg.overlapsInMemory(a, b)) continue;
            const Span& sa = cg.lifetimes[a];
            const Span& sb = cg.lifetimes[b];
            EXPECT_TRUE(sa.last < sb.first || sb.last < sa.first)
                << res2[a].name() << " and " << res2[b].name() << " share memory while alive";
          }
        }
        EXPECT_LE(cg.aliasedBytes, cg.transientBytes);
      }
}

TEST(FrameGraph, AHistoryResourceKeepsItsContentAndStateAcrossTwoFrames) {
  // Frame 1 writes the history; frame 2 starts from frame 1's final state: its first read
  // transitions from GENERAL (content kept), not from UNDEFINED (content discarded).
  vk::SyncState state(1, 1);
  CompiledGraph frames[2];
  for (int frame = 0; frame < 2; ++frame) {
    FrameGraph g;
    const ImageRef h = g.persistentImage(image("history"), state);
    g.addPass("read_history", [&](PassBuilder& b) {
      if (frame > 0) b.sampled(0, h);
      const ImageRef out = b.createImage(image("out"));
      b.storage(1, out, Use::StorageWriteCompute);
      g.output(out);
    });
    g.addPass("write_history", [&](PassBuilder& b) { b.storage(0, h, Use::StorageWriteCompute); });
    frames[frame] = compile(g);
    const CompiledGraph& c = frames[frame];
    // Nobody reads the history this frame, yet its writer stays: the next frame does.
    EXPECT_TRUE(c.alive(1)) << "frame " << frame;
    EXPECT_EQ(c.placements[h.id].arena, kAll);  // never aliased
    if (frame == 1) {
      auto b = barriersOf(passNamed(g, c, "read_history"), h.id);
      ASSERT_EQ(b.size(), 1u);
      EXPECT_EQ(b[0].barrier.masks.oldLayout, VK_IMAGE_LAYOUT_GENERAL);
      EXPECT_EQ(b[0].barrier.masks.srcAccess, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    }
    state = c.finalStates[h.id];
  }
  EXPECT_EQ(state.at(0, 0).layout, VK_IMAGE_LAYOUT_GENERAL);
}

TEST(FrameGraph, AMipChainWriteThenReadGetsPerMipBarriers) {
  FrameGraph g;
  const ImageRef depth =
      g.importImage({"depth", VK_FORMAT_D32_SFLOAT, 64, 64}, vk::SyncState(1, 1));
  const DepthPyramidPass::Outputs pyr = DepthPyramidPass::add(g, depth, 64, 64, 5);
  g.addPass("reader", [&](PassBuilder& b) {
    b.sampled(0, pyr.closest);  // every mip
    const ImageRef out = b.createImage(image("out"));
    b.storage(1, out, Use::StorageWriteCompute);
    g.output(out);
  });
  const CompiledGraph c = compile(g);
  for (uint32_t l = 1; l < 5; ++l) {
    const auto b =
        barriersOf(passNamed(g, c, "depth_pyramid/mip" + std::to_string(l)), pyr.closest.id);
    ASSERT_EQ(b.size(), 2u) << "mip " << l;
    // mip l-1: written by the pass before, now sampled; mip l: about to be written.
    EXPECT_EQ(b[0].barrier.baseMip, l - 1);
    EXPECT_EQ(b[0].barrier.mipCount, 1u);
    EXPECT_EQ(b[0].barrier.masks.oldLayout, VK_IMAGE_LAYOUT_GENERAL);
    EXPECT_EQ(b[0].barrier.masks.newLayout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    EXPECT_EQ(b[1].barrier.baseMip, l);
    EXPECT_EQ(b[1].barrier.mipCount, 1u);
    EXPECT_EQ(b[1].barrier.masks.newLayout, VK_IMAGE_LAYOUT_GENERAL);
  }
  // The reader of the whole chain waits only for the last mip, the one no level read.
  const auto r = barriersOf(passNamed(g, c, "reader"), pyr.closest.id);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].barrier.baseMip, 4u);
  EXPECT_EQ(r[0].barrier.mipCount, 1u);
}

TEST(FrameGraph, BuffersGetBufferBarriers) {
  FrameGraph g;
  BufferRef list;
  g.addPass("fill", [&](PassBuilder& b) {
    list = b.createBuffer({"list", 4096});
    b.storage(0, list, Use::StorageBufferWriteCompute);
  });
  g.addPass("read", [&](PassBuilder& b) {
    b.uniform(0, list);
    const ImageRef out = b.createImage(image("out"));
    b.storage(1, out, Use::StorageWriteCompute);
    g.output(out);
  });
  const CompiledGraph c = compile(g);
  const auto b = barriersOf(passNamed(g, c, "read"), list.id);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].barrier.masks.srcAccess, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  EXPECT_EQ(b[0].barrier.masks.dstAccess, VK_ACCESS_2_UNIFORM_READ_BIT);
  EXPECT_EQ(b[0].barrier.masks.oldLayout, VK_IMAGE_LAYOUT_UNDEFINED);  // buffers: no layouts
  EXPECT_EQ(b[0].barrier.masks.newLayout, VK_IMAGE_LAYOUT_UNDEFINED);
  EXPECT_EQ(c.usage[list.id],
            VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
}

TEST(FrameGraph, OneDeclarationGivesTheLayoutAndRasterPassesUseGraphicsStages) {
  FrameGraph g;
  const BufferRef camera = g.importBuffer({"camera", 256}, vk::SyncState::forBuffer());
  const ImageRef tex = g.importImage(image("tex"), vk::SyncState(1, 1));
  g.addPass("compute", [&](PassBuilder& b) {
    b.uniform(0, camera);
    b.sampled(3, tex);
    b.sideEffect();
  });
  g.addPass("raster", [&](PassBuilder& b) {
    b.uniform(0, camera);
    b.sampled(1, tex);
    const ImageRef target = b.createImage(image("target"));
    b.color(target, LoadOp::Clear);
    g.output(target);
  });
  const vk::SetLayout compute = g.passes()[0].setLayout();
  ASSERT_EQ(compute.size(), 2u);
  EXPECT_EQ(compute[0].type, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER);
  EXPECT_EQ(compute[1].binding, 3u);
  EXPECT_EQ(compute[1].type, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE);
  EXPECT_EQ(compute[1].stages, VkShaderStageFlags(VK_SHADER_STAGE_COMPUTE_BIT));
  const Pass& raster = g.passes()[1];
  EXPECT_TRUE(raster.graphics);
  EXPECT_EQ(raster.setLayout()[1].stages,
            VkShaderStageFlags(VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT));
  EXPECT_EQ(raster.accesses[1].use, Use::SampledFragment);  // declared before the attachment
}

TEST(FrameGraph, WrongDeclarationsAreErrorsThatNameThePass) {
  {
    FrameGraph g;
    ImageRef x;
    g.addPass("reads_garbage", [&](PassBuilder& b) {
      x = b.createImage(image("x"));
      b.sampled(0, x);
      b.sideEffect();
    });
    try {
      compile(g);
      FAIL();
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("'reads_garbage' reads 'x' before any pass writes it"),
                std::string::npos)
          << e.what();
    }
  }
  {
    FrameGraph g;
    ImageRef x;
    g.addPass("w", [&](PassBuilder& b) {
      x = b.createImage(image("x"));
      b.storage(0, x, Use::StorageWriteCompute);
    });
    g.addPass("two_layouts", [&](PassBuilder& b) {
      b.sampled(0, x);
      b.use(x, Use::TransferSrc);
      b.sideEffect();
    });
    EXPECT_THROW(compile(g), Error);
  }
  FrameGraph g;
  const ImageRef t = g.importImage(image("t"), vk::SyncState(1, 1));
  EXPECT_THROW(g.addPass("twice",
                         [&](PassBuilder& b) {
                           b.sampled(0, t);
                           b.sampled(0, t);
                         }),
               Error);
  EXPECT_THROW(
      g.addPass("buffer_use_on_image", [&](PassBuilder& b) { b.use(t, Use::UniformCompute); }),
      Error);
}
