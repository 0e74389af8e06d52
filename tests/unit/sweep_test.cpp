// The sweep's Pareto front (samples/gloam/pareto.h), its temporal knobs, and the plans of the two
// knobs the atlas added: half-resolution SSAO and the high-precision G-buffer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <functional>

#include "frame/frame_builder.h"
#include "gloam/error.hpp"
#include "gloam/frame_plan.hpp"
#include "pareto.h"
#include "sweep_spec.h"
#include "test_limits.h"

using namespace gloam;
using gloam::cli::ParetoPoint;
using gloam::test::lavapipeLimits;

TEST(Pareto, FrontKeepsOnlyUndominatedPoints) {
  // (cost, error): b dominates d; a, b, c trade off; e ties b on cost with more error.
  const std::vector<ParetoPoint> p = {{1, 10}, {2, 5}, {4, 1}, {3, 6}, {2, 7}};
  const std::vector<bool> front = cli::paretoFront(p);
  EXPECT_EQ(front, (std::vector<bool>{true, true, true, false, false}));
  const std::vector<double> m = cli::frontMargins(p);
  EXPECT_DOUBLE_EQ(m[0], 0.0);
  EXPECT_DOUBLE_EQ(m[1], 0.0);
  EXPECT_DOUBLE_EQ(m[3], 1.0 / 6.0);  // b is 33 % cheaper and 17 % more accurate than d
  EXPECT_DOUBLE_EQ(m[4], 0.0);        // only beaten on error, not on both
}

TEST(Pareto, EqualPointsAreBothOnTheFront) {
  const std::vector<ParetoPoint> p = {{2, 3}, {2, 3}};
  EXPECT_EQ(cli::paretoFront(p), (std::vector<bool>{true, true}));
}

namespace {
SceneFeatures opaque(uint32_t localLights) {
  SceneFeatures f;
  f.opaqueDraws = 3;
  f.lights = localLights;
  f.localLights = localLights;
  f.minRoughness = 1.0f;  // nothing reflects
  return f;
}
}  // namespace

TEST(FramePlan, HalfResolutionSsaoPlansAHalfSizeRawImageAndThePyramid) {
  Settings s;
  s.width = 17;
  s.height = 9;
  s.mode = LightingMode::Deferred;  // no culling, no SSR: the pyramid is for SSAO alone
  EXPECT_FALSE(planFrame(opaque(0), s, lavapipeLimits()).has(PassId::DepthPyramid));
  s.ssao.resolution = SsaoResolution::Half;
  const PureFrame p = describeFrame(opaque(0), s, lavapipeLimits());
  ASSERT_TRUE(p.plan.has(PassId::DepthPyramid));
  EXPECT_EQ(p.image("frame.pyramid_closest")->image.mips, 1u);
  EXPECT_EQ(p.image("frame.ao_raw")->image.width, 9u);  // ceil: the pyramid's mip 0
  EXPECT_EQ(p.image("frame.ao_raw")->image.height, 5u);
  EXPECT_EQ(p.image("frame.ao")->image.width, 17u);
  EXPECT_EQ(p.image("frame.ao")->image.height, 9u);
  s.ssao.blur = false;  // the blur is the upsample
  EXPECT_THROW(planFrame(opaque(0), s, lavapipeLimits()), Error);
}

TEST(FramePlan, HighPrecisionGBufferIsTwentyEightBytesPerPixel) {
  Settings s;
  s.width = 17;
  s.height = 9;
  s.gbuffer = GBufferPrecision::High;
  const PureFrame p = describeFrame(opaque(4), s, lavapipeLimits());
  uint64_t bytes = 0;
  for (const char* name : {"frame.depth", "frame.gbuffer0", "frame.gbuffer1", "frame.gbuffer2"})
    bytes += graph::estimateNeeds(*p.image(name), 0).size;
  EXPECT_EQ(bytes, 28u * 17 * 9);
  EXPECT_EQ(p.image("frame.gbuffer1")->image.format, VK_FORMAT_R32G32_SFLOAT);
  EXPECT_EQ(p.image("frame.gbuffer0")->image.format, VK_FORMAT_R16G16B16A16_UNORM);
}

