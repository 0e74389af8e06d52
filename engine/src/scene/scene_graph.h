#pragma once
// What the glTF loader and Scene::animate share: how a node's world matrix places a camera.
#include <optional>

#include <glm/glm.hpp>

namespace gloam {

// Camera::world is a rigid transform: the node's view direction (-Z) and up (+Y) are kept,
// scale and shear dropped; a mirroring node cannot be represented, so +X follows from Y x Z.
// Empty when the matrix is degenerate (no view direction, or up along it).
std::optional<glm::mat4> cameraPlacement(const glm::mat4& world);

}  // namespace gloam
