#pragma once
// What Scene::loadGltf may read and spend (docs/robustness.md). A file that would exceed any
// limit is rejected with a gloam::Error naming the limit, before the memory is allocated.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace gloam {

// One load's limits. The defaults fit a 24 GiB machine with room to spare: a load that stays
// within all of them peaks at roughly 12 GiB (docs/robustness.md has the arithmetic), and a
// file far smaller than the data it asks for (zero-filled accessors, image headers declaring
// huge sizes) is turned away before anything is allocated for it.
struct LoadBudget {
  uint64_t fileBytes = 1ull << 30;    // the model file plus every external buffer and image file
  uint64_t jsonBytes = 256ull << 20;  // the JSON text (.gltf, or a GLB's JSON chunk)
  uint64_t jsonDepth = 64;            // nested arrays and objects; glTF itself needs about 8
  uint64_t jsonValues = 16ull << 20;  // values in the JSON (tinygltf builds a DOM of them)
  uint64_t nodes = 1ull << 20;
  uint64_t draws = 1ull << 20;      // mesh primitives placed by nodes
  uint64_t lights = 65536;          // KHR_lights_punctual lights placed by nodes
  uint64_t vertices = 32ull << 20;  // all meshes together
  uint64_t indices =
      96ull << 20;  // all meshes together (a primitive without indices: its vertices)
  // Accessor elements that no file bytes back (an accessor without a bufferView is zeros plus
  // its sparse values), all accessors together: the one way a tiny file could ask for millions.
  uint64_t zeroFilled = 1ull << 18;
  uint64_t drawnVertices = 256ull << 20;  // the sum over draws of their mesh's vertices
  uint64_t imageSize = 16384;             // width and height of one image, from its header
  uint64_t texels = 256ull << 20;         // all images together
  uint64_t textureBytes = 2ull << 30;     // all images as decoded (8 bytes/texel for 16-bit)
};

// The field names `--budget NAME=VALUE` and setBudget() take, in declaration order.
const std::vector<std::string_view>& budgetNames();
// Sets field `name` ("file-bytes", "json-depth", "vertices", ...); throws gloam::Error for an
// unknown name or a zero value (every limit must allow something).
void setBudget(LoadBudget& budget, std::string_view name, uint64_t value);
uint64_t getBudget(const LoadBudget& budget, std::string_view name);

struct LoadOptions {
  LoadBudget budget;
  // Folders besides the model's own from which buffer and image URIs may be read (after `..`
  // and symbolic links are resolved). Empty: only the model's folder and what lies below it.
  std::vector<std::string> allowedRoots;
};

}  // namespace gloam
