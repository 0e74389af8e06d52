#pragma once
// `gloam bench --floor`: each timed pass beside its floor kernel (engine/src/bench/
// floor_bench.h), run in the same process right after the frames, same repeats, medians.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gloam/gloam.hpp"

namespace gloam::cli {

struct FloorRow {
  double floorMs = 0.0;                // median; NaN: the pass has no floor
  double bandwidthMs = 0.0;            // bytes / device bandwidth; NaN: not measured (a CPU device)
  std::string definition;              // what the floor does, or why there is none
  uint64_t bytes = 0, operations = 0;  // the floor's (bench/floor_bench.h), for the roofline
};

// The floors of the frame `renderer` last planned (`last`: its stats), by pass key; the
// G-buffer's floor draws `scene` from `camera`.
std::map<std::string, FloorRow> measureFloors(Context& ctx, const Renderer& renderer,
                                              const Settings& settings, const Frame& last,
                                              const Scene& scene, const Camera& camera,
                                              uint32_t repeats, double bandwidthGBps);

// The device's bandwidth for the bandwidth floor: measured on a GPU, NaN on a CPU device
// (lavapipe: its screen passes are bound by shader instructions, docs/benchmarks.md).
double floorBandwidth(Context& ctx);

// The per-pass lines of the table: ms, floor ms, ratio (and the bandwidth floor).
void printFloors(const std::vector<PassTiming>& passes, const std::map<std::string, double>& ms,
                 const std::map<std::string, FloorRow>& floors, double frameMs);

}  // namespace gloam::cli
