#include "reference/ao_reference.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "gloam/error.hpp"
#include "reference/lighting_reference.h"

namespace gloam::reference {

namespace {

constexpr double kTwoPi = 6.28318530717958647692;

uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// PCG32 (XSH RR, O'Neill 2014): small, fast and the same on every platform and standard
// library, unlike std::uniform_real_distribution, so reference images are reproducible.
class Pcg32 {
 public:
  explicit Pcg32(uint32_t seed) : state_(splitmix64(seed)) { next(); }
  uint32_t next() {
    const uint64_t old = state_;
    state_ = old * 6364136223846793005ull + 1442695040888963407ull;
    const uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
    const uint32_t rot = uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  // [0, 1): 1 itself would put a direction exactly in the tangent plane.
  double uniform() { return next() * (1.0 / 4294967296.0); }

 private:
  uint64_t state_;
};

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

// What the alpha-test filter needs of one MASK draw: per-triangle UVs (3 per triangle, so a
// hit reads one contiguous run) and the texture's alpha channel.
struct AlphaMask {
  std::vector<glm::vec2> uv;
  const uint8_t* alpha = nullptr;  // width * height bytes, top row first
  uint32_t width = 0;
  uint32_t height = 0;
  float factorAlpha = 1.0f;
  float cutoff = 0.5f;

