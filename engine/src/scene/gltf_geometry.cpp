// glTF accessors and mesh primitives: every index, offset and count from the file is checked
// before it is used, so a malformed file ends in a gloam::Error naming the accessor, never in
// an out-of-bounds read.
#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include "gloam/error.hpp"
#include "scene/gltf_internal.h"

namespace gloam::gltf {

void Context::fail(const std::string& message) const {
  throw Error("file '" + file + "': " + message);
}

void Context::warn(const std::string& message) const {
  if (!warnings) return;
  if (warnings->size() >= kMaxWarnings) {
    ++suppressed;
    return;
  }
  warnings->push_back(message);
}

void Context::warnOnce(const std::string& key, const std::string& message) {
  if (noted.insert(key).second) warn(message);
}

std::string label(const char* kind, size_t index, const std::string& name) {
  std::string s = std::string(kind) + " " + std::to_string(index);
  if (!name.empty()) s += " '" + name + "'";
  return s;
}

namespace {

using std::to_string;

int componentSize(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;  // INT and DOUBLE are not valid accessor component types in glTF 2.0
  }
}

int componentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

std::string typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "type " + to_string(type);
  }
}

std::string componentName(int componentType, bool normalized) {
  std::string n = normalized ? "normalized " : "";
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return n + "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return n + "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return n + "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return n + "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return n + "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return "FLOAT";  // `normalized` has no meaning for floats
    default:
      return "component type " + to_string(componentType);
  }
}

// glTF's normalized integers: unsigned c / max, signed max(c / max, -1) (spec 3.11).
double readComponent(const unsigned char* p, int componentType, bool normalized) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? *p / 255.0 : *p;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? v / 4294967295.0 : v;
    }
    default: {  // FLOAT: the only other type decode() lets through
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

std::string accessorName(int index, const std::string& use) {
  return "accessor " + to_string(index) + " (" + use + ")";
}

// Checks that `count` elements of `elementSize` bytes, `stride` apart and starting `offset`
// bytes into buffer view `viewIndex`, lie inside the view, and the view inside its buffer.
const unsigned char* viewRange(const Context& ctx, const tinygltf::Model& model, int viewIndex,
                               uint64_t offset, uint64_t count, uint64_t elementSize,
                               uint64_t stride, const std::string& who) {
  if (viewIndex < 0 || static_cast<size_t>(viewIndex) >= model.bufferViews.size()) {
    ctx.fail(who + ": buffer view " + to_string(viewIndex) + " out of range (file has " +
             to_string(model.bufferViews.size()) + " buffer views)");
  }
  const tinygltf::BufferView& view = model.bufferViews[static_cast<size_t>(viewIndex)];
  const std::string viewName = "buffer view " + to_string(viewIndex);
  if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model.buffers.size()) {
    ctx.fail(who + ": " + viewName + ": buffer " + to_string(view.buffer) +
             " out of range (file has " + to_string(model.buffers.size()) + " buffers)");
  }
  const uint64_t bufferSize = model.buffers[static_cast<size_t>(view.buffer)].data.size();
  if (view.byteOffset > bufferSize || view.byteLength > bufferSize - view.byteOffset) {
    ctx.fail(who + ": " + viewName + " range [" + to_string(view.byteOffset) + ", " +
             to_string(uint64_t{view.byteOffset} + view.byteLength) + ") exceeds buffer " +
             to_string(view.buffer) + " (" + to_string(bufferSize) + " bytes)");
  }
  if (stride < elementSize) {
    ctx.fail(who + ": byteStride " + to_string(stride) + " of " + viewName +
             " is smaller than one element (" + to_string(elementSize) + " bytes)");
  }
  const uint64_t length = view.byteLength;
  // Bounded before multiplying so that hostile counts and offsets cannot wrap around.
  const bool fits = count >= 1 && offset <= length && count - 1 <= length / stride &&
                    offset + (count - 1) * stride + elementSize <= length;
  if (!fits) {
    const bool small = offset <= length && count - 1 <= length / stride;
    const uint64_t end =
        small ? offset + (count - 1) * stride + elementSize : std::numeric_limits<uint64_t>::max();
    ctx.fail(who + ": range [" + to_string(offset) + ", " + to_string(end) + ") exceeds " +
             viewName + " (" + to_string(length) + " bytes)");
  }
  return model.buffers[static_cast<size_t>(view.buffer)].data.data() + view.byteOffset + offset;
}

