#include "reference/embree_scene.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "gloam/error.hpp"

namespace gloam::reference::detail {

namespace {

const char* errorName(RTCError e) {
  switch (e) {
    case RTC_ERROR_NONE:
      return "RTC_ERROR_NONE";
    case RTC_ERROR_UNKNOWN:
      return "RTC_ERROR_UNKNOWN";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "RTC_ERROR_INVALID_ARGUMENT";
    case RTC_ERROR_INVALID_OPERATION:
      return "RTC_ERROR_INVALID_OPERATION";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "RTC_ERROR_OUT_OF_MEMORY";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "RTC_ERROR_UNSUPPORTED_CPU";
    case RTC_ERROR_CANCELLED:
      return "RTC_ERROR_CANCELLED";
  }
  return "unknown RTCError";
}

// Intersection and occlusion filter for MASK geometry: a hit on a cut-out texel is
// rejected, so Embree continues the ray as if the surface were not there.
void alphaFilter(const RTCFilterFunctionNArguments* args) {
  const auto* g = static_cast<const EmbreeScene::Geometry*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;  // inactive lane
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    const float u = RTCHitN_u(args->hit, args->N, i);
    const float v = RTCHitN_v(args->hit, args->N, i);
    if (!g->opaqueAt(prim, u, v)) args->valid[i] = 0;
  }
}

// Releases our reference to a geometry on every path out of the scope, including throws;
// once attached, the scene holds its own.
struct GeometryRef {
  RTCGeometry geometry;
  ~GeometryRef() {
    if (geometry) rtcReleaseGeometry(geometry);
  }
};

}  // namespace

bool AlphaMask::opaqueAt(glm::vec2 st) const {
  // Repeat wrap, nearest texel: the GPU samples with REPEAT (gpu_scene.cpp). It filters
  // linearly, so the two differ only within half a texel of an alpha edge.
  const float fu = st.x - std::floor(st.x), fv = st.y - std::floor(st.y);
  const uint32_t x = std::min(uint32_t(fu * float(width)), width - 1);
  const uint32_t y = std::min(uint32_t(fv * float(height)), height - 1);
  // The same float expression and comparison as gbuffer.frag's discard.
  const float a = factorAlpha * (float(alpha[size_t(y) * width + x]) / 255.0f);
  return !(a < cutoff);
}

void EmbreeScene::onError(void* user, RTCError, const char* message) {
  auto* self = static_cast<EmbreeScene*>(user);
  std::lock_guard<std::mutex> lock(self->errorMutex_);
  self->lastMessage_ = message ? message : "";
}

void EmbreeScene::check(const std::string& what) {
  const RTCError e = rtcGetDeviceError(device_.handle);
  if (e == RTC_ERROR_NONE) return;
  std::string message;
  {
    std::lock_guard<std::mutex> lock(errorMutex_);
    message = lastMessage_;
  }
  throw Error(options_.owner + ": " + what + " failed: " + errorName(e) +
              (message.empty() ? "" : " (" + message + ")"));
}

