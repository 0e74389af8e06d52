// The guard band's plan (Settings::guardBand): planned only where SSAO or SSR reads past the
// view and temporal reuse is off, with a note either way; the frame's images take the
// enlarged extent, the display image and the read-back regions the view's.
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
SceneFeatures features() {
  SceneFeatures f;
  f.opaqueDraws = 10;
  f.lights = 4;
  f.localLights = 4;
  f.minRoughness = 0.1f;  // smooth enough for SSR
  return f;
}
Settings banded(uint32_t band) {
  Settings s;
  s.width = 160;
  s.height = 90;
  s.guardBand = band;
  return s;
}
}  // namespace

TEST(GuardBandPlan, PlannedForSsaoAndSsrWithTheEnlargedExtent) {
  const FramePlan p = planFrame(features(), banded(16), lavapipeLimits());
  EXPECT_EQ(p.guardBand, 16u);
  EXPECT_EQ(p.width(banded(16)), 192u);
  EXPECT_EQ(p.height(banded(16)), 122u);
  EXPECT_TRUE(hasNote(p, "guard band: 16 px")) << "a note says what it planned";
  const PureFrame f = describeFrame(features(), banded(16), lavapipeLimits());
  for (const char* name : {"frame.depth", "frame.gbuffer1", "frame.hdr", "frame.ao"}) {
    const graph::Resource* r = f.image(name);
    ASSERT_NE(r, nullptr) << name;
    EXPECT_EQ(r->image.width, 192u) << name;
    EXPECT_EQ(r->image.height, 122u) << name;
  }
  // The display image is cropped to the view; the read-back copies the view's centre.
  const graph::Resource* ldr = f.image("frame.ldr_view");
  ASSERT_NE(ldr, nullptr);
  EXPECT_EQ(ldr->image.width, 160u);
  EXPECT_EQ(ldr->image.height, 90u);
  const ReadbackLayout l = readbackLayout(f.graph, f.plan, f.outputs, banded(16));
  const ReadbackItem* hdr = l.find(f.outputs.hdr);
  ASSERT_NE(hdr, nullptr);
  EXPECT_EQ(hdr->x, 16u);
  EXPECT_EQ(hdr->y, 16u);
  EXPECT_EQ(hdr->width, 160u);
  EXPECT_EQ(hdr->height, 90u);
  EXPECT_EQ(hdr->bytes, 160u * 90u * 8u);
  // The same frame without a band holds fewer bytes (what Stats::guardBandBytes reports).
  const PureFrame none = describeFrame(features(), banded(0), lavapipeLimits());
  EXPECT_GT(f.compiled.transientBytes, none.compiled.transientBytes);
  EXPECT_EQ(none.image("frame.ldr_view"), nullptr);
}

TEST(GuardBandPlan, ZeroIsTheDefaultFrame) {
  const FramePlan a = planFrame(features(), banded(0), lavapipeLimits());
  Settings d;
  d.width = 160;
  d.height = 90;
  const FramePlan b = planFrame(features(), d, lavapipeLimits());
  EXPECT_EQ(a.guardBand, 0u);
  EXPECT_EQ(a.passes, b.passes);
  EXPECT_EQ(a.notes, b.notes);
  EXPECT_EQ(a.pyramidLevels, b.pyramidLevels);
  EXPECT_EQ(a.tileBufferBytes, b.tileBufferBytes);
}

TEST(GuardBandPlan, DroppedWithANoteWhereNothingReadsIt) {
  Settings s = banded(16);
  s.ssao.enabled = false;
  s.ssr.enabled = false;
  FramePlan p = planFrame(features(), s, lavapipeLimits());
  EXPECT_EQ(p.guardBand, 0u);
  EXPECT_TRUE(hasNote(p, "guard band dropped: neither SSAO nor SSR"));
  // SSR alone keeps it.
  s.ssr.enabled = true;
  EXPECT_EQ(planFrame(features(), s, lavapipeLimits()).guardBand, 16u);
  // Temporal reuse keeps it: the history covers the enlarged image.
  s = banded(16);
  s.temporal.ao = true;
  p = planFrame(features(), s, lavapipeLimits());
  EXPECT_EQ(p.guardBand, 16u);
  EXPECT_TRUE(p.has(PassId::AoTemporal));
  // The forward mode has neither pass.
  s = banded(16);
  s.mode = LightingMode::Forward;
  p = planFrame(features(), s, lavapipeLimits());
  EXPECT_EQ(p.guardBand, 0u);
  EXPECT_TRUE(hasNote(p, "guard band dropped: the forward mode"));
}

TEST(GuardBandPlan, HalfResolutionSsaoRoundsTheBandUpToEven) {
  Settings s = banded(7);
  s.ssao.resolution = SsaoResolution::Half;
  const FramePlan p = planFrame(features(), s, lavapipeLimits());
  EXPECT_EQ(p.guardBand, 8u);
  EXPECT_TRUE(hasNote(p, "rounded up to even"));
  s.aovs = AovSet::of({Aov::AoRaw});
  const PureFrame g = describeFrame(features(), s, lavapipeLimits());
  const ReadbackLayout layout = readbackLayout(g.graph, g.plan, g.outputs, s);
  const ReadbackItem* raw = layout.find(g.outputs.aoRaw);
  ASSERT_NE(raw, nullptr);
  EXPECT_EQ(raw->x, 4u);  // M / 2 of the half-size image
  EXPECT_EQ(raw->width, 80u);
  EXPECT_EQ(raw->height, 45u);
}

TEST(GuardBandPlan, ABandOverTheDeviceLimitIsAnError) {
  for (uint32_t band : {8113u, 20000u, 0x80000000u, 0xFFFFFFFFu}) {
    try {
      planFrame(features(), banded(band), lavapipeLimits());
      ADD_FAILURE() << "band " << band << " must not plan";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("guard band"), std::string::npos) << e.what();
    }
  }
  // The largest that fits: 160 + 2 x 8112 = 16384 (no local lights: tile lists of that size
  // would exceed the storage-buffer range, a different error).
  SceneFeatures f = features();
  f.lights = f.localLights = 0;
  EXPECT_EQ(planFrame(f, banded(8112), lavapipeLimits()).guardBand, 8112u);
}
