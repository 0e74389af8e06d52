#pragma once
// Internals of Scene::loadGltf (gltf_loader.cpp: the file, nodes, lights, cameras;
// gltf_geometry.cpp: accessors and primitives; gltf_materials.cpp: materials, textures and
// images; gltf_guard.cpp: the checks before tinygltf and the budget's bookkeeping;
// gltf_files.cpp: URI confinement). Exposed in a header so the unit tests can check the
// generators directly.
#include <tiny_gltf.h>

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "gloam/load_options.hpp"
#include "gloam/scene.hpp"

namespace gloam::gltf {

// What the load has spent so far, against LoadBudget (same names, docs/robustness.md).
struct Usage {
  uint64_t fileBytes = 0, vertices = 0, indices = 0, zeroFilled = 0, drawnVertices = 0;
  uint64_t draws = 0, lights = 0, texels = 0, textureBytes = 0;
};

// What every message needs: the file it is about, and where notes go; and the budget.
struct Context {
  std::string file;
  std::vector<std::string>* warnings = nullptr;
  std::set<std::string> noted;  // keys of the notes given once per file
  LoadBudget budget;
  mutable Usage used;  // accounting, not state: charged through const references too
  // Warnings beyond the first kMaxWarnings are counted, not kept: a file of a million bad
  // materials must not turn into a million strings.
  static constexpr size_t kMaxWarnings = 64;
  mutable size_t suppressed = 0;

  [[noreturn]] void fail(const std::string& message) const;
  void warn(const std::string& message) const;
  // Adds `message` the first time `key` is seen, so a note about a whole file's worth of
  // ignored features does not repeat per element.
  void warnOnce(const std::string& key, const std::string& message);
  // Adds `amount` to `used` (a field of `this->used`), or fails before anything is allocated
  // when that would pass `limit`, the budget field called `name`; `what` says who asked.
  void charge(uint64_t& used, uint64_t amount, uint64_t limit, const char* name,
              const std::string& what) const;
  // The same without throwing (for tinygltf's callbacks): false, with the message in `why`.
  bool tryCharge(uint64_t& used, uint64_t amount, uint64_t limit, const char* name,
                 const std::string& what, std::string& why) const;
  // The "... and N more" note for warnings dropped by the cap; call once at the end.
  void finishWarnings() const;
};

// "mesh 3 'column'": the index always, the name when there is one.
std::string label(const char* kind, size_t index, const std::string& name);

// Primitive `primitive` of mesh `mesh` as a gloam mesh: validated attributes and indices,
// generated normals when the file has none, and generated tangents when it has none and
// `needTangents` (the material has a normal texture).
Mesh buildPrimitive(Context& ctx, const tinygltf::Model& model, size_t mesh, size_t primitive,
                    bool needTangents);

// An animation sampler's input (`components` 1: float key times) or output (3: vec3 float;
// 4: rotations as float or normalized 8/16-bit integers, glTF §3.11.2) as floats.
std::vector<float> animationKeys(const Context& ctx, const tinygltf::Model& model, int accessor,
                                 const std::string& use, int components);

// Area-weighted vertex normals; see gltf_geometry.cpp for the method.
void generateNormals(Mesh& mesh);
// Lengyel's per-vertex tangents from UV derivatives; see gltf_geometry.cpp.
void generateTangents(Mesh& mesh);

// Clamps at load (docs/robustness.md): normal-map scales past this are flat against the
// surface anyway; light intensity (candela or lux, colour in [0, 1]) past this would overflow
// float arithmetic in shading (intensity / distance^2 x BRDF) long before it looked different.
constexpr double kMaxNormalScale = 1000.0;
constexpr double kMaxLightIntensity = 1e15;

// `v` held to [lo, hi] (or below `hi`) with a warning naming `what` when it was outside; NaN
// and (for cappedNoted) negative values pass unchanged for Scene::validate to reject by name.
float clampNoted(Context& ctx, double v, double lo, double hi, const std::string& what);
float cappedNoted(Context& ctx, double v, double hi, const std::string& what);

bool supportedExtension(const std::string& extension);
// "extension 'X' is not supported; ignored (what that costs the picture)".
std::string ignoredExtensionNote(const std::string& extension);
// Notes (once per file) an extension that is used but not implemented.
void noteExtension(Context& ctx, const std::string& extension);
// The non-empty lines of `s`.
std::vector<std::string> lines(const std::string& s);

// Materials and the textures they sample (gltf_materials.cpp). Factors are held to the ranges
// glTF gives them, with a warning; textures are made once per (image, sRGB, sampler).
class MaterialReader {
 public:
  MaterialReader(Context& ctx, const tinygltf::Model& model, const std::string& tinyWarnings,
                 Scene& scene);
  Material material(size_t index);

 private:
  // The Scene::textures entry for glTF texture `index` decoded as sRGB or linear (-1: none).
  // One image can be both (an ORM map is linear, the same file reused as base colour is not),
  // so entries are per (image, srgb) pair.
  // `uv` receives the slot's KHR_texture_transform and UV set (identity on TEXCOORD_0 when
  // the texture is ignored).
  int32_t texture(int index, int texCoord, const tinygltf::ExtensionMap& extensions, bool srgb,
                  const std::string& where, const char* slot, TextureTransform& uv);
  // A textureInfo inside an extension (tinygltf leaves those as JSON values).
  int32_t textureInfo(const tinygltf::Value& info, bool srgb, const std::string& where,
                      const char* slot, TextureTransform& uv);
  void transform(const tinygltf::Value& extension, const std::string& use, int& texCoord,
                 TextureTransform& uv);
  void transmission(Material& m, const tinygltf::Value& extension, const std::string& where);
  void volume(Material& m, const tinygltf::Value& extension, const std::string& where);
  // A number member of an extension object held to [lo, hi] with a note; `fallback` when it
  // is absent (or, with a note, not a number).
  double number(const tinygltf::Value& object, const char* key, double fallback, double lo,
                double hi, const std::string& where);
  // An array member of n numbers, each held to [lo, hi]; false (with a note if present but
  // malformed) leaves `out` alone.
  bool numbers(const tinygltf::Value& object, const char* key, size_t n, double lo, double hi,
               const std::string& where, float* out);

  Context& ctx_;
  const tinygltf::Model& model_;
  const std::string& tinyWarnings_;
  Scene& scene_;
  std::map<std::tuple<int, bool, int>, int32_t> textures_;
};

// What tinygltf's image callback needs: the model being filled (its buffers and views are
// parsed before its images), the budget, and the first refusal.
struct ImageGuard {
  const tinygltf::Model* model = nullptr;
  const Context* ctx = nullptr;
  std::string error;
};
// tinygltf::LoadImageDataFunction with an ImageGuard as `user`: checks the image's buffer view
// and its PNG/JPEG header against the budget, then decodes it with tinygltf's stb_image.
bool loadImage(tinygltf::Image* image, int index, std::string* err, std::string* warn, int width,
               int height, const unsigned char* bytes, int size, void* user);

// Any 8- or 16-bit, 1- to 4-channel decoded image as RGBA8 (16-bit: the high byte; one
// channel: grey; two: grey + alpha). Returns false (and sets `why`) for other layouts or when
// `pixels` does not hold width x height x channels x bytes.
bool toRgba8(const std::vector<unsigned char>& pixels, int width, int height, int channels,
             int bits, std::vector<uint8_t>& rgba, std::string& why);

}  // namespace gloam::gltf
