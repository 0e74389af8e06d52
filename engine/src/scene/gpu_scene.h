#pragma once
#include <array>
#include <memory>
#include <vector>

#include "gloam/scene.hpp"
#include "gloam/settings.hpp"
#include "vk/program.h"
#include "shared/gpu_types.h"
#include "vk/resources.h"

namespace gloam {

// A scene's geometry, materials and textures on the GPU (uploaded once per geometryId), and
// its draws' placements, which change without a re-upload: each world step (step()) finds
// what the Scene's draws and materials changed since the last one and stages only that.
// One GpuScene serves every Renderer of a Context that draws the scene (SceneCache).
struct GpuScene {
  struct DrawRange {
    uint32_t firstIndex = 0;
    uint32_t indexCount = 0;
    int32_t vertexOffset = 0;
    uint32_t material = 0;
    uint32_t instance = 0;  // index of the draw in Scene::draws and in `instances`
    uint32_t mesh = 0;
    glm::mat4 model{1.0f};
    AlphaMode alphaMode = AlphaMode::Opaque;
    bool doubleSided = false;
    bool mirrored = false;  // negative-determinant transform: the winding flips
    bool transmits = false;  // Scene::transmits: drawn (as Blend) by the translucent pass
    bool textured = true;    // Material::usesTextures: else the untextured pipeline draws it
    // World space (translucent sorting): the mesh's bounds box through the transform.
    glm::vec3 boundsMin{0.0f}, boundsMax{0.0f};
  };

  // What one world step changed: bytes to copy into `instances` and `materials`, staged in
  // `data` (srcOffset of each copy is an offset into it).
  struct Updates {
    std::vector<uint8_t> data;
    std::vector<VkBufferCopy> instanceCopies, materialCopies;
    bool empty() const { return instanceCopies.empty() && materialCopies.empty(); }
    void clear() {
      data.clear();
      instanceCopies.clear();
      materialCopies.clear();
    }
  };

  uint64_t geometryId = 0;
  vk::Buffer vertices;
  vk::Buffer indices;
  vk::Buffer materials;
  vk::Buffer instances;  // shared::GpuInstance per draw (Scene::draws order)
  std::vector<vk::Image> textures;  // index 0: 1x1 white, then the scene's textures
  std::vector<VkSampler> samplers;  // one per distinct (wrap, filter) the textures use
  std::vector<uint32_t> textureSampler;  // per uploaded texture: index into samplers
  VkDescriptorSetLayout materialSetLayout = VK_NULL_HANDLE;  // set 1 of raster passes
  vk::DescriptorPool pool;
  std::vector<VkDescriptorSet> materialSets;  // one per material: its base colour texture
  std::vector<DrawRange> draws;               // opaque, then mask, then blend
  uint64_t triangles = 0;

  // `textures`: how the mip chains of normal maps and alpha-tested textures are built
  // (TextureSettings); a scene drawn with other texture settings needs a new upload.
  static std::unique_ptr<GpuScene> upload(vk::Device& device, const Scene& scene,
                                          const TextureSettings& textures = {});
  const TextureSettings& textureSettings() const { return textureSettings_; }
  ~GpuScene();
  uint64_t bytes() const;
  // Host bytes the upload wrote (vertices, indices, materials, instances, texture mip 0s and
  // the mip chains built on the CPU).
  uint64_t uploadBytes() const { return uploadBytes_; }

  // Whether `scene` still has the structure this upload was made from: the same meshes
  // (vertex and index counts), textures, draws (mesh, material) and materials (alpha mode,
  // sidedness, texture slots). Transforms and material factors may differ: step() carries
  // them over. A scene that no longer matches needs a new upload.
  bool matches(const Scene& scene) const;

  // One world step: compares the scene's draw transforms and material factors with what the
  // GPU holds and stages the difference in `out` (appended). Moved draws get prevModel = their
  // old model; a draw that did not move since the last step gets prevModel = model (its
  // motion stops). Which calls are new world steps: any call that finds a draw moved, and
  // any call from the view that made the last step (`view`, a token each Renderer holds);
  // another view's call that finds nothing moved is the same world step seen again and
  // stages nothing. Throws gloam::Error naming a draw whose transform is not finite (then
  // nothing changed). Requires matches(scene).
  void step(const Scene& scene, Updates& out, const std::shared_ptr<const void>& view);
  // Once a step staged anything, frames declare the scene-update pass (FrameKey).
  bool dynamic() const { return dynamic_; }
  // Unique per upload (process-wide): a frame graph built for one upload names its buffers.
  uint64_t uploadId() const { return uploadId_; }
  // The staged changes of the last step will not run (the frame failed before recording):
  // the GPU copy is no longer known, so matches() fails from now on and it is uploaded again.
  void invalidate() { stale_ = true; }
  // Material i as the GPU's copy holds it (or will, once the staged copies run).
  const shared::GpuMaterial& material(uint32_t i) const { return materialMirror_.at(i); }

 private:
  vk::Device* device_ = nullptr;
  uint64_t uploadBytes_ = 0;
  bool dynamic_ = false;
  bool stale_ = false;
  std::weak_ptr<const void> driver_;  // the view whose frames advance the world
  uint64_t uploadId_ = 0;
  TextureSettings textureSettings_;
  // Per material: flags the upload adds to its record (GLOAM_MATERIAL_NORMAL_LENGTH).
  std::vector<uint32_t> materialFlags_;
  // What the GPU copies hold (or will, once the staged copies run).
  std::vector<shared::GpuInstance> instanceMirror_;
  std::vector<shared::GpuMaterial> materialMirror_;
  std::vector<glm::vec3> meshMin_, meshMax_;  // per mesh, local space
  std::vector<uint32_t> drawIndex_;           // Scene::draws index -> index into `draws`
  // The structure matches() compares.
  struct Shape {
    std::vector<uint64_t> meshes;     // vertex count << 32 | index count
    std::vector<uint64_t> draws;      // mesh << 32 | material
    std::vector<bool> alphaTested;    // Scene::alphaTested per draw
    std::vector<bool> transmits;      // Scene::transmits per material
    std::vector<std::array<int32_t, 8>> materials;  // alpha mode, sidedness, texture slots
    size_t textures = 0;
    bool operator==(const Shape&) const = default;
  } shape_;
  static Shape shapeOf(const Scene& scene);
  // A draw's model, winding and world bounds at `model`.
  void place(DrawRange& r, const glm::mat4& model) const;
};

// The GPU material record of a glTF material (factors and flags, | extraFlags).
shared::GpuMaterial packMaterial(const Material& m, uint32_t extraFlags = 0);
// The instance record of a draw at `model` whose previous placement was `prev`.
shared::GpuInstance packInstance(const glm::mat4& model, const glm::mat4& prev);

}  // namespace gloam
