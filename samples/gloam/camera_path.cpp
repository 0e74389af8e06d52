#include "camera_path.h"

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "gloam/error.hpp"

namespace gloam::cli {

namespace {

constexpr size_t kMaxKeys = 100000;

bool finite(glm::vec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

glm::vec3 vec3Of(const nlohmann::json& v, const std::string& what) {
  if (!v.is_array() || v.size() != 3) throw Error(what + " must be an array of 3 numbers");
  glm::vec3 r;
  for (int i = 0; i < 3; ++i) {
    if (!v[size_t(i)].is_number()) throw Error(what + " must be an array of 3 numbers");
    r[i] = float(v[size_t(i)].get<double>());
  }
  if (!finite(r)) throw Error(what + " is not finite");
  return r;
}

// Keeps a path's keys usable: increasing times, finite, a direction to look in.
void check(const CameraPath& p, const std::string& where) {
  if (p.keys.empty()) throw Error(where + ": a camera path needs at least one key");
  if (p.keys.size() > kMaxKeys)
    throw Error(where + ": " + std::to_string(p.keys.size()) + " keys, more than " +
                std::to_string(kMaxKeys));
  if (!finite(p.up) || glm::length(p.up) == 0.0f) throw Error(where + ": 'up' must be non-zero");
  for (size_t i = 0; i < p.keys.size(); ++i) {
    const CameraKey& k = p.keys[i];
    const std::string key = where + ": key " + std::to_string(i);
    if (!std::isfinite(k.time)) throw Error(key + ": time is not finite");
    if (i > 0 && !(k.time > p.keys[i - 1].time))
      throw Error(key + ": times must increase (" + std::to_string(k.time) + " after " +
                  std::to_string(p.keys[i - 1].time) + ")");
    const glm::vec3 d = k.target - k.position;
    if (!(glm::length(d) > 0.0f)) throw Error(key + ": target equals position");
    if (glm::length(glm::cross(d, p.up)) <= 1e-6f * glm::length(d) * glm::length(p.up))
      throw Error(key + ": looks along 'up'");
  }
}

}  // namespace

Camera CameraPath::at(double time, const Camera& base) const {
  if (!builtin.empty()) {
    const float t = float(std::clamp(time, keys.front().time, keys.back().time));
    Camera c = base;
    const glm::vec3 fwd = base.forward();
    if (builtin == "orbit") {
      const glm::mat4 turn = glm::translate(glm::mat4(1.0f), centre) *
                             glm::rotate(glm::mat4(1.0f), glm::radians(30.0f) * t, up) *
                             glm::translate(glm::mat4(1.0f), -centre);
      c.world = turn * base.world;
    } else if (builtin == "dolly") {
      c.world[3] += glm::vec4(fwd * (0.1f * focus * t), 0.0f);
    } else if (builtin == "strafe") {
      c.world[3] += glm::vec4(side * (0.1f * focus * t), 0.0f);
    }
    return c;
  }
  glm::vec3 pos = keys.front().position, target = keys.front().target;
  if (time >= keys.back().time) {
    pos = keys.back().position;
    target = keys.back().target;
  } else if (time > keys.front().time) {
    size_t i = 1;
    while (keys[i].time < time) ++i;
    const CameraKey &a = keys[i - 1], &b = keys[i];
    const float f = float((time - a.time) / (b.time - a.time));
    pos = glm::mix(a.position, b.position, f);
    target = glm::mix(a.target, b.target, f);
  }
  Camera c = base;
  c.world = glm::inverse(glm::lookAt(pos, target, up));
  return c;
}

CameraPath builtinPath(const std::string& name, const Camera& start, float focus,
                       double duration) {
  if (!(focus > 0.0f) || !std::isfinite(focus)) focus = 1.0f;
  if (!(duration > 0.0) || !std::isfinite(duration)) duration = 1.0;
  CameraPath p;
  p.name = name;
  const glm::vec3 eye = start.position(), fwd = start.forward();
  const glm::vec3 centre = eye + fwd * focus;
  glm::vec3 side = glm::cross(fwd, p.up);
  side = glm::length(side) > 1e-6f ? glm::normalize(side) : glm::vec3(1, 0, 0);
  // Keys every 1/30 s, so the linear interpolation follows the curve of an orbit closely.
  const int steps = std::max(1, int(std::ceil(duration * 30.0)));
  for (int i = 0; i <= steps; ++i) {
    const double t = duration * i / steps;
    CameraKey k;
    k.time = t;
    if (name == "static") {
      k.position = eye;
      k.target = centre;
    } else if (name == "orbit") {
      const float a = glm::radians(30.0f) * float(t);
      const glm::vec3 r = eye - centre;
      const float c = std::cos(a), s = std::sin(a);
      k.position = centre + glm::vec3(c * r.x + s * r.z, r.y, -s * r.x + c * r.z);
      k.target = centre;
    } else if (name == "dolly") {
      k.position = eye + fwd * (0.1f * focus * float(t));
      k.target = centre;
      if (glm::length(k.target - k.position) < 0.05f * focus) k.target = k.position + fwd * focus;
    } else if (name == "strafe") {
      k.position = eye + side * (0.1f * focus * float(t));
      k.target = k.position + fwd * focus;
    } else {
      throw Error("unknown camera path '" + name + "' (static, orbit, dolly, strafe, or FILE.json)");
    }
    p.keys.push_back(k);
  }
  check(p, "path '" + name + "'");
  p.builtin = name;
  p.centre = centre;
  p.side = side;
  p.focus = focus;
  return p;
}

CameraPath loadPath(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error("camera path '" + file + "': cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().size() > (64u << 20)) throw Error("camera path '" + file + "': over 64 MiB");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const std::exception& e) {
    throw Error("camera path '" + file + "': not JSON (" + e.what() + ")");
  }
  CameraPath p;
  p.name = file;
  try {
    if (!j.is_object() || !j.contains("keys") || !j["keys"].is_array())
      throw Error("wants an object with a 'keys' array");
    if (j.contains("up")) p.up = vec3Of(j["up"], "'up'");
    if (j["keys"].size() > kMaxKeys)
      throw Error(std::to_string(j["keys"].size()) + " keys, more than " + std::to_string(kMaxKeys));
    for (size_t i = 0; i < j["keys"].size(); ++i) {
      const nlohmann::json& k = j["keys"][i];
      const std::string key = "key " + std::to_string(i);
      if (!k.is_object() || !k.contains("time") || !k["time"].is_number() ||
          !k.contains("position") || !k.contains("target"))
        throw Error(key + " wants 'time' (seconds), 'position' and 'target'");
      CameraKey c;
      c.time = k["time"].get<double>();
      c.position = vec3Of(k["position"], key + " 'position'");
      c.target = vec3Of(k["target"], key + " 'target'");
      p.keys.push_back(c);
    }
  } catch (const Error& e) {
    throw Error("camera path '" + file + "': " + e.what());
  }
  check(p, "camera path '" + file + "'");
  return p;
}

CameraPath makePath(const std::string& nameOrFile, const Camera& start, float focus,
                    double duration) {
  for (const char* n : {"static", "orbit", "dolly", "strafe"})
    if (nameOrFile == n) return builtinPath(nameOrFile, start, focus, duration);
  return loadPath(nameOrFile);
}

}  // namespace gloam::cli
