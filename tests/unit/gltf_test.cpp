// Scene::loadGltf on files written by the test (transforms, index types, generated normals and
// tangents, materials, cameras, lights), on a corpus of malformed files that must each end in
// a gloam::Error naming the problem, and on every shared real-world scene.
#include <gtest/gtest.h>
#include <unistd.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "gloam/error.hpp"
#include "gloam/scene.hpp"
#include "scene/gltf_internal.h"

namespace fs = std::filesystem;
using glm::vec2;
using glm::vec3;
using glm::vec4;
using gloam::Scene;

namespace {

constexpr int kUByte = 5121, kUShort = 5123, kUInt = 5125, kFloat = 5126;

// 2x2 RGBA8 PNG: red, green / blue, white at alpha 128.
const unsigned char kPngRgba[] = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52,
    0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x02, 0x08, 0x06, 0x00, 0x00, 0x00, 0x72, 0xb6, 0x0d,
    0x24, 0x00, 0x00, 0x00, 0x13, 0x49, 0x44, 0x41, 0x54, 0x78, 0xda, 0x63, 0xf8, 0xcf, 0xc0, 0xf0,
    0x1f, 0x0c, 0x81, 0x34, 0x08, 0x34, 0x00, 0x00, 0x49, 0x49, 0x09, 0x78, 0x9c, 0x51, 0x17, 0x92,
    0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
// 2x1 16-bit grey PNG: 0x1234, 0xABCD.
const unsigned char kPngGrey16[] = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48,
    0x44, 0x52, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x01, 0x10, 0x00, 0x00, 0x00,
    0x00, 0x81, 0xd9, 0xfc, 0x15, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x44, 0x41, 0x54, 0x78,
    0xda, 0x63, 0x10, 0x32, 0x59, 0x7d, 0x16, 0x00, 0x03, 0x0c, 0x01, 0xbf, 0xb1, 0xe7,
    0xd4, 0x4d, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};

// Per process (ctest may run suites side by side), removed at exit.
fs::path freshDir(const std::string& name) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("gloam_gltf_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  static std::vector<fs::path> made;
  if (made.empty()) {
    std::atexit([] {
      std::error_code ec;
      for (const fs::path& d : made) fs::remove_all(d, ec);
    });
  }
  made.push_back(dir);
  return dir;
}

void writeFile(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

std::string bytesOf(const unsigned char* p, size_t n) {
  return std::string(reinterpret_cast<const char*>(p), n);
}

// A glTF document assembled from JSON fragments plus one binary buffer, so that a test can
// write exactly the (possibly broken) file it needs.
struct Doc {
  std::string bin;
  std::map<std::string, std::vector<std::string>> arrays;
  std::vector<std::string> members = {"'scene': 0"};

  int add(const std::string& array, const std::string& item) {
    arrays[array].push_back(item);
    return int(arrays[array].size()) - 1;
  }
  int view(const std::string& data, int stride = 0) {
    while (bin.size() % 4) bin.push_back('\0');
    const size_t offset = bin.size();
    bin += data;
    return add("bufferViews", "{'buffer': 0, 'byteOffset': " + std::to_string(offset) +
                                  ", 'byteLength': " + std::to_string(data.size()) +
                                  (stride ? ", 'byteStride': " + std::to_string(stride) : "") +
                                  "}");
  }
  template <class T>
  int view(const std::vector<T>& v, int stride = 0) {
    return view(std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T)), stride);
  }
  int accessor(int bufferView, int componentType, size_t count, const std::string& type,
               size_t offset = 0, const std::string& extra = "") {
    return add("accessors", "{'bufferView': " + std::to_string(bufferView) +
                                ", 'byteOffset': " + std::to_string(offset) +
                                ", 'componentType': " + std::to_string(componentType) +
                                ", 'count': " + std::to_string(count) + ", 'type': '" + type + "'" +
                                extra + "}");
  }
  std::string json(const std::string& bufferUri) const {
    std::string s = "{'asset': {'version': '2.0'}";
    for (const std::string& m : members) s += ",\n" + m;
    for (const auto& [name, items] : arrays) {
      s += ",\n'" + name + "': [";
      for (size_t i = 0; i < items.size(); ++i) s += (i ? ",\n  " : "\n  ") + items[i];
      s += "]";
    }
    if (!bin.empty()) {
      s += ",\n'buffers': [{'byteLength': " + std::to_string(bin.size()) +
           (bufferUri.empty() ? "" : ", 'uri': '" + bufferUri + "'") + "}]";
    }
    s += "}\n";
    // Fragments are written with ' for readability; JSON wants ".
    std::replace(s.begin(), s.end(), '\'', '"');
    return s;
  }
  // name.gltf + name.bin in `dir`; returns the .gltf path.
  std::string write(const fs::path& dir, const std::string& name = "scene") const {
    writeFile(dir / (name + ".bin"), bin);
    writeFile(dir / (name + ".gltf"), json(name + ".bin"));
    return (dir / (name + ".gltf")).string();
  }
  std::string glb() const {
    std::string j = json("");
    while (j.size() % 4) j.push_back(' ');
    std::string b = bin;
    while (b.size() % 4) b.push_back('\0');
    const auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    return "glTF" + u32(2) + u32(uint32_t(12 + 8 + j.size() + 8 + b.size())) +
           u32(uint32_t(j.size())) + "JSON" + j + u32(uint32_t(b.size())) +
           std::string("BIN\0", 4) + b;
  }
};

template <class T>
std::string raw(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

// The quad origin, +u, +u+v, +v (counter-clockwise seen from cross(u, v)); UVs run along u and
// against v as in mesh_builders.h. Returns the "attributes" JSON object.
std::string quadAttributes(Doc& d, vec3 o, vec3 u, vec3 v, bool withNormals = false,
                           bool mirrorU = false) {
  const std::vector<vec3> p = {o, o + u, o + u + v, o + v};
  std::vector<vec2> t = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  if (mirrorU) {
    for (vec2& x : t) x.x = 1.0f - x.x;
  }
  // Separate statements: the operands of + are evaluated in no fixed order, and the file
  // layout (accessor 0 = POSITION, 1 = TEXCOORD_0) must be fixed for the malformed cases.
  const int position = d.accessor(d.view(p), kFloat, 4, "VEC3");
  const int uv = d.accessor(d.view(t), kFloat, 4, "VEC2");
  std::string a =
      "{'POSITION': " + std::to_string(position) + ", 'TEXCOORD_0': " + std::to_string(uv);
  if (withNormals) {
    const std::vector<vec3> n(4, glm::normalize(glm::cross(u, v)));
    a += ", 'NORMAL': " + std::to_string(d.accessor(d.view(n), kFloat, 4, "VEC3"));
  }
  return a + "}";
}

int quadIndices(Doc& d) {
  return d.accessor(d.view(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}), kUShort, 6, "SCALAR");
}

