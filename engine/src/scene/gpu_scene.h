#pragma once
#include <memory>
#include <vector>

#include "gloam/scene.hpp"
#include "vk/program.h"
#include "vk/resources.h"

namespace gloam {

// A scene's geometry, materials and textures on the GPU (uploaded once per geometryId).
struct GpuScene {
  struct DrawRange {
    uint32_t firstIndex = 0;
    uint32_t indexCount = 0;
    int32_t vertexOffset = 0;
    uint32_t material = 0;
    glm::mat4 model{1.0f};
    AlphaMode alphaMode = AlphaMode::Opaque;
    bool doubleSided = false;
    bool mirrored = false;  // negative-determinant transform: the winding flips
    glm::vec3 boundsMin{0.0f}, boundsMax{0.0f};  // world space (translucent sorting, lights)
  };

  uint64_t geometryId = 0;
  vk::Buffer vertices;
  vk::Buffer indices;
  vk::Buffer materials;
  std::vector<vk::Image> textures;  // index 0: 1x1 white, then the scene's textures
  std::vector<VkSampler> samplers;  // one per distinct (wrap, filter) the textures use
  std::vector<uint32_t> textureSampler;  // per uploaded texture: index into samplers
  VkDescriptorSetLayout materialSetLayout = VK_NULL_HANDLE;  // set 1 of raster passes
  vk::DescriptorPool pool;
  std::vector<VkDescriptorSet> materialSets;  // one per material: its base colour texture
  std::vector<DrawRange> draws;               // opaque, then mask, then blend
  uint64_t triangles = 0;

  static std::unique_ptr<GpuScene> upload(vk::Device& device, const Scene& scene);
  ~GpuScene();
  uint64_t bytes() const;

 private:
  vk::Device* device_ = nullptr;
};

}  // namespace gloam
