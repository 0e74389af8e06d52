// glTF animation (glTF 2.0 §3.11 and Appendix C): samplers evaluated at a time, nodes posed,
// and what the nodes place (draws, lights, cameras) moved.
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "gloam/error.hpp"
#include "gloam/scene.hpp"
#include "scene/scene_graph.h"

namespace gloam {

namespace {

glm::quat toQuat(const glm::vec4& v) {
  return glm::quat(v.w, v.x, v.y, v.z);
}
glm::vec4 fromQuat(const glm::quat& q) {
  return {q.x, q.y, q.z, q.w};
}

// Normalized, or the identity for a zero quaternion (a file's zero key must not become NaN).
glm::vec4 normalizedRotation(const glm::vec4& v) {
  const float len = glm::length(v);
  return len > 0.0f && std::isfinite(len) ? v / len : glm::vec4(0, 0, 0, 1);
}

}  // namespace

std::optional<glm::mat4> cameraPlacement(const glm::mat4& world) {
  const glm::vec3 z(world[2]);
  if (!(glm::length(z) > 0.0f)) return std::nullopt;
  const glm::vec3 zn = glm::normalize(z);
  const glm::vec3 y = glm::vec3(world[1]) - zn * glm::dot(zn, glm::vec3(world[1]));
  if (!(glm::length(y) > 1e-6f * glm::length(glm::vec3(world[1])))) return std::nullopt;
  const glm::vec3 yn = glm::normalize(y);
  return glm::mat4(glm::vec4(glm::cross(yn, zn), 0.0f), glm::vec4(yn, 0.0f), glm::vec4(zn, 0.0f),
                   glm::vec4(glm::vec3(world[3]), 1.0f));
}

glm::mat4 Node::local() const {
  if (hasMatrix) return matrix;
  glm::mat4 m = glm::mat4_cast(toQuat(normalizedRotation(rotation)));
  m[0] *= scale.x;
  m[1] *= scale.y;
  m[2] *= scale.z;
  m[3] = glm::vec4(translation, 1.0f);
  return m;
}

glm::vec4 AnimationChannel::sample(float t) const {
  const size_t keys = times.size();
  const bool cubic = interpolation == Interpolation::CubicSpline;
  const bool rotation = path == AnimationPath::Rotation;
  auto value = [&](size_t k) { return values[cubic ? 3 * k + 1 : k]; };
  auto finish = [&](glm::vec4 v) { return rotation ? normalizedRotation(v) : v; };
  if (keys == 0) return rotation ? glm::vec4(0, 0, 0, 1) : glm::vec4(0.0f);
  if (!(t > times.front())) return finish(value(0));
  if (t >= times.back()) return finish(value(keys - 1));
  // The key interval [times[k], times[k + 1]) holding t.
  const size_t k = size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
  const float t0 = times[k], dt = times[k + 1] - t0;
  const float u = dt > 0.0f ? (t - t0) / dt : 0.0f;
  switch (interpolation) {
    case Interpolation::Step:
      return finish(value(k));
    case Interpolation::Linear: {
      if (!rotation) return glm::mix(value(k), value(k + 1), u);
      // Spherical linear interpolation along the shorter arc.
      return fromQuat(glm::normalize(glm::slerp(toQuat(normalizedRotation(value(k))),
                                                toQuat(normalizedRotation(value(k + 1))), u)));
    }
    case Interpolation::CubicSpline: {
      // Hermite spline (Appendix C): p0 and p1 the key values, m0 = dt x out-tangent of key k,
      // m1 = dt x in-tangent of key k + 1.
      const glm::vec4 p0 = values[3 * k + 1], m0 = dt * values[3 * k + 2];
      const glm::vec4 p1 = values[3 * (k + 1) + 1], m1 = dt * values[3 * (k + 1)];
      const float u2 = u * u, u3 = u2 * u;
      return finish((2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 +
                    (u3 - u2) * m1);
    }
  }
  return finish(value(k));
}

float Animation::duration() const {
  float d = 0.0f;
  for (const AnimationChannel& c : channels)
    if (!c.times.empty()) d = std::max(d, c.times.back());
  return d;
}

void Scene::animate(float t, size_t index) {
  if (index >= animations.size())
    throw Error("scene '" + name + "': animation " + std::to_string(index) +
                " out of range (it has " + std::to_string(animations.size()) + ")");
  if (!std::isfinite(t)) throw Error("scene '" + name + "': animation time is not finite");
  for (const AnimationChannel& c : animations[index].channels) {
    if (c.node >= nodes.size()) continue;  // the loader checked; a hand-made one may not be
    Node& n = nodes[c.node];
    const glm::vec4 v = c.sample(t);
    if (c.path == AnimationPath::Translation) n.translation = glm::vec3(v);
    if (c.path == AnimationPath::Rotation) n.rotation = v;
    if (c.path == AnimationPath::Scale) n.scale = glm::vec3(v);
  }
  // Parents precede their children in Scene::nodes (the loader's order), so one pass poses all.
  std::vector<glm::mat4> world(nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i) {
    const Node& n = nodes[i];
    const bool rooted = n.parent >= 0 && size_t(n.parent) < i;
    world[i] = rooted ? world[size_t(n.parent)] * n.local() : n.local();
    for (uint32_t d : n.draws)
      if (d < draws.size()) draws[d].transform = world[i];
    for (uint32_t l : n.lights) {
      if (l >= lights.size()) continue;
      lights[l].position = glm::vec3(world[i][3]);
      const glm::vec3 dir = glm::mat3(world[i]) * glm::vec3(0.0f, 0.0f, -1.0f);
      if (glm::length(dir) > 0.0f) lights[l].direction = glm::normalize(dir);
    }
    for (uint32_t c : n.cameras) {
      if (c >= cameras.size()) continue;
      if (const auto placed = cameraPlacement(world[i])) cameras[c].world = *placed;
    }
  }
}

}  // namespace gloam
