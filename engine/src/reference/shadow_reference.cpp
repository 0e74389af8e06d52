#include "reference/shadow_reference.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "gloam/error.hpp"
#include "reference/brdf_double.h"
#include "reference/embree_scene.h"
#include "reference/lighting_reference.h"
#include "reference/parallel_rows.h"

namespace gloam::reference {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

double weightOf(const shared::GpuLight& l, glm::dvec3 p, glm::dvec3 n) {
  return shared_d::lightShadowWeight(p, n, glm::dvec3(glm::vec3(l.positionRange)),
                                     glm::dvec3(glm::vec3(l.directionType)), l.directionType.w,
                                     glm::dvec3(glm::vec3(l.colorIntensity)), l.positionRange.w,
                                     l.spot.x, l.spot.y);
}
}  // namespace

void markShadowedLights(PackedLights& packed, const std::vector<Light>& sceneLights,
                        const std::vector<uint32_t>& shadowed) {
  // Packed order (packLights): directional lights first, then the rest, each in scene order.
  std::vector<uint32_t> packedOf(sceneLights.size());
  uint32_t next = 0;
  for (uint32_t i = 0; i < sceneLights.size(); ++i)
    if (sceneLights[i].type == LightType::Directional) packedOf[i] = next++;
  for (uint32_t i = 0; i < sceneLights.size(); ++i)
    if (sceneLights[i].type != LightType::Directional) packedOf[i] = next++;
  if (packed.lights.size() != sceneLights.size())
    throw Error("markShadowedLights: " + std::to_string(packed.lights.size()) +
                " packed lights for " + std::to_string(sceneLights.size()) + " scene lights");
  for (shared::GpuLight& l : packed.lights) l.spot.z = l.spot.w = 0.0f;
  for (uint32_t s : shadowed) {
    if (s >= sceneLights.size())
      throw Error("markShadowedLights: shadowed light " + std::to_string(s) +
                  " is past the scene's " + std::to_string(sceneLights.size()) + " lights");
    packed.lights[packedOf[s]].spot.w = 1.0f;
  }
}

namespace detail {

double shadowRay(const EmbreeScene& embree, const shared::GpuLight& l, glm::dvec3 p, glm::dvec3 n,
                 double eps, double* hitDistance) {
  if (hitDistance) *hitDistance = kInf;
  glm::dvec3 dir;
  double tfar = kInf;
  if (l.directionType.w > 1.5) {
    dir = -glm::normalize(glm::dvec3(glm::vec3(l.directionType)));
  } else {
    const glm::dvec3 toLight = glm::dvec3(glm::vec3(l.positionRange)) - p;
    const double d = glm::length(toLight);
    if (!(d > eps)) return 1.0;  // at the light: nothing can stand between
    dir = toLight / d;
    tfar = d - eps;
  }
  if (!std::isfinite(dir.x + dir.y + dir.z)) return 1.0;
  // Off the surface on the light's side (a receiver lit from behind its shading normal keeps
  // the offset along -n, so the ray does not start inside what it leaves).
  const glm::dvec3 o = p + (glm::dot(n, dir) >= 0.0 ? n : -n) * eps;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = rayHit(o, dir, eps, tfar);
  // The nearest hit, not any hit: the metrics want the blocker's distance (contacts).
  rtcIntersect1(embree.scene(), &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return 1.0;
  if (hitDistance) *hitDistance = double(rh.ray.tfar);
  return 0.0;
}

}  // namespace detail

struct ShadowTracer::Impl {
  detail::EmbreeScene embree;
  explicit Impl(const Scene& scene)
      : embree(scene, {"ShadowTracer",
                       // The shadow pass draws both faces: a caster's back faces block too.
                       "this Embree build culls back faces; the shadow reference needs "
                       "two-sided occluders",
                       // Corner normals: the shadow-terminator origin below.
                       /*cornerAttributes=*/true}) {}

