#pragma once
// The CPU side of render(): the read-back bytes decoded into the beauty, AOVs and tile lists.
#include "frame/frame_builder.h"
#include "gloam/frame.hpp"

namespace gloam {

struct DecodeInputs {
  const uint8_t* mapped;  // the read-back buffer, after the frame completed
  const ReadbackLayout& layout;
  const FrameOutputs& outputs;
  const graph::FrameGraph& graph;
  const Settings& settings;
  const FramePlan& plan;
  const Camera& camera;
  uint32_t directionalLights;
};

Frame decodeFrame(const DecodeInputs& in);

// Lights-per-tile counters (and an overflow note) from read-back tile lists.
void addTileCounters(Stats& stats, const TileLists& tiles);

}  // namespace gloam
