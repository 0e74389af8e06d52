// The hostile-file corpus (see hostile.h): every file is built here from a valid one-triangle
// glTF, changed in one way.
#include "hostile.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace gloam_corpus {

namespace fs = std::filesystem;

namespace {

// Three vertices (0,0,0) (1,0,0) (0,1,0), then indices 0 1 2 and two bytes of padding.
std::string triangleBytes() {
  const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint16_t i[4] = {0, 1, 2, 0};
  std::string b(reinterpret_cast<const char*>(p), sizeof p);
  b.append(reinterpret_cast<const char*>(i), sizeof i);
  return b;
}

std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < in.size(); i += 3) {
    const uint32_t n = uint32_t(uint8_t(in[i])) << 16 |
                       (i + 1 < in.size() ? uint32_t(uint8_t(in[i + 1])) << 8 : 0) |
                       (i + 2 < in.size() ? uint32_t(uint8_t(in[i + 2])) : 0);
    out += k[n >> 18 & 63];
    out += k[n >> 12 & 63];
    out += i + 1 < in.size() ? k[n >> 6 & 63] : '=';
    out += i + 2 < in.size() ? k[n & 63] : '=';
  }
  return out;
}

std::string dataUri(const std::string& bytes, const char* mime = "application/octet-stream") {
  return std::string("data:") + mime + ";base64," + base64(bytes);
}

// The valid triangle; `uri` empty: the buffer is a GLB's BIN chunk. `top` is appended to the
// top-level object, `primitive` to the primitive's.
std::string triangle(const std::string& uri, const std::string& top = "",
                     const std::string& primitive = "") {
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
         R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1)" +
         primitive + R"(}]}],"buffers":[{"byteLength":44)" +
         (uri.empty() ? std::string() : R"(,"uri":")" + uri + "\"") +
         R"(}],"bufferViews":[{"buffer":0,"byteLength":36},)"
         R"({"buffer":0,"byteOffset":36,"byteLength":6}],)"
         R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",)"
         R"("min":[0,0,0],"max":[1,1,0]},{"bufferView":1,"componentType":5123,"count":3,)"
         R"("type":"SCALAR"}])" +
         top + "}";
}
std::string embedded(const std::string& top = "", const std::string& primitive = "") {
  return triangle(dataUri(triangleBytes()), top, primitive);
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

std::string repeat(const std::string& s, size_t n) {
  std::string out;
  out.reserve(s.size() * n);
  for (size_t i = 0; i < n; ++i) out += s;
  return out;
}

std::string u32(uint32_t v) {
  return std::string(reinterpret_cast<const char*>(&v), 4);
}
constexpr uint32_t kJson = 0x4E4F534A, kBin = 0x004E4942;

// A GLB of `chunks` (type, data) as given (no padding added), with `version` and the length
// field `length` (0: the real length).
std::string glb(const std::vector<std::pair<uint32_t, std::string>>& chunks, uint32_t version = 2,
                uint32_t length = 0) {
  std::string body;
  for (const auto& [type, data] : chunks) body += u32(uint32_t(data.size())) + u32(type) + data;
  return "glTF" + u32(version) + u32(length ? length : uint32_t(12 + body.size())) + body;
}
std::string padded(std::string s, char with) {
  while (s.size() % 4) s += with;
  return s;
}

// A PNG that is only a signature, an IHDR declaring `w` x `h` RGBA8 and IEND: what a
// decoder would be asked to allocate is in the header alone, and the header is all the check
// reads (a real 23000x23000 grey PNG is 516 KB of deflated zeros and took 33 s and 4 GB).
std::string pngHeader(uint32_t w, uint32_t h) {
  const auto be = [](uint32_t v) {
    return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
  };
  return std::string("\x89PNG\r\n\x1a\n", 8) + be(13) + "IHDR" + be(w) + be(h) +
         std::string("\x08\x06\x00\x00\x00", 5) + be(0) + be(0) + "IEND" + be(0);
}
// A JPEG that is SOI, APP0 (JFIF) and a baseline frame header declaring `w` x `h`.
std::string jpegHeader(uint16_t w, uint16_t h) {
  std::string j("\xFF\xD8\xFF\xE0\x00\x10JFIF\x00\x01\x01\x00\x00\x01\x00\x01\x00\x00", 20);
  j += std::string("\xFF\xC0\x00\x11\x08", 5);
  j += {char(h >> 8), char(h), char(w >> 8), char(w)};
  j += std::string("\x03\x01\x22\x00\x02\x11\x01\x03\x11\x01", 10);
  return j + std::string("\xFF\xD9", 2);
}

std::string imageTop(const std::string& uri) {
  return R"(,"images":[{"uri":")" + uri +
         R"("}],"textures":[{"source":0}],)"
         R"("materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}])";
}

