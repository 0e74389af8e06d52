#pragma once
// The viewer's ImGui panel: frame settings (preset, mode, tiles, effects and their knobs,
// lights, debug view), scene cameras, and the live per-pass GPU timings and memory.
#include <string>

#include "gloam/gloam.hpp"

namespace viewer {

struct PanelState {
  gloam::Settings settings;                        // edited in place; `changed` says when
  gloam::Preset preset = gloam::Preset::Balanced;  // the last preset applied to `settings`
  bool changed = false;
  uint32_t lights = 64;  // the demo scene's light count (glTF scenes bring their own)
  bool lightsChanged = false;
  int cameraRequest = -1;  // a scene camera to jump to
  bool saveRequested = false;
  std::string error;      // why the last change was refused
  std::string lastSaved;  // the files the last save wrote
  bool orbitLights = false;   // the demo's point and spot lights orbit the scene
  bool playing = true;        // the glTF animation plays
  float animationTime = 0.0f;  // seconds into animation 0 (the slider scrubs it)
  bool resetHistory = false;   // temporal reuse: start the history again (Renderer::resetHistory)
};

struct PanelInfo {
  const gloam::Scene& scene;
  bool demo;
  const gloam::Stats& stats;
  const std::string& device;
  uint32_t width, height;
  double cpuFrameMs;   // wall time between frames
  double recordMs;     // CPU time of Renderer::record
  float flySpeed;
};

void drawPanel(PanelState& state, const PanelInfo& info);

}  // namespace viewer
