#pragma once
// Procedural geometry for the built-in demo scenes. Every builder appends to a Mesh (so many
// shapes can share one mesh and one draw) and follows the same conventions:
// - triangles are counter-clockwise seen from outside (right-handed, y up), so back-face
//   culling keeps the outer surface;
// - normals are analytic and point outwards;
// - tangent.xyz points along +U and tangent.w = +1, with bitangent = cross(normal, tangent)
//   pointing to decreasing V (glTF's UV origin is the image's top-left corner);
// - tessellation is always the caller's choice, so scenes control their triangle budget.
#include <functional>

#include <glm/glm.hpp>

#include "gloam/scene.hpp"

namespace gloam::scene {

uint32_t addVertex(Mesh& mesh, const Vertex& v);
void addTriangle(Mesh& mesh, uint32_t a, uint32_t b, uint32_t c);

// A parametric patch over s, t in [0, 1], sampled on an (sSegments + 1) x (tSegments + 1)
// grid. The surface function must orient dP/ds x dP/dt along its normal; triangles with two
// coincident corners (e.g. at a sphere's poles) are dropped.
using SurfaceFn = std::function<Vertex(float s, float t)>;
void addSurface(Mesh& mesh, uint32_t sSegments, uint32_t tSegments, const SurfaceFn& surface);

// The parallelogram origin + s * uAxis + t * vAxis, facing cross(uAxis, vAxis). U runs along
// uAxis, V against vAxis, so an upright quad (uAxis right, vAxis up) shows a texture upright.
void addPlane(Mesh& mesh, glm::vec3 origin, glm::vec3 uAxis, glm::vec3 vAxis, uint32_t uSegments,
              uint32_t vSegments);
void addQuad(Mesh& mesh, glm::vec3 origin, glm::vec3 uAxis, glm::vec3 vAxis);

// Axis-aligned box, one quad per face, each face with its own 0..1 UVs.
void addBox(Mesh& mesh, glm::vec3 centre, glm::vec3 halfExtents);

// rings: divisions pole to pole; segments: divisions around the y axis.
void addUvSphere(Mesh& mesh, glm::vec3 centre, float radius, uint32_t rings, uint32_t segments);

// A column standing on `base` (the centre of its footprint), `height` tall overall: a square
// plinth, a shaft with `flutes` grooves whose radius is
// r(theta) = radius * (1 - fluteDepth * 0.5 * (1 - cos(flutes * theta))), and a square capital.
// The shaft has flutes * segmentsPerFlute segments around and heightSegments along y.
void addFlutedColumn(Mesh& mesh, glm::vec3 base, float radius, float height, uint32_t flutes,
                     uint32_t segmentsPerFlute, uint32_t heightSegments, float fluteDepth);

// A semicircular arch in the xy plane, extruded along z by `depth` and centred on `centre`
// (the centre of the circle, at springing height): inner radius span / 2, outer radius
// span / 2 + thickness, `segments` divisions over the half circle. Closed, including the two
// springing faces underneath.
void addArch(Mesh& mesh, glm::vec3 centre, float span, float thickness, float depth,
             uint32_t segments);

// A flight of solid steps rising towards -z: `origin` is the bottom front corner at minimum x,
// step i (0 = lowest) spans x in [0, stepW], y in [0, (i + 1) * stepH] and
// z in [-(i + 1) * stepD, -i * stepD] relative to it.
void addSteps(Mesh& mesh, glm::vec3 origin, uint32_t count, float stepW, float stepH, float stepD);

// Transforms the vertices from firstVertex on by `m` (positions by m, normals by its inverse
// transpose, tangents by its linear part), to place pieces built at the origin. Triangles made
// only of those vertices are rewound if `m` mirrors.
void transformVertices(Mesh& mesh, size_t firstVertex, const glm::mat4& m);

}  // namespace gloam::scene
