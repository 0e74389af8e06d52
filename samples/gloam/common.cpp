#include "common.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace gloam::cli {

std::shared_ptr<Context> makeContext() {
  ContextOptions options;
  options.onMessage = [](const ValidationMessage& m) {
    std::fprintf(stderr, "gloam: validation %s [%s]: %s\n",
                 m.severity == MessageSeverity::Error ? "error" : "warning", m.vuid.c_str(),
                 m.text.c_str());
  };
  return Context::createHeadless(options);
}

int validationExitCode(const Context& ctx) {
  const uint32_t n = ctx.validationMessageCount();
  if (n == 0) return 0;
  std::fprintf(stderr, "gloam: %u validation message(s); failing\n", n);
  return 3;
}

Scene loadScene(const SceneArgs& args) {
  if (!args.scene.empty()) {
    Scene scene = Scene::loadGltf(args.scene);
    for (const std::string& w : scene.warnings)
      std::fprintf(stderr, "gloam: warning: %s\n", w.c_str());
    if (scene.lights.empty()) {
      // Most sample models ship without lights; a viewer's default key light keeps them
      // visible (said on stderr, never silent).
      Light key;
      key.type = LightType::Directional;
      key.direction = glm::normalize(glm::vec3(-0.5f, -1.0f, -0.6f));
      key.intensity = 3.0f;
      scene.lights.push_back(key);
      std::fprintf(stderr, "gloam: note: '%s' has no lights; added a directional key light\n",
                   args.scene.c_str());
    }
    return scene;
  }
  DemoOptions o;
  o.lights = args.lights;
  return Scene::demo(args.demo, o);
}

Camera pickCamera(const Scene& scene, int index) {
  if (scene.cameras.empty()) {
    if (index != 0)
      throw Error("--camera " + std::to_string(index) + ": scene '" + scene.name +
                  "' has no cameras");
    return scene.defaultCamera();
  }
  if (index < 0 || size_t(index) >= scene.cameras.size())
    throw Error("--camera " + std::to_string(index) + " out of range: scene '" + scene.name +
                "' has " + std::to_string(scene.cameras.size()) + " camera(s)");
  return scene.cameras[size_t(index)];
}

void checkWritable(const std::string& path, const char* what) {
  namespace fs = std::filesystem;
  fs::path p(path);
  fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(std::string(what) + " '" + path + "': directory '" + dir.string() +
                "' does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw Error(std::string(what) + " '" + path + "': directory '" + dir.string() +
                "' is not writable");
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text << '\n';
  if (!f) throw Error("cannot write '" + path + "'");
}

}  // namespace gloam::cli