std::string primitive(const std::string& attributes, int indices, int material = -1,
                      const std::string& extra = "") {
  return "{'attributes': " + attributes +
         (indices >= 0 ? ", 'indices': " + std::to_string(indices) : "") +
         (material >= 0 ? ", 'material': " + std::to_string(material) : "") + extra + "}";
}

// A valid file: one quad mesh, material 0, node 0, scene 0 = [node 0].
Doc quadDoc() {
  Doc d;
  const std::string a = quadAttributes(d, vec3(0), vec3(1, 0, 0), vec3(0, 1, 0));
  d.add("meshes", "{'name': 'quad', 'primitives': [" + primitive(a, quadIndices(d), 0) + "]}");
  d.add("materials", "{'name': 'plain'}");
  d.add("nodes", "{'mesh': 0}");
  d.add("scenes", "{'nodes': [0]}");
  return d;
}

vec3 worldVertex(const Scene& s, size_t draw, size_t vertex) {
  const gloam::Draw& d = s.draws.at(draw);
  return vec3(d.transform * vec4(s.meshes.at(d.mesh).vertices.at(vertex).position, 1.0f));
}

void expectNear(vec3 a, vec3 b, float eps = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}

bool hasWarning(const Scene& s, const std::string& part) {
  for (const std::string& w : s.warnings) {
    if (w.find(part) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

TEST(GltfLoader, ComposesNodeTransformsAndSharesMeshes) {
  Doc d = quadDoc();
  // node 0: TRS (translate (1,2,3), 90 degrees about +Y, scale 2) with child node 1, whose
  // column-major matrix scales x by 0.5 and translates by (0,0,5); node 2 reuses the mesh.
  const float h = std::sqrt(0.5f);
  d.arrays["nodes"] = {"{'translation': [1, 2, 3], 'rotation': [0, " + std::to_string(h) + ", 0, " +
                           std::to_string(h) + "], 'scale': [2, 2, 2], 'children': [1]}",
                       "{'mesh': 0, 'matrix': [0.5,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,5,1]}",
                       "{'mesh': 0, 'translation': [0, -1, 0]}"};
  d.arrays["scenes"] = {"{'nodes': [0, 2]}"};
  const Scene s = Scene::loadGltf(d.write(freshDir("transforms")));
  EXPECT_EQ(s.name, "scene");
  ASSERT_EQ(s.meshes.size(), 1u);
  ASSERT_EQ(s.draws.size(), 2u);
  EXPECT_EQ(s.draws[0].mesh, s.draws[1].mesh);
  // Vertex 1 = (1,0,0): child -> (0.5,0,5); scale -> (1,0,10); Ry(90): (x,y,z) -> (z,y,-x)
  // -> (10,0,-1); translate -> (11,2,2).
  expectNear(worldVertex(s, 0, 1), vec3(11, 2, 2));
  expectNear(worldVertex(s, 0, 3), vec3(11, 4, 3));  // (0,1,5), (0,2,10), (10,2,0), (11,4,3)
  expectNear(worldVertex(s, 1, 2), vec3(1, 0, 0));
}

TEST(GltfLoader, ReadsEveryIndexTypeAndUnindexedPrimitives) {
  Doc d;
  const std::vector<uint32_t> idx = {0, 1, 2, 0, 2, 3};
  const std::vector<uint8_t> i8(idx.begin(), idx.end());
  const std::vector<uint16_t> i16(idx.begin(), idx.end());
  const std::string a = quadAttributes(d, vec3(0), vec3(1, 0, 0), vec3(0, 1, 0));
  const int a8 = d.accessor(d.view(i8), kUByte, 6, "SCALAR");
  const int a16 = d.accessor(d.view(i16), kUShort, 6, "SCALAR");
  const int a32 = d.accessor(d.view(idx), kUInt, 6, "SCALAR");
  // Unindexed: six vertices, two triangles.
  const std::vector<vec3> tri = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::string flat =
      "{'POSITION': " + std::to_string(d.accessor(d.view(tri), kFloat, 6, "VEC3")) + "}";
  d.add("meshes", "{'primitives': [" + primitive(a, a8) + ", " + primitive(a, a16) + ", " +
                      primitive(a, a32) + ", " + primitive(flat, -1) + "]}");
  d.add("nodes", "{'mesh': 0}");
  d.add("scenes", "{'nodes': [0]}");
  const Scene s = Scene::loadGltf(d.write(freshDir("indices")));
  ASSERT_EQ(s.meshes.size(), 4u);
  for (size_t m = 0; m < 3; ++m) EXPECT_EQ(s.meshes[m].indices, idx) << "mesh " << m;
  EXPECT_EQ(s.meshes[3].indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(s.triangleCount(), 8u);
  // No material: the glTF default material, appended once.
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].baseColorFactor, vec4(1.0f));
  EXPECT_EQ(s.materials[0].metallic, 1.0f);
  EXPECT_EQ(s.materials[0].roughness, 1.0f);
}

TEST(GltfLoader, HonoursStridesOffsetsNormalizedUvsAndSparseAccessors) {
  Doc d;
  // Interleaved: position (12 bytes) + normalized u16 UV (4 bytes) per 16-byte vertex, the view
  // starting after 8 bytes of padding.
  std::string inter(8, '\x7f');
  const vec3 p[3] = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}};
  const uint16_t uv[3][2] = {{0, 65535}, {65535, 65535}, {0, 0}};
  for (int i = 0; i < 3; ++i)
    inter += raw(std::vector<vec3>{p[i]}) + raw(std::vector<uint16_t>{uv[i][0], uv[i][1]});
  const int v = d.view(inter, 16);
  d.arrays["bufferViews"][size_t(v)] =
      "{'buffer': 0, 'byteOffset': 8, 'byteLength': 48, 'byteStride': 16}";
  const int pos = d.accessor(v, kFloat, 3, "VEC3");
  const int tex = d.accessor(v, kUShort, 3, "VEC2", 12, ", 'normalized': true");
  // Sparse: a copy of the positions with vertex 2 replaced by (0, 3, 1).
  const int si = d.view(std::vector<uint8_t>{2, 0, 0, 0});
  const int sv = d.view(std::vector<vec3>{{0, 3, 1}});
  const int sparse = d.accessor(
      v, kFloat, 3, "VEC3", 0,
      ", 'sparse': {'count': 1, 'indices': {'bufferView': " + std::to_string(si) +
          ", 'componentType': 5121}, " + "'values': {'bufferView': " + std::to_string(sv) + "}}");
  d.add("meshes", "{'primitives': [" +
                      primitive("{'POSITION': " + std::to_string(pos) +
                                    ", 'TEXCOORD_0': " + std::to_string(tex) + "}",
                                -1) +
                      ", " + primitive("{'POSITION': " + std::to_string(sparse) + "}", -1) + "]}");
  d.add("nodes", "{'mesh': 0}");
  d.add("scenes", "{'nodes': [0]}");
  const Scene s = Scene::loadGltf(d.write(freshDir("strides")));
  ASSERT_EQ(s.meshes.size(), 2u);
  const auto& a = s.meshes[0].vertices;
  ASSERT_EQ(a.size(), 3u);
  expectNear(a[1].position, vec3(2, 0, 0));
  EXPECT_EQ(a[1].uv, vec2(1, 1));
  EXPECT_EQ(a[2].uv, vec2(0, 0));
  expectNear(s.meshes[1].vertices[1].position, vec3(2, 0, 0));
  expectNear(s.meshes[1].vertices[2].position, vec3(0, 3, 1));
}

