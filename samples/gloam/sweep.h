#pragma once
#include <string>

namespace gloam::cli {

struct SweepArgs {
  std::string file;    // the sweep description (docs/tradeoffs.md)
  std::string json;    // results in the bench JSON schema ("" for none)
  std::string csv;     // one row per run; "" : next to `json` with .csv
  std::string images;  // folder for the presets' AO / reflection images and the references
};

int runSweep(const SweepArgs& a);

}  // namespace gloam::cli
