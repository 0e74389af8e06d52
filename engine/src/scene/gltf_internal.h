#pragma once
// Internals of Scene::loadGltf (gltf_loader.cpp: file, materials, textures, nodes, lights,
// cameras; gltf_geometry.cpp: accessors and primitives). Exposed in a header so the unit
// tests can check the generators directly.
#include <tiny_gltf.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "gloam/scene.hpp"

namespace gloam::gltf {

// What every message needs: the file it is about, and where notes go.
struct Context {
  std::string file;
  std::vector<std::string>* warnings = nullptr;
  std::set<std::string> noted;  // keys of the notes given once per file

  [[noreturn]] void fail(const std::string& message) const;
  void warn(const std::string& message) const;
  // Adds `message` the first time `key` is seen, so a note about a whole file's worth of
  // ignored features does not repeat per element.
  void warnOnce(const std::string& key, const std::string& message);
};

// "mesh 3 'column'": the index always, the name when there is one.
std::string label(const char* kind, size_t index, const std::string& name);

// Primitive `primitive` of mesh `mesh` as a gloam mesh: validated attributes and indices,
// generated normals when the file has none, and generated tangents when it has none and
// `needTangents` (the material has a normal texture).
Mesh buildPrimitive(Context& ctx, const tinygltf::Model& model, size_t mesh, size_t primitive,
                    bool needTangents);

// Area-weighted vertex normals; see gltf_geometry.cpp for the method.
void generateNormals(Mesh& mesh);
// Lengyel's per-vertex tangents from UV derivatives; see gltf_geometry.cpp.
void generateTangents(Mesh& mesh);

// Any 8- or 16-bit, 1- to 4-channel decoded image as RGBA8 (16-bit: the high byte; one
// channel: grey; two: grey + alpha). Returns false (and sets `why`) for other layouts or when
// `pixels` does not hold width x height x channels x bytes.
bool toRgba8(const std::vector<unsigned char>& pixels, int width, int height, int channels,
             int bits, std::vector<uint8_t>& rgba, std::string& why);

}  // namespace gloam::gltf
