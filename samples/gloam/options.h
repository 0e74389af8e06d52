#pragma once
// Options shared by the gloam subcommands.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "common.h"

namespace gloam::cli {

// The CLI's bound on an image side (an option value, checked before anything is built); the
// device's own limit is checked again when the frame is planned (Context::limits()).
inline constexpr uint32_t kMaxImageSide = 16384;

struct LightingArgs {
  uint32_t tileSize = 16;
  uint32_t tileCapacity = 256;
  float exposure = 1.0f;
  bool noSsao = false;
  bool noSsr = false;
  bool shadows = false;
  std::optional<uint32_t> shadowSize, shadowCascades, shadowPcf, shadowLights;  // preset's
  uint32_t contactSteps = 0;
  uint32_t refractionLevels = 7;
  bool ssrDiffuseOnly = false;
  bool noSsrCompact = false;
  bool ssrFullResPyramid = false;
  bool noTileClasses = false;
  std::string ssrFallback = "none";
  std::string ssrProbe = "camera";  // --ssr-probe camera|centre|X,Y,Z
  std::optional<uint32_t> ssrProbeSize;
  uint32_t depthLayers = 1;  // 1 or 2 (Settings::depthLayers)
  std::optional<float> aoRadius;      // absent: the default, scaled to the scene
  std::optional<float> ssrThickness;  // absent: the default, scaled to the scene
  std::string ssaoResolution = "full";
  // --guard-band PX (docs/ssao.md, "Guard band"); the bench takes a list and runs each
  // (empty: 0, off).
  std::vector<uint32_t> guardBands;
  std::optional<uint32_t> ssaoRays, ssaoSteps;  // absent: the preset's
  bool noSsaoBlur = false, noSsaoNoise = false;
  std::string gbuffer = "compact";
  // Temporal reuse (docs/temporal.md): "off", "ao", "ssr" or "ao,ssr".
  std::string temporal = "off";
  uint32_t history = TemporalSettings{}.maxHistory;
  bool noSsrClamp = false;
  std::string velocity = "auto";
  bool aoAfterBlur = false;
  bool noAoBlurTiles = false;
  bool noFusedResolve = false;
  uint32_t shrinkAge = TemporalSettings{}.shrinkAge;
  std::string specularAa = "toksvig";
  std::string coverageMips = "on";
  bool mip0Only = false;
  // --culling bounds|mask; the bench takes a list and runs each (empty: the engine default).
  std::vector<std::string> culling;
};

// The --culling modes, each checked by name (empty list: the engine's default alone).
std::vector<CullingMode> parseCullingModes(const LightingArgs& l);

Settings makeSettings(uint32_t w, uint32_t h, const std::string& preset, bool hdr32,
                      const LightingArgs& l);
LightingMode parseMode(const std::string& name);
// A debug view by name (--view); throws gloam::Error listing the known views.
View parseViewName(const std::string& name);
// `temporal`: add --temporal (the bench has its own --temporal, which runs with and without).
void addLightingOptions(CLI::App* cmd, LightingArgs& l, bool temporal = true);
// The world-unit defaults scaled to the scene's size (scaleToScene), then the explicit
// --ao-radius and --ssr-thickness over them.
void scaleToScene(Settings& s, const Scene& scene, const LightingArgs& l);
void reportOverflow(const Frame& f);
// Limits for planning before a device exists (knobs, AOVs, views); the Renderer plans again
// against its device's real limits.
DeviceLimits anyDeviceLimits();
// --demo, --scene (they exclude each other), --lights (demo only), --camera, --allow-path,
// --budget.
void addSceneOptions(CLI::App* cmd, SceneArgs& a, bool lights);
std::string statsJson(const Context& ctx, const Settings& s, const std::string& preset,
                      const Frame& f);

}  // namespace gloam::cli