TEST(GltfLoader, GeneratesFaceNormalsAndTangentsAlongU) {
  const fs::path dir = freshDir("generated");
  writeFile(dir / "tex.png", bytesOf(kPngRgba, sizeof(kPngRgba)));
  Doc d;
  // A tilted quad (u, v orthogonal): flat normal cross(u, v), tangent u with w = +1; the same
  // quad with U mirrored: tangent -u with w = -1 (bitangent still towards decreasing V).
  const vec3 u = glm::normalize(vec3(1, 0, 1)), v = vec3(0, 1, 0);
  const int ia = quadIndices(d);
  d.add("meshes", "{'primitives': [" + primitive(quadAttributes(d, vec3(0), u, v), ia, 0) + ", " +
                      primitive(quadAttributes(d, vec3(0), u, v, false, true), ia, 0) + ", " +
                      primitive(quadAttributes(d, vec3(0), u, v), ia, 1) + "]}");
  d.add("images", "{'uri': 'tex.png'}");
  d.add("textures", "{'source': 0}");
  d.add("materials", "{'normalTexture': {'index': 0}}");
  d.add("materials", "{}");
  d.add("nodes", "{'mesh': 0}");
  d.add("scenes", "{'nodes': [0]}");
  const Scene s = Scene::loadGltf(d.write(dir));
  ASSERT_EQ(s.meshes.size(), 3u);
  const vec3 n = glm::normalize(glm::cross(u, v));
  for (const gloam::Vertex& x : s.meshes[0].vertices) {
    expectNear(x.normal, n);
    expectNear(vec3(x.tangent), u);
    EXPECT_EQ(x.tangent.w, 1.0f);
  }
  for (const gloam::Vertex& x : s.meshes[1].vertices) {
    expectNear(vec3(x.tangent), -u);
    EXPECT_EQ(x.tangent.w, -1.0f);
  }
  // Without a normal texture tangents are not generated: the Vertex default stays.
  EXPECT_EQ(s.meshes[2].vertices[0].tangent, vec4(1, 0, 0, 1));

  // Degenerate UVs (all equal): any unit tangent perpendicular to N.
  gloam::Mesh m;
  m.vertices.resize(3);
  m.vertices[1].position = vec3(1, 0, 0);
  m.vertices[2].position = vec3(0, 0, -1);
  m.indices = {0, 1, 2};
  gloam::gltf::generateNormals(m);
  gloam::gltf::generateTangents(m);
  expectNear(m.vertices[0].normal, vec3(0, 1, 0));
  EXPECT_NEAR(glm::length(vec3(m.vertices[0].tangent)), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(vec3(m.vertices[0].tangent), m.vertices[0].normal), 0.0f, 1e-6f);
}

TEST(GltfLoader, ReadsMaterialsAndMakesOneTexturePerImageAndColourSpace) {
  const fs::path dir = freshDir("materials");
  writeFile(dir / "tex.png", bytesOf(kPngRgba, sizeof(kPngRgba)));
  writeFile(dir / "grey16.png", bytesOf(kPngGrey16, sizeof(kPngGrey16)));
  Doc d;
  const std::string a = quadAttributes(d, vec3(0), vec3(1, 0, 0), vec3(0, 1, 0), true);
  const int ia = quadIndices(d);
  std::string prims;
  for (int m = 0; m < 5; ++m) prims += (m ? ", " : "") + primitive(a, ia, m);
  d.add("meshes", "{'primitives': [" + prims + "]}");
  d.add("images", "{'uri': 'tex.png'}");
  d.add("images", "{'uri': 'grey16.png'}");
  d.add("textures", "{'source': 0}");
  d.add("textures", "{'source': 1}");
  d.members.push_back(
      "'extensionsUsed': ['KHR_materials_emissive_strength', 'KHR_materials_sheen']");
  d.add("materials",
        "{'name': 'full', 'pbrMetallicRoughness': {'baseColorFactor': [0.5, 0.25, 1, 0.75], "
        "'metallicFactor': 0.2, 'roughnessFactor': 0.4, 'baseColorTexture': {'index': 0}, "
        "'metallicRoughnessTexture': {'index': 0}}, 'normalTexture': {'index': 0, "
        "'scale': 0.5}, 'occlusionTexture': {'index': 1, 'strength': 0.3}, "
        "'emissiveTexture': {'index': 0}, 'emissiveFactor': [1, 0.5, 0], 'extensions': "
        "{'KHR_materials_emissive_strength': {'emissiveStrength': 4}, "
        "'KHR_materials_sheen': {}}}");
  d.add("materials", "{'alphaMode': 'MASK', 'alphaCutoff': 0.3}");
  d.add("materials", "{'alphaMode': 'MASK', 'doubleSided': true}");
  d.add("materials", "{'alphaMode': 'BLEND'}");
  d.add("materials", "{'pbrMetallicRoughness': {'baseColorTexture': {'index': 0, 'texCoord': 2}}}");
  d.add("nodes", "{'mesh': 0}");
  d.add("scenes", "{'nodes': [0]}");
  const Scene s = Scene::loadGltf(d.write(dir));
  ASSERT_EQ(s.materials.size(), 5u);
  const gloam::Material& f = s.materials[0];
  EXPECT_EQ(f.name, "full");
  EXPECT_EQ(f.baseColorFactor, vec4(0.5f, 0.25f, 1.0f, 0.75f));
  EXPECT_FLOAT_EQ(f.metallic, 0.2f);
  EXPECT_FLOAT_EQ(f.roughness, 0.4f);
  EXPECT_EQ(f.emissiveFactor, vec3(1, 0.5f, 0));
  EXPECT_EQ(f.emissiveStrength, 4.0f);
  EXPECT_EQ(f.normalScale, 0.5f);
  EXPECT_FLOAT_EQ(f.occlusionStrength, 0.3f);
  EXPECT_EQ(f.alphaMode, gloam::AlphaMode::Opaque);
  EXPECT_FALSE(f.doubleSided);
  // Image 0 as sRGB (base colour, emissive) and as linear (metallic-roughness, normal).
  ASSERT_EQ(s.textures.size(), 3u);
  EXPECT_EQ(f.baseColorTexture, f.emissiveTexture);
  EXPECT_EQ(f.metallicRoughnessTexture, f.normalTexture);
  EXPECT_NE(f.baseColorTexture, f.normalTexture);
  EXPECT_TRUE(s.textures[size_t(f.baseColorTexture)].srgb);
  EXPECT_FALSE(s.textures[size_t(f.normalTexture)].srgb);
  const gloam::Texture& t = s.textures[size_t(f.baseColorTexture)];
  EXPECT_EQ(t.width, 2u);
  EXPECT_EQ(t.rgba, (std::vector<uint8_t>{255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255,
                                          255, 128}));
  // The 16-bit grey image: high bytes, grey to RGB, opaque.
  const gloam::Texture& g = s.textures[size_t(f.occlusionTexture)];
  EXPECT_EQ(g.rgba, (std::vector<uint8_t>{0x12, 0x12, 0x12, 255, 0xab, 0xab, 0xab, 255}));
  EXPECT_EQ(s.materials[1].alphaMode, gloam::AlphaMode::Mask);
  EXPECT_FLOAT_EQ(s.materials[1].alphaCutoff, 0.3f);
  EXPECT_EQ(s.materials[2].alphaMode, gloam::AlphaMode::Mask);
  EXPECT_FLOAT_EQ(s.materials[2].alphaCutoff, 0.5f);  // the glTF default
  EXPECT_TRUE(s.materials[2].doubleSided);
  EXPECT_EQ(s.materials[3].alphaMode, gloam::AlphaMode::Blend);
  EXPECT_EQ(s.materials[4].baseColorTexture, -1);  // TEXCOORD_2: ignored, with a warning
  EXPECT_TRUE(hasWarning(s, "TEXCOORD_2"));
  EXPECT_TRUE(hasWarning(s, "KHR_materials_sheen"));
  EXPECT_FALSE(hasWarning(s, "emissive_strength"));
}

