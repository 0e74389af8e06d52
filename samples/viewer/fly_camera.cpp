#include "fly_camera.h"

#include <algorithm>
#include <cmath>

namespace viewer {

namespace {
glm::vec3 forwardOf(float yaw, float pitch) {
  return {std::sin(yaw) * std::cos(pitch), std::sin(pitch), -std::cos(yaw) * std::cos(pitch)};
}
}  // namespace

void FlyCamera::reset(const gloam::Camera& camera, float sceneSize) {
  camera_ = camera;
  position_ = camera.position();
  const glm::vec3 f = glm::normalize(-glm::vec3(camera.world[2]));
  yaw_ = std::atan2(f.x, -f.z);
  pitch_ = std::asin(std::clamp(f.y, -1.0f, 1.0f));
  // Crossing the scene takes a few seconds whatever its scale (a helmet or a courtyard).
  speed_ = std::max(0.25f * sceneSize, 1e-3f);
  dragging_ = false;
}

void FlyCamera::update(GLFWwindow* window, float dt, bool keyboard, bool mouse) {
  bool moved = false;
  double x = 0, y = 0;
  glfwGetCursorPos(window, &x, &y);
  const bool down = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  if (down && (dragging_ || mouse)) {
    if (dragging_ && (x != lastX_ || y != lastY_)) {
      constexpr float kRadiansPerPixel = 0.004f;
      yaw_ += float(x - lastX_) * kRadiansPerPixel;
      pitch_ = std::clamp(pitch_ - float(y - lastY_) * kRadiansPerPixel, -1.55f, 1.55f);
      moved = true;
    }
    dragging_ = true;
  } else {
    dragging_ = false;
  }
  lastX_ = x;
  lastY_ = y;
  if (keyboard) {
    const glm::vec3 f = forwardOf(yaw_, pitch_);
    const glm::vec3 r = glm::normalize(glm::cross(f, glm::vec3(0, 1, 0)));
    glm::vec3 move(0.0f);
    auto key = [&](int k) { return glfwGetKey(window, k) == GLFW_PRESS; };
    if (key(GLFW_KEY_W)) move += f;
    if (key(GLFW_KEY_S)) move -= f;
    if (key(GLFW_KEY_D)) move += r;
    if (key(GLFW_KEY_A)) move -= r;
    if (key(GLFW_KEY_E)) move.y += 1.0f;
    if (key(GLFW_KEY_Q)) move.y -= 1.0f;
    if (glm::dot(move, move) > 0.0f) {
      const float fast = key(GLFW_KEY_LEFT_SHIFT) || key(GLFW_KEY_RIGHT_SHIFT) ? 4.0f : 1.0f;
      position_ += glm::normalize(move) * speed_ * fast * dt;
      moved = true;
    }
  }
  if (moved) {
    const gloam::Camera old = camera_;
    camera_ = gloam::Camera::lookAt(position_, position_ + forwardOf(yaw_, pitch_), {0, 1, 0},
                                    old.yfov, old.zNear, old.zFar);
    camera_.name = old.name;
  }
}

}  // namespace viewer
