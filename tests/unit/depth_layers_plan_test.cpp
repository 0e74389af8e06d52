// The second depth layer in the plan (Settings::depthLayers): planned only with 2 layers and
// a reader (full-resolution SSAO or SSR), between the G-buffer and the depth pyramid, with its
// bytes in the notes; otherwise a note says why not. Bad values are errors that say so.
#include <gtest/gtest.h>

#include <algorithm>

#include "frame/frame_builder.h"
#include "gloam/error.hpp"
#include "gloam/frame_plan.hpp"
#include "test_limits.h"

using namespace gloam;
using gloam::test::hasNote;
using gloam::test::lavapipeLimits;

namespace {
SceneFeatures glossy() { return gloam::test::glossyFeatures(); }
Settings small(uint32_t layers) {
  Settings s;
  s.width = 160;
  s.height = 90;
  s.depthLayers = layers;
  return s;
}
std::string error(const Settings& s, const SceneFeatures& f = glossy()) {
  try {
    planFrame(f, s, lavapipeLimits());
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}
}  // namespace

TEST(DepthLayersPlan, OneLayerPlansNoSecondLayer) {
  const PureFrame f = describeFrame(glossy(), small(1), lavapipeLimits());
  EXPECT_FALSE(f.plan.has(PassId::DepthBack));
  EXPECT_EQ(f.image("frame.depth_back"), nullptr);
  EXPECT_FALSE(hasNote(f.plan, "depth layers"));
}

TEST(DepthLayersPlan, TwoLayersPlanTheBackFacePassAfterTheGBuffer) {
  const PureFrame f = describeFrame(glossy(), small(2), lavapipeLimits());
  ASSERT_TRUE(f.plan.has(PassId::DepthBack));
  const auto at = [&](PassId id) {
    return std::find(f.plan.passes.begin(), f.plan.passes.end(), id) - f.plan.passes.begin();
  };
  EXPECT_LT(at(PassId::GBuffer), at(PassId::DepthBack));
  EXPECT_LT(at(PassId::DepthBack), at(PassId::DepthPyramid));
  EXPECT_EQ(toString(PassId::DepthBack), "depth_back");
  const graph::Resource* back = f.image("frame.depth_back");
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(back->image.format, VK_FORMAT_D32_SFLOAT);
  EXPECT_EQ(graph::estimateNeeds(*back, 0).size, 160u * 90 * 4);
  EXPECT_TRUE(hasNote(f.plan, "depth layers 2: nearest back faces")) << f.plan.notes.front();
  EXPECT_TRUE(hasNote(f.plan, "(57600 bytes) for SSAO and SSR"));
  // Both readers bind it; the graph keeps the pass.
  bool ran = false;
  for (const graph::Pass& p : f.graph.passes()) ran |= p.name == "depth_back";
  EXPECT_TRUE(ran);
}

TEST(DepthLayersPlan, WithoutAReaderTheLayerIsANote) {
  Settings s = small(2);
  s.ssao.enabled = false;
  s.ssr.enabled = false;
  FramePlan p = planFrame(glossy(), s, lavapipeLimits());
  EXPECT_FALSE(p.has(PassId::DepthBack));
  EXPECT_TRUE(hasNote(p, "depth layers 2: no second layer (SSAO off, no SSR)"));
  // Half-resolution SSAO marches the pyramid, not the layer: only SSR would read it.
  s.ssao.enabled = true;
  s.ssao.resolution = SsaoResolution::Half;
  p = planFrame(glossy(), s, lavapipeLimits());
  EXPECT_FALSE(p.has(PassId::DepthBack));
  EXPECT_TRUE(hasNote(p, "SSAO at half resolution does not read it"));
  s.ssr.enabled = true;
  p = planFrame(glossy(), s, lavapipeLimits());
  EXPECT_TRUE(p.has(PassId::DepthBack));
  EXPECT_TRUE(hasNote(p, "for SSR (half-resolution SSAO keeps the constant range)"));
  // SSAO alone.
  Settings aoOnly = small(2);
  SceneFeatures rough = glossy();
  rough.minRoughness = 1.0f;
  p = planFrame(rough, aoOnly, lavapipeLimits());
  EXPECT_TRUE(p.has(PassId::DepthBack));
  EXPECT_TRUE(hasNote(p, "for SSAO"));
  Settings forward = small(2);
  forward.mode = LightingMode::Forward;
  p = planFrame(glossy(), forward, lavapipeLimits());
  EXPECT_FALSE(p.has(PassId::DepthBack));
  EXPECT_TRUE(hasNote(p, "depth layers 2: not in the forward mode"));
}

TEST(DepthLayersPlan, BadValuesAndTheViewWithoutTheLayerAreErrorsThatSayWhy) {
  EXPECT_EQ(error(small(3)),
            "depth layers 3 is not supported (1: the G-buffer's depth, 2: also the nearest back "
            "faces)");
  EXPECT_NE(error(small(0)), "");
  Settings view = small(1);
  view.view = View::DepthBack;
  EXPECT_EQ(error(view),
            "view 'depth_back' cannot be shown: no second depth layer (--depth-layers 2, with "
            "full-resolution SSAO or SSR)");
  view.depthLayers = 2;
  EXPECT_EQ(error(view), "");
  EXPECT_EQ(parseView("depth_back"), View::DepthBack);
}
