#pragma once
#include <glm/glm.hpp>

#include "gloam/settings.hpp"
#include "graph/frame_graph.h"

namespace gloam {

// Where the SSR probe stands and what it covers (GpuSsrPush::probe*).
struct ProbeParams {
  glm::vec4 position{0.0f};  // xyz, w the longest march
  glm::vec4 boxMin{0.0f}, boxMax{0.0f};
};

// ReflectionPass (shaders/ssr.comp: Hi-Z traversal or the linear baseline, the first
// crossing's hit, fades) and CompositePass (shaders/ssr_composite.comp: hdr += reflection x
// Fresnel x weight). The mode, iteration cap, linear step count, occluder recovery and
// fallback are specialization constants.
struct SsrPass {
  struct Inputs {
    graph::BufferRef camera;
    graph::ImageRef depth, gbuffer0, gbuffer1, gbuffer2, pyramidClosest, noise;
    graph::ImageRef reflected;   // what a hit reflects: the HDR image, or its diffuse part
    graph::ImageRef unusedHits;  // any RGBA32F storage image, bound when hits are not kept
    graph::ImageRef depthBack;   // the second depth layer (Settings::depthLayers = 2), or null
    // The probe fallback's six faces (RGBA16F array, shared/probe.h), or a placeholder: always
    // bound, read only when SsrSettings::fallback is Probe.
    graph::ImageRef probe;
    // DepthPyramidPass::Outputs::closestBase. 1: the closest chain has a full-resolution mip 0,
    // and the Hi-Z march reads it at level 0 (one image at every level).
    uint32_t pyramidClosestBase = 0;
  };
  struct Outputs {
    graph::ImageRef reflection;  // RGBA16F: colour, weight
    graph::ImageRef hits;        // RGBA32F hit pixel + iterations (SsrSettings::readHits)
    // SsrSettings::compact: the traced pixels' list and its indirect dispatch, else empty.
    graph::BufferRef list, dispatch;
  };
  struct Settings {
    uint32_t width = 1, height = 1;
    SsrSettings ssr;
    ProbeParams probe;
  };

  // "reflections/clear" then "reflections/trace". Most pixels reflect nothing: clearing the
  // outputs (a fill) is cheaper than a store from every invocation, so the trace writes only
  // pixels below the roughness cutoff.
  static Outputs addTrace(graph::FrameGraph& g, const Inputs& in, const Settings& s);
  // "composite": adds the reflection, weighted by Fresnel, to `hdr`; with `traced` (the
  // trace's list and dispatch) only over the listed pixels, whose reflection alone can be
  // non-zero (temporal SSR resolves over the same list: TemporalPass::addSsr).
  static void addComposite(graph::FrameGraph& g, const Inputs& in, graph::ImageRef reflection,
                           graph::ImageRef hdr, const Settings& s, bool hdr32,
                           const Outputs* traced = nullptr);
};

}  // namespace gloam
