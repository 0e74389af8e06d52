#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gloam/gloam.hpp"

namespace gloam::cli {

// Context for the CLI: validation messages go to stderr with their VUID.
std::shared_ptr<Context> makeContext();
// Exit code 3 (after printing a count) when the validation layer reported anything.
int validationExitCode(const Context& ctx);

struct SceneArgs {
  std::string demo = "courtyard";
  std::string scene;  // glTF path
  uint32_t lights = 64;
  int camera = 0;
  std::vector<std::string> allowPaths;  // --allow-path: more folders URIs may read
  std::vector<std::string> budget;      // --budget NAME=VALUE
  std::string time;                     // --time SECONDS: pose the scene's animation (empty: none)
  uint32_t animation = 0;               // --animation INDEX
  float scale = 1.0f;                   // --scene-scale: the scene and its cameras scaled
};
// The LoadOptions that --allow-path and --budget ask for; throws gloam::Error naming the
// option for a bad name, value or folder.
LoadOptions loadOptions(const SceneArgs& args);
// The scene of `args`, scaled by args.scale (scaleScene) when that is not 1.
Scene loadScene(const SceneArgs& args);
Camera pickCamera(const Scene& scene, int index);

// The same picture at another size: every draw, light and camera scaled about the origin by
// `factor`, point and spot intensities by factor^2 (so the illuminance a scaled surface
// receives, I / d^2, is unchanged), light ranges and camera planes by factor. What changes
// is only what depends on absolute units: the screen-space effects' world-unit defaults
// (docs/ssao.md, docs/ssr.md measure a scene at 0.01, 1 and 100 with it).
void scaleScene(Scene& scene, float factor);
Camera scaleCamera(Camera camera, float factor);

// The upper bounds of the CLI's counts (docs/robustness.md); the README lists them.
inline constexpr uint32_t kMaxLights = 65536;  // the extremes suite renders this many
inline constexpr uint32_t kMaxRepeats = 1000;  // timed frames per bench run
inline constexpr uint32_t kMaxRays = 65536;    // reference rays per pixel
// Throws gloam::Error "OPTION VALUE is outside LO..HI" unless lo <= value <= hi.
void checkRange(const char* option, uint64_t value, uint64_t lo, uint64_t hi);
// Throws unless value is finite, > 0 and < 1e30 ("OPTION VALUE must be ...").
void checkPositive(const char* option, double value);

// Throws gloam::Error naming the option and the path when an output there would fail
// (gloam::checkOutputPath), so a bad --out fails before the frame is rendered.
void checkWritable(const std::string& path, const char* what);
// Every (path, option) output checked as above, and no two of them the same file.
void checkOutputs(const std::vector<std::pair<std::string, const char*>>& outputs);
// Writes `text` and a newline through gloam::writeFileAtomically.
void writeText(const std::string& path, const std::string& text);

}  // namespace gloam::cli
