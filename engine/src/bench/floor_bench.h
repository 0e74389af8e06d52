#pragma once
// `gloam bench --floor`: the floor kernels (bench/floor_kernels.h) of the passes a real frame
// ran, sized from that frame (settings, plan, lights per tile), each in a frame graph of its
// own so that its timing scope is the floor alone, timed like the frame (timestamps, medians).
#include <glm/glm.hpp>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gloam/frame.hpp"
#include "gloam/frame_plan.hpp"
#include "gloam/scene.hpp"
#include "gloam/settings.hpp"

namespace gloam::vk {
class Buffer;
class Device;
}  // namespace gloam::vk

namespace gloam::floors {

// What the floors are sized from.
struct FloorFrame {
  Settings settings;
  FramePlan plan;
  double lightsPerTileMean = 0.0;  // the frame's counter (tiled shading)
  uint32_t lights = 0;             // the scene's lights (culling tests each; deferred shades each)
  uint32_t directionalLights = 0;  // of those, the ones tiled shading evaluates at every pixel
  // The frame's light evaluations per pixel, over all pixels (sky: none), when known (the
  // bench reads them from the tile counts and the depth); < 0: lightsPerTileMean +
  // directionalLights (tiled), lights (deferred).
  double lightsPerPixel = -1.0;
  // The scene and camera the frame drew: the G-buffer's floor draws the same triangles (a
  // position-only raster, floor_raster.vert/.frag). Without a scene it is the bandwidth
  // kernel alone (floor_gbuffer.comp).
  const Scene* scene = nullptr;
  glm::mat4 viewProj{1.0f};
};

struct Floor {
  std::string pass;         // the real pass's timing key (the bench JSON key)
  std::string definition;   // what the kernel does, for the table and the JSON
  uint64_t bytes = 0;       // image and buffer bytes read + written once (the bandwidth floor)
  uint64_t operations = 0;  // texel fetches + stores + light or sphere evaluations, all pixels
};

class FloorBench {
 public:
  FloorBench(vk::Device& device, const FloorFrame& frame);
  ~FloorBench();
  FloorBench(const FloorBench&) = delete;
  FloorBench& operator=(const FloorBench&) = delete;

  // The floors this frame has (in pass order); a pass without one is not listed.
  const std::vector<Floor>& floors() const { return floors_; }
  // Runs every floor once to warm up, then `repeats` times; per pass, the GPU ms of each run.
  std::map<std::string, std::vector<double>> run(uint32_t repeats);

  // Device bandwidth in GB/s from a timed copy of `bytes` between two device buffers (read +
  // written: 2 x bytes moved); 0 when the device has no timestamps.
  static double measureBandwidth(vk::Device& device, uint64_t bytes);

 private:
  struct Graph;
  vk::Device& device_;
  std::unique_ptr<vk::Buffer> noise_;  // the inputs' content (see the constructor)
  // The G-buffer raster floor's geometry: every mesh's positions (vec4) and indices.
  std::unique_ptr<vk::Buffer> rasterVertices_, rasterIndices_;
  std::vector<Floor> floors_;
  std::vector<std::unique_ptr<Graph>> graphs_;
};

// The light evaluations per pixel the shading pass of `frame` made, over all its pixels: per
// covered pixel (depth AOV > 0) its tile's list (tiled, from Frame::tiles) or every local
// light, plus the directional lights; the sky none. < 0 without the depth AOV.
double lightEvaluationsPerPixel(const Frame& frame, bool tiled, uint32_t localLights,
                                uint32_t directionalLights);

// Why a pass has no floor (empty: it has one).
std::string noFloorReason(const std::string& pass);

}  // namespace gloam::floors
