#pragma once
#include <cstdint>
#include <string>

#include "common.h"
#include "options.h"

namespace viewer {

struct Args {
  gloam::cli::SceneArgs scene;
  gloam::cli::LightingArgs lighting;
  std::string mode = "tiled";
  std::string preset = "balanced";
  std::string view = "beauty";
  uint32_t width = 1280, height = 720;
  bool hdr32 = false;
  uint32_t frames = 0;  // 0: until the window closes
  std::string screenshot, screenshotUi;
  bool hideUi = false;
  bool resizeTest = false;
  bool cycleViews = false;
  bool shadowPanelTest = false;  // scripted: the shadow panel's changes, frame by frame
  bool orbitLights = false;  // start with the demo's lights orbiting
  bool play = true;          // play the scene's glTF animation (space pauses)
  std::string savePrefix = "gloam-viewer";
  std::string saveLast;
};

// Opens the window and runs until it closes or `frames` have been shown. Returns the exit
// code: 0, or 3 when the validation layer reported anything. Throws gloam::Error on bad
// input or a failed Vulkan call.
int run(const Args& args);

}  // namespace viewer
