// Scene::loadGltf: glTF 2.0 through tinygltf (Debian's shared libtinygltf, which decodes PNG and
// JPEG with stb_image into RGBA, 8 or 16 bits per channel), flattened into gloam's scene model.
// Accessors and primitives are in gltf_geometry.cpp.
//
// Supported: .gltf with external, embedded (data URI) or GLB-chunk buffers and images; the
// default scene's node tree; TRIANGLES primitives; the core metallic-roughness material with
// KHR_materials_emissive_strength; KHR_lights_punctual; perspective cameras. Skipped with a
// note in Scene::warnings: other primitive modes, orthographic cameras, textures on
// TEXCOORD_n with n > 0, animations, skins, morph targets, other extensions.
// KHR_texture_transform is not implemented (a per-texture UV transform needs shader support
// that the G-buffer pass lacks), so it is ignored when only used and rejected when required.
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <tuple>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "gloam/error.hpp"
#include "gloam/scene.hpp"
#include "scene/gltf_internal.h"

namespace gloam {

namespace gltf {

bool toRgba8(const std::vector<unsigned char>& pixels, int width, int height, int channels,
             int bits, std::vector<uint8_t>& rgba, std::string& why) {
  if (width < 1 || height < 1 || channels < 1 || channels > 4 || (bits != 8 && bits != 16)) {
    why = std::to_string(width) + "x" + std::to_string(height) + ", " + std::to_string(channels) +
          " channels of " + std::to_string(bits) + " bits is not a supported layout";
    return false;
  }
  const size_t texels = size_t(width) * size_t(height);
  const size_t bytes = bits / 8;
  if (pixels.size() != texels * size_t(channels) * bytes) {
    why = std::to_string(pixels.size()) + " bytes of pixels, expected " + std::to_string(width) +
          "x" + std::to_string(height) + "x" + std::to_string(channels) + "x" +
          std::to_string(bytes);
    return false;
  }
  // 16-bit samples are native-endian uint16 (stb_image); their high byte is the 8-bit value
  // rounded down, which is what an 8-bit upload can hold.
  const auto sample = [&](size_t texel, int c) -> uint8_t {
    const size_t at = (texel * size_t(channels) + size_t(c)) * bytes;
    if (bytes == 1) return pixels[at];
    uint16_t v;
    std::memcpy(&v, &pixels[at], 2);
    return static_cast<uint8_t>(v >> 8);
  };
  rgba.resize(texels * 4);
  for (size_t t = 0; t < texels; ++t) {
    uint8_t* o = &rgba[t * 4];
    if (channels <= 2) {  // grey, or grey + alpha
      o[0] = o[1] = o[2] = sample(t, 0);
      o[3] = channels == 2 ? sample(t, 1) : 255;
    } else {
      for (int c = 0; c < 3; ++c) o[c] = sample(t, c);
      o[3] = channels == 4 ? sample(t, 3) : 255;
    }
  }
  return true;
}

}  // namespace gltf

namespace {

using gltf::Context;
using gltf::label;
using std::to_string;

// Extensions whose absence would change the result: the loader implements these.
bool supported(const std::string& extension) {
  return extension == "KHR_lights_punctual" || extension == "KHR_materials_emissive_strength";
}

// tinygltf 2.7.0 passes an image's bytes as &buffer.data[view.byteOffset] with the view's
// byteLength without checking that the view lies inside its buffer; the check is made here,
// before stb_image reads them. `user` is the Model being filled, whose buffers and buffer views
// are parsed before its images.
bool loadImageChecked(tinygltf::Image* image, const int index, std::string* err, std::string* warn,
                      int width, int height, const unsigned char* bytes, int size, void* user) {
  const auto* model = static_cast<const tinygltf::Model*>(user);
  if (image->bufferView >= 0) {
    const size_t v = static_cast<size_t>(image->bufferView);
    const tinygltf::BufferView* view =
        v < model->bufferViews.size() ? &model->bufferViews[v] : nullptr;
    const bool inside =
        view && view->buffer >= 0 && static_cast<size_t>(view->buffer) < model->buffers.size() &&
        view->byteOffset <= model->buffers[size_t(view->buffer)].data.size() &&
        view->byteLength <= model->buffers[size_t(view->buffer)].data.size() - view->byteOffset &&
        view->byteLength <= size_t(std::numeric_limits<int>::max());
    if (!inside) {
      if (err) {
        *err += "image[" + to_string(index) + "]: buffer view " + to_string(image->bufferView) +
                " lies outside its buffer\n";
      }
      return false;
    }
  }
  return tinygltf::LoadImageData(image, index, err, warn, width, height, bytes, size, nullptr);
}

// tinygltf's multi-line messages as one line.
std::string oneLine(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char& c : s) {
    if (c == '\n') c = ';';
  }
  return s;
}

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) {
    if (!l.empty()) out.push_back(l);
  }
  return out;
}

