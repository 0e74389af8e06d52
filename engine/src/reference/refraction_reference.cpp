#include "reference/refraction_reference.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "gloam/error.hpp"
#include "reference/embree_scene.h"
#include "reference/lighting_reference.h"
#include "reference/parallel_rows.h"

namespace gloam::reference {

const char* toString(RefractionClass c) {
  switch (c) {
    case RefractionClass::NotTransmitting:
      return "not_transmitting";
    case RefractionClass::Visible:
      return "visible";
    case RefractionClass::Hidden:
      return "hidden";
    case RefractionClass::OffScreen:
      return "off_screen";
    case RefractionClass::Miss:
      return "miss";
    case RefractionClass::Internal:
      return "internal";
  }
  return "?";
}

namespace {

struct Hit {
  bool hit = false;
  double t = 0.0;
  glm::dvec3 normal{0.0};  // shading normal, unit (geometric where it has none)
  uint32_t material = 0;
  glm::mat4 transform{1.0f};
};

Hit intersect(const detail::EmbreeScene& embree, const Scene& scene, glm::dvec3 o, glm::dvec3 d,
              double tnear) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = detail::rayHit(o, d, tnear);
  rtcIntersect1(embree.scene(), &context, &rh);
  Hit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  h.hit = true;
  h.t = rh.ray.tfar;
  const detail::EmbreeScene::Geometry& g = embree.geometry(rh.hit.geomID);
  h.material = g.material;
  h.transform = scene.draws[g.draw].transform;
  glm::dvec3 n(0.0);
  if (!g.normal.empty()) n = glm::dvec3(g.normalAt(rh.hit.primID, rh.hit.u, rh.hit.v));
  if (!(glm::length(n) > 0.0)) n = glm::dvec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  const double len = glm::length(n);
  h.normal = len > 0.0 && std::isfinite(len) ? n / len : -d;
  return h;
}

// Snell's law for unit d arriving at a surface with unit normal n facing d's origin, eta =
// n_from / n_to; false on total internal reflection.
bool refractRay(glm::dvec3 d, glm::dvec3 n, double eta, glm::dvec3& out) {
  const double cosI = -glm::dot(d, n);
  const double k = 1.0 - eta * eta * (1.0 - cosI * cosI);
  if (k < 0.0) return false;
  out = glm::normalize(eta * d + (eta * cosI - std::sqrt(k)) * n);
  return true;
}

}  // namespace

struct RefractionTracer::Impl {
  detail::EmbreeScene glass;
  detail::EmbreeScene opaque;
  Scene scene;  // a copy of the draws and materials: the caller's need not outlive us

  explicit Impl(const Scene& s)
      : glass(s, {"RefractionTracer", "this Embree build culls back faces",
                  /*cornerAttributes=*/true, /*transmittingOnly=*/true}),
        opaque(s, {"RefractionTracer", "this Embree build culls back faces"}),
        scene(s) {}
};

RefractionTracer::RefractionTracer(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}

RefractionTracer::~RefractionTracer() = default;

