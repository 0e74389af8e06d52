#pragma once
#include <string>

namespace gloam::cli {

struct SweepArgs {
  std::string file;    // the sweep description (docs/tradeoffs.md)
  std::string json;    // results in the bench JSON schema ("" for none)
  std::string csv;     // one row per run; "" : next to `json` with .csv
  std::string images;  // folder for the presets' AO / reflection images and the references
  // "COST,ERROR" (e.g. "0.1,0.02"): fail (exit 4) when another setting of a preset's scene and
  // effect is more than COST cheaper and more than ERROR more accurate (relative), naming
  // the preset and the setting that beats it (docs/tradeoffs.md). Empty: no check.
  std::string frontCheck;
};

int runSweep(const SweepArgs& a);

}  // namespace gloam::cli
