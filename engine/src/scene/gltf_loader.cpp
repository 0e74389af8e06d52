// Scene::loadGltf: glTF 2.0 through tinygltf (Debian's shared libtinygltf, which decodes PNG and
// JPEG with stb_image into RGBA, 8 or 16 bits per channel), flattened into gloam's scene model.
// Accessors and primitives are in gltf_geometry.cpp, materials and images in
// gltf_materials.cpp; what runs before tinygltf sees the file (JSON nesting and ids, the GLB
// container, image headers) in gltf_guard.cpp, and URI confinement in gltf_files.cpp.
//
// Supported: .gltf with external, embedded (data URI) or GLB-chunk buffers and images; the
// default scene's node tree; TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN (as lists); COLOR_0,
// TEXCOORD_0 and _1; the core metallic-roughness material with KHR_materials_emissive_strength
// and KHR_texture_transform; KHR_mesh_quantization; KHR_lights_punctual; perspective and
// orthographic cameras.
// KHR_materials_transmission and _volume are drawn by screen-space refraction
// (docs/transmission.md); KHR_materials_ior bends the refraction (reflection keeps F0 0.04).
// Skipped with a note in Scene::warnings: points and lines, textures on
// TEXCOORD_n with n > 1, animations, skins, morph targets, other extensions (docs/gltf.md lists
// each with its note).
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
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "gloam/error.hpp"
#include "gloam/scene.hpp"
#include "scene/gltf_files.h"
#include "scene/gltf_guard.h"
#include "scene/gltf_internal.h"
#include "scene/scene_graph.h"

namespace gloam {

namespace {

using gltf::Context;
using gltf::label;
using std::to_string;

// tinygltf's multi-line messages as one line.
std::string oneLine(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char& c : s) {
    if (c == '\n') c = ';';
  }
  return s;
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
      : ctx_(ctx), model_(model), scene_(out), materials_(ctx, model, tinyWarnings, out) {}

  void run() {
    checkExtensions();
    if (model_.nodes.size() > ctx_.budget.nodes) {
      ctx_.fail(to_string(model_.nodes.size()) + " nodes, past the load budget of " +
                to_string(ctx_.budget.nodes) +
                " (raise it with LoadOptions::budget, or gloam --budget nodes=N)");
    }
    for (size_t i = 0; i < model_.materials.size(); ++i) {
      scene_.materials.push_back(materials_.material(i));
    }
    size_t primitives = 0;
    for (const tinygltf::Mesh& m : model_.meshes) {
      firstPrimitive_.push_back(primitives);
      primitives += m.primitives.size();
    }
    builtMesh_.assign(primitives, kNotBuilt);
    walkNodes();
    readAnimations();
    if (scene_.draws.empty()) ctx_.fail("the scene has nothing to draw");
    checkWorldBounds();
  }

 private:
  static constexpr int64_t kNotBuilt = -2;
  static constexpr int64_t kSkipped = -1;

  void checkExtensions() {
    for (const std::string& e : model_.extensionsRequired) {
      if (!gltf::supportedExtension(e))
        ctx_.fail("required extension '" + e + "' is not supported");
    }
    for (const std::string& e : model_.extensionsUsed) gltf::noteExtension(ctx_, e);
  }

