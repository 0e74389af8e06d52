// libFuzzer target for the glTF loader: every input must either load or throw gloam::Error
// (never crash, hang, leak or trip a sanitizer). The loader reads files, so the input is
// written to a per-process temporary file named .glb or .gltf by its magic.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "gloam/error.hpp"
#include "gloam/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool glb = size >= 4 && data[0] == 'g' && data[1] == 'l' && data[2] == 'T' && data[3] == 'F';
  const std::string path =
      "/tmp/gloam_fuzz_" + std::to_string(getpid()) + (glb ? ".glb" : ".gltf");
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  try {
    gloam::Scene s = gloam::Scene::loadGltf(path);
    (void)s.triangleCount();
  } catch (const gloam::Error&) {
    // Expected for malformed input: a clear message, no crash.
  }
  std::remove(path.c_str());
  return 0;
}
