#include "frame/shadows.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "shared/depth.h"

namespace gloam {

namespace {

std::string number(float v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", double(v));
  return b;
}

// A right-handed view looking along `dir` from `eye` with a fixed world up, so the map's
// texel grid does not turn with the camera.
glm::mat4 lightView(glm::vec3 eye, glm::vec3 dir) {
  const glm::vec3 up = std::abs(dir.y) < 0.99f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 f = glm::normalize(dir);
  const glm::vec3 r = glm::normalize(glm::cross(f, up));
  const glm::vec3 u = glm::cross(r, f);
  glm::mat4 m(1.0f);
  m[0][0] = r.x, m[1][0] = r.y, m[2][0] = r.z;
  m[0][1] = u.x, m[1][1] = u.y, m[2][1] = u.z;
  m[0][2] = -f.x, m[1][2] = -f.y, m[2][2] = -f.z;
  m[3][0] = -glm::dot(r, eye), m[3][1] = -glm::dot(u, eye), m[3][2] = glm::dot(f, eye);
  return m;
}

std::array<glm::vec3, 8> corners(const Bounds& b) {
  std::array<glm::vec3, 8> c;
  for (int i = 0; i < 8; ++i)
    c[size_t(i)] = {i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z};
  return c;
}

// The camera slice [t0, t1] of view distance: its 8 corners.
std::array<glm::vec3, 8> sliceCorners(const Camera& cam, float aspect, float t0, float t1) {
  const glm::vec3 pos(cam.world[3]);
  const glm::vec3 right = glm::normalize(glm::vec3(cam.world[0]));
  const glm::vec3 up = glm::normalize(glm::vec3(cam.world[1]));
  const glm::vec3 fwd = -glm::normalize(glm::vec3(cam.world[2]));
  std::array<glm::vec3, 8> c;
  for (int i = 0; i < 8; ++i) {
    const float t = i & 4 ? t1 : t0;
    const float hh = cam.orthographic ? cam.ymag : t * std::tan(0.5f * cam.yfov);
    const float hw = hh * aspect;
    c[size_t(i)] = pos + fwd * t + right * (i & 1 ? hw : -hw) + up * (i & 2 ? hh : -hh);
  }
  return c;
}

struct Plane {
  glm::vec3 n;
  float d;  // inside: dot(n, p) + d >= 0
};

// A convex polygon on the stack: a quad clipped by six planes gains at most one vertex per
// plane (10), so this runs every frame for every draw without allocating.
struct Polygon {
  std::array<glm::vec3, 12> v;
  size_t n = 0;
};

// Sutherland-Hodgman: the part of the convex polygon `poly` on the inside of `pl`.
Polygon clip(const Polygon& poly, const Plane& pl) {
  Polygon out;
  for (size_t i = 0; i < poly.n; ++i) {
    const glm::vec3 a = poly.v[i], b = poly.v[(i + 1) % poly.n];
    const float da = glm::dot(pl.n, a) + pl.d, db = glm::dot(pl.n, b) + pl.d;
    if (da >= 0.0f) out.v[out.n++] = a;
    if ((da >= 0.0f) != (db >= 0.0f)) out.v[out.n++] = a + (b - a) * (da / (da - db));
  }
  return out;
}

}  // namespace

float nearestVisibleDistance(const std::vector<Bounds>& boxes, const Camera& camera, float aspect,
                             float zNear, float zFar) {
  // The frustum's six planes from its corners (bit 0: right, bit 1: up, bit 2: far), each
  // turned so the frustum's centre is inside; perspective and orthographic alike.
  const std::array<glm::vec3, 8> c = sliceCorners(camera, aspect, zNear, zFar);
  glm::vec3 centre(0.0f);
  for (const glm::vec3& p : c) centre += p / 8.0f;
  const int faces[6][3] = {{0, 2, 4}, {1, 3, 5}, {0, 1, 4}, {2, 3, 6}, {0, 1, 2}, {4, 5, 6}};
  std::array<Plane, 6> planes;
  for (int i = 0; i < 6; ++i) {
    const glm::vec3 a = c[size_t(faces[i][0])], b = c[size_t(faces[i][1])], d = c[size_t(faces[i][2])];
    glm::vec3 n = glm::cross(b - a, d - a);
    const float len = glm::length(n);
    n = len > 0.0f ? n / len : glm::vec3(0.0f);
    Plane p{n, -glm::dot(n, a)};
    if (glm::dot(p.n, centre) + p.d < 0.0f) p = {-p.n, -p.d};
    planes[size_t(i)] = p;
  }
  const glm::vec3 pos(camera.world[3]);
  const glm::vec3 fwd = -glm::normalize(glm::vec3(camera.world[2]));
  float best = zFar;
  for (const Bounds& b : boxes) {
    if (b.empty()) continue;
    const std::array<glm::vec3, 8> k = corners(b);
    // The box's faces as quads of its corners (bit 0: x, bit 1: y, bit 2: z).
    const int quads[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                             {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
    for (const auto& q : quads) {
      Polygon poly;
      for (int i = 0; i < 4; ++i) poly.v[poly.n++] = k[size_t(q[i])];
      for (const Plane& pl : planes) {
        if (poly.n == 0) break;
        poly = clip(poly, pl);
      }
      for (size_t i = 0; i < poly.n; ++i) best = std::min(best, glm::dot(poly.v[i] - pos, fwd));
    }
  }
  return std::max(best, zNear);
}

std::vector<float> cascadeSplits(float n, float f, uint32_t cascades) {
  std::vector<float> out;
  constexpr float lambda = 0.75f;
  for (uint32_t i = 1; i <= cascades; ++i) {
    const float x = float(i) / float(cascades);
    const float logSplit = n * std::pow(f / n, x);
    const float uniform = n + (f - n) * x;
    out.push_back(lambda * logSplit + (1.0f - lambda) * uniform);
  }
  out.back() = f;
  return out;
}

ShadowSetup planShadows(PackedLights& packed, const std::vector<Light>& sceneLights,
                        const Camera& camera, float aspect, const Bounds& bounds,
                        const ShadowSettings& s, const FramePlan& plan,
                        const std::vector<Bounds>* receivers) {
  ShadowSetup out;
  for (shared::GpuLight& l : packed.lights) l.spot.z = l.spot.w = 0.0f;
  if (plan.shadowMaps == 0 || bounds.empty()) return out;
  // Scene indices of the packed lights (directional first, then the rest, in scene order).
  std::vector<uint32_t> sceneIndex;
  for (uint32_t i = 0; i < sceneLights.size(); ++i)
    if (sceneLights[i].type == LightType::Directional) sceneIndex.push_back(i);
  for (uint32_t i = 0; i < sceneLights.size(); ++i)
    if (sceneLights[i].type != LightType::Directional) sceneIndex.push_back(i);
  auto name = [&](uint32_t packedIndex) {
    return "light " + std::to_string(packedIndex < sceneIndex.size() ? sceneIndex[packedIndex]
                                                                     : packedIndex);
  };
  auto peak = [](const shared::GpuLight& l) {
    return std::max({l.colorIntensity.x, l.colorIntensity.y, l.colorIntensity.z});
  };
  // The scene light's Light::shadow mark (packed lights beyond the scene's: Auto).
  auto mark = [&](uint32_t packedIndex) {
    return packedIndex < sceneIndex.size() && sceneIndex[packedIndex] < sceneLights.size()
               ? sceneLights[sceneIndex[packedIndex]].shadow
               : Light::Shadow::Auto;
  };
  auto marked = [&](uint32_t packedIndex) {
    return mark(packedIndex) == Light::Shadow::Always ? std::string(", marked gloam_shadow")
                                                      : std::string();
  };
  const uint32_t size = s.mapSize;
  auto tile = [&](uint32_t index) {
    return glm::vec4(float((index % 4) * size), float((index / 4) * size), float(size), 0.0f);
  };

  // The shadowed range of view distance: the camera's near plane to the farthest drawn point
  // in front of it (or the far plane, or ShadowSettings::distance, if nearer).
  const glm::vec3 camPos(camera.world[3]);
  const glm::vec3 fwd = -glm::normalize(glm::vec3(camera.world[2]));
  float farthest = 0.0f;
  for (const glm::vec3& c : corners(bounds)) farthest = std::max(farthest, glm::dot(c - camPos, fwd));
  const float zNear = std::max(camera.zNear, 1e-6f);
  float zFar = farthest;
  if (camera.zFar > 0.0f) zFar = std::min(zFar, camera.zFar);
  if (s.distance > 0.0f) zFar = std::min(zFar, s.distance);
  zFar = std::max(zFar, zNear * 1.001f + 1e-6f);

  uint32_t next = 0;
  // The directional light with cascades: a marked one before the rest, then the brightest;
  // none marked Never.
  uint32_t best = packed.directionalCount;
  for (uint32_t i = 0; i < packed.directionalCount; ++i) {
    if (mark(i) == Light::Shadow::Never) continue;
    if (best == packed.directionalCount) {
      best = i;
      continue;
    }
    const bool a = mark(i) == Light::Shadow::Always, b = mark(best) == Light::Shadow::Always;
    if (a != b ? a : peak(packed.lights[i]) > peak(packed.lights[best])) best = i;
  }
  if (plan.shadowCascades > 0 && best < packed.directionalCount) {
    shared::GpuLight& light = packed.lights[best];
    const glm::vec3 dir = glm::normalize(glm::vec3(light.directionType));
    const glm::mat4 view = lightView(glm::vec3(0.0f), dir);
    // Depth range: every drawn point along the light, so casters outside the slice count.
    float tMin = 1e30f, tMax = -1e30f;
    for (const glm::vec3& c : corners(bounds)) {
      const float t = -(view * glm::vec4(c, 1.0f)).z;
      tMin = std::min(tMin, t), tMax = std::max(tMax, t);
    }
    const float pad = 0.01f * (tMax - tMin) + 1e-4f * std::max(std::abs(tMin), std::abs(tMax)) +
                      1e-6f;
    tMin -= pad, tMax += pad;
    // Where the cascades start: the nearest drawn surface in view, quantized down to 1/8
    // octave (the splits then hold while the camera moves a little), at most half the range.
    float zStart = zNear;
    if (receivers) {
      const float t = nearestVisibleDistance(*receivers, camera, aspect, zNear, zFar);
      const float q = std::exp2(std::floor(std::log2(std::max(t, 1e-30f)) * 8.0f) / 8.0f);
      zStart = std::clamp(q, zNear, std::max(zNear, 0.5f * zFar));
    }
    out.splits = cascadeSplits(zStart, zFar, plan.shadowCascades);
    float t0 = zStart;
    std::string splits;
    for (uint32_t k = 0; k < plan.shadowCascades; ++k) {
      const float t1 = out.splits[k];
      // The slice's bounding sphere: its radius depends on the slice alone (not on the
      // camera's rotation), quantized to 1/8 octaves so small moves keep it.
      const std::array<glm::vec3, 8> sc = sliceCorners(camera, aspect, t0, t1);
      glm::vec3 centre(0.0f);
      for (const glm::vec3& c : sc) centre += c / 8.0f;
      float r = 0.0f;
      for (const glm::vec3& c : sc) r = std::max(r, glm::length(c - centre));
      r = std::exp2(std::ceil(std::log2(std::max(r, 1e-6f)) * 8.0f) / 8.0f);
      // Texel snapping: the centre moves in whole texels of the light's fixed grid, so the
      // rasterized edges stay put as the camera moves.
      const float texel = 2.0f * r / float(size);
      glm::vec3 cl(view * glm::vec4(centre, 1.0f));
      cl.x = std::floor(cl.x / texel) * texel;
      cl.y = std::floor(cl.y / texel) * texel;
      glm::mat4 proj(1.0f);
      proj[0][0] = 1.0f / r;
      proj[1][1] = 1.0f / r;
      proj[3][0] = -cl.x / r;
      proj[3][1] = -cl.y / r;
      // Reversed-Z orthographic: d = (tMax - t) / (tMax - tMin), 1 nearest the light.
      proj[2][2] = 1.0f / (tMax - tMin);
      proj[3][2] = tMax / (tMax - tMin);
      shared::GpuShadowMap& m = out.maps[next];
      m.viewProj = proj * view;
      m.rect = tile(next);
      m.params = glm::vec4(texel, 0.0f, t1, 0.0f);
      m.axis = glm::vec4(dir, 0.0f);
      ++next;
      splits += (k ? ", " : "") + number(t1);
      t0 = t1;
    }
    light.spot.z = 0.0f;
    light.spot.w = float(plan.shadowCascades);
    out.sceneLights.push_back(best < sceneIndex.size() ? sceneIndex[best] : best);
    out.notes.push_back("shadow: " + name(best) + " (directional, the brightest of " +
                        std::to_string(packed.directionalCount) + marked(best) + "): " +
                        std::to_string(plan.shadowCascades) + " cascades from " + number(zStart) + " to " + splits);
  }

  if (plan.shadowLocalLights > 0) {
    // Importance to the view: peak intensity x the distance falloff at the camera, 0 for a
    // light whose reach misses the sphere around the shadowed range of the view.
    const std::array<glm::vec3, 8> view = sliceCorners(camera, aspect, zNear, zFar);
    glm::vec3 vc(0.0f);
    for (const glm::vec3& c : view) vc += c / 8.0f;
    float vr = 0.0f;
    for (const glm::vec3& c : view) vr = std::max(vr, glm::length(c - vc));
    std::vector<std::pair<float, uint32_t>> scored;
    const uint32_t locals = packed.localCount();
    for (uint32_t i = packed.directionalCount; i < packed.lights.size(); ++i) {
      if (mark(i) == Light::Shadow::Never) continue;
      const shared::GpuLight& l = packed.lights[i];
      const glm::vec4 sphere = l.cullSphere;
      if (glm::length(glm::vec3(sphere) - vc) > sphere.w + vr) continue;
      const glm::vec3 d = glm::vec3(l.positionRange) - camPos;
      const float score = peak(l) / std::max(glm::dot(d, d), 1e-4f);
      if (score > 0.0f) scored.push_back({score, i});
    }
    // Marked lights first, then by importance.
    std::stable_sort(scored.begin(), scored.end(), [&](const auto& a, const auto& b) {
      const bool ma = mark(a.second) == Light::Shadow::Always;
      const bool mb = mark(b.second) == Light::Shadow::Always;
      return ma != mb ? ma : a.first > b.first;
    });
    const size_t keep = std::min<size_t>(plan.shadowLocalLights, scored.size());
    // One perspective map: from `pos` along `dir`, half angle `half`, reversed-Z to `range`.
    auto perspective = [&](glm::vec3 pos, glm::vec3 dir, float half, float range) {
      const float f = 1.0f / std::tan(half);
      const glm::vec2 ab = shared::reversedZTerms(range * 1e-3f, range);
      glm::mat4 proj(0.0f);
      proj[0][0] = f;
      proj[1][1] = f;
      proj[2][2] = -ab.x;
      proj[3][2] = ab.y;
      proj[2][3] = -1.0f;
      shared::GpuShadowMap& m = out.maps[next];
      m.viewProj = proj * lightView(pos, dir);
      m.rect = tile(next);
      m.params = glm::vec4(2.0f * std::tan(half) / float(size), 1.0f, 1e30f, 0.0f);
      m.axis = glm::vec4(dir, 0.0f);
      ++next;
    };
    for (size_t j = 0; j < keep; ++j) {
      shared::GpuLight& l = packed.lights[scored[j].second];
      const glm::vec3 pos(l.positionRange), dir = glm::normalize(glm::vec3(l.directionType));
      const float range = std::max(l.positionRange.w, 1e-4f);
      const bool spot = l.directionType.w > 0.5f;
      l.spot.z = float(next);
      out.packedLocal.push_back(scored[j].second);
      out.sceneLights.push_back(scored[j].second < sceneIndex.size() ? sceneIndex[scored[j].second]
                                                                     : scored[j].second);
      if (spot) {
        // The cone's half angle from its packed offset (-cos(outer) x scale) and scale.
        const float cosOuter = l.spot.x > 0.0f ? -l.spot.y / l.spot.x : 0.0f;
        const float outer = std::acos(std::clamp(cosOuter, -1.0f, 1.0f));
        perspective(pos, dir, std::min(outer * 1.05f + 0.01f, 1.40f), range);  // 80 deg at most
        l.spot.w = 1.0f;
      } else {
        // A cube: +x, -x, +y, -y, +z, -z faces (shaders/lib/shadows.glsl picks one by the
        // major axis), each a little over 45 degrees so a face's PCF footprint stays inside.
        const glm::vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (const glm::vec3& a : axes) perspective(pos, a, 0.7854f * 1.04f, range);
        l.spot.w = 6.0f;
      }
      out.notes.push_back("shadow: " + name(scored[j].second) + (spot ? " (spot, " : " (point, cube, ") +
                          std::to_string(j + 1) + " of " + std::to_string(locals) +
                          " spot/point lights by importance to the view, " +
                          number(scored[j].first) + marked(scored[j].second) + ")");
    }
    if (locals > keep)
      out.notes.push_back("shadow: " + std::to_string(locals - keep) +
                          " spot/point lights unshadowed (ShadowSettings::localLights " +
                          std::to_string(s.localLights) +
                          ", out of view, or marked gloam_shadow false)");
  }
  out.count = next;
  return out;
}

}  // namespace gloam