const tinygltf::Accessor& accessorAt(const Context& ctx, const tinygltf::Model& model, int index,
                                     const std::string& use) {
  if (index < 0 || static_cast<size_t>(index) >= model.accessors.size()) {
    ctx.fail(use + ": accessor " + to_string(index) + " out of range (file has " +
             to_string(model.accessors.size()) + " accessors)");
  }
  return model.accessors[static_cast<size_t>(index)];
}

struct Format {
  int componentType;
  bool normalized;
};

// Rejects an accessor whose type or component type this attribute does not allow.
void expectFormat(const Context& ctx, const tinygltf::Accessor& a, int index,
                  const std::string& use, int type, std::initializer_list<Format> allowed) {
  bool ok = a.type == type;
  bool any = false;
  for (const Format& f : allowed) {
    const bool isFloat = f.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
    any = any || (a.componentType == f.componentType && (isFloat || a.normalized == f.normalized));
  }
  if (ok && any) return;
  std::string expected;
  for (const Format& f : allowed) {
    expected += (expected.empty() ? "" : " or ") + componentName(f.componentType, f.normalized);
  }
  ctx.fail(accessorName(index, use) + ": " + typeName(a.type) + " " +
           componentName(a.componentType, a.normalized) + ", expected " + typeName(type) + " " +
           expected);
}

// All of an accessor's elements as doubles (exact for every glTF component type), with sparse
// substitution applied; `components` values per element.
std::vector<double> decode(const Context& ctx, const tinygltf::Model& model, int index,
                           const std::string& use) {
  const tinygltf::Accessor& a = model.accessors[static_cast<size_t>(index)];
  const std::string who = accessorName(index, use);
  const int size = componentSize(a.componentType);
  const int components = componentCount(a.type);
  if (size == 0 || components == 0) {
    ctx.fail(who + ": unsupported " + typeName(a.type) + " " +
             componentName(a.componentType, a.normalized));
  }
  const uint64_t elementSize = uint64_t(size) * components;
  if (a.count == 0) ctx.fail(who + ": count is 0");
  // An accessor without a buffer view is all zeros (plus any sparse values): nothing in the
  // file backs its count, so all of them together are held to the budget's zero-filled (a
  // 2 KB file once asked for 2^24 such vertices and took 110 s and 3.3 GB).
  if (a.bufferView < 0) {
    ctx.charge(ctx.used.zeroFilled, a.count, ctx.budget.zeroFilled, "zero-filled",
               who + " (no bufferView)");
  }
  const unsigned char* base = nullptr;
  uint64_t stride = elementSize;
  if (a.bufferView >= 0) {
    if (static_cast<size_t>(a.bufferView) < model.bufferViews.size()) {
      const size_t s = model.bufferViews[static_cast<size_t>(a.bufferView)].byteStride;
      if (s != 0) stride = s;
    }
    base = viewRange(ctx, model, a.bufferView, a.byteOffset, a.count, elementSize, stride, who);
  }
  // Only now is the count known to be backed by file data (or capped above).
  std::vector<double> out(a.count * components, 0.0);
  if (base) {
    for (size_t i = 0; i < a.count; ++i) {
      const unsigned char* e = base + i * stride;
      for (int c = 0; c < components; ++c) {
        out[i * components + c] = readComponent(e + c * size, a.componentType, a.normalized);
      }
    }
  }
  if (!a.sparse.isSparse) return out;

  const int n = a.sparse.count;
  if (n < 1 || static_cast<size_t>(n) > a.count) {
    ctx.fail(who + ": sparse count " + to_string(n) + " outside [1, " + to_string(a.count) + "]");
  }
  const int indexType = a.sparse.indices.componentType;
  if (indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
      indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
    ctx.fail(who + ": sparse indices have " + componentName(indexType, false) +
             ", expected an unsigned integer type");
  }
  if (a.sparse.indices.byteOffset < 0 || a.sparse.values.byteOffset < 0) {
    ctx.fail(who + ": negative sparse byteOffset");
  }
  const int indexSize = componentSize(indexType);
  const unsigned char* indices =
      viewRange(ctx, model, a.sparse.indices.bufferView, uint64_t(a.sparse.indices.byteOffset),
                uint64_t(n), uint64_t(indexSize), uint64_t(indexSize), who + " sparse indices");
  const unsigned char* values =
      viewRange(ctx, model, a.sparse.values.bufferView, uint64_t(a.sparse.values.byteOffset),
                uint64_t(n), elementSize, elementSize, who + " sparse values");
  for (int k = 0; k < n; ++k) {
    const double target = readComponent(indices + k * indexSize, indexType, false);
    if (target >= static_cast<double>(a.count)) {
      ctx.fail(who + ": sparse index " + to_string(k) + " is " + to_string(uint64_t(target)) +
               ", past count " + to_string(a.count));
    }
    const size_t t = static_cast<size_t>(target);
    for (int c = 0; c < components; ++c) {
      out[t * components + c] =
          readComponent(values + k * elementSize + c * size, a.componentType, a.normalized);
    }
  }
  return out;
}