  bool opaqueAt(uint32_t prim, float u, float v) const {
    const glm::vec2* t = &uv[size_t(prim) * 3];
    const glm::vec2 st = (1.0f - u - v) * t[0] + u * t[1] + v * t[2];
    // Repeat wrap, nearest texel: the GPU samples with REPEAT (gpu_scene.cpp). It filters
    // linearly, so the two differ only within half a texel of an alpha edge.
    const float fu = st.x - std::floor(st.x), fv = st.y - std::floor(st.y);
    const uint32_t x = std::min(uint32_t(fu * float(width)), width - 1);
    const uint32_t y = std::min(uint32_t(fv * float(height)), height - 1);
    // The same float expression and comparison as gbuffer.frag's discard.
    const float a = factorAlpha * (float(alpha[size_t(y) * width + x]) / 255.0f);
    return !(a < cutoff);
  }
};

// Intersection and occlusion filter for MASK geometry: a hit on a cut-out texel is
// rejected, so Embree continues the ray as if the surface were not there.
void alphaFilter(const RTCFilterFunctionNArguments* args) {
  const auto* mask = static_cast<const AlphaMask*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;  // inactive lane
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    const float u = RTCHitN_u(args->hit, args->N, i);
    const float v = RTCHitN_v(args->hit, args->N, i);
    if (!mask->opaqueAt(prim, u, v)) args->valid[i] = 0;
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

struct AoReference::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  // Per MASK draw with a texture; the filter reads them through the geometry user pointer,
  // so they must not move once attached (hence unique_ptr).
  std::vector<std::unique_ptr<AlphaMask>> masks;
  std::vector<std::vector<uint8_t>> textureAlpha;  // per scene texture; empty when unused

  std::mutex errorMutex;
  std::string lastMessage;  // from the device error callback: more than the error code

  static void onError(void* user, RTCError, const char* message) {
    auto* self = static_cast<Impl*>(user);
    std::lock_guard<std::mutex> lock(self->errorMutex);
    self->lastMessage = message ? message : "";
  }

  void check(const std::string& what) {
    const RTCError e = rtcGetDeviceError(device);
    if (e == RTC_ERROR_NONE) return;
    std::string message;
    {
      std::lock_guard<std::mutex> lock(errorMutex);
      message = lastMessage;
    }
    throw Error("AoReference: " + what + " failed: " + errorName(e) +
                (message.empty() ? "" : " (" + message + ")"));
  }

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

AoReference::AoReference(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  scene.validate();
  Impl& im = *impl_;
  im.device = rtcNewDevice(nullptr);
  if (!im.device) {
    throw Error(std::string("AoReference: rtcNewDevice failed: ") +
                errorName(rtcGetDeviceError(nullptr)));
  }
  rtcSetDeviceErrorFunction(im.device, &Impl::onError, &im);
  // Occluders are hit from either side (a closed object's back faces occlude as well as its
  // front faces); an Embree built with culling would silently disagree with that.
  if (rtcGetDeviceProperty(im.device, RTC_DEVICE_PROPERTY_BACKFACE_CULLING_ENABLED) != 0) {
    throw Error(
        "AoReference: this Embree build culls back faces; the AO reference needs "
        "two-sided occluders");
  }
  const bool filterSupported =
      rtcGetDeviceProperty(im.device, RTC_DEVICE_PROPERTY_FILTER_FUNCTION_SUPPORTED) != 0;

  im.scene = rtcNewScene(im.device);
  im.check("rtcNewScene");
  // Built once and traced millions of times: the better BVH pays off, and robust mode avoids
  // the traversal shortcuts that can let a ray slip through a shared edge.
  rtcSetSceneBuildQuality(im.scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(im.scene, RTC_SCENE_FLAG_ROBUST);
  im.textureAlpha.resize(scene.textures.size());

  for (size_t di = 0; di < scene.draws.size(); ++di) {
    const Draw& draw = scene.draws[di];
    const Material& mat = scene.materials[draw.material];
    const Mesh& mesh = scene.meshes[draw.mesh];
    // BLEND draws are not in the G-buffer or the depth buffer (scene_raster.cpp leaves them
    // to a translucent pass), so SSAO cannot see them; left out, the reference estimates
    // the same thing.
    if (mat.alphaMode == AlphaMode::Blend) continue;
    if (mesh.indices.empty()) continue;
    const bool textured = mat.baseColorTexture >= 0;
    // Untextured MASK: the alpha test has the same outcome everywhere, so the draw is either
    // entirely discarded (nothing to add) or plain opaque (no filter needed).
    if (mat.alphaMode == AlphaMode::Mask && !textured && mat.baseColorFactor.a < mat.alphaCutoff)
      continue;
    const bool alphaTested = mat.alphaMode == AlphaMode::Mask && textured;
    if (alphaTested && !filterSupported) {
      throw Error("AoReference: draw " + std::to_string(di) +
                  " is alpha-masked, but this Embree build has no filter-function support");
    }

    const std::string what = "draw " + std::to_string(di) + " ('" + mesh.name + "')";
    const GeometryRef ref{rtcNewGeometry(im.device, RTC_GEOMETRY_TYPE_TRIANGLE)};
    im.check("rtcNewGeometry for " + what);
    RTCGeometry geom = ref.geometry;
    const size_t triangles = mesh.indices.size() / 3;
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                           RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                           mesh.vertices.size()));
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles));
    if (!vb || !ib) {
      im.check("rtcSetNewGeometryBuffer for " + what);
      throw Error("AoReference: rtcSetNewGeometryBuffer for " + what + " returned null");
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

    if (alphaTested) {
      const auto ti = size_t(mat.baseColorTexture);
      const Texture& tex = scene.textures[ti];
      std::vector<uint8_t>& alpha = im.textureAlpha[ti];
      if (alpha.empty()) {
        alpha.resize(size_t(tex.width) * tex.height);
        for (size_t k = 0; k < alpha.size(); ++k) alpha[k] = tex.rgba[k * 4 + 3];
      }
      auto mask = std::make_unique<AlphaMask>();
      mask->alpha = alpha.data();
      mask->width = tex.width;
      mask->height = tex.height;
      mask->factorAlpha = mat.baseColorFactor.a;
      mask->cutoff = mat.alphaCutoff;
      mask->uv.resize(mesh.indices.size());
      for (size_t k = 0; k < mesh.indices.size(); ++k)
        mask->uv[k] = mesh.vertices[mesh.indices[k]].uv;
      rtcSetGeometryUserData(geom, mask.get());
      rtcSetGeometryIntersectFilterFunction(geom, &alphaFilter);
      rtcSetGeometryOccludedFilterFunction(geom, &alphaFilter);
      im.masks.push_back(std::move(mask));
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(im.scene, geom);
    im.check("building " + what);
  }
  rtcCommitScene(im.scene);
  im.check("rtcCommitScene");
}

AoReference::~AoReference() = default;

uint32_t AoReference::pixelSeed(uint32_t seed, uint64_t pixelIndex) {
  return uint32_t(splitmix64(splitmix64(seed) + pixelIndex) >> 32);
}

float AoReference::visibility(glm::dvec3 p, glm::dvec3 n, float radius, uint32_t rays,
                              uint32_t seed) const {
  if (!(radius > 0.0f) || rays == 0) return 1.0f;
  const double len = glm::length(n);
  if (!(len > 0.0) || !std::isfinite(len)) return 1.0f;
  n /= len;

  // Self-intersection guard, relative to the magnitude of p: float positions far from the
  // origin are coarser. The origin moves off the surface along n and hits nearer than eps
  // along the ray are ignored, so creases narrower than ~eps read as open.
  const double eps = 1e-4 * std::max(1.0, glm::length(p));
  const glm::dvec3 o = p + n * eps;

  // Orthonormal basis around n (Duff et al. 2017), the one ssao.comp builds.
  const double sgn = n.z >= 0.0 ? 1.0 : -1.0;
  const double a = -1.0 / (sgn + n.z);
  const double b = n.x * n.y * a;
  const glm::dvec3 t(1.0 + sgn * n.x * n.x * a, sgn * b, -sgn * n.x);
  const glm::dvec3 bt(b, sgn + n.y * n.y * a, -n.y);

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  Pcg32 rng(seed);
  uint32_t occluded = 0;
  for (uint32_t k = 0; k < rays; ++k) {
    // Cosine-weighted (Malley): a uniform point on the unit disc lifted onto the hemisphere.
    const double u1 = rng.uniform(), u2 = rng.uniform();
    const double r = std::sqrt(u1), phi = kTwoPi * u2;
    const glm::dvec3 d =
        t * (r * std::cos(phi)) + bt * (r * std::sin(phi)) + n * std::sqrt(1.0 - u1);
    RTCRay ray;
    ray.org_x = float(o.x);
    ray.org_y = float(o.y);
    ray.org_z = float(o.z);
    ray.tnear = float(eps);
    ray.dir_x = float(d.x);
    ray.dir_y = float(d.y);
    ray.dir_z = float(d.z);
    ray.time = 0.0f;
    ray.tfar = radius;  // d is unit length, so t is the distance in world units
    ray.mask = ~0u;
    ray.id = k;
    ray.flags = 0;
    rtcOccluded1(impl_->scene, &context, &ray);
    // Embree marks an occluded ray by setting tfar to -inf.
    if (ray.tfar < 0.0f) ++occluded;
  }
  return float(1.0 - double(occluded) / double(rays));
}

ImageData AoReference::aoImage(const Camera& cam, const ImageData& depthAov,
                               const ImageData& normalAov, float radius, uint32_t rays,
                               uint32_t seed) const {
  const uint32_t w = depthAov.width, h = depthAov.height;
  if (depthAov.channelCount() != 1 || depthAov.pixels.size() != size_t(w) * h) {
    throw Error("AoReference::aoImage: depth AOV must be " + std::to_string(w) + "x" +
                std::to_string(h) + " with 1 channel (has " +
                std::to_string(depthAov.channelCount()) + " channels, " +
                std::to_string(depthAov.pixels.size()) + " values)");
  }
  if (normalAov.width != w || normalAov.height != h || normalAov.channelCount() != 3 ||
      normalAov.pixels.size() != size_t(w) * h * 3) {
    throw Error("AoReference::aoImage: normal AOV is " + std::to_string(normalAov.width) + "x" +
                std::to_string(normalAov.height) + " with " +
                std::to_string(normalAov.channelCount()) + " channels; expected " +
                std::to_string(w) + "x" + std::to_string(h) + " with 3 (X, Y, Z)");
  }
  ImageData out;
  out.layer = "ao_reference";
  out.width = w;
  out.height = h;
  out.channels = {"Y"};
  out.type = PixelType::Half;
  out.pixels.assign(size_t(w) * h, 1.0f);
  if (w == 0 || h == 0) return out;

  std::atomic<uint32_t> nextRow{0};
  auto worker = [&] {
    for (uint32_t y = nextRow.fetch_add(1); y < h; y = nextRow.fetch_add(1)) {
      for (uint32_t x = 0; x < w; ++x) {
        const size_t i = size_t(y) * w + x;
        const double depth = depthAov.pixels[i];
        if (!(depth > 0.0) || !std::isfinite(depth)) continue;  // sky: nothing to occlude
        const glm::dvec3 n(normalAov.pixels[i * 3 + 0], normalAov.pixels[i * 3 + 1],
                           normalAov.pixels[i * 3 + 2]);
        const glm::dvec3 p = worldPosition(cam, w, h, x, y, depth);
        out.pixels[i] = visibility(p, n, radius, rays, pixelSeed(seed, i));
      }
    }
  };
  // Rows are handed out dynamically (rows near occluders are slower); each pixel's result
  // depends only on its own seed, so the thread count does not change the image.
  const uint32_t threads = std::min(std::max(1u, std::thread::hardware_concurrency()), h);
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (uint32_t k = 1; k < threads; ++k) {
    // Fewer threads only make it slower (the rows are shared), so a refused thread is fine.
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error&) {
      break;
    }
  }
  worker();
  for (std::thread& th : pool) th.join();
  return out;
}

}  // namespace gloam::reference
