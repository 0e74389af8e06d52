// Temporal reuse is planned only when asked for and only for effects the frame runs; the
// velocity target only when a draw moves (Auto), when asked, or for the velocity AOV by name;
// the history images are the frame's only persistent resources; bad knobs are errors.
#include <gtest/gtest.h>

#include "frame/frame_builder.h"
#include "gloam/error.hpp"
#include "gloam/frame_plan.hpp"
#include "test_limits.h"

using namespace gloam;
using gloam::test::lavapipeLimits;
using P = PassId;

namespace {
SceneFeatures reflective() {
  SceneFeatures f;
  f.opaqueDraws = 10;
  f.lights = f.localLights = 4;
  f.minRoughness = 0.1f;
  return f;
}
Settings small() {
  Settings s;
  s.width = 320, s.height = 180;
  return s;
}
}  // namespace

TEST(TemporalPlan, OffByDefaultAndOnlyForTheEffectsThatRun) {
  const SceneFeatures f = reflective();
  Settings s = small();
  FramePlan p = planFrame(f, s, lavapipeLimits());
  for (P id : {P::AoTemporal, P::SsrTemporal, P::History}) EXPECT_FALSE(p.has(id));
  EXPECT_FALSE(p.velocityTarget);
  s.temporal.ao = s.temporal.ssr = true;
  p = planFrame(f, s, lavapipeLimits());
  EXPECT_EQ(p.passes, (std::vector<P>{P::GBuffer, P::DepthPyramid, P::LightCulling, P::Ssao,
                                      P::SsaoBlur, P::AoTemporal, P::Shading, P::Reflections,
                                      P::SsrTemporal, P::Composite, P::History, P::Tonemap}));
  EXPECT_FALSE(p.velocityTarget) << "a static scene rebuilds motion from depth (Auto)";
  // SSAO off: no AO history; no reflective surface: no SSR history; neither: no history pass.
  Settings noAo = s;
  noAo.ssao.enabled = false;
  EXPECT_FALSE(planFrame(f, noAo, lavapipeLimits()).has(P::AoTemporal));
  SceneFeatures rough = f;
  rough.minRoughness = 1.0f;
  EXPECT_FALSE(planFrame(rough, s, lavapipeLimits()).has(P::SsrTemporal));
  EXPECT_FALSE(planFrame(rough, noAo, lavapipeLimits()).has(P::History));
}

TEST(TemporalPlan, VelocityTargetWhenDrawsMoveOrWhenAsked) {
  SceneFeatures f = reflective();
  Settings s = small();
  s.temporal.ao = true;
  EXPECT_FALSE(planFrame(f, s, lavapipeLimits()).velocityTarget);
  f.moving = true;
  EXPECT_TRUE(planFrame(f, s, lavapipeLimits()).velocityTarget);
  s.temporal.velocity = VelocitySource::Depth;
  EXPECT_FALSE(planFrame(f, s, lavapipeLimits()).velocityTarget);
  f.moving = false;
  s.temporal.velocity = VelocitySource::Target;
  EXPECT_TRUE(planFrame(f, s, lavapipeLimits()).velocityTarget);
  // The AOV by name plans it without temporal; "all" does not add a fifth attachment.
  Settings aov = small();
  aov.aovs = AovSet::of({Aov::Beauty, Aov::Velocity});
  EXPECT_TRUE(planFrame(f, aov, lavapipeLimits()).velocityTarget);
  aov.aovs = AovSet::all();
  const FramePlan all = planFrame(f, aov, lavapipeLimits());
  EXPECT_FALSE(all.velocityTarget);
  EXPECT_FALSE(all.aovs.has(Aov::Velocity));
  EXPECT_FALSE(all.aovs.has(Aov::History));
  // Asked for by name without temporal: an error naming why.
  aov.aovs = AovSet::of({Aov::Beauty, Aov::History});
  EXPECT_THROW(planFrame(f, aov, lavapipeLimits()), Error);
  // A device with four colour attachments cannot hold the target.
  DeviceLimits four = lavapipeLimits();
  four.maxColorAttachments = 4;
  s.temporal.velocity = VelocitySource::Target;
  EXPECT_THROW(planFrame(f, s, four), Error);
}

TEST(TemporalPlan, HistoryImagesAndTheVelocityTargetInTheGraph) {
  SceneFeatures f = reflective();
  f.moving = true;
  Settings s = small();
  s.temporal.ao = s.temporal.ssr = true;
  const PureFrame frame = describeFrame(f, s, lavapipeLimits());
  for (const char* name : {"history.ao", "history.ssr", "history.ssr_age", "history.depth",
                           "history.normal", "frame.velocity", "frame.ao_temporal",
                           "frame.reflection_temporal"})
    EXPECT_NE(frame.image(name), nullptr) << name;
  // The history's geometry is the frame's own depth and normals, copied: their formats.
  EXPECT_EQ(frame.image("history.depth")->image.format, frame.image("frame.depth")->image.format);
  EXPECT_EQ(frame.image("history.normal")->image.format,
            frame.image("frame.gbuffer1")->image.format);
  EXPECT_EQ(frame.image("frame.velocity")->image.format, VK_FORMAT_R16G16B16A16_SFLOAT);
  // Off: none of them.
  const PureFrame off = describeFrame(f, small(), lavapipeLimits());
  for (const char* name : {"history.ao", "history.depth", "history.normal", "frame.velocity"})
    EXPECT_EQ(off.image(name), nullptr) << name;
}

TEST(TemporalPlan, BadKnobsAreErrors) {
  const SceneFeatures f = reflective();
  for (auto edit : std::vector<void (*)(Settings&)>{
           [](Settings& s) { s.temporal.maxHistory = 0; },
           [](Settings& s) { s.temporal.maxHistory = 257; },
           [](Settings& s) { s.temporal.depthTolerance = 0.0f; },
           [](Settings& s) { s.temporal.depthTolerance = NAN; },
           [](Settings& s) { s.temporal.normalTolerance = 1.5f; },
           [](Settings& s) { s.temporal.shrinkAge = 1000; },
           [](Settings& s) { s.temporal.velocity = VelocitySource(7); }}) {
    Settings s = small();
    s.temporal.ao = true;
    edit(s);
    EXPECT_THROW(planFrame(f, s, lavapipeLimits()), Error);
  }
}
