#pragma once
// Helpers of the pure planning tests. Device limits: the values lavapipe (Mesa 22.3) reports, written
// here in the tests rather than in the engine's public headers (planFrame takes the limits
// of the device it plans for; Context::limits() gives the real ones).
#include <algorithm>
#include <string>
#include <string_view>

#include "gloam/frame_plan.hpp"
#include "gloam/scene.hpp"

namespace gloam::test {
inline DeviceLimits lavapipeLimits() {
  DeviceLimits l;
  l.maxImageDimension2D = 16384;
  l.maxStorageBufferRange = 128ull << 20;
  l.maxComputeWorkGroupCount[0] = l.maxComputeWorkGroupCount[1] = 65535;
  l.maxColorAttachments = 8;
  l.maxShaderLoopIterations = 65535;  // LP_MAX_TGSI_LOOP_ITERATIONS
  l.maxTexelBufferElements = 128u << 20;
  return l;
}

// A scene's features like the courtyard's: opaque draws, 8 local lights, glossy enough for
// reflections.
inline SceneFeatures glossyFeatures() {
  SceneFeatures f;
  f.opaqueDraws = 10;
  f.lights = f.localLights = 8;
  f.minRoughness = 0.1f;
  return f;
}

// Whether one of the plan's notes contains `needle`.
inline bool hasNote(const FramePlan& p, std::string_view needle) {
  return std::any_of(p.notes.begin(), p.notes.end(),
                     [&](const std::string& n) { return n.find(needle) != std::string::npos; });
}
}  // namespace gloam::test
