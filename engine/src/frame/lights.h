#pragma once
#include <vector>

#include "gloam/scene.hpp"
#include "shared/gpu_types.h"

namespace gloam {

// The scene's lights as the GPU and the CPU references see them: directional lights
// first, then point and spot lights with an effective range and a culling sphere.
struct PackedLights {
  std::vector<shared::GpuLight> lights;
  uint32_t directionalCount = 0;
  uint32_t localCount() const { return uint32_t(lights.size()) - directionalCount; }
};

inline constexpr uint32_t kMaxLights = 1u << 20;

// `cutoff`: the illuminance at which a light without a range stops (see
// lightRangeFromIntensity). Throws gloam::Error for more than kMaxLights lights.
PackedLights packLights(const std::vector<Light>& lights, float cutoff);

// Bounding sphere of a spot light's lit region (a cone of half-angle `outer` capped by a
// sphere of radius `range`): the smallest sphere through the apex and the cap's rim for
// narrow cones, else the sphere around the cap's rim circle.
glm::vec4 spotBoundingSphere(glm::vec3 apex, glm::vec3 dir, float range, float outer);

}  // namespace gloam
