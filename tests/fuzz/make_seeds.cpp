// Builds the fuzz seed corpus at test time: two small glTF files written here (a bare
// triangle; materials, KHR_lights_punctual and a camera), the hostile-file corpus
// (tests/corpus/hostile.h: deep nesting, huge counts, path tricks, GLB container faults),
// plus the shared sample scenes (never copied into the repository) re-written as
// self-contained .glb files with their buffers and images embedded, so mutations reach the
// accessor and image code.
#include <tiny_gltf.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "corpus/hostile.h"

namespace fs = std::filesystem;

namespace {
const char* kMinimal = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
 "nodes":[{"mesh":0,"translation":[0,0,-2]}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
 "buffers":[{"byteLength":42,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIA"}],
 "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":6}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
              {"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]})";
const char* kMaterialsLights =
    R"({"asset":{"version":"2.0"},"extensionsUsed":["KHR_lights_punctual","KHR_materials_emissive_strength"],
 "extensions":{"KHR_lights_punctual":{"lights":[{"type":"spot","intensity":5,"range":4,"spot":{"innerConeAngle":0.2,"outerConeAngle":0.5}},{"type":"directional"}]}},
 "scene":0,"scenes":[{"nodes":[0,1,2]}],
 "nodes":[{"mesh":0,"rotation":[0,0.7071068,0,0.7071068],"scale":[2,2,2]},{"extensions":{"KHR_lights_punctual":{"light":0}},"translation":[0,2,0]},{"camera":0,"translation":[0,0,5]}],
 "cameras":[{"type":"perspective","perspective":{"yfov":0.8,"znear":0.1}}],
 "materials":[{"pbrMetallicRoughness":{"baseColorFactor":[1,0,0,0.5],"metallicFactor":0,"roughnessFactor":0.3},"alphaMode":"BLEND","doubleSided":true,"emissiveFactor":[1,1,1],"extensions":{"KHR_materials_emissive_strength":{"emissiveStrength":3}}}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0},"material":0}]}],
 "buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
 "bufferViews":[{"buffer":0,"byteLength":36}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}]})";
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: make_seeds SHARED_GLTF_DIR OUT_DIR\n");
    return 2;
  }
  const fs::path root = argv[1], out = argv[2];
  fs::create_directories(out);
  std::ofstream(out / "minimal.gltf") << kMinimal;
  std::ofstream(out / "materials_lights.gltf") << kMaterialsLights;
  const int hostile = gloam_corpus::writeCorpus((out / "hostile").string(), true);
  std::printf("make_seeds: %d hostile seeds\n", hostile);
  if (!fs::is_directory(root)) {
    std::printf("make_seeds: %s absent, only the repository's seeds are used\n", argv[1]);
    return 0;
  }
  int written = 0;
  for (const char* model : {"BoxTextured", "TextureCoordinateTest", "OrientationTest", "Cameras",
                            "TwoSidedPlane", "NegativeScaleTest"}) {
    const fs::path in = root / model / "glTF" / (std::string(model) + ".gltf");
    if (!fs::exists(in)) continue;
    tinygltf::TinyGLTF gltf;
    tinygltf::Model m;
    std::string err, warn;
    if (!gltf.LoadASCIIFromFile(&m, &err, &warn, in.string())) continue;
    const fs::path dst = out / (std::string(model) + ".glb");
    if (gltf.WriteGltfSceneToFile(&m, dst.string(), true, true, false, true)) ++written;
  }
  std::printf("make_seeds: %d seeds from %s\n", written, argv[1]);
  return 0;
}
