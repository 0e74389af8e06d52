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
SceneFeatures courtyardLike() {
  SceneFeatures f;
  f.opaqueDraws = 10;
  f.lights = f.localLights = 8;
  f.minRoughness = 0.1f;  // glossy enough for reflections
  return f;
}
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