RefractionReference RefractionTracer::trace(const Camera& cam, const ImageData& depthAov) const {
  const uint32_t w = depthAov.width, h = depthAov.height;
  if (depthAov.channelCount() != 1 || depthAov.pixels.size() != size_t(w) * h)
    throw Error("RefractionTracer::trace: the depth AOV must have 1 channel of " +
                std::to_string(w) + "x" + std::to_string(h) + " pixels");
  RefractionReference out;
  const size_t n = size_t(w) * h;
  out.cls.assign(n, RefractionClass::NotTransmitting);
  out.truePixel.assign(n, glm::vec2(-1.0f));
  out.modelPixel.assign(n, glm::vec2(-1.0f));
  out.chordPixel.assign(n, glm::vec2(-1.0f));
  out.material.assign(n, 0u);
  if (n == 0) return out;
  const Impl& im = *impl_;
  const double aspect = double(w) / double(h);
  const glm::dmat4 view = glm::dmat4(cam.view());
  const glm::dmat4 viewProj = glm::dmat4(cam.projection(float(aspect))) * view;
  const glm::dmat4 world = glm::dmat4(cam.world);
  const glm::dvec3 forward(cam.forward());

  auto project = [&](glm::dvec3 p, double* viewDepth) {
    const glm::dvec4 clip = viewProj * glm::dvec4(p, 1.0);
    *viewDepth = -(view * glm::dvec4(p, 1.0)).z;
    if (!(clip.w > 0.0) || !(*viewDepth > 0.0)) return glm::dvec2(-1e9);
    return glm::dvec2((clip.x / clip.w + 1.0) * 0.5 * w, (clip.y / clip.w + 1.0) * 0.5 * h);
  };

  auto tracePixel = [&](size_t i, uint32_t x, uint32_t y) {
    // The pixel centre's view ray, in world space (either projection).
    const glm::dvec3 pv = viewRay(cam, w, h, x + 0.5, y + 0.5);
    glm::dvec3 o, d;
    if (cam.orthographic) {
      o = glm::dvec3(world * glm::dvec4(pv.x, pv.y, 0.0, 1.0));
      d = forward;
    } else {
      o = glm::dvec3(world[3]);
      d = glm::normalize(glm::dvec3(world * glm::dvec4(pv, 0.0)));
    }
    const double depth = depthAov.pixels[i];
    const Hit g = intersect(im.glass, im.scene, o, d, double(cam.zNear) * 0.5);
    if (!g.hit) return;
    const double glassDepth = g.t * glm::dot(d, forward);
    if (depth > 0.0 && std::isfinite(depth) && glassDepth >= depth * (1.0 - 1e-4)) return;
    const Material& m = im.scene.materials[g.material];
    glm::dvec3 nrm = glm::dot(g.normal, d) > 0.0 ? -g.normal : g.normal;  // faces the eye
    const glm::dvec3 p = o + d * g.t;
    const double scale = std::cbrt(std::abs(double(glm::determinant(glm::mat3(g.transform)))));
    const double thickness = std::max(double(m.thickness), 0.0) * scale;
    const double ior = std::max(double(m.ior), 1.0);
    out.cls[i] = RefractionClass::Miss;
    out.material[i] = g.material;
    const double eps = 1e-5 * std::max(g.t, glm::length(p));

    // The engine's model: a slab of `thickness` left parallel to the view ray.
    glm::dvec3 r1 = d, exitModel = p, exitChord = p;
    if (thickness > 0.0 && refractRay(d, nrm, 1.0 / ior, r1)) {
      const double cosT = -glm::dot(r1, nrm);
      exitModel = p + r1 * (thickness / std::max(cosT, 0.05));
      exitChord = p + r1 * (thickness * std::max(cosT, 0.0));
    }
    // As translucent.frag: from the exit point along the view ray to the view depth of the
    // opaque surface where the exit point projects.
    auto modelRead = [&](glm::dvec3 exit) {
      double exitDepth = 0.0;
      glm::dvec2 px = project(exit, &exitDepth);
      if (thickness <= 0.0 || px.x < -1e8) return px;
      const uint32_t ex = uint32_t(std::clamp(px.x, 0.0, double(w) - 1.0));
      const uint32_t ey = uint32_t(std::clamp(px.y, 0.0, double(h) - 1.0));
      const double behind = depthAov.pixels[size_t(ey) * w + ex];
      const double along = glm::dot(d, forward);
      if (!(behind > 0.0) || !(along > 1e-3)) return px;
      double unused;
      const glm::dvec2 q = project(exit + d * (std::max(behind - exitDepth, 0.0) / along), &unused);
      return q.x < -1e8 ? px : q;
    };
    out.modelPixel[i] = glm::vec2(modelRead(exitModel));
    out.chordPixel[i] = glm::vec2(modelRead(exitChord));

    // The truth: through the real glass. Thin-walled: straight on.
    glm::dvec3 from = p, dir = d;
    if (thickness > 0.0) {
      const Hit back = intersect(im.glass, im.scene, p + r1 * eps, r1, eps);
      if (back.hit) {
        const glm::dvec3 e = p + r1 * (eps + back.t);
        const glm::dvec3 nIn = glm::dot(back.normal, r1) < 0.0 ? back.normal : -back.normal;
        glm::dvec3 r2;
        if (!refractRay(r1, nIn, ior, r2)) {
          out.cls[i] = RefractionClass::Internal;
          return;
        }
        from = e;
        dir = r2;
      } else {
        from = exitModel;  // an open surface: the slab is all there is to trace
        dir = d;
      }
    }
    const Hit hit = intersect(im.opaque, im.scene, from + dir * eps, dir, eps);
    if (!hit.hit) return;  // Miss
    const glm::dvec3 hp = from + dir * (eps + hit.t);
    double tH = 0.0;
    const glm::dvec2 px = project(hp, &tH);
    if (!(px.x >= 0.0 && px.x < double(w) && px.y >= 0.0 && px.y < double(h))) {
      out.cls[i] = RefractionClass::OffScreen;
      return;
    }
    const uint32_t hx = std::min(uint32_t(px.x), w - 1), hy = std::min(uint32_t(px.y), h - 1);
    const double dz = depthAov.pixels[size_t(hy) * w + hx];
    if (std::abs(tH - dz) <= 0.02 * dz) {  // scale-free, as ReflectionTracer
      out.cls[i] = RefractionClass::Visible;
      out.truePixel[i] = glm::vec2(px);
    } else {
      out.cls[i] = RefractionClass::Hidden;
    }
  };

  forEachRowParallel(h, [&](uint32_t y) {
    for (uint32_t x = 0; x < w; ++x) tracePixel(size_t(y) * w + x, x, y);
  });
  out.transmitting = 0;
  for (RefractionClass c : out.cls) out.transmitting += c != RefractionClass::NotTransmitting;
  return out;
}

}  // namespace gloam::reference
