#include "scene/mesh_builders.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace gloam::scene {

namespace {

constexpr float kPi = 3.14159265358979f;

Vertex makeVertex(glm::vec3 p, glm::vec3 n, glm::vec2 uv, glm::vec3 t) {
  Vertex v;
  v.position = p;
  v.normal = glm::normalize(n);
  v.uv = uv;
  v.tangent = glm::vec4(glm::normalize(t), 1.0f);
  return v;
}

}  // namespace

uint32_t addVertex(Mesh& mesh, const Vertex& v) {
  mesh.vertices.push_back(v);
  return static_cast<uint32_t>(mesh.vertices.size() - 1);
}

void addTriangle(Mesh& mesh, uint32_t a, uint32_t b, uint32_t c) {
  mesh.indices.insert(mesh.indices.end(), {a, b, c});
}

void addSurface(Mesh& mesh, uint32_t sSegments, uint32_t tSegments, const SurfaceFn& surface) {
  sSegments = std::max(sSegments, 1u);
  tSegments = std::max(tSegments, 1u);
  const auto first = static_cast<uint32_t>(mesh.vertices.size());
  for (uint32_t j = 0; j <= tSegments; ++j) {
    for (uint32_t i = 0; i <= sSegments; ++i) {
      addVertex(mesh, surface(float(i) / float(sSegments), float(j) / float(tSegments)));
    }
  }
  const uint32_t row = sSegments + 1;
  // Zero-area triangles would only cost rasteriser time and give NaN face normals to tools.
  auto emit = [&](uint32_t a, uint32_t b, uint32_t c) {
    const glm::vec3 pa = mesh.vertices[a].position;
    const glm::vec3 pb = mesh.vertices[b].position;
    const glm::vec3 pc = mesh.vertices[c].position;
    if (pa == pb || pb == pc || pc == pa) return;
    addTriangle(mesh, a, b, c);
  };
  for (uint32_t j = 0; j < tSegments; ++j) {
    for (uint32_t i = 0; i < sSegments; ++i) {
      const uint32_t p00 = first + j * row + i;
      const uint32_t p10 = p00 + 1;
      const uint32_t p01 = p00 + row;
      const uint32_t p11 = p01 + 1;
      emit(p00, p10, p11);
      emit(p00, p11, p01);
    }
  }
}

void addPlane(Mesh& mesh, glm::vec3 origin, glm::vec3 uAxis, glm::vec3 vAxis, uint32_t uSegments,
              uint32_t vSegments) {
  const glm::vec3 n = glm::cross(uAxis, vAxis);
  addSurface(mesh, uSegments, vSegments, [&](float s, float t) {
    return makeVertex(origin + s * uAxis + t * vAxis, n, {s, 1.0f - t}, uAxis);
  });
}

void addQuad(Mesh& mesh, glm::vec3 origin, glm::vec3 uAxis, glm::vec3 vAxis) {
  addPlane(mesh, origin, uAxis, vAxis, 1, 1);
}

