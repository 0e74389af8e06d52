#pragma once
// Camera paths for `gloam render --frames N --path ...` and `gloam bench --temporal`
// (docs/temporal.md): the camera of each frame of a run.
#include <string>
#include <vector>

#include "gloam/scene.hpp"

namespace gloam::cli {

// One key: where the camera is and what it looks at, at `time` seconds from the path's start.
struct CameraKey {
  double time = 0.0;
  glm::vec3 position{0.0f}, target{0.0f, 0.0f, -1.0f};
};

// Keys in increasing time; between keys position and target are interpolated linearly
// (Catmull-Rom would round the corners, but a linear path keeps the motion per frame exactly
// what the keys say, which the temporal measurements need). Before the first key and after
// the last, the camera holds. The projection (field of view, planes, orthographic) is the
// start camera's throughout.
struct CameraPath {
  std::string name;
  std::vector<CameraKey> keys;
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  // A built-in path moves the start camera's own transform (so its roll is kept and time 0 is
  // exactly the start camera); a file's keys build the camera with lookAt.
  std::string builtin;
  glm::vec3 centre{0.0f}, side{1.0f, 0.0f, 0.0f};
  float focus = 1.0f;
  Camera at(double time, const Camera& base) const;
};

// A built-in path from `start` (docs/temporal.md): "static" (the start camera held),
// "orbit" (30 degrees per second about the vertical axis through the point `focus` ahead of
// the camera), "dolly" (towards that point at 10 % of the distance per second), "strafe"
// (sideways at 10 % of the distance per second). `focus` is the distance to the point the
// camera looks at (the CLI takes the distance to the centre of the scene's bounds). Spans
// `duration` seconds.
CameraPath builtinPath(const std::string& name, const Camera& start, float focus, double duration);

// A path from a JSON file: {"up": [0, 1, 0], "keys": [{"time": 0, "position": [x, y, z],
// "target": [x, y, z]}, ...]} ("up" optional). Throws gloam::Error naming the file and the
// problem (unreadable, not JSON, no keys, times not increasing, non-finite numbers, a key
// whose target is its position, more than 100000 keys).
CameraPath loadPath(const std::string& file);

// builtinPath for a known name, else loadPath(nameOrFile).
CameraPath makePath(const std::string& nameOrFile, const Camera& start, float focus,
                    double duration);

}  // namespace gloam::cli
