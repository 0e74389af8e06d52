#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "scene.hpp"
#include "settings.hpp"

namespace gloam {

// The passes a frame may record, in pipeline order (DESIGN.md §1, docs/architecture.md).
// Only passes that exist in this version are listed; the plan never names a pass that
// cannot run.
enum class PassId {
  GBuffer,
  Forward,
  EmissiveCopy,  // the HDR target right after the G-buffer (emissive view and AOV)
  DepthBack,     // the second depth layer: nearest back faces behind the G-buffer's depth
  DepthPyramid,
  LightCulling,
  Ssao,
  SsaoBlur,
  AoTemporal,   // AO accumulated over frames (Settings::temporal.ao)
  Shadows,  // depth-only shadow maps into one atlas (ShadowSettings)
  Shading,
  LightVolumes,  // Volumes mode: each local light's screen bounds, added over the shading
  Reflections,
  SsrTemporal,  // reflections accumulated over frames (Settings::temporal.ssr)
  Composite,
  History,      // the depth and normals the next frame's temporal passes test against
  Refraction,   // the lit opaque image and its blurred levels, for transmitting surfaces
  Translucent,
  Tonemap,
  View  // a debug view of one AOV into the LDR image, instead of Tonemap (Settings::view)
};
std::string_view toString(PassId pass);  // the bench JSON key and the frame-graph pass name

// The limits of the device a frame is planned for (Context::limits() gives the real ones).
struct DeviceLimits {
  uint32_t maxImageDimension2D = 0;
  uint64_t maxStorageBufferRange = 0;
  uint32_t maxComputeWorkGroupCount[2] = {0, 0};
  uint32_t maxColorAttachments = 0;
  // The most loop iterations one shader invocation may run in all, where the driver ends
  // loops beyond it (llvmpipe: 65535); 0: no such limit.
  uint32_t maxShaderLoopIterations = 0;
  uint32_t maxTexelBufferElements = 0;  // texels one texel-buffer view may hold
};

struct FramePlan {
  std::vector<PassId> passes;
  bool tiledShading = false;       // ShadingPass reads tile lists (else loops over all lights)
  uint32_t pyramidLevels = 0;      // mips of the depth pyramid; 0: no pyramid
  // The closest chain has a full-resolution mip 0 below the pyramid (a copy of the depth):
  // planned for the Hi-Z march, which then fetches one image per iteration (docs/ssr.md).
  bool pyramidFullRes = false;
  uint64_t tileBufferBytes = 0;    // per-tile light lists; 0 when culling is not planned
  // ShadingPass reads lights and tile lists as uniform texel buffers (they fit the device's
  // maxTexelBufferElements), else as storage buffers.
  bool texelLightReads = false;
  // Tiled shading in two dispatches over listed tiles (Settings::tileClasses): those whose
  // list holds a light, then those whose list is empty, without the light loop.
  bool shadingTileClasses = false;
  bool velocityTarget = false;     // the G-buffer pass writes motion vectors (docs/temporal.md)
  uint32_t refractionLevels = 0;   // levels of the refraction source (0: not planned)
  AovSet aovs;                     // what will be read back
  // Shadows: maps in the atlas (cascades of the directional light + local lights' maps), the
  // cascades of the one directional light with maps (0: none), the spot/point lights with
  // maps (each reserves 6 maps, a cube, when the scene has a point light, else 1), and the
  // atlas in texels.
  uint32_t shadowMaps = 0, shadowCascades = 0, shadowLocalLights = 0, shadowMapsPerLocal = 0;
  uint32_t shadowAtlasWidth = 0, shadowAtlasHeight = 0;
  uint32_t skippedDraws = 0;       // draws no planned pass renders (reported, never silent)
  // Guard band (Settings::guardBand): the margin planned on each side, 0 when off or dropped
  // (a note says why). Every pass up to the display runs over the internal extent below; the
  // outputs are its centre W x H crop.
  uint32_t guardBand = 0;
  std::vector<std::string> notes;  // why a pass is in or out

  bool has(PassId p) const;
  // The internal extent: the view enlarged by the guard band on each side.
  uint32_t width(const Settings& s) const { return s.width + 2 * guardBand; }
  uint32_t height(const Settings& s) const { return s.height + 2 * guardBand; }
};

// Pure: the ordered passes for these features and settings on a device with these limits.
// Throws gloam::Error for invalid settings, a plan the device cannot run (an image over
// maxImageDimension2D, tile lists over maxStorageBufferRange, a dispatch over the
// work-group count) or an AOV that no planned pass can produce. The frame graph built from
// the plan (docs/architecture.md) declares the images these passes need.
FramePlan planFrame(const SceneFeatures& features, const Settings& settings,
                    const DeviceLimits& limits);

}  // namespace gloam
