#pragma once
// A fly camera: WASD (+ Q/E down/up, Shift faster) moves, left-drag turns. It starts as a
// scene camera and keeps that camera exactly (roll, projection) until the user moves, so an
// untouched viewer renders what `gloam render --camera N` renders.
#include <GLFW/glfw3.h>

#include "gloam/scene.hpp"

namespace viewer {

class FlyCamera {
 public:
  // `sceneSize`: the scene bounds' diagonal; the speed is a fraction of it per second.
  void reset(const gloam::Camera& camera, float sceneSize);
  // Polls keys and the mouse; `keyboard`/`mouse` false while ImGui wants them.
  void update(GLFWwindow* window, float dt, bool keyboard, bool mouse);
  const gloam::Camera& camera() const { return camera_; }
  float speed() const { return speed_; }

 private:
  gloam::Camera camera_;
  glm::vec3 position_{0.0f};
  float yaw_ = 0.0f, pitch_ = 0.0f;  // radians; yaw 0 looks down -Z
  float speed_ = 1.0f;               // world units per second
  bool dragging_ = false;
  double lastX_ = 0.0, lastY_ = 0.0;
};

}  // namespace viewer