  // Every vertex of every draw in world space is finite when the corners of each mesh's
  // bounding box are: node scales and translations may each be finite and still overflow
  // float in their product with POSITION. (Corners, not vertices: draws x vertices could be
  // large, draws x 8 is not.)
  void checkWorldBounds() const {
    std::vector<Bounds> local(scene_.meshes.size());
    for (size_t m = 0; m < scene_.meshes.size(); ++m) {
      for (const Vertex& v : scene_.meshes[m].vertices) local[m].extend(v.position);
    }
    for (size_t d = 0; d < scene_.draws.size(); ++d) {
      const Draw& draw = scene_.draws[d];
      const Bounds& b = local[draw.mesh];
      for (int corner = 0; corner < 8; ++corner) {
        const glm::vec3 p((corner & 1) ? b.max.x : b.min.x, (corner & 2) ? b.max.y : b.min.y,
                          (corner & 4) ? b.max.z : b.min.z);
        const glm::vec4 w = draw.transform * glm::vec4(p, 1.0f);
        if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z)) {
          ctx_.fail("draw " + to_string(d) + " (mesh '" + scene_.meshes[draw.mesh].name +
                    "'): world-space positions overflow float (node transform x POSITION)");
        }
      }
    }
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
    failOnCycle();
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
    // Each entry: the glTF node, its parent's world matrix and Scene::nodes index.
    struct Visit {
      int index;
      glm::mat4 parentWorld;
      int32_t parent;
    };
    std::vector<Visit> stack;
    for (auto r = roots.rbegin(); r != roots.rend(); ++r) stack.push_back({*r, glm::mat4(1.0f), -1});
    std::vector<bool> visited(count, false);
    sceneNode_.assign(count, -1);
    while (!stack.empty()) {
      const auto [index, parentWorld, parent] = stack.back();
      stack.pop_back();
      const size_t i = size_t(index);
      const tinygltf::Node& node = model_.nodes[i];
      if (visited[i]) {
        // Once per file: a root list naming one node a million times is one note.
        ctx_.warnOnce("reached twice", label("node", i, node.name) +
                                           " is reached twice from the scene's roots; drawn once");
        continue;
      }
      visited[i] = true;
      const glm::mat4 world = parentWorld * localTransform(i);
      // Scene::nodes in visit order: a parent precedes its children (Scene::animate).
      const int32_t self = int32_t(scene_.nodes.size());
      sceneNode_[i] = self;
      scene_.nodes.push_back(sceneNode(i, parent));
      const size_t draws = scene_.draws.size(), lights = scene_.lights.size(),
                   cameras = scene_.cameras.size();
      addNode(i, world);
      Node& placed = scene_.nodes.back();
      for (size_t d = draws; d < scene_.draws.size(); ++d) placed.draws.push_back(uint32_t(d));
      for (size_t l = lights; l < scene_.lights.size(); ++l) placed.lights.push_back(uint32_t(l));
      for (size_t c = cameras; c < scene_.cameras.size(); ++c)
        placed.cameras.push_back(uint32_t(c));
      for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) {
        stack.push_back({*c, world, self});
      }
    }
  }

  // The node's local transform as Scene::Node (already checked by localTransform).
  Node sceneNode(size_t index, int32_t parent) const {
    const tinygltf::Node& n = model_.nodes[index];
    Node out;
    out.name = n.name;
    out.parent = parent;
    if (n.matrix.size() == 16) {
      out.hasMatrix = true;
      out.matrix = glm::mat4(glm::make_mat4(n.matrix.data()));
    }
    if (n.translation.size() == 3) out.translation = glm::vec3(glm::make_vec3(n.translation.data()));
    if (n.rotation.size() == 4) {
      const glm::dvec4 q(n.rotation[0], n.rotation[1], n.rotation[2], n.rotation[3]);
      out.rotation = glm::vec4(q / glm::length(q));
    }
    if (n.scale.size() == 3) out.scale = glm::vec3(glm::make_vec3(n.scale.data()));
    return out;
  }

  // glTF animations (§3.11): each channel with its sampler's keys. Channels of nodes outside
  // the drawn scene, of a node with a fixed matrix, or of morph weights are noted and left out.
  void readAnimations() {
    for (size_t a = 0; a < model_.animations.size(); ++a) {
      const tinygltf::Animation& ga = model_.animations[a];
      const std::string where = label("animation", a, ga.name);
      Animation out;
      out.name = ga.name.empty() ? "animation" + to_string(a) : ga.name;
      for (size_t c = 0; c < ga.channels.size(); ++c) {
        const tinygltf::AnimationChannel& gc = ga.channels[c];
        const std::string at = where + " channel " + to_string(c);
        if (gc.target_path == "weights") {
          ctx_.warnOnce("morph weights", "morph target weights are not animated (morph targets "
                                         "are ignored): meshes keep their base shape");
          continue;
        }
        AnimationChannel ch;
        if (gc.target_path == "translation") {
          ch.path = AnimationPath::Translation;
        } else if (gc.target_path == "rotation") {
          ch.path = AnimationPath::Rotation;
        } else if (gc.target_path == "scale") {
          ch.path = AnimationPath::Scale;
        } else {
          ctx_.warn(at + ": target path '" + gc.target_path + "' is not animated; skipped");
          continue;
        }
        if (gc.target_node < 0 || size_t(gc.target_node) >= model_.nodes.size())
          ctx_.fail(at + ": target node " + to_string(gc.target_node) + " out of range (file has " +
                    to_string(model_.nodes.size()) + " nodes)");
        if (gc.sampler < 0 || size_t(gc.sampler) >= ga.samplers.size())
          ctx_.fail(at + ": sampler " + to_string(gc.sampler) + " out of range (animation has " +
                    to_string(ga.samplers.size()) + " samplers)");
        const int32_t node = sceneNode_[size_t(gc.target_node)];
        if (node < 0) continue;  // not in the drawn scene: moves nothing
        if (scene_.nodes[size_t(node)].hasMatrix) {
          ctx_.warn(at + ": " + label("node", size_t(gc.target_node), "") +
                    " has a matrix, which glTF does not animate; channel skipped");
          continue;
        }
        ch.node = uint32_t(node);
        const tinygltf::AnimationSampler& gs = ga.samplers[size_t(gc.sampler)];
        if (gs.interpolation == "STEP") {
          ch.interpolation = Interpolation::Step;
        } else if (gs.interpolation == "CUBICSPLINE") {
          ch.interpolation = Interpolation::CubicSpline;
        } else if (gs.interpolation.empty() || gs.interpolation == "LINEAR") {
          ch.interpolation = Interpolation::Linear;
        } else {
          ctx_.fail(at + ": interpolation '" + gs.interpolation + "' is not LINEAR, STEP or CUBICSPLINE");
        }
        const int components = ch.path == AnimationPath::Rotation ? 4 : 3;
        const std::vector<float> times = gltf::animationKeys(ctx_, model_, gs.input, at + " input", 1);
        const std::vector<float> values =
            gltf::animationKeys(ctx_, model_, gs.output, at + " output", components);
        for (size_t k = 0; k < times.size(); ++k) {
          if (!std::isfinite(times[k]) || (k > 0 && !(times[k] > times[k - 1])))
            ctx_.fail(at + ": key times must be finite and strictly increasing (key " + to_string(k) + ")");
        }
        const size_t perKey = ch.interpolation == Interpolation::CubicSpline ? 3 : 1;
        if (values.size() != times.size() * perKey * size_t(components))
          ctx_.fail(at + ": " + to_string(values.size() / size_t(components)) + " output values for " +
                    to_string(times.size()) + " keys, expected " + to_string(times.size() * perKey));
        for (float v : values)
          if (!std::isfinite(v)) ctx_.fail(at + ": an output value is not finite");
        ch.times = times;
        for (size_t v = 0; v < values.size() / size_t(components); ++v) {
          glm::vec4 e(0.0f);
          for (int k = 0; k < components; ++k) e[k] = values[v * size_t(components) + size_t(k)];
          ch.values.push_back(e);
        }
        out.channels.push_back(std::move(ch));
      }
      scene_.animations.push_back(std::move(out));
    }
  }

  // With one parent per node the parent links form chains that either end at a root or
  // loop; each node's chain is followed until it reaches a node already settled, so the whole
  // check is linear in the node count (walking every node's ancestors could be quadratic).
  void failOnCycle() const {
    enum : uint8_t { kUnseen, kOnPath, kDone };
    std::vector<uint8_t> state(parent_.size(), kUnseen);
    std::vector<size_t> path;
    for (size_t start = 0; start < parent_.size(); ++start) {
      path.clear();
      int64_t n = int64_t(start);
      while (n >= 0 && state[size_t(n)] == kUnseen) {
        state[size_t(n)] = kOnPath;
        path.push_back(size_t(n));
        n = parent_[size_t(n)];
      }
      if (n >= 0 && state[size_t(n)] == kOnPath) {
        ctx_.fail("node cycle: " + label("node", size_t(n), model_.nodes[size_t(n)].name) +
                  " is its own ancestor");
      }
      for (size_t p : path) state[p] = kDone;
    }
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
        gltf::noteExtension(ctx_, name);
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
        if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            prim.mode != TINYGLTF_MODE_TRIANGLE_FAN) {
          ctx_.warn(at + ": mode " + modeName(prim.mode) + " (" + to_string(prim.mode) +
                    ") is not supported, only TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN; "
                    "skipped");
          built = kSkipped;
        } else {
          const bool normalMapped = scene_.materials[material].normalTexture >= 0;
          scene_.meshes.push_back(gltf::buildPrimitive(ctx_, model_, mesh, p, normalMapped));
          built = int64_t(scene_.meshes.size() - 1);
        }
      }
      if (built == kSkipped) continue;
      ctx_.charge(ctx_.used.draws, 1, ctx_.budget.draws, "draws", at + " drawn by " + where);
      ctx_.charge(ctx_.used.drawnVertices, scene_.meshes[size_t(built)].vertices.size(),
                  ctx_.budget.drawnVertices, "drawn-vertices", at + " drawn by " + where);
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
    const bool ortho = g.type == "orthographic";
    if (g.type != "perspective" && !ortho) {
      ctx_.warn(name + ": " + (g.type.empty() ? "untyped" : g.type) +
                " cameras are not supported; skipped");
      return;
    }
    if (ortho && !(g.orthographic.zfar > g.orthographic.znear && g.orthographic.znear >= 0.0 &&
                   g.orthographic.ymag != 0.0 && std::isfinite(g.orthographic.zfar) &&
                   std::isfinite(g.orthographic.ymag))) {
      ctx_.warn(name + ": an orthographic camera needs 0 <= znear < zfar and ymag != 0; skipped");
      return;
    }
    const std::optional<glm::mat4> placed = cameraPlacement(world);
    if (!placed) {
      ctx_.warn(name + ": the node's world matrix is degenerate; skipped");
      return;
    }
    Camera c;
    c.name = node.name.empty() ? g.name : node.name;
    c.world = *placed;
    if (ortho) {
      // The view volume's height is kept; its width follows the image's aspect (as a
      // perspective camera's yfov does), so an image of another shape than xmag / ymag shows
      // more or less to the sides rather than a stretched picture.
      c.orthographic = true;
      c.ymag = float(std::abs(g.orthographic.ymag));
      c.zNear = float(g.orthographic.znear);
      c.zFar = float(g.orthographic.zfar);
    } else {
      c.yfov = float(g.perspective.yfov);
      c.zNear = float(g.perspective.znear);
      c.zFar = float(g.perspective.zfar);  // absent: 0, an infinite far plane
    }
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
    const std::string name = label("light", size_t(index), g.name) + " (" + where + ")";
    ctx_.charge(ctx_.used.lights, 1, ctx_.budget.lights, "lights", name);
    // KHR_lights_punctual: colour in [0, 1]; with that, a bounded intensity bounds their
    // product (1e38 x 10 was Inf in the light buffer).
    if (g.color.size() == 3) {
      for (int c = 0; c < 3; ++c) {
        l.color[c] = gltf::cappedNoted(ctx_, g.color[size_t(c)], 1.0,
                                       name + ": color[" + to_string(c) + "]");
      }
    }
    l.intensity =
        gltf::cappedNoted(ctx_, g.intensity, gltf::kMaxLightIntensity, name + ": intensity");
    l.range = float(g.range);  // absent: 0, "none given"
    l.innerConeAngle = float(g.spot.innerConeAngle);
    l.outerConeAngle = float(g.spot.outerConeAngle);
    l.position = glm::vec3(world[3]);
    // Lights shine down their node's local -Z; a zero-length result is left for validate().
    const glm::vec3 d = glm::mat3(world) * glm::vec3(0.0f, 0.0f, -1.0f);
    l.direction = glm::length(d) > 0.0f ? glm::normalize(d) : d;
    // Application data: {"gloam_shadow": true | false} on the light (docs/shadows.md).
    if (g.extras.IsObject() && g.extras.Has("gloam_shadow")) {
      const tinygltf::Value& v = g.extras.Get("gloam_shadow");
      if (v.IsBool())
        l.shadow = v.Get<bool>() ? Light::Shadow::Always : Light::Shadow::Never;
      else
        ctx_.warn(name + ": extras.gloam_shadow is not true or false; ignored");
    }
    scene_.lights.push_back(l);
  }

  Context& ctx_;
  const tinygltf::Model& model_;
  Scene& scene_;
  gltf::MaterialReader materials_;
  std::vector<size_t> firstPrimitive_;  // per glTF mesh, its first entry in builtMesh_
  std::vector<int64_t> builtMesh_;      // per (mesh, primitive): Scene::meshes index
  std::vector<int> parent_;
  std::vector<int32_t> sceneNode_;  // per glTF node: its Scene::nodes index (-1: not drawn)
  int64_t defaultMaterial_ = -1;
};

}  // namespace