// `count` accessors of `elements` zero-filled vertices each (no bufferView), one mesh per
// accessor, one node per mesh.
std::string zeroFilled(size_t count, size_t elements) {
  std::string nodes, meshes, accessors, roots;
  for (size_t i = 0; i < count; ++i) {
    const std::string n = std::to_string(i);
    roots += (i ? "," : "") + n;
    nodes += std::string(i ? "," : "") + R"({"mesh":)" + n + "}";
    meshes +=
        std::string(i ? "," : "") + R"({"primitives":[{"attributes":{"POSITION":)" + n + "}}]}";
    accessors += std::string(i ? "," : "") + R"({"componentType":5126,"count":)" +
                 std::to_string(elements) + R"(,"type":"VEC3","min":[0,0,0],"max":[0,0,0]})";
  }
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[)" + roots +
         R"(]}],"nodes":[)" + nodes + R"(],"meshes":[)" + meshes + R"(],"accessors":[)" +
         accessors + "]}";
}

}  // namespace

std::vector<HostileCase> hostileCases() {
  std::vector<HostileCase> c;
  const auto add = [&](const char* name, const char* cls, std::string bytes, std::string expect,
                       bool loads = false, bool tiny = false, const char* ext = ".gltf") {
    HostileCase h;
    h.name = name;
    h.cls = cls;
    h.file = std::string(name) + ext;
    h.bytes = std::move(bytes);
    h.expect = std::move(expect);
    h.loads = loads;
    h.tiny = tiny;
    c.push_back(std::move(h));
    return &c.back();
  };
  const std::string deep = "64 levels";

  // ---- Parsing: nesting, ids, the GLB container.
  add("deep_extras", "parsing", embedded(R"(,"extras":)" + repeat("[", 15000) + repeat("]", 15000)),
      deep);
  add("deep_extensions", "parsing",
      embedded(R"(,"extensions":{"EXT_deep":)" + repeat(R"({"a":)", 15000) + "1" +
               repeat("}", 15000) + "}"),
      deep);
  add("deep_glb", "parsing",
      glb({{kJson,
            padded(triangle("", R"(,"extras":)" + repeat("[", 15000) + repeat("]", 15000)), ' ')},
           {kBin, triangleBytes()}}),
      deep, false, false, ".glb");
  add("negative_indices", "parsing", replaced(embedded(), R"("indices":1)", R"("indices":-1)"),
      "meshes[0].primitives[0].indices is -1: glTF ids and counts are non-negative integers");
  add("negative_buffer_view", "parsing",
      replaced(embedded(), R"({"bufferView":1,)", R"({"bufferView":-1,)"),
      "accessors[1].bufferView is -1");
  add("negative_scene", "parsing", replaced(embedded(), R"("scene":0)", R"("scene":-1)"),
      "scene is -1");
  add("fractional_index", "parsing", replaced(embedded(), R"("indices":1)", R"("indices":1.0)"),
      "meshes[0].primitives[0].indices is 1.0");
  add("escaped_key", "parsing", replaced(embedded(), R"("indices":1)", R"("ind\u0069ces":-2)"),
      "meshes[0].primitives[0].indices is -2");
  add("glb_version_1", "parsing",
      glb({{kJson, padded(triangle(""), ' ')}, {kBin, triangleBytes()}}, 1),
      "GLB version 1 is not 2", false, false, ".glb");
  add("glb_second_bin", "parsing",
      glb({{kJson, padded(triangle(""), ' ')}, {kBin, triangleBytes()}, {kBin, triangleBytes()}}),
      "a second BIN chunk", false, false, ".glb");
  add("glb_bin_first", "parsing",
      glb({{kBin, triangleBytes()}, {kJson, padded(triangle(""), ' ')}}),
      "the first chunk must be JSON", false, false, ".glb");
  {
    std::string json = triangle("");
    if (json.size() % 4 == 0) json += "  ";
    while (json.size() % 4 != 2) json += ' ';
    add("glb_misaligned", "parsing", glb({{kJson, json}, {kBin, triangleBytes()}}),
        "is not a multiple of 4", false, false, ".glb");
  }
  add("glb_length", "parsing",
      glb({{kJson, padded(triangle(""), ' ')}, {kBin, triangleBytes()}}, 2, 1u << 30),
      "GLB: the header's length is 1073741824 bytes", false, false, ".glb");

  // ---- Budget: tiny files that ask for gigabytes.
  // 2^24 - 1: a multiple of 3, so every other check passes, and under the old per-accessor
  // cap of 2^24 (which took 110 s and 3.3 GB for it).
  add("zero_filled_2p24", "budget", zeroFilled(1, (size_t(1) << 24) - 1),
      "needs 16777215 zero-filled with 0 used so far", false, true);
  add("zero_filled_16x", "budget", zeroFilled(16, 200001),
      "needs 200001 zero-filled with 200001 used so far", false, true);
  add("png_23000", "budget", embedded(imageTop(dataUri(pngHeader(23000, 23000), "image/png"))),
      "its PNG header declares 23000x23000, past the load budget of 16384 per side", false, true);
  add("jpeg_65000", "budget", embedded(imageTop(dataUri(jpegHeader(65000, 65000), "image/jpeg"))),
      "its JPEG header declares 65000x65000", false, true);

  // ---- Paths: nothing outside the model's folder is read, or described.
  const std::string outside = "leads outside the model's folder";
  add("escape_dotdot", "paths", triangle("../secret.bin"), "URI '../secret.bin' " + outside);
  add("escape_percent", "paths", triangle("%2e%2e/secret.bin"), "URI '../secret.bin' " + outside);
  add("escape_absolute", "paths", triangle("/etc/passwd"), "URI '/etc/passwd' is an absolute path");
  add("escape_absolute_missing", "paths", triangle("/nonexistent-gloam/x.bin"),
      "URI '/nonexistent-gloam/x.bin' is an absolute path");
  add("escape_image", "paths", embedded(imageTop("../secret.bin")),
      "URI '../secret.bin' " + outside);
  add("escape_symlink", "paths", triangle("link.bin"),
      "URI 'link.bin' " + outside + " through a symbolic link")
      ->extra = {{"link.bin", "link:../secret.bin"}};
  add("escape_symlink_dir", "paths", triangle("up/secret.bin"),
      "URI 'up/secret.bin' " + outside + " through a symbolic link")
      ->extra = {{"up", "link:.."}};
  add("uri_dot", "paths", triangle("."), "URI '.' is a directory");
  add("uri_directory", "paths", triangle("sub"), "URI 'sub' is a directory")->extra = {
      {"sub", "dir:"}};
  add("uri_fifo", "paths", triangle("pipe"), "URI 'pipe' is not a regular file")->extra = {
      {"pipe", "fifo:"}};
  add("model_is_a_directory", "paths", "dir:", "the file is a directory");

  // ---- Values: products of finite factors that overflow.
  add("emissive_overflow", "values",
      embedded(R"(,"extensionsUsed":["KHR_materials_emissive_strength"],)"
               R"("materials":[{"emissiveFactor":[1e20,1e20,1e20],"extensions":)"
               R"({"KHR_materials_emissive_strength":{"emissiveStrength":1e20}}}])",
               R"(,"material":0)"),
      "emissiveStrength 1e+20 is outside [0, 65000]; clamped", true);
  add("light_overflow", "values",
      replaced(embedded(R"(,"extensionsUsed":["KHR_lights_punctual"],"extensions":)"
                        R"({"KHR_lights_punctual":{"lights":[{"type":"point",)"
                        R"("intensity":1e38,"color":[10,10,10]}]}})"),
               R"("nodes":[{"mesh":0}])",
               R"("nodes":[{"mesh":0,"extensions":{"KHR_lights_punctual":{"light":0}}}])"),
      "intensity 1e+38 is above 1e+15; clamped", true);
  add("world_overflow", "values",
      replaced(embedded(), R"("nodes":[{"mesh":0}])",
               R"("nodes":[{"mesh":0,"translation":[3e38,0,0],"scale":[3e38,1,1]}])"),
      "world-space positions overflow float");
  return c;
}