const char* modeName(int mode) {
  switch (mode) {
    case TINYGLTF_MODE_POINTS:
      return "POINTS";
    case TINYGLTF_MODE_LINE:
      return "LINES";
    case TINYGLTF_MODE_LINE_LOOP:
      return "LINE_LOOP";
    case TINYGLTF_MODE_LINE_STRIP:
      return "LINE_STRIP";
    case TINYGLTF_MODE_TRIANGLE_STRIP:
      return "TRIANGLE_STRIP";
    case TINYGLTF_MODE_TRIANGLE_FAN:
      return "TRIANGLE_FAN";
    default:
      return "unknown";
  }
}

class Loader {
 public:
  Loader(Context& ctx, const tinygltf::Model& model, const std::string& tinyWarnings, Scene& out)
      : ctx_(ctx), model_(model), tinyWarnings_(tinyWarnings), scene_(out) {}

  void run() {
    checkExtensions();
    for (size_t i = 0; i < model_.materials.size(); ++i) {
      scene_.materials.push_back(material(i));
    }
    size_t primitives = 0;
    for (const tinygltf::Mesh& m : model_.meshes) {
      firstPrimitive_.push_back(primitives);
      primitives += m.primitives.size();
    }
    builtMesh_.assign(primitives, kNotBuilt);
    if (!model_.animations.empty()) ctx_.warn("animations are ignored: nodes keep their pose");
    walkNodes();
    if (scene_.draws.empty()) ctx_.fail("the scene has nothing to draw");
  }

 private:
  static constexpr int64_t kNotBuilt = -2;
  static constexpr int64_t kSkipped = -1;

  void checkExtensions() {
    for (const std::string& e : model_.extensionsRequired) {
      if (!supported(e)) ctx_.fail("required extension '" + e + "' is not supported");
    }
    for (const std::string& e : model_.extensionsUsed) noteExtension(e);
  }

  void noteExtension(const std::string& e) {
    if (!supported(e)) {
      ctx_.warnOnce("extension " + e, "extension '" + e + "' is not supported; ignored");
    }
  }