Scene Scene::loadGltf(const std::string& path, const LoadOptions& options) {
  Scene scene;
  Context ctx;
  ctx.file = path;
  ctx.warnings = &scene.warnings;
  ctx.budget = options.budget;

  // The file is read here, not by tinygltf, so that it is a regular file within the budget
  // and its JSON is checked (nesting, size, ids) before tinygltf parses it.
  gltf::FileAccess files(ctx, path, options.allowedRoots);
  const std::string bytes = files.readModel();
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  // GLB by its magic, or by its extension (so a mangled .glb gets the container's diagnostics
  // rather than a JSON parse error).
  const bool binary = bytes.rfind("glTF", 0) == 0 || ext == ".glb";
  if (bytes.size() > std::numeric_limits<unsigned int>::max()) {
    ctx.fail("larger than 4 GiB, which tinygltf cannot take");
  }
  gltf::scanJson(ctx, binary ? gltf::checkGlb(ctx, bytes) : std::string_view(bytes));

  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  gltf::ImageGuard images{&model, &ctx, {}};
  loader.SetImageLoader(gltf::loadImage, &images);
  loader.SetFsCallbacks(files.callbacks());
  std::string err, warn;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const auto size = static_cast<unsigned int>(bytes.size());
  const bool ok =
      binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, data, size, files.baseDir())
             : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), size, files.baseDir());
  // Our own refusals first: tinygltf's message for them would be a misleading "not found".
  if (!files.error().empty()) ctx.fail(files.error());
  if (!images.error.empty()) ctx.fail(images.error);
  if (!ok) {
    ctx.fail("tinygltf: " + oneLine(err.empty() ? "loading failed" : err) +
             (warn.empty() ? "" : " (warnings: " + oneLine(warn) + ")"));
  }
  for (const std::string& l : gltf::lines(err + warn)) ctx.warn("tinygltf: " + l);
  if (model.asset.version.rfind("2.", 0) != 0) {
    ctx.fail("asset.version '" + model.asset.version + "' is not glTF 2.x");
  }

  scene.name = std::filesystem::path(path).stem().string();
  Loader(ctx, model, warn, scene).run();
  ctx.finishWarnings();
  try {
    scene.validate();
  } catch (const Error& e) {
    ctx.fail(e.what());
  }
  return scene;
}

}  // namespace gloam