std::string triangleGltf(const std::string& top, const std::string& primitive,
                         const std::string& uri) {
  return uri.empty() ? embedded(top, primitive) : triangle(uri, top, primitive);
}

std::string triangleBuffer() {
  return triangleBytes();
}

std::string animatedGltf() {
  std::string bin;
  auto floats = [&](std::initializer_list<float> v) {
    for (float f : v) bin.append(reinterpret_cast<const char*>(&f), 4);
  };
  // 0: cube positions (8 x vec3), 96 bytes.
  for (int i = 0; i < 8; ++i)
    floats({i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f});
  // 96: 36 uint16 indices, counter-clockwise from outside.
  const uint16_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces)
    for (uint16_t i : {f[0], f[1], f[2], f[0], f[2], f[3]})
      bin.append(reinterpret_cast<const char*>(&i), 2);
  // 168: key times; 180: rotations; 228: bob's spline; 336: pulse's scales. 372 in all.
  floats({kAnimatedTimes[0], kAnimatedTimes[1], kAnimatedTimes[2]});
  const float h = 0.70710678f;
  floats({0, 0, 0, 1, 0, h, 0, h, 0, 1, 0, 0});
  for (const auto& key : kAnimatedBob)
    for (const auto& v : key) floats({v[0], v[1], v[2]});
  for (float sc : kAnimatedPulse) floats({sc, sc, sc});
  auto view = [](int offset, int length) {
    return R"({"buffer":0,"byteOffset":)" + std::to_string(offset) + R"(,"byteLength":)" +
           std::to_string(length) + "}";
  };
  return R"({"asset":{"version":"2.0"},"extensionsUsed":["KHR_lights_punctual"],)"
         R"("extensions":{"KHR_lights_punctual":{"lights":[{"type":"directional","intensity":3}]}},)"
         R"("scene":0,"scenes":[{"nodes":[0,3,4]}],)"
         R"("nodes":[{"name":"spinner","children":[1,2]},)"
         R"({"name":"bob","mesh":0,"translation":[1.5,0,0]},)"
         R"({"name":"pulse","mesh":0,"translation":[-1.5,0,0]},)"
         R"({"name":"sun","rotation":[-0.3826834,0,0,0.9238795],)"
         R"("extensions":{"KHR_lights_punctual":{"light":0}}},)"
         R"({"name":"eye","camera":0,"translation":[0,0.5,8]}],)"
         R"("cameras":[{"type":"perspective","perspective":{"yfov":0.7,"znear":0.1}}],)"
         R"("materials":[{"pbrMetallicRoughness":{"baseColorFactor":[0.8,0.3,0.2,1],)"
         R"("metallicFactor":0,"roughnessFactor":0.5}}],)"
         R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"material":0}]}],)"
         R"("animations":[{"name":"spin","channels":[)"
         R"({"sampler":0,"target":{"node":0,"path":"rotation"}},)"
         R"({"sampler":1,"target":{"node":1,"path":"translation"}},)"
         R"({"sampler":2,"target":{"node":2,"path":"scale"}}],)"
         R"("samplers":[{"input":2,"output":3,"interpolation":"LINEAR"},)"
         R"({"input":2,"output":4,"interpolation":"CUBICSPLINE"},)"
         R"({"input":2,"output":5,"interpolation":"STEP"}]}],)"
         R"("accessors":[)"
         R"({"bufferView":0,"componentType":5126,"count":8,"type":"VEC3",)"
         R"("min":[-0.5,-0.5,-0.5],"max":[0.5,0.5,0.5]},)"
         R"({"bufferView":1,"componentType":5123,"count":36,"type":"SCALAR"},)"
         R"({"bufferView":2,"componentType":5126,"count":3,"type":"SCALAR","min":[0],"max":[2]},)"
         R"({"bufferView":3,"componentType":5126,"count":3,"type":"VEC4"},)"
         R"({"bufferView":4,"componentType":5126,"count":9,"type":"VEC3"},)"
         R"({"bufferView":5,"componentType":5126,"count":3,"type":"VEC3"}],)"
         R"("bufferViews":[)" +
         view(0, 96) + "," + view(96, 72) + "," + view(168, 12) + "," + view(180, 48) + "," +
         view(228, 108) + "," + view(336, 36) + R"(],"buffers":[{"byteLength":)" +
         std::to_string(bin.size()) + R"(,"uri":")" + dataUri(bin) + R"("}]})";
}

