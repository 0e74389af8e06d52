#include "common.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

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

namespace {

// "64M" = 64 x 2^20; K, M, G and T are binary, as the budget's byte counts are.
uint64_t parseCount(const std::string& option, const std::string& text) {
  size_t used = 0;
  uint64_t v = 0;
  try {
    if (!text.empty() && text[0] != '-') v = std::stoull(text, &used, 10);
  } catch (const std::exception&) {
    used = 0;
  }
  const std::string suffix = used ? text.substr(used) : std::string();
  int shift = suffix == "K" ? 10 : suffix == "M" ? 20 : suffix == "G" ? 30 : suffix == "T" ? 40 : 0;
  if (used == 0 || (!suffix.empty() && shift == 0) || (v << shift >> shift) != v) {
    throw Error(option + ": '" + text + "' is not a count (digits, optionally K, M, G or T)");
  }
  return v << shift;
}

}  // namespace

LoadOptions loadOptions(const SceneArgs& args) {
  LoadOptions o;
  for (const std::string& b : args.budget) {
    const size_t eq = b.find('=');
    if (eq == std::string::npos) throw Error("--budget '" + b + "': expected NAME=VALUE");
    const std::string name = b.substr(0, eq);
    try {
      setBudget(o.budget, name, parseCount("--budget " + name, b.substr(eq + 1)));
    } catch (const Error& e) {
      throw Error(std::string("--budget: ") + e.what());
    }
  }
  for (const std::string& p : args.allowPaths) {
    std::error_code ec;
    if (!std::filesystem::is_directory(p, ec))
      throw Error("--allow-path '" + p + "' is not a directory");
    o.allowedRoots.push_back(p);
  }
  return o;
}

void checkRange(const char* option, uint64_t value, uint64_t lo, uint64_t hi) {
  if (value < lo || value > hi)
    throw Error(std::string(option) + " " + std::to_string(value) + " is outside " +
                std::to_string(lo) + ".." + std::to_string(hi));
}

void checkPositive(const char* option, double value) {
  if (!(value > 0.0 && value < 1e30)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", value);
    throw Error(std::string(option) + " " + buf + " must be a finite number > 0 (and < 1e30)");
  }
}

// --time / --animation: the scene posed at that time of that animation.
void poseScene(Scene& scene, const SceneArgs& args) {
  if (args.time.empty()) {
    if (args.animation != 0) throw Error("--animation needs --time");
    return;
  }
  char* end = nullptr;
  const double t = std::strtod(args.time.c_str(), &end);
  if (end == args.time.c_str() || *end != '\0' || !std::isfinite(t) || std::abs(t) > 1e9)
    throw Error("--time " + args.time + " must be a finite number of seconds");
  if (scene.animations.empty())
    throw Error("--time: scene '" + scene.name + "' has no animations");
  if (args.animation >= scene.animations.size())
    throw Error("--animation " + std::to_string(args.animation) + ": scene '" + scene.name +
                "' has " + std::to_string(scene.animations.size()) + " animations");
  scene.animate(float(t), args.animation);
}

void scaleScene(Scene& scene, float factor) {
  const glm::mat4 s = glm::mat4(glm::mat3(factor));
  for (Draw& d : scene.draws) d.transform = s * d.transform;
  for (Light& l : scene.lights) {
    l.position *= factor;
    l.range *= factor;
    if (l.type != LightType::Directional) l.intensity *= factor * factor;
  }
  for (Camera& c : scene.cameras) c = scaleCamera(c, factor);
  scene.touchGeometry();
}

Camera scaleCamera(Camera c, float factor) {
  c.world[3] = glm::vec4(glm::vec3(c.world[3]) * factor, 1.0f);
  c.zNear *= factor;
  c.zFar *= factor;
  c.ymag *= factor;  // orthographic: the view volume scales with the scene
  return c;
}

namespace {
Scene loadUnscaled(const SceneArgs& args) {
  if (!args.scene.empty()) {
    Scene scene = Scene::loadGltf(args.scene, loadOptions(args));
    poseScene(scene, args);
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
  Scene demo = Scene::demo(args.demo, o);
  poseScene(demo, args);
  return demo;
}

}  // namespace

Scene loadScene(const SceneArgs& args) {
  checkRange("--lights", args.lights, 0, kMaxLights);
  if (!(args.scale >= 1e-6f && args.scale <= 1e6f)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", double(args.scale));
    throw Error(std::string("--scene-scale ") + buf + " is outside 1e-6..1e6");
  }
  Scene scene = loadUnscaled(args);
  if (args.scale != 1.0f) scaleScene(scene, args.scale);
  return scene;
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
  try {
    checkOutputPath(path);
  } catch (const Error& e) {
    throw Error(std::string(what) + ": " + e.what());
  }
}

void checkOutputs(const std::vector<std::pair<std::string, const char*>>& outputs) {
  for (size_t i = 0; i < outputs.size(); ++i) {
    checkWritable(outputs[i].first, outputs[i].second);
    for (size_t k = 0; k < i; ++k) {
      if (sameOutputFile(outputs[i].first, outputs[k].first))
        throw Error(std::string(outputs[i].second) + " '" + outputs[i].first +
                    "' is the same file as " + outputs[k].second + " '" + outputs[k].first +
                    "': one would overwrite the other");
    }
  }
}

void writeText(const std::string& path, const std::string& text) {
  writeFileAtomically(path, text + "\n", "text file");
}

}  // namespace gloam::cli