TEST(GltfLoader, ConvertsOneToFourChannelImages) {
  std::vector<uint8_t> out;
  std::string why;
  ASSERT_TRUE(gloam::gltf::toRgba8({10, 20}, 2, 1, 1, 8, out, why));
  EXPECT_EQ(out, (std::vector<uint8_t>{10, 10, 10, 255, 20, 20, 20, 255}));
  ASSERT_TRUE(gloam::gltf::toRgba8({10, 99}, 1, 1, 2, 8, out, why));
  EXPECT_EQ(out, (std::vector<uint8_t>{10, 10, 10, 99}));
  ASSERT_TRUE(gloam::gltf::toRgba8({1, 2, 3}, 1, 1, 3, 8, out, why));
  EXPECT_EQ(out, (std::vector<uint8_t>{1, 2, 3, 255}));
  const uint16_t rgb16[3] = {0x0100, 0xff00, 0x80ff};
  std::vector<unsigned char> p(6);
  std::memcpy(p.data(), rgb16, 6);
  ASSERT_TRUE(gloam::gltf::toRgba8(p, 1, 1, 3, 16, out, why));
  EXPECT_EQ(out, (std::vector<uint8_t>{1, 255, 128, 255}));
  EXPECT_FALSE(gloam::gltf::toRgba8({1, 2, 3}, 2, 1, 3, 8, out, why));  // too few bytes
  EXPECT_FALSE(gloam::gltf::toRgba8(std::vector<unsigned char>(8), 1, 1, 1, 32, out, why));
}

TEST(GltfLoader, ReadsPerspectiveAndOrthographicCameras) {
  Doc d = quadDoc();
  d.add("cameras",
        "{'name': 'wide', 'type': 'perspective', 'perspective': {'yfov': 0.6, "
        "'znear': 0.1, 'aspectRatio': 2}}");
  d.add("cameras",
        "{'type': 'perspective', 'perspective': {'yfov': 1.2, 'znear': 0.5, 'zfar': "
        "100}}");
  d.add("cameras",
        "{'type': 'orthographic', 'orthographic': {'xmag': 1, 'ymag': 1, 'znear': 0.1, "
        "'zfar': 10}}");
  // Rx(90): local -Z looks along +Y, local +Y points along +Z; scaled by 2, at (0,1,5).
  const float h = std::sqrt(0.5f);
  d.add("nodes", "{'camera': 0, 'translation': [0, 1, 5], 'rotation': [" + std::to_string(h) +
                     ", 0, 0, " + std::to_string(h) + "], 'scale': [2, 2, 2]}");
  d.add("nodes", "{'name': 'near', 'camera': 1}");
  d.add("nodes", "{'camera': 2}");
  d.arrays["scenes"] = {"{'nodes': [0, 1, 2, 3]}"};
  const Scene s = Scene::loadGltf(d.write(freshDir("cameras")));
  ASSERT_EQ(s.cameras.size(), 3u);
  const gloam::Camera& c = s.cameras[0];
  EXPECT_EQ(c.name, "wide");  // the node has no name
  EXPECT_FLOAT_EQ(c.yfov, 0.6f);
  EXPECT_FLOAT_EQ(c.zNear, 0.1f);
  EXPECT_EQ(c.zFar, 0.0f);  // absent: infinite
  expectNear(c.position(), vec3(0, 1, 5));
  expectNear(vec3(c.world * vec4(0, 0, -1, 0)), vec3(0, 1, 0));
  expectNear(vec3(c.world * vec4(0, 1, 0, 0)), vec3(0, 0, 1));
  expectNear(vec3(c.world * vec4(1, 0, 0, 0)), vec3(1, 0, 0));  // unit length: scale removed
  EXPECT_EQ(s.cameras[1].name, "near");
  EXPECT_FLOAT_EQ(s.cameras[1].zFar, 100.0f);
  EXPECT_FALSE(s.cameras[1].orthographic);
  const gloam::Camera& o = s.cameras[2];
  EXPECT_TRUE(o.orthographic);
  EXPECT_FLOAT_EQ(o.ymag, 1.0f);
  EXPECT_FLOAT_EQ(o.zNear, 0.1f);
  EXPECT_FLOAT_EQ(o.zFar, 10.0f);
  EXPECT_FALSE(hasWarning(s, "orthographic"));
}

