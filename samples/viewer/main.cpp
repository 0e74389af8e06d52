// gloam-viewer: a window onto Gloam. A host application of the library like samples/embed:
// it owns its instance, device, swapchain and ImGui, lends the device to Gloam
// (Context::borrow) and has the same gloam::Renderer the CLI uses record each frame into the
// swapchain image (Renderer::record), then draws its panel on top. docs/viewer.md.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>

#include "common.h"
#include "options.h"
#include "viewer_app.h"

using namespace gloam;
using namespace gloam::cli;

int main(int argc, char** argv) {
  viewer::Args a;
  CLI::App app{"gloam-viewer: fly through a scene and look inside every pass"};
  addSceneOptions(&app, a.scene, true);
  addLightingOptions(&app, a.lighting);
  app.add_option("--mode", a.mode, "lighting: forward, deferred, tiled or volumes");
  app.add_option("--preset", a.preset, "fast|balanced|quality|reference");
  app.add_option("--view", a.view, "start in this debug view (beauty, albedo, normal, ...)");
  app.add_option("--width", a.width, "window width");
  app.add_option("--height", a.height, "window height");
  app.add_flag("--hdr32", a.hdr32, "RGBA32F HDR target");
  app.add_option("--frames", a.frames, "render this many frames, then exit (0: until closed)");
  app.add_option("--screenshot", a.screenshot,
                 "after the last frame, save Gloam's image (without the panel) as PNG");
  app.add_option("--screenshot-ui", a.screenshotUi,
                 "after the last frame, save the window with the panel as PNG");
  app.add_flag("--hide-ui", a.hideUi, "start with the panel hidden (H toggles)");
  app.add_flag("--resize-test", a.resizeTest,
               "scripted: resize the window, iconify and restore it during the run");
  app.add_flag("--cycle-views", a.cycleViews, "show the next debug view every frame");
  app.add_flag("--shadow-panel-test", a.shadowPanelTest,
               "scripted: make the shadow panel's changes (shadows on, 2 cascades of 512^2, the "
               "shadow-map view, the cascades view) on frames 1-3");
  app.add_flag("--orbit-lights", a.orbitLights, "start with the point and spot lights orbiting");
  app.add_flag("!--pause", a.play, "start with the glTF animation paused (space toggles)");
  app.add_option("--save-prefix", a.savePrefix,
                 "F12/P saves PREFIX-NNNN.exr (all AOVs) and PREFIX-NNNN.png");
  app.add_option("--save-last", a.saveLast,
                 "after the last frame, save PREFIX.exr (all AOVs) and PREFIX.png");
  CLI11_PARSE(app, argc, argv);
  try {
    return viewer::run(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gloam-viewer: error: %s\n", e.what());
    return 2;
  }
}
