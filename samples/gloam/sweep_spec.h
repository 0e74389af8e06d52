#pragma once
// The sweep file of `gloam bench --sweep FILE.json` (format: docs/tradeoffs.md).
#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

#include "common.h"

namespace gloam::cli {

// What a group measures: which passes are its cost and which error it minimizes.
enum class Effect { Ssao, Ssr, Tiles, Precision, Translucent, Lights };
std::string_view toString(Effect e);

struct SweepScene {
  std::string label;       // short name in the outputs
  SceneArgs args;          // demo name or glTF path (resolved against the sweep file's folder)
  float aoRadius = -1.0f;  // < 0: the default radius
};

struct Knob {
  std::string name;
  nlohmann::ordered_json value;
};

struct SweepGroup {
  std::string name;
  Effect effect = Effect::Ssao;
  Preset base = Preset::Balanced;  // the preset every run starts from
  std::vector<Preset> presets;     // also run as they are (marked in the outputs)
  std::vector<Knob> fixed;         // applied to every run of the group, presets included
  std::vector<std::pair<std::string, std::vector<nlohmann::ordered_json>>> knobs;  // the product
  std::vector<std::string> scenes;  // scene labels; empty: every scene
};

struct SweepSpec {
  std::string name = "sweep";
  uint32_t width = 320, height = 180;
  uint32_t repeats = 3;
  uint32_t referenceRays = 128;
  // Frames a run with temporal reuse on (knob temporal.ao or temporal.ssr) renders on the
  // static camera; its error is the last frame's, its cost the median per-frame GPU ms.
  // Runs with temporal off are timed over `repeats` frames as before.
  uint32_t frames = 8;
  // The camera path temporal runs follow (camera_path.h): "static", "orbit", "dolly",
  // "strafe" or a path file (resolved against the sweep file's folder), at `fps` frames per
  // second from the scene's camera. Every run, temporal or not, is scored at the camera of
  // the path's last frame, against references traced there; on "static" that is the scene's
  // camera itself, so single-frame runs are measured exactly as without temporal knobs.
  std::string path = "static";
  double fps = 30.0;
  std::vector<SweepScene> scenes;
  std::vector<SweepGroup> groups;
};

// Throws gloam::Error naming the file and the problem (syntax, unknown key or knob, bad value).
SweepSpec parseSweep(const std::string& path);

// One run's configuration: settings plus the demo's light count.
struct RunConfig {
  Settings settings;
  uint32_t lights = 64;
};
// Whether a run accumulates over frames (and is measured over SweepSpec::frames).
inline bool temporalRun(const RunConfig& run) {
  return run.settings.temporal.ao || run.settings.temporal.ssr;
}
// Applies knob `name` = `v`; throws gloam::Error naming the knob and the value.
void applyKnob(RunConfig& run, const std::string& name, const nlohmann::ordered_json& v);
// Every knob's value in `run`, in a fixed order (CSV columns, JSON "knobs", run identity).
std::vector<std::pair<std::string, std::string>> knobValues(const RunConfig& run);
const std::vector<std::string>& knobNames();

}  // namespace gloam::cli