TEST(GltfLoader, ReadsPunctualLightsFromNodes) {
  Doc d = quadDoc();
  d.members.push_back("'extensionsUsed': ['KHR_lights_punctual']");
  d.members.push_back(
      "'extensions': {'KHR_lights_punctual': {'lights': ["
      "{'type': 'point', 'color': [1, 0.5, 0.25], 'intensity': 20, 'range': 10},"
      "{'type': 'spot', 'intensity': 5, 'spot': {'innerConeAngle': 0.2, "
      "'outerConeAngle': 0.5}},"
      "{'type': 'directional', 'intensity': 3}]}}");
  const auto light = [](int i) {
    return "'extensions': {'KHR_lights_punctual': {'light': " + std::to_string(i) + "}}";
  };
  const float h = std::sqrt(0.5f);
  d.add("nodes", "{'translation': [1, 2, 3], 'children': [2], " + light(0) + "}");
  d.add("nodes", "{'translation': [0, 0, 1], " + light(0) + "}");  // child of node 1
  d.add("nodes", "{'translation': [4, 0, 0], 'rotation': [" + std::to_string(h) + ", 0, 0, " +
                     std::to_string(h) + "], " + light(1) + "}");
  d.add("nodes", "{" + light(2) + "}");
  d.arrays["scenes"] = {"{'nodes': [0, 1, 3, 4]}"};
  const Scene s = Scene::loadGltf(d.write(freshDir("lights")));
  ASSERT_EQ(s.lights.size(), 4u);
  EXPECT_EQ(s.lights[0].type, gloam::LightType::Point);
  expectNear(s.lights[0].position, vec3(1, 2, 3));
  EXPECT_EQ(s.lights[0].color, vec3(1, 0.5f, 0.25f));
  EXPECT_EQ(s.lights[0].intensity, 20.0f);
  EXPECT_EQ(s.lights[0].range, 10.0f);
  expectNear(s.lights[1].position, vec3(1, 2, 4));
  EXPECT_EQ(s.lights[2].type, gloam::LightType::Spot);
  expectNear(s.lights[2].position, vec3(4, 0, 0));
  expectNear(s.lights[2].direction, vec3(0, 1, 0));  // local -Z rotated 90 degrees about +X
  EXPECT_FLOAT_EQ(s.lights[2].innerConeAngle, 0.2f);
  EXPECT_FLOAT_EQ(s.lights[2].outerConeAngle, 0.5f);
  EXPECT_EQ(s.lights[2].range, 0.0f);  // absent
  EXPECT_EQ(s.lights[3].type, gloam::LightType::Directional);
  expectNear(s.lights[3].direction, vec3(0, 0, -1));
  EXPECT_EQ(s.lights[3].color, vec3(1));
}

// The shadow mark in a light's extras (docs/shadows.md): true Always, false Never, absent or
// anything else Auto (the latter with a warning naming the light).
TEST(GltfLoader, ReadsTheShadowMarkFromALightsExtras) {
  Doc d = quadDoc();
  d.members.push_back("'extensionsUsed': ['KHR_lights_punctual']");
  d.members.push_back(
      "'extensions': {'KHR_lights_punctual': {'lights': ["
      "{'type': 'point', 'extras': {'gloam_shadow': true}},"
      "{'type': 'spot', 'spot': {}, 'extras': {'gloam_shadow': false, 'other': 1}},"
      "{'type': 'directional', 'extras': {'gloam_shadow': 'yes'}},"
      "{'type': 'point', 'extras': {'unrelated': true}}]}}");
  for (int i = 0; i < 4; ++i)
    d.add("nodes", "{'extensions': {'KHR_lights_punctual': {'light': " + std::to_string(i) + "}}}");
  d.arrays["scenes"] = {"{'nodes': [0, 1, 2, 3, 4]}"};
  const Scene s = Scene::loadGltf(d.write(freshDir("shadow_marks")));
  ASSERT_EQ(s.lights.size(), 4u);
  EXPECT_EQ(s.lights[0].shadow, gloam::Light::Shadow::Always);
  EXPECT_EQ(s.lights[1].shadow, gloam::Light::Shadow::Never);
  EXPECT_EQ(s.lights[2].shadow, gloam::Light::Shadow::Auto);
  EXPECT_EQ(s.lights[3].shadow, gloam::Light::Shadow::Auto);
  EXPECT_TRUE(hasWarning(s, "gloam_shadow is not true or false"));
}

TEST(GltfLoader, LoadsGlbPicksTheDefaultSceneAndSkipsNonTriangleModes) {
  Doc d = quadDoc();
  d.arrays["meshes"][0] = "{'primitives': [" + primitive("{'POSITION': 0}", 2, 0) + ", " +
                          primitive("{'POSITION': 0}", 2, 0, ", 'mode': 1") + "]}";
  d.add("nodes", "{'mesh': 0, 'translation': [0, 0, 7]}");
  d.add("scenes", "{'nodes': [1]}");
  d.members = {"'scene': 1"};
  // The image travels in the BIN chunk too.
  const int png = d.view(bytesOf(kPngRgba, sizeof(kPngRgba)));
  d.add("images", "{'bufferView': " + std::to_string(png) + ", 'mimeType': 'image/png'}");
  d.add("textures", "{'source': 0}");
  d.arrays["materials"][0] = "{'pbrMetallicRoughness': {'baseColorTexture': {'index': 0}}}";
  const fs::path dir = freshDir("glb");
  writeFile(dir / "box.glb", d.glb());
  const Scene s = Scene::loadGltf((dir / "box.glb").string());
  EXPECT_EQ(s.name, "box");
  ASSERT_EQ(s.draws.size(), 1u);
  expectNear(worldVertex(s, 0, 0), vec3(0, 0, 7));
  EXPECT_TRUE(hasWarning(s, "LINES"));
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(s.textures[0].rgba.size(), 16u);
  EXPECT_EQ(s.textures[0].rgba[15], 128);
  // No "scenes" at all: every root node is drawn.
  d.arrays.erase("scenes");
  d.members.clear();
  EXPECT_EQ(Scene::loadGltf(d.write(dir, "noscene")).draws.size(), 2u);
}

