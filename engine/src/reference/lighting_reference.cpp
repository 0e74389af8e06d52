#include "reference/lighting_reference.h"

#include <cmath>

#include "reference/brdf_double.h"

namespace gloam::reference {

glm::dvec3 viewRay(const Camera& cam, uint32_t width, uint32_t height, double px, double py) {
  // Inverse of Camera::projection() + the Vulkan viewport transform at t = 1 (clip.w = 1):
  // ndc.x = x f / aspect, ndc.y = -y f (clip y points down), pixel = (ndc + 1) / 2 x size.
  const double tanHalf = std::tan(double(cam.yfov) * 0.5);
  const double aspect = double(width) / double(height);
  const double ndcX = 2.0 * px / double(width) - 1.0;
  const double ndcY = 2.0 * py / double(height) - 1.0;
  if (cam.orthographic) {
    const double ymag = cam.ymag;  // half the view volume's height
    return {ndcX * aspect * ymag, -ndcY * ymag, -1.0};
  }
  return {ndcX * aspect * tanHalf, -ndcY * tanHalf, -1.0};
}

glm::dvec3 worldPosition(const Camera& cam, uint32_t width, uint32_t height, uint32_t x, uint32_t y,
                         double viewDepth) {
  glm::dvec3 view = viewRay(cam, width, height, x + 0.5, y + 0.5);
  if (cam.orthographic)
    view.z = -viewDepth;  // parallel rays: x and y do not grow with depth
  else
    view *= viewDepth;
  return glm::dvec3(glm::dmat4(cam.world) * glm::dvec4(view, 1.0));
}

bool lightReaches(const shared::GpuLight& l, glm::dvec3 p) {
  const double type = l.directionType.w;
  if (type > 1.5) return true;  // directional
  const glm::dvec3 toLight = glm::dvec3(glm::vec3(l.positionRange)) - p;
  const double d2 = glm::dot(toLight, toLight);
  const double range = l.positionRange.w;
  // The same strict test as lightEvaluate: range 0 reaches nothing.
  if (!(d2 < range * range)) return false;
  if (type < 0.5) return true;   // point
  if (!(d2 > 0.0)) return true;  // at the apex: a normal along -direction is inside the cone
  const glm::dvec3 lv = toLight / std::sqrt(d2);
  const double cd = glm::dot(glm::dvec3(glm::vec3(l.directionType)), -lv);
  return shared_d::lightSpotAttenuation(cd, l.spot.x, l.spot.y) > 0.0;
}

std::vector<uint32_t> lightsReaching(const PackedLights& lights, glm::dvec3 p) {
  std::vector<uint32_t> out;
  for (uint32_t i = lights.directionalCount; i < lights.lights.size(); ++i)
    if (lightReaches(lights.lights[i], p)) out.push_back(i);
  return out;
}

namespace {
// Every light's lobes at the surface; the packed (float) light parameters are the input both
// precisions share.
template <typename Add>
void forEachLightLobes(const PackedLights& lights, const Surface& s, glm::dvec3 cameraPos,
                       const std::vector<double>& visibility, Add add) {
  const glm::dvec3 v = glm::normalize(cameraPos - s.position);
  for (size_t i = 0; i < lights.lights.size(); ++i) {
    const shared::GpuLight& l = lights.lights[i];
    const double vis = i < visibility.size() ? visibility[i] : 1.0;
    if (!(vis > 0.0)) continue;
    shared_d::BrdfLobes b = shared_d::lightEvaluateLobes(
        s.position, s.normal, v, s.baseColor, s.metallic, s.roughness,
        glm::dvec3(glm::vec3(l.positionRange)), glm::dvec3(glm::vec3(l.directionType)),
        l.directionType.w, glm::dvec3(glm::vec3(l.colorIntensity)), l.positionRange.w, l.spot.x,
        l.spot.y);
    b.diffuse *= vis;
    b.specular *= vis;
    add(b);
  }
}
}  // namespace

glm::dvec3 shade(const PackedLights& lights, const Ambient& ambient, const Surface& s,
                 glm::dvec3 cameraPos, double ao, const std::vector<double>& visibility) {
  glm::dvec3 c = s.emissive + shared_d::ambientEvaluate(s.normal, s.baseColor, s.metallic,
                                                        ambient.sky, ambient.ground, ao);
  forEachLightLobes(lights, s, cameraPos, visibility,
                    [&](const shared_d::BrdfLobes& b) { c += b.diffuse + b.specular; });
  return c;
}

glm::dvec3 shadeDiffuse(const PackedLights& lights, const Ambient& ambient, const Surface& s,
                        glm::dvec3 cameraPos, double ao, const std::vector<double>& visibility) {
  glm::dvec3 c = s.emissive + shared_d::ambientDiffuse(s.normal, s.baseColor, s.metallic,
                                                       ambient.sky, ambient.ground, ao);
  forEachLightLobes(lights, s, cameraPos, visibility,
                    [&](const shared_d::BrdfLobes& b) { c += b.diffuse; });
  return c;
}

}  // namespace gloam::reference
