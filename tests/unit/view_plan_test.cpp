// Debug views in the plan: a view replaces the tonemap, adds only the image it needs (the
// emissive copy), and a view no planned pass can produce is an error that says why.
#include <gtest/gtest.h>

#include "frame/frame_builder.h"
#include "gloam/error.hpp"
#include "gloam/frame_plan.hpp"
#include "test_limits.h"

using namespace gloam;
using gloam::test::lavapipeLimits;

namespace {
SceneFeatures courtyardLike() { return gloam::test::glossyFeatures(); }
Settings small(View view, LightingMode mode = LightingMode::Tiled) {
  Settings s;
  s.width = 160;
  s.height = 90;
  s.view = view;
  s.mode = mode;
  return s;
}
}  // namespace

TEST(ViewPlan, NamesRoundTrip) {
  for (uint32_t i = 0; i < uint32_t(View::Count); ++i)
    EXPECT_EQ(parseView(toString(View(i))), View(i));
  EXPECT_EQ(parseView("reflection_weight"), View::ReflectionWeight);
  EXPECT_EQ(parseView("shadow_map"), View::ShadowMap);
  EXPECT_EQ(parseView("shadow-map"), View::ShadowMap);  // the spelling issue 18 uses
  EXPECT_EQ(parseView("cascades"), View::Cascades);
  EXPECT_FALSE(parseView("bogus").has_value());
  EXPECT_EQ(sourceAov(View::ReflectionWeight), Aov::Reflection);
  EXPECT_EQ(sourceAov(View::Emissive), Aov::Emissive);
}

TEST(ViewPlan, BeautyTonemapsAndAViewReplacesIt) {
  const FramePlan beauty = planFrame(courtyardLike(), small(View::Beauty), lavapipeLimits());
  EXPECT_EQ(beauty.passes.back(), PassId::Tonemap);
  EXPECT_FALSE(beauty.has(PassId::View));
  for (uint32_t i = 1; i < uint32_t(View::Count); ++i) {
    if (View(i) == View::History) continue;  // needs temporal reuse: temporal_plan_test.cpp
    if (View(i) == View::Cascades || View(i) == View::ShadowMap) continue;  // shadows: below
    if (View(i) == View::DepthBack) continue;  // needs depth layers 2: depth_layers_plan_test
    if (View(i) == View::FallbackWeight) continue;  // needs an SSR fallback: below
    const PureFrame f = describeFrame(courtyardLike(), small(View(i)), lavapipeLimits());
    const FramePlan& p = f.plan;
    SCOPED_TRACE(std::string(toString(View(i))));
    EXPECT_EQ(p.passes.back(), PassId::View);
    EXPECT_FALSE(p.has(PassId::Tonemap));
    // Everything else in the frame is the beauty's, but the emissive view's copy of the HDR
    // target after the G-buffer pass: the only view that needs an image of its own.
    std::vector<PassId> rest;
    for (PassId q : p.passes)
      if (q != PassId::View && q != PassId::EmissiveCopy) rest.push_back(q);
    EXPECT_EQ(rest, std::vector<PassId>(beauty.passes.begin(), beauty.passes.end() - 1));
    EXPECT_EQ(p.has(PassId::EmissiveCopy), View(i) == View::Emissive);
    const graph::Resource* copy = f.image("frame.emissive");
    EXPECT_EQ(copy != nullptr, View(i) == View::Emissive);
    if (copy) {
      EXPECT_EQ(graph::estimateNeeds(*copy, 0).size, 160u * 90 * 8);
    }
  }
}

TEST(ViewPlan, AViewWithoutItsProducerIsAnErrorThatSaysWhy) {
  try {
    planFrame(courtyardLike(), small(View::Normal, LightingMode::Forward), lavapipeLimits());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "view 'normal' cannot be shown: the forward mode writes no G-buffer");
  }
  Settings noAo = small(View::AoRaw);
  noAo.ssao.enabled = false;
  EXPECT_THROW(planFrame(courtyardLike(), noAo, lavapipeLimits()), Error);
  Settings noSsr = small(View::ReflectionWeight);
  noSsr.ssr.enabled = false;
  EXPECT_THROW(planFrame(courtyardLike(), noSsr, lavapipeLimits()), Error);
  EXPECT_THROW(
      planFrame(courtyardLike(), small(View::Lights, LightingMode::Deferred), lavapipeLimits()),
      Error);
  Settings bad = small(View::Beauty);
  bad.view = View(99);
  EXPECT_THROW(validate(bad, 16384), Error);
}

// The fallback-weight view needs an SSR fallback, and says so; with one it replaces the
// tonemap and keeps the trace's hits image, which it reads.
TEST(ViewPlan, FallbackWeightNeedsAFallback) {
  try {
    planFrame(courtyardLike(), small(View::FallbackWeight), lavapipeLimits());
    FAIL() << "no fallback: the view cannot be shown";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--ssr-fallback"), std::string::npos) << e.what();
  }
  Settings s = small(View::FallbackWeight);
  s.ssr.fallback = SsrFallback::Sky;
  const PureFrame f = describeFrame(courtyardLike(), s, lavapipeLimits());
  EXPECT_EQ(f.plan.passes.back(), PassId::View);
  EXPECT_NE(f.image("frame.reflection_hits"), nullptr);
}

// The shadow views need shadow maps (and the cascades view a directional light's cascades);
// with them they add no pass and no image of their own beside the view.
TEST(ViewPlan, ShadowViewsNeedTheirMaps) {
  SceneFeatures f = courtyardLike();
  f.lights = 9;
  f.directionalLights = 1;
  auto message = [&](const SceneFeatures& features, View v, bool shadows) {
    Settings s = small(v);
    s.shadows.enabled = shadows;
    try {
      planFrame(features, s, lavapipeLimits());
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(f, View::Cascades, false),
            "view 'cascades' cannot be shown: no cascaded shadow map (shadows off: --shadows, "
            "no directional light, or no surface to receive it)");
  EXPECT_EQ(message(f, View::ShadowMap, false),
            "view 'shadow_map' cannot be shown: no shadow maps (shadows off: --shadows, or no "
            "light casts onto a surface)");
  SceneFeatures noSun = courtyardLike();  // local lights only: maps, but no cascades
  EXPECT_NE(message(noSun, View::Cascades, true), "");
  EXPECT_EQ(message(noSun, View::ShadowMap, true), "");
  Settings forward = small(View::Cascades, LightingMode::Forward);
  forward.shadows.enabled = true;
  EXPECT_THROW(planFrame(f, forward, lavapipeLimits()), Error);

  Settings beautySettings = small(View::Beauty);
  beautySettings.shadows.enabled = true;
  const FramePlan beauty = planFrame(f, beautySettings, lavapipeLimits());
  for (View v : {View::Cascades, View::ShadowMap}) {
    SCOPED_TRACE(std::string(toString(v)));
    Settings s = beautySettings;
    s.view = v;
    const PureFrame pf = describeFrame(f, s, lavapipeLimits());
    EXPECT_EQ(pf.plan.passes.back(), PassId::View);
    std::vector<PassId> rest(pf.plan.passes.begin(), pf.plan.passes.end() - 1);
    EXPECT_EQ(rest, std::vector<PassId>(beauty.passes.begin(), beauty.passes.end() - 1));
    EXPECT_NE(pf.image("frame.shadow_atlas"), nullptr);
  }
}
