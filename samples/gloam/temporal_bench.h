#pragma once
#include <string>

#include "bench.h"

namespace gloam::cli {

// gloam bench --temporal: --path and --frames of the run (docs/temporal.md).
struct TemporalBenchArgs {
  bool enabled = false;
  std::string path = "static";
  uint32_t frames = 16;
  // GGX samples per pixel of the glossy SSR reference (ReflectionTracer::traceGlossy); 0: not
  // traced. Each frame's rough reflections (0.1 < roughness < cutoff) are scored against it.
  uint32_t glossySamples = 0;
};

int runTemporalBench(const BenchArgs& a, const TemporalBenchArgs& t);

}  // namespace gloam::cli
