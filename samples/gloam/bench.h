#pragma once
#include <string>
#include <vector>

#include "options.h"

namespace gloam::cli {

struct BenchArgs {
  SceneArgs scene;
  LightingArgs lighting;
  uint32_t width = 1280, height = 720;
  std::string preset = "balanced";
  std::vector<std::string> presets;  // empty: just `preset`
  std::vector<std::string> ssr;      // "hiz", "linear"; empty: the default (hiz)
  uint32_t referenceRays = 256;
  std::vector<std::string> modes{"tiled"};
  std::vector<uint32_t> lights{64};
  uint32_t repeats = 5;
  std::string json;
  bool hdr32 = false;
  bool reference = false;
  bool floor = false;  // time each pass's floor kernel too (docs/benchmarks.md, "Floors")
};

int runBench(const BenchArgs& a);

}  // namespace gloam::cli