// One attribute as floats, `components` per vertex, checked against the POSITION count.
std::vector<float> attribute(const Context& ctx, const tinygltf::Model& model, int index,
                             const std::string& use, int type, std::initializer_list<Format> ok,
                             size_t vertexCount) {
  const tinygltf::Accessor& a = accessorAt(ctx, model, index, use);
  expectFormat(ctx, a, index, use, type, ok);
  if (vertexCount != 0 && a.count != vertexCount) {
    ctx.fail(accessorName(index, use) + ": count " + to_string(a.count) +
             " differs from the POSITION count " + to_string(vertexCount));
  }
  const std::vector<double> d = decode(ctx, model, index, use);
  return std::vector<float>(d.begin(), d.end());
}

glm::vec3 perpendicular(glm::vec3 n) {
  const glm::vec3 a = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::normalize(a - n * glm::dot(n, a));
}

}  // namespace

Mesh buildPrimitive(Context& ctx, const tinygltf::Model& model, size_t meshIndex,
                    size_t primitiveIndex, bool needTangents) {
  const tinygltf::Mesh& gm = model.meshes[meshIndex];
  const tinygltf::Primitive& p = gm.primitives[primitiveIndex];
  const std::string where =
      label("mesh", meshIndex, gm.name) + " primitive " + to_string(primitiveIndex);
  Mesh mesh;
  mesh.name = (gm.name.empty() ? "mesh" + to_string(meshIndex) : gm.name) +
              (gm.primitives.size() > 1 ? "." + to_string(primitiveIndex) : "");

  const auto found = [&](const char* semantic) { return p.attributes.find(semantic); };
  const auto position = found("POSITION");
  if (position == p.attributes.end()) ctx.fail(where + ": no POSITION attribute");
  // Totals are charged before anything is decoded, so a budget stops the allocation too.
  const std::string posUse = where + " POSITION";
  const uint64_t vertexCount = accessorAt(ctx, model, position->second, posUse).count;
  ctx.charge(ctx.used.vertices, vertexCount, ctx.budget.vertices, "vertices",
             accessorName(position->second, posUse));
  const uint64_t given =
      p.indices >= 0 ? accessorAt(ctx, model, p.indices, where + " indices").count : vertexCount;
  const bool strip = p.mode == TINYGLTF_MODE_TRIANGLE_STRIP,
             fan = p.mode == TINYGLTF_MODE_TRIANGLE_FAN;
  // Strips and fans become lists: 3 (n - 2) indices, charged as such.
  ctx.charge(ctx.used.indices, strip || fan ? 3 * (std::max<uint64_t>(given, 2) - 2) : given,
             ctx.budget.indices, "indices", where + " indices");
  // KHR_mesh_quantization adds (normalized) 8- and 16-bit integer positions, normals, tangents
  // and texture coordinates to the core float (and normalized unsigned UV) formats; the node
  // transform carries the dequantization scale and offset, so decoding is exact (readComponent).
  const std::initializer_list<Format> quantized = {{TINYGLTF_COMPONENT_TYPE_FLOAT, false},
                                                   {TINYGLTF_COMPONENT_TYPE_BYTE, false},
                                                   {TINYGLTF_COMPONENT_TYPE_BYTE, true},
                                                   {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, false},
                                                   {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, true},
                                                   {TINYGLTF_COMPONENT_TYPE_SHORT, false},
                                                   {TINYGLTF_COMPONENT_TYPE_SHORT, true},
                                                   {TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, false},
                                                   {TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, true}};
  const std::initializer_list<Format> signedNormalized = {{TINYGLTF_COMPONENT_TYPE_FLOAT, false},
                                                          {TINYGLTF_COMPONENT_TYPE_BYTE, true},
                                                          {TINYGLTF_COMPONENT_TYPE_SHORT, true}};
  const std::vector<float> pos =
      attribute(ctx, model, position->second, posUse, TINYGLTF_TYPE_VEC3, quantized, 0);
  const size_t n = pos.size() / 3;
  if (n > std::numeric_limits<uint32_t>::max()) ctx.fail(where + ": too many vertices");
  mesh.vertices.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const glm::vec3 v(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
      ctx.fail(accessorName(position->second, where + " POSITION") + ": element " + to_string(i) +
               " is not finite");
    }
    mesh.vertices[i].position = v;
  }

  const auto normal = found("NORMAL");
  if (normal != p.attributes.end()) {
    const std::vector<float> d = attribute(ctx, model, normal->second, where + " NORMAL",
                                           TINYGLTF_TYPE_VEC3, signedNormalized, n);
    for (size_t i = 0; i < n; ++i) mesh.vertices[i].normal = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
  }
  for (int set = 0; set < 2; ++set) {
    const std::string semantic = "TEXCOORD_" + to_string(set);
    const auto uv = found(semantic.c_str());
    if (uv == p.attributes.end()) continue;
    const std::vector<float> d =
        attribute(ctx, model, uv->second, where + " " + semantic, TINYGLTF_TYPE_VEC2, quantized, n);
    for (size_t i = 0; i < n; ++i)
      (set == 0 ? mesh.vertices[i].uv : mesh.vertices[i].uv1) = {d[2 * i], d[2 * i + 1]};
  }
  const auto color = found("COLOR_0");
  if (color != p.attributes.end()) {
    // VEC3 or VEC4 (alpha 1 when absent), float or normalized unsigned 8/16 bits (spec 3.7.2.1).
    const std::string use = where + " COLOR_0";
    const tinygltf::Accessor& a = accessorAt(ctx, model, color->second, use);
    const int type = a.type == TINYGLTF_TYPE_VEC3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC4;
    const size_t k = type == TINYGLTF_TYPE_VEC3 ? 3 : 4;
    const std::vector<float> d = attribute(ctx, model, color->second, use, type,
                                           {{TINYGLTF_COMPONENT_TYPE_FLOAT, false},
                                            {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, true},
                                            {TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, true}},
                                           n);
    for (size_t i = 0; i < n; ++i) {
      glm::vec4 c(1.0f);
      for (size_t j = 0; j < k; ++j) c[int(j)] = d[k * i + j];
      // Floats may hold anything: held to [0, 1] (NaN stays, for validate() to name).
      for (int j = 0; j < 4; ++j)
        if (!(c[j] >= 0.0f && c[j] <= 1.0f) && !std::isnan(c[j]))
          c[j] = std::clamp(c[j], 0.0f, 1.0f);
      mesh.vertices[i].color = c;
    }
    mesh.vertexColors = true;
  }
  const auto tangent = found("TANGENT");
  if (tangent != p.attributes.end()) {
    const std::vector<float> d = attribute(ctx, model, tangent->second, where + " TANGENT",
                                           TINYGLTF_TYPE_VEC4, signedNormalized, n);
    for (size_t i = 0; i < n; ++i) {
      mesh.vertices[i].tangent = {d[4 * i], d[4 * i + 1], d[4 * i + 2], d[4 * i + 3]};
    }
  }
  for (const auto& [semantic, accessor] : p.attributes) {
    (void)accessor;
    if (semantic == "POSITION" || semantic == "NORMAL" || semantic == "TEXCOORD_0" ||
        semantic == "TEXCOORD_1" || semantic == "COLOR_0" || semantic == "TANGENT") {
      continue;
    }
    ctx.warnOnce("attribute " + semantic,
                 "attribute " + semantic + " is ignored (first on " + where + ")");
  }
  if (!p.targets.empty()) {
    ctx.warnOnce("morph targets", "morph targets are ignored: meshes keep their base shape");
  }

  if (p.indices >= 0) {
    const std::string use = where + " indices";
    const tinygltf::Accessor& a = accessorAt(ctx, model, p.indices, use);
    expectFormat(ctx, a, p.indices, use, TINYGLTF_TYPE_SCALAR,
                 {{TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, false},
                  {TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, false},
                  {TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, false}});
    const std::vector<double> d = decode(ctx, model, p.indices, use);
    mesh.indices.resize(d.size());
    for (size_t k = 0; k < d.size(); ++k) {
      if (d[k] >= static_cast<double>(n)) {
        ctx.fail(accessorName(p.indices, use) + ": element " + to_string(k) + " is " +
                 to_string(uint64_t(d[k])) + ", past vertex count " + to_string(n));
      }
      mesh.indices[k] = static_cast<uint32_t>(d[k]);
    }
  } else {
    mesh.indices.resize(n);
    for (size_t k = 0; k < n; ++k) mesh.indices[k] = static_cast<uint32_t>(k);
  }
  if (strip || fan) {
    // glTF 3.7.2.1: strip triangle i is (v_i, v_{i+1+i%2}, v_{i+2-i%2}), so every triangle keeps
    // the strip's winding; fan triangle i is (v_{i+1}, v_{i+2}, v_0).
    const std::vector<uint32_t> listed = std::move(mesh.indices);
    mesh.indices.clear();
    for (size_t i = 0; i + 2 < listed.size(); ++i) {
      if (strip) {
        mesh.indices.insert(mesh.indices.end(),
                            {listed[i], listed[i + 1 + i % 2], listed[i + 2 - i % 2]});
      } else {
        mesh.indices.insert(mesh.indices.end(), {listed[i + 1], listed[i + 2], listed[0]});
      }
    }
  }
  if (mesh.indices.size() % 3 != 0) {
    ctx.fail(where + ": " + to_string(mesh.indices.size()) +
             " indices (or unindexed vertices) is not a multiple of 3 for TRIANGLES");
  }

  if (normal == p.attributes.end()) generateNormals(mesh);
  if (tangent == p.attributes.end() && needTangents) generateTangents(mesh);
  return mesh;
}

