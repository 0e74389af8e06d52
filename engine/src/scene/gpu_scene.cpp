#include "scene/gpu_scene.h"

#include <algorithm>
#include <cstring>

#include "gloam/error.hpp"
#include "shared/gpu_types.h"
#include "vk/check.h"
#include "vk/device.h"

namespace gloam {

namespace {

vk::Image uploadTexture(vk::Device& device, const Texture& t, const std::string& name) {
  vk::ImageDesc desc;
  desc.name = name;
  desc.format = t.srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM;
  desc.width = t.width;
  desc.height = t.height;
  desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  vk::Image image(device, desc);
  vk::Buffer staging(device, name + ".staging", t.rgba.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                     true);
  std::memcpy(staging.mapped(), t.rgba.data(), t.rgba.size());
  device.submitAndWait(
      [&](VkCommandBuffer cmd) {
        vk::BarrierBatch batch;
        image.use(batch, vk::Use::TransferDst);
        batch.flush(cmd);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {t.width, t.height, 1};
        vkCmdCopyBufferToImage(cmd, staging.handle(), image.handle(),
                               VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
        image.use(batch, vk::Use::SampledFragment);
        batch.flush(cmd);
      },
      "upload " + name);
  return image;
}

}  // namespace

std::unique_ptr<GpuScene> GpuScene::upload(vk::Device& device, const Scene& scene) {
  scene.validate();
  auto gs = std::make_unique<GpuScene>();
  gs->device_ = &device;
  gs->geometryId = scene.geometryId();

  // One vertex and one index buffer for the whole scene; draws address ranges in them.
  std::vector<shared::GpuVertex> vertices;
  std::vector<uint32_t> indices;
  std::vector<uint32_t> meshFirstIndex, meshVertexOffset;
  for (const Mesh& m : scene.meshes) {
    meshFirstIndex.push_back(uint32_t(indices.size()));
    meshVertexOffset.push_back(uint32_t(vertices.size()));
    for (const Vertex& v : m.vertices) {
      vertices.push_back({glm::vec4(v.position, v.uv.x), glm::vec4(v.normal, v.uv.y), v.tangent});
    }
    indices.insert(indices.end(), m.indices.begin(), m.indices.end());
  }
  if (vertices.empty() || indices.empty())
    throw Error("scene '" + scene.name + "' has no geometry to upload");
  gs->vertices = vk::uploadBuffer(device, scene.name + ".vertices", vertices.data(),
                                  vertices.size() * sizeof(shared::GpuVertex),
                                  VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  gs->indices =
      vk::uploadBuffer(device, scene.name + ".indices", indices.data(),
                       indices.size() * sizeof(uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);

  std::vector<shared::GpuMaterial> materials;
  for (const Material& m : scene.materials) {
    shared::GpuMaterial g{};
    g.baseColorFactor = m.baseColorFactor;
    g.emissive = glm::vec4(m.emissiveFactor * m.emissiveStrength, 0.0f);
    g.metallic = m.metallic;
    g.roughness = m.roughness;
    g.alphaCutoff = m.alphaCutoff;
    g.alphaMode = m.alphaMode == AlphaMode::Opaque ? GLOAM_ALPHA_OPAQUE
                  : m.alphaMode == AlphaMode::Mask ? GLOAM_ALPHA_MASK
                                                   : GLOAM_ALPHA_BLEND;
    g.flags = m.baseColorTexture >= 0 ? 1u : 0u;
    materials.push_back(g);
  }
  if (materials.empty()) materials.push_back(shared::GpuMaterial{});
  gs->materials = vk::uploadBuffer(device, scene.name + ".materials", materials.data(),
                                   materials.size() * sizeof(shared::GpuMaterial),
                                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);

  // Only textures some material uses are uploaded.
  std::vector<int32_t> textureSlot(scene.textures.size(), -1);
  Texture white{"white", 1, 1, true, {255, 255, 255, 255}};
  gs->textures.push_back(uploadTexture(device, white, scene.name + ".texture.white"));
  for (const Material& m : scene.materials) {
    int32_t t = m.baseColorTexture;
    if (t >= 0 && textureSlot[size_t(t)] < 0) {
      textureSlot[size_t(t)] = int32_t(gs->textures.size());
      const Texture& tex = scene.textures[size_t(t)];
      gs->textures.push_back(uploadTexture(device, tex, scene.name + ".texture." + tex.name));
    }
  }

  VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  si.magFilter = si.minFilter = VK_FILTER_LINEAR;
  si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  si.maxLod = VK_LOD_CLAMP_NONE;
  vk::check(vkCreateSampler(device.handle(), &si, nullptr, &gs->sampler), "vkCreateSampler",
            "material sampler");
  device.name(gs->sampler, VK_OBJECT_TYPE_SAMPLER, scene.name + ".sampler");

  VkDescriptorSetLayoutBinding b{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1,
                                 VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  li.bindingCount = 1;
  li.pBindings = &b;
  vk::check(vkCreateDescriptorSetLayout(device.handle(), &li, nullptr, &gs->materialSetLayout),
            "vkCreateDescriptorSetLayout", "material set");
  device.name(gs->materialSetLayout, VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT,
              scene.name + ".material.layout");
  const uint32_t setCount = uint32_t(std::max<size_t>(scene.materials.size(), 1));
  gs->pool = vk::DescriptorPool(device, scene.name + ".material.pool", setCount);
  for (uint32_t i = 0; i < setCount; ++i) {
    int32_t t = i < scene.materials.size() ? scene.materials[i].baseColorTexture : -1;
    const vk::Image& img = gs->textures[t >= 0 ? size_t(textureSlot[size_t(t)]) : 0];
    std::string n = i < scene.materials.size() ? scene.materials[i].name : "default";
    VkDescriptorSet set = gs->pool.allocate(gs->materialSetLayout, scene.name + ".material." + n);
    vk::DescriptorWriter(set)
        .image(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, img.view(),
               VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, gs->sampler)
        .commit(device.handle());
    gs->materialSets.push_back(set);
  }

  for (const Draw& d : scene.draws) {
    const Mesh& mesh = scene.meshes[d.mesh];
    const Material& mat = scene.materials[d.material];
    DrawRange r;
    r.firstIndex = meshFirstIndex[d.mesh];
    r.indexCount = uint32_t(mesh.indices.size());
    r.vertexOffset = int32_t(meshVertexOffset[d.mesh]);
    r.material = d.material;
    r.model = d.transform;
    r.alphaMode = mat.alphaMode;
    r.doubleSided = mat.doubleSided;
    gs->draws.push_back(r);
    gs->triangles += r.indexCount / 3;
  }
  std::stable_sort(gs->draws.begin(), gs->draws.end(), [](const DrawRange& x, const DrawRange& y) {
    return int(x.alphaMode) < int(y.alphaMode);
  });
  return gs;
}

GpuScene::~GpuScene() {
  if (!device_) return;
  if (sampler) vkDestroySampler(device_->handle(), sampler, nullptr);
  if (materialSetLayout)
    vkDestroyDescriptorSetLayout(device_->handle(), materialSetLayout, nullptr);
}

uint64_t GpuScene::bytes() const {
  uint64_t b = vertices.bytes() + indices.bytes() + materials.bytes();
  for (const vk::Image& t : textures) b += t.bytes();
  return b;
}

}  // namespace gloam
