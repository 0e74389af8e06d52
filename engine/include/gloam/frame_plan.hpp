#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "scene.hpp"
#include "settings.hpp"

namespace gloam {

// The passes a frame may record, in pipeline order (DESIGN.md §1). Only passes that
// exist in this version are listed; the plan never names a pass that cannot run.
enum class PassId {
  GBuffer,
  Forward,
  DepthPyramid,
  LightCulling,
  Ssao,
  SsaoBlur,
  Shading,
  Reflections,
  Composite,
  Translucent,
  Tonemap,
  View  // a debug view of one AOV into the LDR image, instead of Tonemap (Settings::view)
};
std::string_view toString(PassId pass);  // the bench JSON key

// The images a frame may need.
enum class ImageId {
  Depth,
  GBuffer0,
  GBuffer1,
  GBuffer2,
  Hdr,
  PyramidClosest,
  PyramidFarthest,
  AoRaw,
  Ao,
  Reflection,
  ReflectionHits,
  Diffuse,  // the lit colour's diffuse part, for SSR's diffuse-only option
  Ldr,
  Emissive,  // the HDR target right after the G-buffer pass, for View::Emissive only
  Count
};
std::string_view toString(ImageId image);

struct ImagePlan {
  ImageId id;
  VkFormat format;
  uint32_t width;
  uint32_t height;
  uint32_t bytesPerPixel;
  uint32_t mipLevels = 1;
  uint64_t bytes() const;  // all mips
};

struct FramePlan {
  std::vector<PassId> passes;
  std::vector<ImagePlan> images;
  bool tiledShading = false;       // ShadingPass reads tile lists (else loops over all lights)
  uint64_t tileBufferBytes = 0;    // per-tile light lists; 0 when culling is not planned
  AovSet aovs;                     // what will be read back
  uint32_t skippedDraws = 0;       // draws no planned pass renders (reported, never silent)
  std::vector<std::string> notes;  // why a pass is in or out

  bool has(PassId p) const;
  const ImagePlan* image(ImageId id) const;
  uint64_t imageBytes() const;
  uint64_t bytes() const { return imageBytes() + tileBufferBytes; }
};

// Pure: the ordered passes and the images they need for these features and settings.
// Throws gloam::Error for invalid settings, a plan that exceeds device limits (tile
// lists over kMaxStorageBufferBytes) or an AOV that no planned pass can produce.
FramePlan planFrame(const SceneFeatures& features, const Settings& settings);

}  // namespace gloam