TEST(GltfLoader, DecodesQuantizedAttributesExactly) {
  // KHR_mesh_quantization: 16-bit normalized positions (dequantized by the node's scale and
  // translation), 8-bit normalized normals, 8-bit integer TEXCOORD_0, 16-bit normalized
  // TEXCOORD_1. Each must decode to the spec's formula exactly: max(c / (2^(n-1) - 1), -1)
  // for signed normalized values, c itself for unnormalized ones.
  constexpr int kByte = 5120, kShort = 5122;
  Doc d;
  d.members.push_back("'extensionsUsed': ['KHR_mesh_quantization']");
  d.members.push_back("'extensionsRequired': ['KHR_mesh_quantization']");
  const std::vector<int16_t> p = {-32768, 0,     16384, 0, 32767, 0,     0, 0,
                                  32767,  32767, -1,    0, 0,     32767, 1, 0};  // stride 8
  const std::vector<int8_t> n = {0, 0, 127, 0, 0, 0, -128, 0, 0, -127, 0, 0, 127, 0, 0, 0};
  const std::vector<int8_t> t0 = {-3, 5, 0, 0, 127, -128, 0, 0, 0, 0, 0, 0, 1, 1, 0, 0};
  const std::vector<int16_t> t1 = {-32767, 32767, 12345, -1, 0, 1, -32768, 100};
  const std::string norm = ", 'normalized': true";
  const int pos = d.accessor(d.view(p, 8), kShort, 4, "VEC3", 0, norm);
  const int nor = d.accessor(d.view(n, 4), kByte, 4, "VEC3", 0, norm);
  const int uv0 = d.accessor(d.view(t0, 4), kByte, 4, "VEC2");
  const int uv1 = d.accessor(d.view(t1), kShort, 4, "VEC2", 0, norm);
  const std::string attributes =
      "{'POSITION': " + std::to_string(pos) + ", 'NORMAL': " + std::to_string(nor) +
      ", 'TEXCOORD_0': " + std::to_string(uv0) + ", 'TEXCOORD_1': " + std::to_string(uv1) + "}";
  d.add("meshes", "{'primitives': [" + primitive(attributes, quadIndices(d), 0) + "]}");
  d.add("materials", "{'name': 'plain'}");
  d.add("nodes", "{'mesh': 0, 'scale': [4, 4, 4], 'translation': [1, 2, 3]}");
  d.add("scenes", "{'nodes': [0]}");
  const Scene s = Scene::loadGltf(d.write(freshDir("quantized")));
  EXPECT_FALSE(hasWarning(s, "KHR_mesh_quantization"));
  ASSERT_EQ(s.meshes.size(), 1u);
  const std::vector<gloam::Vertex>& v = s.meshes[0].vertices;
  ASSERT_EQ(v.size(), 4u);
  const auto snorm16 = [](int c) { return float(std::max(c / 32767.0, -1.0)); };
  const auto snorm8 = [](int c) { return float(std::max(c / 127.0, -1.0)); };
  for (size_t i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(v[i].position[c], snorm16(p[4 * i + size_t(c)])) << "vertex " << i << " axis " << c;
      EXPECT_EQ(v[i].normal[c], snorm8(n[4 * i + size_t(c)])) << "vertex " << i << " axis " << c;
    }
    for (int c = 0; c < 2; ++c) {
      EXPECT_EQ(v[i].uv[c], float(t0[4 * i + size_t(c)])) << "vertex " << i;
      EXPECT_EQ(v[i].uv1[c], snorm16(t1[2 * i + size_t(c)])) << "vertex " << i;
    }
  }
  EXPECT_EQ(snorm16(-32768), -1.0f);  // the one value clamped
  // The node transform carries the dequantization: world = 4 x decoded + (1, 2, 3).
  expectNear(worldVertex(s, 0, 2), vec3(5, 6, 3 + 4 * snorm16(-1)), 1e-6f);
}

TEST(GltfLoader, StripsAndFansBecomeListsThatKeepTheirWinding) {
  // Five vertices on the unit circle's upper half, all counter-clockwise seen from +Z.
  Doc d;
  std::vector<vec3> pts;
  for (int i = 0; i < 5; ++i)
    pts.push_back(vec3(std::cos(0.7f * float(i)), std::sin(0.7f * float(i)), 0.0f));
  const int pos = d.accessor(d.view(pts), kFloat, 5, "VEC3");
  const std::string a = "{'POSITION': " + std::to_string(pos) + "}";
  // Strip order 0, 1, 4, 2, 3 zig-zags across the arc; fan order is the arc from vertex 0.
  const int strip = d.accessor(d.view(std::vector<uint16_t>{0, 1, 4, 2, 3}), kUShort, 5, "SCALAR");
  const int fan = d.accessor(d.view(std::vector<uint16_t>{0, 1, 2, 3, 4}), kUShort, 5, "SCALAR");
  d.add("meshes", "{'primitives': [" + primitive(a, strip, 0, ", 'mode': 5") + ", " +
                      primitive(a, fan, 0, ", 'mode': 6") + "]}");
  d.add("materials", "{'name': 'plain'}");
  d.add("nodes", "{'mesh': 0}");
  d.add("scenes", "{'nodes': [0]}");
  const Scene s = Scene::loadGltf(d.write(freshDir("strips")));
  ASSERT_EQ(s.meshes.size(), 2u);
  // glTF 3.7.2.1: strip triangle i is (p_i, p_{i+1+i%2}, p_{i+2-i%2}); fan i is (p_{i+1},
  // p_{i+2}, p_0).
  EXPECT_EQ(s.meshes[0].indices, (std::vector<uint32_t>{0, 1, 4, 1, 2, 4, 4, 2, 3}));
  EXPECT_EQ(s.meshes[1].indices, (std::vector<uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0}));
  for (const gloam::Mesh& m : s.meshes)
    for (size_t t = 0; t < m.indices.size(); t += 3) {
      const vec3 e1 = m.vertices[m.indices[t + 1]].position - m.vertices[m.indices[t]].position;
      const vec3 e2 = m.vertices[m.indices[t + 2]].position - m.vertices[m.indices[t]].position;
      EXPECT_GT(glm::cross(e1, e2).z, 0.0f) << m.name << " triangle " << t / 3;
    }
}

// ---- Malformed input: each file must fail with a gloam::Error naming it and the problem.

using Maker = std::function<std::string(const fs::path&)>;  // writes files, returns the path

struct BadCase {
  const char* name;
  Maker make;
  const char* expect;  // a substring of the message
};

// The valid quad file after `change`.
Maker edited(std::function<void(Doc&)> change) {
  return [change](const fs::path& dir) {
    Doc d = quadDoc();
    change(d);
    return d.write(dir);
  };
}
Maker replaced(const std::string& array, size_t index, const std::string& item) {
  return edited([=](Doc& d) { d.arrays[array][index] = item; });
}
Maker withMember(const std::string& member) {
  return edited([=](Doc& d) { d.members.push_back(member); });
}
Maker withBytes(size_t offset, const std::string& bytes) {
  return edited([=](Doc& d) { d.bin.replace(offset, bytes.size(), bytes); });
}
// The quad with material 0 sampling texture 0 = image `uri`, `png` written as tex.png, then
// `array`[0] replaced by `item` (when given).
Maker textured(const std::string& uri, const std::string& png, const std::string& array = "",
               const std::string& item = "") {
  return [=](const fs::path& dir) {
    Doc d = quadDoc();
    d.add("images", "{'uri': '" + uri + "'}");
    d.add("textures", "{'source': 0}");
    d.arrays["materials"][0] = "{'pbrMetallicRoughness': {'baseColorTexture': {'index': 0}}}";
    if (!array.empty()) d.arrays[array][0] = item;
    writeFile(dir / "tex.png", png);
    return d.write(dir);
  };
}
Maker file(const std::string& name, std::function<std::string()> bytes) {
  return [=](const fs::path& dir) {
    writeFile(dir / name, bytes());
    return (dir / name).string();
  };
}
std::string meshOf(const std::string& primitives) {
  return "{'primitives': [" + primitives + "]}";
}
std::string accessorJson(int view, int componentType, int count, const char* type) {
  return "{'bufferView': " + std::to_string(view) +
         ", 'componentType': " + std::to_string(componentType) +
         ", 'count': " + std::to_string(count) + ", 'type': '" + type + "'}";
}
const std::string kPng = bytesOf(kPngRgba, sizeof(kPngRgba));
const std::string kLightOn0 = "{'mesh': 0, 'extensions': {'KHR_lights_punctual': {'light': 0}}}";

