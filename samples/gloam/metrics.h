#pragma once
// Errors of a frame against its references, shared by `gloam bench` and `gloam bench --sweep`
// (DESIGN.md §3, bench JSON error fields).
#include <memory>
#include <vector>

#include "gloam/gloam.hpp"
#include "reference/reflection_reference.h"

namespace gloam::cli {

struct Summary {
  double median = 0, min = 0, max = 0;
};
Summary summarize(std::vector<double> v);

// rgb_rmse_vs_forward: RMSE of (image - forward) over the RMS of forward, on pixels covered
// by opaque geometry (`depth` > 0).
double relativeRmse(const ImageData& img, const ImageData& fwd, const ImageData& depth);

// The restricted light set's reference (DESIGN.md: translucent surfaces get at most K lights):
// the same frame with every light on every translucent draw, and the pixels translucent
// surfaces cover (where that frame differs from one without them). `full.beauty` is empty
// when the scene has no translucent draw.
struct TranslucentReference {
  ImageData full;
  std::vector<bool> covered;
};
TranslucentReference translucentReference(const std::shared_ptr<Context>& ctx, const Scene& scene,
                                          const Camera& camera, const Settings& settings);
// Relative RMSE of `frame` against the reference over the covered pixels; -1 without one.
double translucentRmse(const TranslucentReference& ref, const Frame& frame);
double translucentRmse(const std::shared_ptr<Context>& ctx, const Scene& scene,
                       const Camera& camera, const Settings& settings, const Frame& frame);

// SSR against the ray-traced mirror hits: recall over reference hits that are visible on
// screen, precision over SSR's hits (a hit is true when it lands within 2 px of the
// reference's), colour RMSE where both hit (relative), and iterations per ray.
struct SsrError {
  double recall = 0, precision = 0, colorRmse = 0, meanIterations = 0;
  // The seed's cases (docs/ssr.md, "What the screen lacks"): by where the reference's mirror
  // ray goes - a hit visible on screen, one occluded on screen, one off screen, or a miss
  // (the environment) - the share of mirror pixels whose reflected colour (the reflection
  // AOV's RGB where its weight is > 0, else 0) is within 10 % of the reference's (per
  // channel, relative to the reference's brightest channel, at least 0.1), and the pixels.
  enum Case { kVisible, kOccluded, kOffScreen, kMiss, kCases };
  double within[kCases] = {};
  size_t pixels[kCases] = {};
};
// The reference's ambient hemisphere (shading of hits, the environment of misses).
reference::Ambient referenceAmbient(const Settings& s);
const char* caseName(int c);
SsrError ssrError(const Frame& f, const reference::ReflectionReference& ref,
                  const ImageData& roughness);
// Relative RMSE (sqrt(sum d^2 / sum ref^2)) of SSR's reflected colour (the Reflection AOV)
// against the glossy reference (ReflectionTracer::traceGlossy) over the rough reflective
// pixels, 0.1 < roughness < cutoff, whose reflection has a weight > 0: how close the jittered
// rays (averaged over frames with temporal reuse) come to the GGX lobe's radiance.
double glossyRmse(const ImageData& reflection, const ImageData& glossy, const ImageData& roughness,
                  float cutoff);

}  // namespace gloam::cli