// The temporal knobs of the sweep (samples/gloam/sweep_spec.cpp, docs/tradeoffs.md): parsed,
// range-checked with messages that name the knob, and a `frames` field for their runs.
namespace {
std::string writeSweep(const std::string& name, const std::string& text) {
  const char* dir = std::getenv("GLOAM_TEST_OUTPUT_DIR");
  const std::string path = std::string(dir ? dir : ".") + "/" + name;
  std::ofstream(path) << text;
  return path;
}
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(SweepSpec, TemporalKnobsSetTheTemporalSettings) {
  cli::RunConfig run;
  EXPECT_FALSE(cli::temporalRun(run));
  cli::applyKnob(run, "temporal.ao", true);
  EXPECT_TRUE(run.settings.temporal.ao);
  EXPECT_TRUE(cli::temporalRun(run));
  cli::applyKnob(run, "temporal.ao", false);
  cli::applyKnob(run, "temporal.ssr", true);
  EXPECT_TRUE(run.settings.temporal.ssr);
  EXPECT_TRUE(cli::temporalRun(run));
  cli::applyKnob(run, "temporal.history", 4);
  EXPECT_EQ(run.settings.temporal.maxHistory, 4u);
  cli::applyKnob(run, "temporal.clamp_ssr", false);
  EXPECT_FALSE(run.settings.temporal.clampSsr);
  std::map<std::string, std::string> values;
  for (const auto& [k, v] : cli::knobValues(run)) values[k] = v;
  EXPECT_EQ(values["temporal.ao"], "false");
  EXPECT_EQ(values["temporal.ssr"], "true");
  EXPECT_EQ(values["temporal.history"], "4");
  EXPECT_EQ(values["temporal.clamp_ssr"], "false");
  for (const char* k : {"temporal.ao", "temporal.ssr", "temporal.history", "temporal.clamp_ssr"})
    EXPECT_NE(std::find(cli::knobNames().begin(), cli::knobNames().end(), k),
              cli::knobNames().end())
        << k;
}

TEST(SweepSpec, CullingKnobSetsTheModeAndNamesTheChoices) {
  cli::RunConfig run;
  cli::applyKnob(run, "culling", "boxes");
  EXPECT_EQ(run.settings.culling, CullingMode::Boxes);
  std::map<std::string, std::string> values;
  for (const auto& [k, v] : cli::knobValues(run)) values[k] = v;
  EXPECT_EQ(values["culling"], "boxes");
  EXPECT_NE(std::find(cli::knobNames().begin(), cli::knobNames().end(), "culling"),
            cli::knobNames().end());
  EXPECT_NE(errorOf([&] { cli::applyKnob(run, "culling", "slices"); }).find("bounds, mask, boxes"),
            std::string::npos);
}

TEST(SweepSpec, BadTemporalKnobValuesNameTheKnob) {
  cli::RunConfig run;
  EXPECT_NE(errorOf([&] {
              cli::applyKnob(run, "temporal.ao", "yes");
            }).find("knob 'temporal.ao' wants true or false"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              cli::applyKnob(run, "temporal.history", 0);
            }).find("knob 'temporal.history' must be 1..256 frames, got 0"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              cli::applyKnob(run, "temporal.history", 257);
            }).find("knob 'temporal.history' must be 1..256 frames, got 257"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              cli::applyKnob(run, "temporal.history", -3);
            }).find("knob 'temporal.history' wants a non-negative integer"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              cli::applyKnob(run, "temporal.clamp_ssr", 1);
            }).find("knob 'temporal.clamp_ssr' wants true or false"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              cli::applyKnob(run, "temporal.blend", 1);
            }).find("unknown knob 'temporal.blend'"),
            std::string::npos);
}