  // The shadow ray's origin for the surface the pixel shows at p (seen from `eye` along `dir`):
  // on a smooth-shaded mesh, lifted off its flat triangle onto the surface its vertex normals
  // describe (Hanika 2021, "Hacking the Shadow Terminator", Ray Tracing Gems II ch. 4:
  // p' = p - sum_i b_i min(0, (p - P_i).n_i) n_i), so a facet lit through its shading normal
  // near the terminator is not shadowed by its neighbour (the engine's smooth G-buffer normal
  // lights it). A flat triangle gives p' = p. p itself when the view ray does not land on p.
  glm::dvec3 terminatorOrigin(glm::dvec3 eye, glm::dvec3 p, glm::dvec3 n, double depth) const {
    const glm::dvec3 d = p - eye;
    const double len = glm::length(d);
    if (!(len > 0.0)) return p;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh = detail::rayHit(eye, d / len, 0.0, len * 1.01 + 1e-3 * depth);
    rtcIntersect1(embree.scene(), &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return p;
    const glm::dvec3 hp = eye + d / len * double(rh.ray.tfar);
    if (glm::length(hp - p) > 1e-3 * std::max(depth, 1e-6)) return p;  // another surface
    RTCGeometry geom = rtcGetGeometry(embree.scene(), rh.hit.geomID);
    const auto* vb =
        static_cast<const float*>(rtcGetGeometryBufferData(geom, RTC_BUFFER_TYPE_VERTEX, 0));
    const auto* ib =
        static_cast<const unsigned*>(rtcGetGeometryBufferData(geom, RTC_BUFFER_TYPE_INDEX, 0));
    const detail::EmbreeScene::Geometry& g = embree.geometry(rh.hit.geomID);
    if (!vb || !ib || g.normal.size() < size_t(rh.hit.primID) * 3 + 3) return p;
    const double b[3] = {1.0 - double(rh.hit.u) - double(rh.hit.v), double(rh.hit.u),
                         double(rh.hit.v)};
    glm::dvec3 vn[3], vp[3], mean(0.0);
    for (int k = 0; k < 3; ++k) {
      const unsigned vi = ib[size_t(rh.hit.primID) * 3 + k];
      vp[k] = glm::dvec3(vb[vi * 3], vb[vi * 3 + 1], vb[vi * 3 + 2]);
      vn[k] = glm::dvec3(g.normal[size_t(rh.hit.primID) * 3 + k]);
      const double l = glm::length(vn[k]);
      if (!(l > 0.0) || !std::isfinite(l)) return p;
      vn[k] /= l;
      mean += b[k] * vn[k];
    }
    // The side the pixel's normal is on (a two-sided surface seen from behind flips it).
    const double side = glm::dot(mean, n) < 0.0 ? -1.0 : 1.0;
    glm::dvec3 q = p;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 nk = side * vn[k];
      q -= b[k] * std::min(0.0, glm::dot(p - vp[k], nk)) * nk;
    }
    return std::isfinite(q.x + q.y + q.z) ? q : p;
  }
};

ShadowTracer::ShadowTracer(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}
ShadowTracer::~ShadowTracer() = default;

double ShadowTracer::visibility(const shared::GpuLight& l, glm::dvec3 p, glm::dvec3 n,
                                double viewDepth, double* hitDistance) const {
  const double len = glm::length(n);
  if (!(len > 0.0) || !std::isfinite(len)) {
    if (hitDistance) *hitDistance = kInf;
    return 1.0;
  }
  const double eps = 1e-4 * std::max({glm::length(p), viewDepth, 1e-6});
  return detail::shadowRay(impl_->embree, l, p, n / len, eps, hitDistance);
}

ShadowVisibility ShadowTracer::image(const Camera& cam, const ImageData& depthAov,
                                     const ImageData& normalAov, const PackedLights& lights) const {
  const uint32_t w = depthAov.width, h = depthAov.height;
  if (depthAov.channelCount() != 1 || depthAov.pixels.size() != size_t(w) * h)
    throw Error("ShadowTracer::image: the depth AOV must have 1 channel of " + std::to_string(w) +
                "x" + std::to_string(h) + " values (has " +
                std::to_string(depthAov.channelCount()) + " channels, " +
                std::to_string(depthAov.pixels.size()) + " values)");
  if (normalAov.width != w || normalAov.height != h || normalAov.channelCount() != 3 ||
      normalAov.pixels.size() != size_t(w) * h * 3)
    throw Error("ShadowTracer::image: the normal AOV is " + std::to_string(normalAov.width) + "x" +
                std::to_string(normalAov.height) + " with " +
                std::to_string(normalAov.channelCount()) + " channels; expected " +
                std::to_string(w) + "x" + std::to_string(h) + " with 3 (X, Y, Z)");
  ShadowVisibility out;
  out.width = w;
  out.height = h;
  out.visibility.layer = "shadow_reference";
  out.visibility.width = w;
  out.visibility.height = h;
  out.visibility.channels = {"Y"};
  out.visibility.type = PixelType::Half;
  out.visibility.pixels.assign(size_t(w) * h, 1.0f);
  out.measured.assign(size_t(w) * h, 0);
  out.occluderPixels.assign(size_t(w) * h, std::numeric_limits<float>::infinity());
  std::vector<uint32_t> shadowed;
  for (uint32_t i = 0; i < lights.lights.size(); ++i)
    if (lights.lights[i].spot.w > 0.5f) shadowed.push_back(i);
  if (w == 0 || h == 0 || shadowed.empty()) return out;
  // World size of one pixel at view depth 1 (perspective) or at any depth (orthographic).
  const double pixelAt1 = cam.orthographic ? 2.0 * double(cam.ymag) / double(h)
                                           : 2.0 * std::tan(0.5 * double(cam.yfov)) / double(h);
  forEachRowParallel(h, [&](uint32_t y) {
    for (uint32_t x = 0; x < w; ++x) {
      const size_t i = size_t(y) * w + x;
      const double depth = depthAov.pixels[i];
      if (!(depth > 0.0) || !std::isfinite(depth)) continue;
      glm::dvec3 n(normalAov.pixels[i * 3], normalAov.pixels[i * 3 + 1],
                   normalAov.pixels[i * 3 + 2]);
      const double len = glm::length(n);
      if (!(len > 0.0) || !std::isfinite(len)) continue;
      n /= len;
      const glm::dvec3 surface = worldPosition(cam, w, h, x, y, depth);
      const glm::dvec3 eye = cam.orthographic ? surface - glm::dvec3(cam.forward()) * (depth + 1.0)
                                              : glm::dvec3(cam.position());
      const glm::dvec3 p = impl_->terminatorOrigin(eye, surface, n, depth);
      const double footprint = pixelAt1 * (cam.orthographic ? 1.0 : depth);
      double weight = 0.0, lit = 0.0, nearest = kInf;
      for (uint32_t k : shadowed) {
        const double wt = weightOf(lights.lights[k], surface, n);
        if (!(wt > 0.0) || !std::isfinite(wt)) continue;
        double hit = kInf;
        lit += wt * visibility(lights.lights[k], p, n, depth, &hit);
        weight += wt;
        nearest = std::min(nearest, hit);
      }
      if (!(weight > 0.0)) continue;
      out.measured[i] = 1;
      out.visibility.pixels[i] = float(std::clamp(lit / weight, 0.0, 1.0));
      if (std::isfinite(nearest) && footprint > 0.0)
        out.occluderPixels[i] = float(nearest / footprint);
    }
  });
  return out;
}

}  // namespace gloam::reference
