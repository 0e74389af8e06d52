#pragma once
#include <memory>
#include <string>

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
};
Scene loadScene(const SceneArgs& args);
Camera pickCamera(const Scene& scene, int index);

// Throws gloam::Error naming the path when its directory does not exist or is not writable,
// so a bad --out fails before the frame is rendered.
void checkWritable(const std::string& path, const char* what);
void writeText(const std::string& path, const std::string& text);

}  // namespace gloam::cli