int writeCorpus(const std::string& dirName, bool plainFilesOnly) {
  const fs::path dir(dirName);
  fs::create_directories(dir);
  std::ofstream(dir / kSecretName, std::ios::binary) << std::string(kSecretSize, 'S');
  std::ofstream manifest(dir / "manifest.txt");
  int written = 0;
  for (const HostileCase& h : hostileCases()) {
    const fs::path folder = dir / h.name;
    fs::remove_all(folder);
    fs::create_directories(folder);
    if (h.bytes == "dir:") {
      if (plainFilesOnly) continue;
      fs::create_directories(folder / h.file);
    } else {
      std::ofstream(folder / h.file, std::ios::binary) << h.bytes;
    }
    bool special = false;
    for (const auto& [path, what] : h.extra) {
      const fs::path p = folder / path;
      if (what == "dir:") {
        fs::create_directories(p);
      } else if (what.rfind("link:", 0) == 0) {
        special = true;
        if (!plainFilesOnly) fs::create_symlink(what.substr(5), p);
      } else if (what == "fifo:") {
        special = true;
        if (!plainFilesOnly) ::mkfifo(p.c_str(), 0600);
      } else {
        std::ofstream(p, std::ios::binary) << what;
      }
    }
    if (special && plainFilesOnly) continue;
    manifest << (fs::path(h.name) / h.file).string() << '\t' << h.cls << '\t'
             << (h.loads ? "loads" : "fails") << '\t' << (h.tiny ? "tiny" : "-") << '\t' << h.expect
             << '\n';
    ++written;
  }
  return written;
}

}  // namespace gloam_corpus