TEST(SweepSpec, FramesDefaultsToEightAndIsRangeChecked) {
  const std::string body =
      R"("scenes": [{"demo": "courtyard"}],
         "groups": [{"name": "ssao", "effect": "ssao",
                     "knobs": {"temporal.ao": [false, true], "temporal.history": [4, 16]}}]})";
  const cli::SweepSpec def = cli::parseSweep(writeSweep("sweep_frames_default.json", "{" + body));
  EXPECT_EQ(def.frames, 8u);
  ASSERT_EQ(def.groups.size(), 1u);
  ASSERT_EQ(def.groups[0].knobs.size(), 2u);
  EXPECT_EQ(def.groups[0].knobs[0].first, "temporal.ao");
  EXPECT_EQ(def.groups[0].knobs[1].second.size(), 2u);
  const cli::SweepSpec five =
      cli::parseSweep(writeSweep("sweep_frames_5.json", R"({"frames": 5, )" + body));
  EXPECT_EQ(five.frames, 5u);
  for (const char* bad : {R"({"frames": 1, )", R"({"frames": "many", )", R"({"frames": 1001, )"}) {
    const std::string msg = errorOf(
        [&] { cli::parseSweep(writeSweep("sweep_frames_bad.json", std::string(bad) + body)); });
    EXPECT_NE(msg.find("'frames' must be an integer in 2..1000"), std::string::npos) << msg;
  }
  const std::string msg = errorOf([&] {
    cli::parseSweep(writeSweep("sweep_history_bad.json",
                               R"({"scenes": [{"demo": "courtyard"}],
            "groups": [{"name": "g", "effect": "ssao", "knobs": {"temporal.history": [8, 0]}}]})"));
  });
  EXPECT_NE(msg.find("group 'g': knob 'temporal.history' must be 1..256 frames, got 0"),
            std::string::npos)
      << msg;
}

TEST(SweepSpec, PathAndFpsAreCheckedWhenParsed) {
  const std::string body =
      R"("scenes": [{"demo": "courtyard"}],
         "groups": [{"name": "ssao", "effect": "ssao", "knobs": {"temporal.ao": [true]}}]})";
  const cli::SweepSpec def = cli::parseSweep(writeSweep("sweep_path_default.json", "{" + body));
  EXPECT_EQ(def.path, "static");
  EXPECT_DOUBLE_EQ(def.fps, 30.0);
  const cli::SweepSpec orbit = cli::parseSweep(
      writeSweep("sweep_path_orbit.json", R"({"path": "orbit", "fps": 60, )" + body));
  EXPECT_EQ(orbit.path, "orbit");
  EXPECT_DOUBLE_EQ(orbit.fps, 60.0);
  // A path file is resolved against the sweep file's folder and read at once.
  writeSweep("sweep_path_keys.json",
             R"({"keys": [{"time": 0, "position": [0, 3, 9], "target": [0, 0, 0]}]})");
  const cli::SweepSpec file = cli::parseSweep(
      writeSweep("sweep_path_file.json", R"({"path": "sweep_path_keys.json", )" + body));
  EXPECT_NE(file.path.find("sweep_path_keys.json"), std::string::npos);
  EXPECT_NE(errorOf([&] {
              cli::parseSweep(writeSweep("sweep_path_missing.json",
                                         R"({"path": "no_such_path.json", )" + body));
            }).find("'path': camera path"),
            std::string::npos);
  for (const char* bad : {R"({"fps": 0, )", R"({"fps": "fast", )", R"({"fps": 1e9, )"})
    EXPECT_NE(errorOf([&] {
                cli::parseSweep(writeSweep("sweep_fps_bad.json", std::string(bad) + body));
              }).find("'fps' must be a number in (0, 1000]"),
              std::string::npos)
        << bad;
}
