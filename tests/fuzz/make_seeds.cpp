// Builds the fuzz seed corpus at test time from the shared sample scenes (which are never
// copied into the repository): each small .gltf is re-written as a self-contained .glb
// with its buffers and images embedded, so mutations reach the accessor and image code.
#include <tiny_gltf.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: make_seeds SHARED_GLTF_DIR OUT_DIR\n");
    return 2;
  }
  const fs::path root = argv[1], out = argv[2];
  fs::create_directories(out);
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