void addBox(Mesh& mesh, glm::vec3 centre, glm::vec3 halfExtents) {
  struct Face {
    glm::vec3 n, u, v;  // cross(u, v) == n, so each face winds outwards
  };
  static constexpr Face kFaces[] = {
      {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
  };
  const glm::vec3 h = halfExtents;
  for (const Face& f : kFaces) {
    const glm::vec3 u = f.u * h;
    const glm::vec3 v = f.v * h;
    addQuad(mesh, centre + f.n * h - u - v, 2.0f * u, 2.0f * v);
  }
}

void addUvSphere(Mesh& mesh, glm::vec3 centre, float radius, uint32_t rings, uint32_t segments) {
  rings = std::max(rings, 2u);
  segments = std::max(segments, 3u);
  // s runs east around y, t runs south to north; east x north is outward, as addSurface needs.
  addSurface(mesh, segments, rings, [&](float s, float t) {
    const float theta = 2.0f * kPi * s;
    const float phi = kPi * (1.0f - t);  // polar angle from +y
    // Exact zeros at the poles make the degenerate triangles there detectable.
    const float sinPhi = (t == 0.0f || t == 1.0f) ? 0.0f : std::sin(phi);
    const float cosPhi = t == 0.0f ? -1.0f : t == 1.0f ? 1.0f : std::cos(phi);
    const glm::vec3 n(sinPhi * std::sin(theta), cosPhi, sinPhi * std::cos(theta));
    const glm::vec3 east(std::cos(theta), 0.0f, -std::sin(theta));
    return makeVertex(centre + radius * n, n, {s, 1.0f - t}, east);
  });
}

void addFlutedColumn(Mesh& mesh, glm::vec3 base, float radius, float height, uint32_t flutes,
                     uint32_t segmentsPerFlute, uint32_t heightSegments, float fluteDepth) {
  flutes = std::max(flutes, 1u);
  const float plinthH = std::min(0.6f * radius, 0.2f * height);
  const float capitalH = plinthH;
  const float shaftH = height - plinthH - capitalH;
  const glm::vec3 shaftBase = base + glm::vec3(0.0f, plinthH, 0.0f);
  const auto nf = float(flutes);

  // The shaft's open ends are buried in the plinth and capital, so it needs no caps.
  addSurface(mesh, flutes * std::max(segmentsPerFlute, 1u), std::max(heightSegments, 1u),
             [&](float s, float t) {
               const float theta = 2.0f * kPi * s;
               const float st = std::sin(theta), ct = std::cos(theta);
               const float r = radius * (1.0f - fluteDepth * 0.5f * (1.0f - std::cos(nf * theta)));
               const float dr = -radius * fluteDepth * 0.5f * nf * std::sin(nf * theta);
               // P = (r sin, y, r cos): dP/dtheta is the tangent and dP/dtheta x (0,1,0) the
               // outward normal, exact at every flute rather than interpolated.
               const glm::vec3 tangent(dr * st + r * ct, 0.0f, dr * ct - r * st);
               const glm::vec3 normal(-tangent.z, 0.0f, tangent.x);
               const glm::vec3 p = shaftBase + glm::vec3(r * st, t * shaftH, r * ct);
               return makeVertex(p, normal, {s, 1.0f - t}, tangent);
             });

  addBox(mesh, base + glm::vec3(0.0f, plinthH * 0.5f, 0.0f),
         glm::vec3(1.4f * radius, plinthH * 0.5f, 1.4f * radius));
  addBox(mesh, base + glm::vec3(0.0f, height - capitalH * 0.5f, 0.0f),
         glm::vec3(1.45f * radius, capitalH * 0.5f, 1.45f * radius));
}

void addArch(Mesh& mesh, glm::vec3 centre, float span, float thickness, float depth,
             uint32_t segments) {
  segments = std::max(segments, 2u);
  const float ri = span * 0.5f;
  const float ro = ri + thickness;
  const float z0 = -depth * 0.5f;
  auto radial = [](float a) { return glm::vec3(std::cos(a), std::sin(a), 0.0f); };
  auto along = [](float a) { return glm::vec3(-std::sin(a), std::cos(a), 0.0f); };
  const glm::vec3 zAxis(0.0f, 0.0f, 1.0f);

  // Each surface picks its (s, t) order so that dP/ds x dP/dt points out of the solid.
  // Extrados: s along the angle, t along +z.
  addSurface(mesh, segments, 1, [&](float s, float t) {
    const float a = kPi * s;
    const glm::vec3 p = centre + ro * radial(a) + glm::vec3(0.0f, 0.0f, z0 + t * depth);
    return makeVertex(p, radial(a), {s, 1.0f - t}, along(a));
  });
  // Intrados (the underside of the opening): s along +z, t along the angle.
  addSurface(mesh, 1, segments, [&](float s, float t) {
    const float a = kPi * t;
    const glm::vec3 p = centre + ri * radial(a) + glm::vec3(0.0f, 0.0f, z0 + s * depth);
    return makeVertex(p, -radial(a), {s, 1.0f - t}, zAxis);
  });
  // Front (+z): s along the radius, t along the angle.
  addSurface(mesh, 1, segments, [&](float s, float t) {
    const float a = kPi * t;
    const glm::vec3 p = centre + (ri + s * thickness) * radial(a) + glm::vec3(0, 0, -z0);
    return makeVertex(p, zAxis, {s, 1.0f - t}, radial(a));
  });
  // Back (-z): s along the angle, t along the radius.
  addSurface(mesh, segments, 1, [&](float s, float t) {
    const float a = kPi * s;
    const glm::vec3 p = centre + (ri + t * thickness) * radial(a) + glm::vec3(0, 0, z0);
    return makeVertex(p, -zAxis, {s, 1.0f - t}, along(a));
  });
  // Springing faces, facing down onto whatever carries the arch.
  const glm::vec3 u(thickness, 0.0f, 0.0f);
  const glm::vec3 v(0.0f, 0.0f, depth);
  addQuad(mesh, centre + glm::vec3(ri, 0.0f, z0), u, v);
  addQuad(mesh, centre + glm::vec3(-ro, 0.0f, z0), u, v);
}

void addSteps(Mesh& mesh, glm::vec3 origin, uint32_t count, float stepW, float stepH, float stepD) {
  for (uint32_t i = 0; i < count; ++i) {
    const float h = float(i + 1) * stepH;
    addBox(mesh, origin + glm::vec3(stepW * 0.5f, h * 0.5f, -(float(i) + 0.5f) * stepD),
           glm::vec3(stepW * 0.5f, h * 0.5f, stepD * 0.5f));
  }
}

void transformVertices(Mesh& mesh, size_t firstVertex, const glm::mat4& m) {
  const glm::mat3 linear(m);
  const glm::mat3 normalMatrix = glm::transpose(glm::inverse(linear));
  // A mirroring transform turns outward windings inward and flips the tangent frame's
  // handedness; both are restored so the pieces still cull and shade correctly.
  const bool mirrored = glm::determinant(linear) < 0.0f;
  const float handedness = mirrored ? -1.0f : 1.0f;
  if (mirrored) {
    for (size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
      if (mesh.indices[k] >= firstVertex && mesh.indices[k + 1] >= firstVertex &&
          mesh.indices[k + 2] >= firstVertex) {
        std::swap(mesh.indices[k + 1], mesh.indices[k + 2]);
      }
    }
  }
  for (size_t i = firstVertex; i < mesh.vertices.size(); ++i) {
    Vertex& v = mesh.vertices[i];
    v.position = glm::vec3(m * glm::vec4(v.position, 1.0f));
    v.normal = glm::normalize(normalMatrix * v.normal);
    v.tangent = glm::vec4(glm::normalize(linear * glm::vec3(v.tangent)), v.tangent.w * handedness);
  }
}

}  // namespace gloam::scene
