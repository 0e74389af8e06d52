#include "frame/lights.h"

#include <cmath>
#include <string>

#include "gloam/error.hpp"
#include "shared/brdf.h"

namespace gloam {

glm::vec4 spotBoundingSphere(glm::vec3 apex, glm::vec3 dir, float range, float outer) {
  const float c = std::cos(outer);
  if (outer <= 0.785398163f) {
    // Narrow cone: the apex and the rim lie on a sphere of radius R / (2 cos θ) centred on
    // the axis, which also contains the cap (its tip is at R <= 2 x that radius).
    const float r = range / (2.0f * c);
    return glm::vec4(apex + dir * r, r);
  }
  // Wide cone: centre on the rim circle's plane; the apex (R cos θ away) and the tip
  // (R (1 - cos θ) away) are within R sin θ for θ in (45°, 90°].
  return glm::vec4(apex + dir * (range * c), range * std::sin(outer));
}

PackedLights packLights(const std::vector<Light>& lights, float cutoff) {
  if (lights.size() > kMaxLights)
    throw Error("too many lights: " + std::to_string(lights.size()) + " (at most " +
                std::to_string(kMaxLights) + ")");
  PackedLights out;
  out.lights.reserve(lights.size());
  auto pack = [&](const Light& l) {
    shared::GpuLight g{};
    const glm::vec3 ci = l.color * l.intensity;
    glm::vec3 dir =
        glm::length(l.direction) > 0.0f ? glm::normalize(l.direction) : glm::vec3(0, 0, -1);
    g.colorIntensity = glm::vec4(ci, 0.0f);
    if (l.type == LightType::Directional) {
      g.directionType = glm::vec4(dir, float(GLOAM_LIGHT_DIRECTIONAL));
      return g;
    }
    float range = l.range > 0.0f ? l.range : shared::lightRangeFromIntensity(ci, cutoff);
    g.positionRange = glm::vec4(l.position, range);
    if (l.type == LightType::Spot) {
      const float cosOuter = std::cos(l.outerConeAngle);
      const float cosInner = std::cos(l.innerConeAngle);
      const float scale = 1.0f / std::max(cosInner - cosOuter, 0.001f);
      g.spot = glm::vec4(scale, -cosOuter * scale, 0.0f, 0.0f);
      g.directionType = glm::vec4(dir, float(GLOAM_LIGHT_SPOT));
      g.cullSphere = spotBoundingSphere(l.position, dir, range, l.outerConeAngle);
    } else {
      g.directionType = glm::vec4(dir, float(GLOAM_LIGHT_POINT));
      g.cullSphere = glm::vec4(l.position, range);
    }
    return g;
  };
  for (const Light& l : lights)
    if (l.type == LightType::Directional) out.lights.push_back(pack(l));
  out.directionalCount = uint32_t(out.lights.size());
  for (const Light& l : lights)
    if (l.type != LightType::Directional) out.lights.push_back(pack(l));
  return out;
}

}  // namespace gloam