const BadCase kBadCases[] = {
    {"malformed_json", file("scene.gltf", [] { return R"({"asset": {"version": "2.0"}, [)"; }),
     "tinygltf: [json.exception.parse_error"},
    {"missing_bin",
     [](const fs::path& dir) {
       const std::string path = quadDoc().write(dir);
       fs::remove(dir / "scene.bin");
       return path;
     },
     "tinygltf: File not found : scene.bin"},
    {"missing_image", textured("nope.png", kPng), "image 0 'nope.png'"},
    {"undecodable_image", textured("tex.png", "not a PNG at all"), "image 0: neither PNG nor JPEG"},
    {"accessor_past_view", replaced("accessors", 0, accessorJson(0, kFloat, 5, "VEC3")),
     "accessor 0 (mesh 0 'quad' primitive 0 POSITION): range [0, 60) exceeds buffer view 0 (48 "
     "bytes)"},
    {"view_past_buffer",
     replaced("bufferViews", 0, "{'buffer': 0, 'byteOffset': 80, 'byteLength': 48}"),
     "accessor 0 (mesh 0 'quad' primitive 0 POSITION): buffer view 0 range [80, 128) exceeds "
     "buffer 0 (92 bytes)"},
    {"index_past_vertices", withBytes(80, raw(std::vector<uint16_t>{4})),
     "accessor 2 (mesh 0 'quad' primitive 0 indices): element 0 is 4, past vertex count 4"},
    {"nan_position", withBytes(12, raw(std::vector<float>{NAN})),
     "accessor 0 (mesh 0 'quad' primitive 0 POSITION): element 1 is not finite"},
    {"inf_position", withBytes(4, raw(std::vector<float>{INFINITY})), "element 0 is not finite"},
    {"required_extension",
     withMember("'extensionsUsed': ['EXT_foo'], 'extensionsRequired': ['EXT_foo']"),
     "required extension 'EXT_foo' is not supported"},
    {"clearcoat_required",
     withMember("'extensionsUsed': ['KHR_materials_clearcoat'], 'extensionsRequired': "
                "['KHR_materials_clearcoat']"),
     "required extension 'KHR_materials_clearcoat' is not supported"},
    {"empty_scene", replaced("nodes", 0, "{'name': 'empty'}"), "the scene has nothing to draw"},
    {"only_lines",
     replaced("meshes", 0, meshOf(primitive("{'POSITION': 0}", -1, -1, ", 'mode': 1"))),
     "the scene has nothing to draw"},
    {"no_position", replaced("meshes", 0, meshOf(primitive("{'TEXCOORD_0': 1}", 2))),
     "mesh 0 primitive 0: no POSITION attribute"},
    {"scalar_position", replaced("accessors", 0, accessorJson(0, kFloat, 4, "SCALAR")),
     "POSITION): SCALAR FLOAT, expected VEC3 FLOAT"},
    {"float_indices", replaced("accessors", 2, accessorJson(0, kFloat, 6, "SCALAR")),
     "indices): SCALAR FLOAT, expected SCALAR UNSIGNED_BYTE or UNSIGNED_SHORT or UNSIGNED_INT"},
    {"five_indices", replaced("accessors", 2, accessorJson(2, kUShort, 5, "SCALAR")),
     "5 indices (or unindexed vertices) is not a multiple of 3"},
    {"uv_count_mismatch", replaced("accessors", 1, accessorJson(1, kFloat, 3, "VEC2")),
     "TEXCOORD_0): count 3 differs from the POSITION count 4"},
    {"attribute_accessor", replaced("meshes", 0, meshOf(primitive("{'POSITION': 9}", -1))),
     "mesh 0 primitive 0 POSITION: accessor 9 out of range (file has 3 accessors)"},
    {"mesh_index", replaced("nodes", 0, "{'mesh': 5}"),
     "node 0: mesh 5 out of range (file has 1 meshes)"},
    {"material_index", replaced("meshes", 0, meshOf(primitive("{'POSITION': 0}", 2, 7))),
     "mesh 0 primitive 0: material 7 out of range (file has 1 materials)"},
    {"texture_index", textured("tex.png", kPng, "materials", "{'normalTexture': {'index': 3}}"),
     "material 0 normalTexture: texture 3 out of range (file has 1 textures)"},
    {"image_index", textured("tex.png", kPng, "textures", "{'source': 4}"),
     "texture 0 (material 0 baseColorTexture): image 4 out of range (file has 1 images)"},
    {"node_cycle", edited([](Doc& d) {
       d.arrays["nodes"] = {"{'mesh': 0, 'children': [1]}", "{'children': [0]}"};
     }),
     "node cycle: node 0 is its own ancestor"},
    {"self_parent", replaced("nodes", 0, "{'mesh': 0, 'children': [0]}"), "node cycle"},
    {"child_index", replaced("nodes", 0, "{'mesh': 0, 'children': [9]}"),
     "node 0: child 9 out of range (file has 1 nodes)"},
    {"two_parents", edited([](Doc& d) {
       d.arrays["nodes"] = {"{'children': [2]}", "{'children': [2]}", "{'mesh': 0}"};
       d.arrays["scenes"][0] = "{'nodes': [0, 1]}";
     }),
     "node 2 has more than one parent (nodes 0 and 1)"},
    {"scene_node_index", replaced("scenes", 0, "{'nodes': [3]}"),
     "scene 0: node 3 out of range (file has 1 nodes)"},
    {"light_index", replaced("nodes", 0, kLightOn0),
     "node 0: KHR_lights_punctual light 0 out of range (file has 0 lights)"},
    {"bad_spot_cone", edited([](Doc& d) {
       d.members.push_back(
           "'extensions': {'KHR_lights_punctual': {'lights': [{'type': 'spot', 'spot': "
           "{'innerConeAngle': 0.6, 'outerConeAngle': 0.5}}]}}");
       d.arrays["nodes"][0] = kLightOn0;
     }),
     "light 0: spot cone angles need 0 <= inner (0.600000) < outer (0.500000)"},
    {"sparse_index_past_count", edited([](Doc& d) {
       const int si = d.view(std::vector<uint8_t>{9, 0, 0, 0});
       d.arrays["accessors"][0] = accessorJson(0, kFloat, 4, "VEC3");
       d.arrays["accessors"][0].pop_back();
       d.arrays["accessors"][0] +=
           ", 'sparse': {'count': 1, 'indices': {'bufferView': " + std::to_string(si) +
           ", 'componentType': 5121}, 'values': {'bufferView': 0}}}";
     }),
     "POSITION): sparse index 0 is 9, past count 4"},
    {"image_view_past_buffer",
     file("scene.glb",
          [] {
            Doc d = quadDoc();
            d.add("bufferViews", "{'buffer': 0, 'byteOffset': 64, 'byteLength': 100000}");
            d.add("images", "{'bufferView': 3, 'mimeType': 'image/png'}");
            d.add("textures", "{'source': 0}");
            return d.glb();
          }),
     "image[0]: buffer view 3 lies outside its buffer"},
    {"truncated_glb",
     file("scene.glb",
          [] {
            const std::string g = quadDoc().glb();
            return g.substr(0, g.size() - 40);
          }),
     "GLB: the header's length is 880 bytes but the file has 840"},
    {"bad_glb_magic", file("scene.glb", [] { return "gLTF" + quadDoc().glb().substr(4); }),
     "GLB: bad magic"},
    {"no_such_file", [](const fs::path& dir) { return (dir / "absent.gltf").string(); },
     "cannot open the file"},
};