  Material material(size_t index) {
    const tinygltf::Material& g = model_.materials[index];
    const std::string where = label("material", index, g.name);
    Material m;
    m.name = g.name;
    const tinygltf::PbrMetallicRoughness& pbr = g.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() == 4) {
      m.baseColorFactor = glm::vec4(glm::make_vec4(pbr.baseColorFactor.data()));
    }
    m.metallic = float(pbr.metallicFactor);
    m.roughness = float(pbr.roughnessFactor);
    if (g.emissiveFactor.size() == 3) {
      m.emissiveFactor = glm::vec3(glm::make_vec3(g.emissiveFactor.data()));
    }
    if (g.alphaMode == "MASK") {
      m.alphaMode = AlphaMode::Mask;
    } else if (g.alphaMode == "BLEND") {
      m.alphaMode = AlphaMode::Blend;
    } else if (g.alphaMode != "OPAQUE") {
      ctx_.warn(where + ": alphaMode '" + g.alphaMode + "' is not OPAQUE, MASK or BLEND; OPAQUE");
    }
    m.alphaCutoff = float(g.alphaCutoff);
    m.doubleSided = g.doubleSided;
    for (const auto& [name, value] : g.extensions) {
      if (name != "KHR_materials_emissive_strength") {
        noteExtension(name);
      } else if (value.Has("emissiveStrength") && value.Get("emissiveStrength").IsNumber()) {
        m.emissiveStrength = float(value.Get("emissiveStrength").GetNumberAsDouble());
      }
    }
    m.baseColorTexture = texture(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                 pbr.baseColorTexture.extensions, true, where, "baseColorTexture");
    m.metallicRoughnessTexture =
        texture(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                pbr.metallicRoughnessTexture.extensions, false, where, "metallicRoughnessTexture");
    m.normalTexture = texture(g.normalTexture.index, g.normalTexture.texCoord,
                              g.normalTexture.extensions, false, where, "normalTexture");
    m.normalScale = float(g.normalTexture.scale);
    m.occlusionTexture = texture(g.occlusionTexture.index, g.occlusionTexture.texCoord,
                                 g.occlusionTexture.extensions, false, where, "occlusionTexture");
    m.occlusionStrength = float(g.occlusionTexture.strength);
    m.emissiveTexture = texture(g.emissiveTexture.index, g.emissiveTexture.texCoord,
                                g.emissiveTexture.extensions, true, where, "emissiveTexture");
    return m;
  }

  // The Scene::textures entry for glTF texture `index` decoded as sRGB or linear (-1: none).
  // One image can be both (an ORM map is linear, the same file reused as base colour is not),
  // so entries are per (image, srgb) pair.
  int32_t texture(int index, int texCoord, const tinygltf::ExtensionMap& extensions, bool srgb,
                  const std::string& where, const char* slot) {
    if (index < 0) return -1;
    const std::string use = where + " " + slot;
    if (static_cast<size_t>(index) >= model_.textures.size()) {
      ctx_.fail(use + ": texture " + to_string(index) + " out of range (file has " +
                to_string(model_.textures.size()) + " textures)");
    }
    for (const auto& extension : extensions) noteExtension(extension.first);
    if (texCoord != 0) {
      ctx_.warn(use + " uses TEXCOORD_" + to_string(texCoord) +
                "; only TEXCOORD_0 is supported, so the texture is ignored");
      return -1;
    }
    const tinygltf::Texture& t = model_.textures[size_t(index)];
    const std::string textureName = label("texture", size_t(index), t.name);
    for (const auto& extension : t.extensions) noteExtension(extension.first);
    if (t.source < 0) {
      ctx_.warn(use + ": " + textureName + " has no PNG/JPEG source; ignored");
      return -1;
    }
    if (static_cast<size_t>(t.source) >= model_.images.size()) {
      ctx_.fail(textureName + " (" + use + "): image " + to_string(t.source) +
                " out of range (file has " + to_string(model_.images.size()) + " images)");
    }
    const auto key = std::make_tuple(t.source, srgb, t.sampler);
    if (const auto it = textures_.find(key); it != textures_.end()) return it->second;

    const tinygltf::Image& image = model_.images[size_t(t.source)];
    const std::string imageName =
        label("image", size_t(t.source), image.name.empty() ? image.uri : image.name);
    if (image.image.empty()) {
      // tinygltf only warns about an image file it cannot read; its note says why.
      std::string why;
      for (const std::string& l : lines(tinyWarnings_)) {
        const bool about = l.find("image[" + to_string(t.source) + "]") != std::string::npos ||
                           (!image.uri.empty() && l.find(image.uri) != std::string::npos);
        if (about) why += (why.empty() ? "" : "; ") + l;
      }
      ctx_.fail(imageName + " (" + use + "): no pixel data" +
                (why.empty() ? std::string() : " (tinygltf: " + why + ")"));
    }
    Texture out;
    out.name = image.name.empty() ? image.uri : image.name;
    out.srgb = srgb;
    std::string why;
    if (!gltf::toRgba8(image.image, image.width, image.height, image.component, image.bits,
                       out.rgba, why)) {
      ctx_.fail(imageName + " (" + use + "): " + why);
    }
    out.width = uint32_t(image.width);
    out.height = uint32_t(image.height);
    if (t.sampler >= 0) {
      if (static_cast<size_t>(t.sampler) >= model_.samplers.size())
        ctx_.fail(textureName + " (" + use + "): sampler " + to_string(t.sampler) +
                  " out of range (file has " + to_string(model_.samplers.size()) + " samplers)");
      const tinygltf::Sampler& smp = model_.samplers[size_t(t.sampler)];
      // GL enums as glTF spells them: 33071 CLAMP_TO_EDGE, 33648 MIRRORED_REPEAT, 9728
      // NEAREST, 9984/9986 NEAREST_MIPMAP_*; anything else is the default (repeat, linear).
      const auto wrap = [](int w) {
        return w == 33071 ? TextureWrap::ClampToEdge
               : w == 33648 ? TextureWrap::MirroredRepeat
                            : TextureWrap::Repeat;
      };
      out.wrapU = wrap(smp.wrapS);
      out.wrapV = wrap(smp.wrapT);
      out.magNearest = smp.magFilter == 9728;
      out.minNearest = smp.minFilter == 9728 || smp.minFilter == 9984 || smp.minFilter == 9986;
    }
    scene_.textures.push_back(std::move(out));
    const int32_t created = int32_t(scene_.textures.size() - 1);
    textures_.emplace(key, created);
    return created;
  }

  glm::mat4 localTransform(size_t index) const {
    const tinygltf::Node& n = model_.nodes[index];
    const auto sized = [&](const std::vector<double>& v, size_t expected, const char* what) {
      if (!v.empty() && v.size() != expected) {
        ctx_.fail(label("node", index, n.name) + ": " + what + " has " + to_string(v.size()) +
                  " values, expected " + to_string(expected));
      }
      return !v.empty();
    };
    if (sized(n.matrix, 16, "matrix")) return glm::mat4(glm::make_mat4(n.matrix.data()));
    glm::mat4 m(1.0f);
    if (sized(n.translation, 3, "translation")) {
      m[3] = glm::vec4(glm::vec3(glm::make_vec3(n.translation.data())), 1.0f);
    }
    if (sized(n.rotation, 4, "rotation")) {
      // glTF stores x, y, z, w; a non-unit quaternion is normalized rather than rejected.
      glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
      const double len = glm::length(q);
      if (!(len > 0.0) || !std::isfinite(len)) {
        ctx_.fail(label("node", index, n.name) + ": rotation is not a usable quaternion");
      }
      m = m * glm::mat4(glm::mat4_cast(q / len));
    }
    if (sized(n.scale, 3, "scale")) {
      const glm::vec3 s(glm::make_vec3(n.scale.data()));
      m[0] *= s.x;
      m[1] *= s.y;
      m[2] *= s.z;
    }
    return m;
  }

  void walkNodes() {
    const size_t count = model_.nodes.size();
    parent_.assign(count, -1);
    for (size_t i = 0; i < count; ++i) {
      for (int c : model_.nodes[i].children) {
        if (c < 0 || static_cast<size_t>(c) >= count) {
          ctx_.fail(label("node", i, model_.nodes[i].name) + ": child " + to_string(c) +
                    " out of range (file has " + to_string(count) + " nodes)");
        }
        // glTF nodes form disjoint trees; a shared child would also let a small file expand
        // into exponentially many draws.
        if (parent_[size_t(c)] >= 0) {
          ctx_.fail(label("node", size_t(c), model_.nodes[size_t(c)].name) +
                    " has more than one parent (nodes " + to_string(parent_[size_t(c)]) + " and " +
                    to_string(i) + ")");
        }
        parent_[size_t(c)] = int(i);
      }
    }
    std::vector<int> roots;
    if (model_.defaultScene >= 0 || !model_.scenes.empty()) {
      const size_t s = model_.defaultScene >= 0 ? size_t(model_.defaultScene) : 0;
      if (s >= model_.scenes.size()) {
        ctx_.fail("default scene " + to_string(s) + " out of range (file has " +
                  to_string(model_.scenes.size()) + " scenes)");
      }
      roots = model_.scenes[s].nodes;
      for (int r : roots) {
        if (r < 0 || static_cast<size_t>(r) >= count) {
          ctx_.fail(label("scene", s, model_.scenes[s].name) + ": node " + to_string(r) +
                    " out of range (file has " + to_string(count) + " nodes)");
        }
      }
    } else {
      for (size_t i = 0; i < count; ++i) {
        if (parent_[i] < 0) roots.push_back(int(i));
      }
    }
    // Iterative, so a hostile million-deep chain cannot overflow the stack.
    std::vector<std::pair<int, glm::mat4>> stack;
    for (auto r = roots.rbegin(); r != roots.rend(); ++r) stack.emplace_back(*r, glm::mat4(1.0f));
    std::vector<bool> visited(count, false);
    while (!stack.empty()) {
      const auto [index, parentWorld] = stack.back();
      stack.pop_back();
      const size_t i = size_t(index);
      const tinygltf::Node& node = model_.nodes[i];
      if (visited[i]) {
        if (inCycle(i))
          ctx_.fail("node cycle: " + label("node", i, node.name) + " is its own ancestor");
        ctx_.warn(label("node", i, node.name) +
                  " is reached twice from the scene's roots; drawn once");
        continue;
      }
      visited[i] = true;
      const glm::mat4 world = parentWorld * localTransform(i);
      addNode(i, world);
      for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) {
        stack.emplace_back(*c, world);
      }
    }
  }

  bool inCycle(size_t node) const {
    int p = parent_[node];
    for (size_t steps = 0; p >= 0 && steps <= parent_.size(); ++steps) {
      if (size_t(p) == node) return true;
      p = parent_[size_t(p)];
    }
    return false;
  }

  void addNode(size_t index, const glm::mat4& world) {
    const tinygltf::Node& node = model_.nodes[index];
    const std::string where = label("node", index, node.name);
    if (node.skin >= 0)
      ctx_.warnOnce("skins", "skins are ignored: skinned meshes keep their bind pose");
    if (node.mesh >= 0) addMesh(where, size_t(node.mesh), world);
    if (node.camera >= 0) addCamera(where, node, world);
    for (const auto& [name, value] : node.extensions) {
      if (name != "KHR_lights_punctual") {
        noteExtension(name);
        continue;
      }
      if (!value.Has("light") || !value.Get("light").IsInt()) {
        ctx_.fail(where + ": KHR_lights_punctual without an integer 'light'");
      }
      addLight(where, value.Get("light").GetNumberAsInt(), world);
    }
  }

  void addMesh(const std::string& where, size_t mesh, const glm::mat4& world) {
    if (mesh >= model_.meshes.size()) {
      ctx_.fail(where + ": mesh " + to_string(mesh) + " out of range (file has " +
                to_string(model_.meshes.size()) + " meshes)");
    }
    const tinygltf::Mesh& gm = model_.meshes[mesh];
    for (size_t p = 0; p < gm.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = gm.primitives[p];
      const std::string at = label("mesh", mesh, gm.name) + " primitive " + to_string(p);
      uint32_t material;
      if (prim.material < 0) {
        material = defaultMaterial();
      } else if (static_cast<size_t>(prim.material) < model_.materials.size()) {
        material = uint32_t(prim.material);
      } else {
        ctx_.fail(at + ": material " + to_string(prim.material) + " out of range (file has " +
                  to_string(model_.materials.size()) + " materials)");
      }
      int64_t& built = builtMesh_[firstPrimitive_[mesh] + p];
      if (built == kNotBuilt) {
        if (prim.mode != TINYGLTF_MODE_TRIANGLES) {
          ctx_.warn(at + ": mode " + modeName(prim.mode) + " (" + to_string(prim.mode) +
                    ") is not supported, only TRIANGLES; skipped");
          built = kSkipped;
        } else {
          const bool normalMapped = scene_.materials[material].normalTexture >= 0;
          scene_.meshes.push_back(gltf::buildPrimitive(ctx_, model_, mesh, p, normalMapped));
          built = int64_t(scene_.meshes.size() - 1);
        }
      }
      if (built == kSkipped) continue;
      scene_.draws.push_back(Draw{uint32_t(built), material, world});
    }
  }

  // The glTF default material (spec 3.9.6): base colour 1, metallic 1, roughness 1.
  uint32_t defaultMaterial() {
    if (defaultMaterial_ < 0) {
      Material m;
      m.name = "default";
      scene_.materials.push_back(m);
      defaultMaterial_ = int64_t(scene_.materials.size() - 1);
    }
    return uint32_t(defaultMaterial_);
  }

  void addCamera(const std::string& where, const tinygltf::Node& node, const glm::mat4& world) {
    const size_t index = size_t(node.camera);
    if (index >= model_.cameras.size()) {
      ctx_.fail(where + ": camera " + to_string(index) + " out of range (file has " +
                to_string(model_.cameras.size()) + " cameras)");
    }
    const tinygltf::Camera& g = model_.cameras[index];
    const std::string name = label("camera", index, g.name) + " (" + where + ")";
    if (g.type != "perspective") {
      ctx_.warn(name + ": " + (g.type.empty() ? "untyped" : g.type) +
                " cameras are not supported; skipped");
      return;
    }
    // Camera::world is a rigid transform: keep the view direction (-Z) and up (+Y), drop
    // scale and shear. A mirroring node cannot be represented, so +X follows from Y x Z.
    const glm::vec3 z(world[2]);
    if (!(glm::length(z) > 0.0f)) {
      ctx_.warn(name + ": the node's world matrix is degenerate; skipped");
      return;
    }
    const glm::vec3 zn = glm::normalize(z);
    const glm::vec3 y = glm::vec3(world[1]) - zn * glm::dot(zn, glm::vec3(world[1]));
    if (!(glm::length(y) > 1e-6f * glm::length(glm::vec3(world[1])))) {
      ctx_.warn(name + ": the node's world matrix is degenerate; skipped");
      return;
    }
    const glm::vec3 yn = glm::normalize(y);
    Camera c;
    c.name = node.name.empty() ? g.name : node.name;
    c.world = glm::mat4(glm::vec4(glm::cross(yn, zn), 0.0f), glm::vec4(yn, 0.0f),
                        glm::vec4(zn, 0.0f), glm::vec4(glm::vec3(world[3]), 1.0f));
    c.yfov = float(g.perspective.yfov);
    c.zNear = float(g.perspective.znear);
    c.zFar = float(g.perspective.zfar);  // absent: 0, an infinite far plane
    scene_.cameras.push_back(c);
  }

  void addLight(const std::string& where, int index, const glm::mat4& world) {
    if (index < 0 || static_cast<size_t>(index) >= model_.lights.size()) {
      ctx_.fail(where + ": KHR_lights_punctual light " + to_string(index) +
                " out of range (file has " + to_string(model_.lights.size()) + " lights)");
    }
    const tinygltf::Light& g = model_.lights[size_t(index)];
    Light l;
    if (g.type == "point") {
      l.type = LightType::Point;
    } else if (g.type == "spot") {
      l.type = LightType::Spot;
    } else if (g.type == "directional") {
      l.type = LightType::Directional;
    } else {
      ctx_.warn(label("light", size_t(index), g.name) + " (" + where + "): type '" + g.type +
                "' is not point, spot or directional; skipped");
      return;
    }
    if (g.color.size() == 3) l.color = glm::vec3(glm::make_vec3(g.color.data()));
    l.intensity = float(g.intensity);
    l.range = float(g.range);  // absent: 0, "none given"
    l.innerConeAngle = float(g.spot.innerConeAngle);
    l.outerConeAngle = float(g.spot.outerConeAngle);
    l.position = glm::vec3(world[3]);
    // Lights shine down their node's local -Z; a zero-length result is left for validate().
    const glm::vec3 d = glm::mat3(world) * glm::vec3(0.0f, 0.0f, -1.0f);
    l.direction = glm::length(d) > 0.0f ? glm::normalize(d) : d;
    scene_.lights.push_back(l);
  }

  Context& ctx_;
  const tinygltf::Model& model_;
  const std::string& tinyWarnings_;
  Scene& scene_;
  std::map<std::tuple<int, bool, int>, int32_t> textures_;
  std::vector<size_t> firstPrimitive_;  // per glTF mesh, its first entry in builtMesh_
  std::vector<int64_t> builtMesh_;      // per (mesh, primitive): Scene::meshes index
  std::vector<int> parent_;
  int64_t defaultMaterial_ = -1;
};

}  // namespace

