// CPU reference for the lighting passes, in double precision: pixel -> world position
// reconstruction, brute-force light/point reach (the truth tiled culling is checked
// against), and the shading sum a GPU shading pass computes with the float BRDF.
#pragma once
#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

#include "frame/lights.h"
#include "gloam/scene.hpp"
#include "shared/gpu_types.h"

namespace gloam::reference {

// The view-space point at view distance t = 1 (z = -1) seen through image position
// (px, py): continuous coordinates in pixels, x right and y down, pixel (x, y) covering
// [x, x + 1) x [y, y + 1), so its centre is (x + 0.5, y + 0.5). Same yfov and aspect
// (width / height) as Camera::projection(). Orthographic cameras: the point at t = 1 on the
// pixel's (parallel) view ray.
glm::dvec3 viewRay(const Camera& cam, uint32_t width, uint32_t height, double px, double py);

// World position of pixel (x, y)'s centre at linear view depth `viewDepth` (the depth AOV:
// t = -z_view, not the Euclidean distance to the camera), for either projection.
glm::dvec3 worldPosition(const Camera& cam, uint32_t width, uint32_t height, uint32_t x, uint32_t y,
                         double viewDepth);

// True when `l` gives non-zero radiance at `p` for some normal (the set a light-culling pass
// must never miss): directional lights always; point lights strictly inside their range;
// spot lights strictly inside their range and their outer cone. A light exactly at p counts
// (lightEvaluate then lights along the normal, which some normal puts inside the cone).
bool lightReaches(const shared::GpuLight& l, glm::dvec3 p);

// Brute force: the indices into lights.lights of the local (point and spot) lights that
// reach p, ascending.
std::vector<uint32_t> lightsReaching(const PackedLights& lights, glm::dvec3 p);

struct Surface {
  glm::dvec3 position{0.0};
  glm::dvec3 normal{0.0, 0.0, 1.0};  // unit, as the G-buffer decodes it
  glm::dvec3 baseColor{1.0};
  double metallic = 0.0;
  double roughness = 1.0;
  glm::dvec3 emissive{0.0};
};

struct Ambient {
  glm::dvec3 sky{0.0};
  glm::dvec3 ground{0.0};
};

// Outgoing radiance towards cameraPos: emissive + hemispherical ambient x ao + every light's
// lightEvaluate, the double-precision twin of the GPU shading pass. Lights that do not reach
// the surface contribute exactly 0, so summing all of them equals summing the culled list.
// `visibility`: empty, or one factor per packed light (the shadow reference's 0 or 1 for the
// lights a frame shadows, 1 for the rest) that scales that light's lobes.
glm::dvec3 shade(const PackedLights& lights, const Ambient& ambient, const Surface& surface,
                 glm::dvec3 cameraPos, double ao = 1.0, const std::vector<double>& visibility = {});

// The diffuse part of shade() (what ShadingPass writes for SSR's diffuse-only option):
// emissive + the ambient's diffuse part + every light's diffuse lobe, seen from cameraPos
// (the lobe's (1 - F) weight depends on the half vector).
glm::dvec3 shadeDiffuse(const PackedLights& lights, const Ambient& ambient, const Surface& surface,
                        glm::dvec3 cameraPos, double ao = 1.0,
                        const std::vector<double>& visibility = {});

}  // namespace gloam::reference