TEST(GltfLoader, MalformedFilesFailWithNamedErrors) {
  for (const BadCase& c : kBadCases) {
    SCOPED_TRACE(c.name);
    const std::string path = c.make(freshDir(std::string("bad_") + c.name));
    try {
      const Scene s = Scene::loadGltf(path);
      ADD_FAILURE() << c.name << ": loaded without an error";
    } catch (const gloam::Error& e) {
      const std::string m = e.what();
      std::cout << "[ error    ] " << c.name << ": " << m << "\n";
      EXPECT_NE(m.find("file '" + path + "'"), std::string::npos) << m;
      EXPECT_NE(m.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << m;
    } catch (const std::exception& e) {
      ADD_FAILURE() << c.name << ": not a gloam::Error: " << e.what();
    }
  }
}

// ---- The shared real-world scenes.

fs::path sharedGltfDir() {
  const char* env = std::getenv("GLOAM_SHARED_DIR");
#ifdef GLOAM_SOURCE_DIR
  const std::string fallback = std::string(GLOAM_SOURCE_DIR) + "/../shared";
#else
  const std::string fallback = "/work/main/../shared";
#endif
  return fs::path(env && *env ? env : fallback) / "assets" / "gltf";
}

// MANIFEST.md's per-model "N triangles drawn by the default scene", by model name.
std::map<std::string, size_t> manifestDrawnTriangles(const fs::path& dir) {
  std::map<std::string, size_t> out;
  std::ifstream in(dir / "MANIFEST.md");
  const std::regex heading(R"(^### (\S+))"), drawn(R"(; ([0-9,]+) triangles drawn)");
  std::string model;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, heading)) model = m[1];
    if (!model.empty() && line.find("**Geometry**") != std::string::npos &&
        std::regex_search(line, m, drawn)) {
      std::string digits = m[1];
      digits.erase(std::remove(digits.begin(), digits.end(), ','), digits.end());
      out[model] = std::stoul(digits);
    }
  }
  return out;
}

TEST(GltfSharedAssets, EverySceneLoads) {
  const fs::path dir = sharedGltfDir();
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no shared glTF assets at " << dir;
  const auto expected = manifestDrawnTriangles(dir);
  std::vector<fs::path> files;  // sorted, so the printed table is stable
  for (const auto& model : fs::directory_iterator(dir)) {
    if (!fs::is_directory(model.path() / "glTF")) continue;
    for (const auto& file : fs::directory_iterator(model.path() / "glTF")) {
      if (file.path().extension() == ".gltf") files.push_back(file.path());
    }
  }
  std::sort(files.begin(), files.end());
  size_t loaded = 0;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    Scene s;
    try {
      s = Scene::loadGltf(file.string());
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    ++loaded;
    const std::string name = file.parent_path().parent_path().filename().string();
    const auto it = expected.find(name);
    std::cout << "[ scene    ] " << name << ": " << s.triangleCount() << " triangles (MANIFEST "
              << (it != expected.end() ? std::to_string(it->second) : "-") << "), "
              << s.materials.size() << " materials, " << s.textures.size() << " textures, "
              << s.lights.size() << " lights, " << s.cameras.size() << " cameras\n";
    for (const std::string& w : s.warnings) std::cout << "[  warning ]   " << w << "\n";
    EXPECT_GT(s.triangleCount(), 0u);
    if (it != expected.end()) {
      EXPECT_EQ(s.triangleCount(), it->second) << name << " (MANIFEST.md drawn triangles)";
    }
  }
  EXPECT_GE(loaded, 14u);
}

TEST(GltfSharedAssets, KnownFeaturesComeThrough) {
  const fs::path dir = sharedGltfDir();
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no shared glTF assets at " << dir;
  const auto load = [&](const char* model) {
    return Scene::loadGltf((dir / model / "glTF" / (std::string(model) + ".gltf")).string());
  };
  const Scene alpha = load("AlphaBlendModeTest");
  std::vector<float> cutoffs;
  size_t blend = 0;
  for (const gloam::Material& m : alpha.materials) {
    if (m.alphaMode == gloam::AlphaMode::Mask) cutoffs.push_back(m.alphaCutoff);
    blend += m.alphaMode == gloam::AlphaMode::Blend;
  }
  std::sort(cutoffs.begin(), cutoffs.end());
  EXPECT_EQ(cutoffs, (std::vector<float>{0.25f, 0.5f, 0.75f}));
  EXPECT_EQ(blend, 1u);

  const Scene cams = load("Cameras");
  ASSERT_EQ(cams.cameras.size(), 2u);
  EXPECT_FLOAT_EQ(cams.cameras[0].yfov, 0.7f);
  EXPECT_FALSE(cams.cameras[0].orthographic);
  EXPECT_TRUE(cams.cameras[1].orthographic);  // camera 1: xmag = ymag = 1
  EXPECT_FLOAT_EQ(cams.cameras[1].ymag, 1.0f);
  EXPECT_FALSE(hasWarning(cams, "orthographic"));

  const Scene lamp = load("LightsPunctualLamp");
  ASSERT_EQ(lamp.lights.size(), 5u);
  for (const gloam::Light& l : lamp.lights) {
    EXPECT_EQ(l.type, gloam::LightType::Point);
    EXPECT_EQ(l.range, 0.0f);
  }

  // Tangents generated for a mesh that has authored ones agree with them.
  const Scene mirror = load("NormalTangentMirrorTest");
  ASSERT_EQ(mirror.meshes.size(), 1u);
  gloam::Mesh regenerated = mirror.meshes[0];
  gloam::gltf::generateTangents(regenerated);
  size_t agree = 0;
  const size_t n = regenerated.vertices.size();
  for (size_t i = 0; i < n; ++i) {
    const vec4 a = mirror.meshes[0].vertices[i].tangent, b = regenerated.vertices[i].tangent;
    agree += glm::dot(vec3(a), vec3(b)) > 0.9f && a.w == b.w;
  }
  std::cout << "[ tangents ] " << agree << " of " << n << " generated tangents agree\n";
  EXPECT_GE(agree, n * 9 / 10);
}