EmbreeScene::EmbreeScene(const Scene& scene, Options options) : options_(std::move(options)) {
  scene.validate();
  const std::string& owner = options_.owner;
  device_.handle = rtcNewDevice(nullptr);
  if (!device_.handle) {
    throw Error(owner + ": rtcNewDevice failed: " + errorName(rtcGetDeviceError(nullptr)));
  }
  RTCDevice device = device_.handle;
  rtcSetDeviceErrorFunction(device, &EmbreeScene::onError, this);
  // Both users need two-sided geometry (each says why in its cullingError); an Embree built
  // with culling would silently disagree with that.
  if (rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_BACKFACE_CULLING_ENABLED) != 0) {
    throw Error(owner + ": " + options_.cullingError);
  }
  const bool filterSupported =
      rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_FILTER_FUNCTION_SUPPORTED) != 0;

  scene_.handle = rtcNewScene(device);
  check("rtcNewScene");
  RTCScene rtScene = scene_.handle;
  // Built once and traced millions of times: the better BVH pays off, and robust mode avoids
  // the traversal shortcuts that can let a ray slip through a shared edge.
  rtcSetSceneBuildQuality(rtScene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(rtScene, RTC_SCENE_FLAG_ROBUST);
  textureAlpha_.resize(scene.textures.size());

  for (size_t di = 0; di < scene.draws.size(); ++di) {
    const Draw& draw = scene.draws[di];
    const Material& mat = scene.materials[draw.material];
    const Mesh& mesh = scene.meshes[draw.mesh];
    // BLEND and transmitting draws are not in the G-buffer or the depth buffer
    // (scene_raster.cpp leaves them to the translucent pass), so neither SSAO nor SSR can see
    // them; left out, the references estimate the same thing.
    if (options_.transmittingOnly) {
      if (!scene.transmits(draw.material)) continue;
    } else if (mat.alphaMode == AlphaMode::Blend || scene.transmits(draw.material)) {
      continue;
    }
    if (mesh.indices.empty()) continue;
    const bool textured = mat.baseColorTexture >= 0;
    // Untextured MASK: the alpha test has the same outcome everywhere, so the draw is either
    // entirely discarded (nothing to add) or plain opaque (no filter needed).
    if (mat.alphaMode == AlphaMode::Mask && !textured && mat.baseColorFactor.a < mat.alphaCutoff)
      continue;
    const bool alphaTested = mat.alphaMode == AlphaMode::Mask && textured;
    if (alphaTested && !filterSupported) {
      throw Error(owner + ": draw " + std::to_string(di) +
                  " is alpha-masked, but this Embree build has no filter-function support");
    }

    const std::string what = "draw " + std::to_string(di) + " ('" + mesh.name + "')";
    const GeometryRef ref{rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE)};
    check("rtcNewGeometry for " + what);
    RTCGeometry geom = ref.geometry;
    const size_t triangles = mesh.indices.size() / 3;
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                           RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                           mesh.vertices.size()));
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles));
    if (!vb || !ib) {
      check("rtcSetNewGeometryBuffer for " + what);
      throw Error(owner + ": rtcSetNewGeometryBuffer for " + what + " returned null");
    }
    // World space in double, then float: what the vertex shader computes, less its rounding.
    const glm::dmat4 xf(draw.transform);
    for (size_t k = 0; k < mesh.vertices.size(); ++k) {
      const glm::dvec4 w = xf * glm::dvec4(glm::dvec3(mesh.vertices[k].position), 1.0);
      vb[k * 3 + 0] = float(w.x);
      vb[k * 3 + 1] = float(w.y);
      vb[k * 3 + 2] = float(w.z);
    }
    std::copy(mesh.indices.begin(), mesh.indices.end(), ib);

    auto data = std::make_unique<Geometry>();
    data->draw = uint32_t(di);
    data->material = draw.material;
    const size_t corners = triangles * 3;
    if (options_.cornerAttributes) {
      const glm::dmat3 nxf = glm::transpose(glm::inverse(glm::dmat3(xf)));
      data->normal.resize(corners);
      for (size_t k = 0; k < corners; ++k)
        data->normal[k] = glm::vec3(nxf * glm::dvec3(mesh.vertices[mesh.indices[k]].normal));
    }
    if (options_.cornerAttributes || alphaTested) {
      data->uv.resize(corners);
      for (size_t k = 0; k < corners; ++k) data->uv[k] = mesh.vertices[mesh.indices[k]].uv;
    }
    if (alphaTested) {
      const auto ti = size_t(mat.baseColorTexture);
      const Texture& tex = scene.textures[ti];
      std::vector<uint8_t>& alpha = textureAlpha_[ti];
      if (alpha.empty()) {
        alpha.resize(size_t(tex.width) * tex.height);
        for (size_t k = 0; k < alpha.size(); ++k) alpha[k] = tex.rgba[k * 4 + 3];
      }
      AlphaMask& mask = data->mask.emplace();
      mask.alpha = alpha.data();
      mask.width = tex.width;
      mask.height = tex.height;
      mask.factorAlpha = mat.baseColorFactor.a;
      mask.cutoff = mat.alphaCutoff;
      rtcSetGeometryIntersectFilterFunction(geom, &alphaFilter);
      rtcSetGeometryOccludedFilterFunction(geom, &alphaFilter);
    }
    rtcSetGeometryUserData(geom, data.get());
    rtcCommitGeometry(geom);
    const unsigned id = rtcAttachGeometry(rtScene, geom);
    check("building " + what);
    if (geoms_.size() <= id) geoms_.resize(size_t(id) + 1);
    geoms_[id] = std::move(data);
  }
  rtcCommitScene(rtScene);
  check("rtcCommitScene");
}

EmbreeScene::~EmbreeScene() = default;

}  // namespace gloam::reference::detail