Scene Scene::loadGltf(const std::string& path) {
  Scene scene;
  Context ctx;
  ctx.file = path;
  ctx.warnings = &scene.warnings;

  // GLB by its magic, or by its extension (so a truncated or mangled .glb gets tinygltf's
  // binary diagnostics rather than a JSON parse error).
  bool binary = false;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) ctx.fail("cannot open the file");
    char magic[4] = {};
    in.read(magic, 4);
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    binary = (in.gcount() == 4 && std::memcmp(magic, "glTF", 4) == 0) || ext == ".glb";
  }

  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(loadImageChecked, &model);
  std::string err, warn;
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                         : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!ok) {
    ctx.fail("tinygltf: " + oneLine(err.empty() ? "loading failed" : err) +
             (warn.empty() ? "" : " (warnings: " + oneLine(warn) + ")"));
  }
  for (const std::string& l : lines(err + warn)) scene.warnings.push_back("tinygltf: " + l);
  if (model.asset.version.rfind("2.", 0) != 0) {
    ctx.fail("asset.version '" + model.asset.version + "' is not glTF 2.x");
  }

  scene.name = std::filesystem::path(path).stem().string();
  Loader(ctx, model, warn, scene).run();
  try {
    scene.validate();
  } catch (const Error& e) {
    ctx.fail(e.what());
  }
  return scene;
}

}  // namespace gloam
