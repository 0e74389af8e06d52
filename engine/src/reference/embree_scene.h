#pragma once

// Internal to the CPU references: the Embree 3 scene that AoReference and ReflectionTracer
// both trace against, built from a gloam::Scene the way the rasteriser sees it.

#include <embree3/rtcore.h>

#include <glm/glm.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "gloam/scene.hpp"

namespace gloam::reference::detail {

// What the alpha-test filter needs of one MASK draw's base colour texture: its alpha channel
// and the material's alpha factor and cutoff.
struct AlphaMask {
  const uint8_t* alpha = nullptr;  // width * height bytes, top row first
  uint32_t width = 0;
  uint32_t height = 0;
  float factorAlpha = 1.0f;
  float cutoff = 0.5f;

  // Whether the texel at texture coordinate st survives gbuffer.frag's discard.
  bool opaqueAt(glm::vec2 st) const;
};

class EmbreeScene {
 public:
  struct Options {
    std::string owner;         // prefixes every error message, e.g. "AoReference"
    std::string cullingError;  // the message (after owner) when Embree culls back faces
    // Keep world-space normals and UVs per triangle corner for every geometry (for shading
    // hits); without it only alpha-tested geometry keeps UVs, and none keeps normals.
    bool cornerAttributes = false;
    // Only the transmitting draws (Scene::transmits; RefractionTracer), instead of the ones
    // the G-buffer holds.
    bool transmittingOnly = false;
  };

  // What a user of a hit needs of one Embree geometry (one draw).
  struct Geometry {
    uint32_t draw = 0;
    uint32_t material = 0;
    // Per triangle corner (3 per triangle, so a hit reads one contiguous run).
    std::vector<glm::vec3> normal;  // world-space shading normals (not normalised)
    std::vector<glm::vec2> uv;
    std::optional<AlphaMask> mask;  // set for alpha-tested (textured MASK) draws

    glm::vec2 uvAt(uint32_t prim, float u, float v) const {
      const glm::vec2* t = &uv[size_t(prim) * 3];
      return (1.0f - u - v) * t[0] + u * t[1] + v * t[2];
    }
    glm::vec3 normalAt(uint32_t prim, float u, float v) const {
      const glm::vec3* t = &normal[size_t(prim) * 3];
      return (1.0f - u - v) * t[0] + u * t[1] + v * t[2];
    }
    bool opaqueAt(uint32_t prim, float u, float v) const {
      return !mask || mask->opaqueAt(uvAt(prim, u, v));
    }
  };

  // Validates the scene, then builds (and commits) it; throws gloam::Error on failure.
  EmbreeScene(const Scene& scene, Options options);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene scene() const { return scene_.handle; }
  RTCDevice device() const { return device_.handle; }
  // By Embree geometry id (RTCHit::geomID); every id a hit can report has a record.
  const Geometry& geometry(unsigned geomID) const { return *geoms_[geomID]; }
  size_t geometryCount() const { return geoms_.size(); }

 private:
  static void onError(void* user, RTCError, const char* message);
  // Throws, naming what failed, if the device has an error pending.
  void check(const std::string& what);

  struct DeviceHandle {
    RTCDevice handle = nullptr;
    ~DeviceHandle() {
      if (handle) rtcReleaseDevice(handle);
    }
  };
  struct SceneHandle {
    RTCScene handle = nullptr;
    ~SceneHandle() {
      if (handle) rtcReleaseScene(handle);
    }
  };

  Options options_;
  // Declared before the handles so they outlive them: the error callback and the filters
  // read them until the scene and device are released.
  std::mutex errorMutex_;
  std::string lastMessage_;  // from the device error callback: more than the error code
  std::vector<std::vector<uint8_t>> textureAlpha_;  // per scene texture; empty when unused
  // The filter reads a record through the geometry user pointer, so records must not move
  // once attached (hence unique_ptr). Indexed by Embree geometry id.
  std::vector<std::unique_ptr<Geometry>> geoms_;
  DeviceHandle device_;
  SceneHandle scene_;
};

// One ray from o along unit d over (tnear, tfar), no hit yet: what every reference traces
// with rtcIntersect1 (a tfar that is not finite becomes infinity).
inline RTCRayHit rayHit(glm::dvec3 o, glm::dvec3 d, double tnear, double tfar = 1e30) {
  RTCRayHit rh;
  rh.ray.org_x = float(o.x);
  rh.ray.org_y = float(o.y);
  rh.ray.org_z = float(o.z);
  rh.ray.tnear = float(tnear);
  rh.ray.dir_x = float(d.x);
  rh.ray.dir_y = float(d.y);
  rh.ray.dir_z = float(d.z);
  rh.ray.time = 0.0f;
  rh.ray.tfar = std::isfinite(tfar) ? float(tfar) : std::numeric_limits<float>::infinity();
  rh.ray.mask = ~0u;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

}  // namespace gloam::reference::detail