// Each vertex gets the normalized sum of the unnormalized face normals cross(p1 - p0, p2 - p0)
// of the triangles that use it. Their length is twice the triangle's area, so large faces
// outweigh slivers and zero-area triangles add nothing. glTF asks for flat normals when a
// primitive has none; exporters split vertices along hard edges and unindexed primitives share
// no vertices, so there this gives exactly the face normals, while a vertex shared across a
// crease gets the area-weighted average ("flat-ish"). Unused vertices or vertices used only by
// degenerate triangles get +Z.
void generateNormals(Mesh& mesh) {
  std::vector<glm::dvec3> sum(mesh.vertices.size(), glm::dvec3(0.0));
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const uint32_t i[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
    const glm::dvec3 p0(mesh.vertices[i[0]].position), p1(mesh.vertices[i[1]].position),
        p2(mesh.vertices[i[2]].position);
    const glm::dvec3 face = glm::cross(p1 - p0, p2 - p0);  // counter-clockwise is the front
    for (uint32_t v : i) sum[v] += face;
  }
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const double len = glm::length(sum[v]);
    mesh.vertices[v].normal = len > 0.0 ? glm::vec3(sum[v] / len) : glm::vec3(0, 0, 1);
  }
}

// Lengyel, "Computing Tangent Space Basis Vectors for an Arbitrary Mesh" (2001): per triangle,
// solve e1 = du1 T + dv1 B, e2 = du2 T + dv2 B for the position derivatives T = dP/du and
// B = dP/dv, add them to the triangle's three vertices, then Gram-Schmidt T against the vertex
// normal. The handedness follows this engine's (and glTF's) convention that
// bitangent = cross(N, T) * w points towards decreasing V (V grows down the image), so w = +1
// when cross(N, T) opposes the accumulated dP/dv. Where the UVs give no direction (degenerate
// or missing UVs, or T parallel to N) any unit vector perpendicular to N is used, with w = +1.
void generateTangents(Mesh& mesh) {
  const size_t n = mesh.vertices.size();
  std::vector<glm::dvec3> dpdu(n, glm::dvec3(0.0)), dpdv(n, glm::dvec3(0.0));
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const Vertex& a = mesh.vertices[mesh.indices[t]];
    const Vertex& b = mesh.vertices[mesh.indices[t + 1]];
    const Vertex& c = mesh.vertices[mesh.indices[t + 2]];
    const glm::dvec3 e1 = glm::dvec3(b.position) - glm::dvec3(a.position);
    const glm::dvec3 e2 = glm::dvec3(c.position) - glm::dvec3(a.position);
    const glm::dvec2 d1 = glm::dvec2(b.uv) - glm::dvec2(a.uv);
    const glm::dvec2 d2 = glm::dvec2(c.uv) - glm::dvec2(a.uv);
    const double r = d1.x * d2.y - d2.x * d1.y;  // twice the signed UV-space area
    if (!(std::abs(r) > 1e-20)) continue;
    const glm::dvec3 su = (e1 * d2.y - e2 * d1.y) / r;
    const glm::dvec3 sv = (e2 * d1.x - e1 * d2.x) / r;
    for (size_t k = 0; k < 3; ++k) {
      dpdu[mesh.indices[t + k]] += su;
      dpdv[mesh.indices[t + k]] += sv;
    }
  }
  for (size_t v = 0; v < n; ++v) {
    const double nl = glm::length(glm::dvec3(mesh.vertices[v].normal));
    const glm::dvec3 nn =
        nl > 0.0 ? glm::dvec3(mesh.vertices[v].normal) / nl : glm::dvec3(0.0, 0.0, 1.0);
    const glm::dvec3 t = dpdu[v] - nn * glm::dot(nn, dpdu[v]);
    const double tl = glm::length(t);
    if (!(tl > 1e-9 * glm::length(dpdu[v])) || !std::isfinite(tl)) {
      mesh.vertices[v].tangent = glm::vec4(perpendicular(glm::vec3(nn)), 1.0f);
      continue;
    }
    const float w = glm::dot(glm::cross(nn, t), dpdv[v]) > 0.0 ? -1.0f : 1.0f;
    mesh.vertices[v].tangent = glm::vec4(glm::vec3(t / tl), w);
  }
}

std::vector<float> animationKeys(const Context& ctx, const tinygltf::Model& model, int accessor,
                                 const std::string& use, int components) {
  const int type = components == 1   ? TINYGLTF_TYPE_SCALAR
                   : components == 3 ? TINYGLTF_TYPE_VEC3
                                     : TINYGLTF_TYPE_VEC4;
  if (components == 4) {
    return attribute(ctx, model, accessor, use, type,
                     {{TINYGLTF_COMPONENT_TYPE_FLOAT, false},
                      {TINYGLTF_COMPONENT_TYPE_BYTE, true},
                      {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, true},
                      {TINYGLTF_COMPONENT_TYPE_SHORT, true},
                      {TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, true}},
                     0);
  }
  return attribute(ctx, model, accessor, use, type, {{TINYGLTF_COMPONENT_TYPE_FLOAT, false}}, 0);
}

}  // namespace gloam::gltf
