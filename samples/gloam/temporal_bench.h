#pragma once
#include <string>

#include "bench.h"

namespace gloam::cli {

// gloam bench --temporal: --path and --frames of the run (docs/temporal.md).
struct TemporalBenchArgs {
  bool enabled = false;
  std::string path = "static";
  uint32_t frames = 16;
};

int runTemporalBench(const BenchArgs& a, const TemporalBenchArgs& t);

}  // namespace gloam::cli
