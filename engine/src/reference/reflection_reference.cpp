#include "reference/reflection_reference.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "gloam/error.hpp"

namespace gloam::reference {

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

// Texel coordinate along one axis for texture coordinate s, nearest filtering.
uint32_t wrapTexel(float s, uint32_t size, TextureWrap wrap) {
  float f = s;
  switch (wrap) {
    case TextureWrap::Repeat:
      f = s - std::floor(s);
      break;
    case TextureWrap::ClampToEdge:
      f = std::clamp(s, 0.0f, 1.0f);
      break;
    case TextureWrap::MirroredRepeat: {
      const float m = s - 2.0f * std::floor(s * 0.5f);  // [0, 2)
      f = m <= 1.0f ? m : 2.0f - m;
      break;
    }
  }
  if (!std::isfinite(f)) f = 0.0f;
  return std::min(uint32_t(std::max(f, 0.0f) * float(size)), size - 1);
}

double srgbDecode(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// What shading a hit needs of one draw, per triangle corner (3 per triangle), in world space.
// For alpha-tested MASK draws the same record feeds the filter (geometry user pointer), so
// records must not move once attached (hence unique_ptr).
struct GeomData {
  uint32_t material = 0;
  std::vector<glm::vec3> normal;  // world-space shading normals (not normalised)
  std::vector<glm::vec2> uv;
  const Texture* baseTex = nullptr;  // base colour texture, or null
  float factorAlpha = 1.0f;
  float cutoff = 0.5f;

  glm::vec2 uvAt(uint32_t prim, float u, float v) const {
    const glm::vec2* t = &uv[size_t(prim) * 3];
    return (1.0f - u - v) * t[0] + u * t[1] + v * t[2];
  }
  const uint8_t* texel(glm::vec2 st) const {
    const uint32_t x = wrapTexel(st.x, baseTex->width, baseTex->wrapU);
    const uint32_t y = wrapTexel(st.y, baseTex->height, baseTex->wrapV);
    return &baseTex->rgba[(size_t(y) * baseTex->width + x) * 4];
  }
  // The alpha test of AoReference's AlphaMask (repeat wrap, nearest texel).
  bool opaqueAt(uint32_t prim, float u, float v) const {
    const glm::vec2 st = uvAt(prim, u, v);
    const float fu = st.x - std::floor(st.x), fv = st.y - std::floor(st.y);
    const uint32_t x = std::min(uint32_t(fu * float(baseTex->width)), baseTex->width - 1);
    const uint32_t y = std::min(uint32_t(fv * float(baseTex->height)), baseTex->height - 1);
    const float a =
        factorAlpha * (float(baseTex->rgba[(size_t(y) * baseTex->width + x) * 4 + 3]) / 255.0f);
    return !(a < cutoff);
  }
};

void alphaFilter(const RTCFilterFunctionNArguments* args) {
  const auto* g = static_cast<const GeomData*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    const float u = RTCHitN_u(args->hit, args->N, i);
    const float v = RTCHitN_v(args->hit, args->N, i);
    if (!g->opaqueAt(prim, u, v)) args->valid[i] = 0;
  }
}

struct GeometryRef {
  RTCGeometry geometry;
  ~GeometryRef() {
    if (geometry) rtcReleaseGeometry(geometry);
  }
};

void checkAov(const ImageData& img, uint32_t w, uint32_t h, size_t channels, const char* name) {
  if (img.width != w || img.height != h || img.channelCount() != channels ||
      img.pixels.size() != size_t(w) * h * channels) {
    throw Error(std::string("ReflectionTracer::trace: ") + name + " AOV is " +
                std::to_string(img.width) + "x" + std::to_string(img.height) + " with " +
                std::to_string(img.channelCount()) + " channels; expected " + std::to_string(w) +
                "x" + std::to_string(h) + " with " + std::to_string(channels));
  }
}

}  // namespace

struct ReflectionTracer::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<Material> materials;
  std::vector<std::unique_ptr<GeomData>> geoms;  // indexed by Embree geometry id
  std::vector<Texture> textures;                 // a copy: the Scene need not outlive us

  std::mutex errorMutex;
  std::string lastMessage;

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
    throw Error("ReflectionTracer: " + what + " failed: " + errorName(e) +
                (message.empty() ? "" : " (" + message + ")"));
  }

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

ReflectionTracer::ReflectionTracer(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  scene.validate();
  Impl& im = *impl_;
  im.materials = scene.materials;
  im.textures = scene.textures;
  im.device = rtcNewDevice(nullptr);
  if (!im.device) {
    throw Error(std::string("ReflectionTracer: rtcNewDevice failed: ") +
                errorName(rtcGetDeviceError(nullptr)));
  }
  rtcSetDeviceErrorFunction(im.device, &Impl::onError, &im);
  // Mirror rays may reach back faces (e.g. the inside of open or single-sided geometry);
  // hitting them is what the real scene does, so culling would disagree.
  if (rtcGetDeviceProperty(im.device, RTC_DEVICE_PROPERTY_BACKFACE_CULLING_ENABLED) != 0) {
    throw Error("ReflectionTracer: this Embree build culls back faces");
  }
  const bool filterSupported =
      rtcGetDeviceProperty(im.device, RTC_DEVICE_PROPERTY_FILTER_FUNCTION_SUPPORTED) != 0;

  im.scene = rtcNewScene(im.device);
  im.check("rtcNewScene");
  rtcSetSceneBuildQuality(im.scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(im.scene, RTC_SCENE_FLAG_ROBUST);

  for (size_t di = 0; di < scene.draws.size(); ++di) {
    const Draw& draw = scene.draws[di];
    const Material& mat = scene.materials[draw.material];
    const Mesh& mesh = scene.meshes[draw.mesh];
    if (mat.alphaMode == AlphaMode::Blend) continue;  // not in the G-buffer: SSR cannot see it
    if (mesh.indices.empty()) continue;
    const bool textured = mat.baseColorTexture >= 0;
    if (mat.alphaMode == AlphaMode::Mask && !textured && mat.baseColorFactor.a < mat.alphaCutoff)
      continue;  // discarded everywhere
    const bool alphaTested = mat.alphaMode == AlphaMode::Mask && textured;
    if (alphaTested && !filterSupported) {
      throw Error("ReflectionTracer: draw " + std::to_string(di) +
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
      throw Error("ReflectionTracer: rtcSetNewGeometryBuffer for " + what + " returned null");
    }
    const glm::dmat4 xf(draw.transform);
    const glm::dmat3 nxf = glm::transpose(glm::inverse(glm::dmat3(xf)));
    for (size_t k = 0; k < mesh.vertices.size(); ++k) {
      const glm::dvec4 w = xf * glm::dvec4(glm::dvec3(mesh.vertices[k].position), 1.0);
      vb[k * 3 + 0] = float(w.x);
      vb[k * 3 + 1] = float(w.y);
      vb[k * 3 + 2] = float(w.z);
    }
    std::copy(mesh.indices.begin(), mesh.indices.end(), ib);

    auto data = std::make_unique<GeomData>();
    data->material = draw.material;
    data->normal.resize(triangles * 3);
    data->uv.resize(triangles * 3);
    for (size_t k = 0; k < triangles * 3; ++k) {
      const Vertex& vx = mesh.vertices[mesh.indices[k]];
      data->normal[k] = glm::vec3(nxf * glm::dvec3(vx.normal));
      data->uv[k] = vx.uv;
    }
    if (textured) data->baseTex = &im.textures[size_t(mat.baseColorTexture)];
    data->factorAlpha = mat.baseColorFactor.a;
    data->cutoff = mat.alphaCutoff;
    rtcSetGeometryUserData(geom, data.get());
    if (alphaTested) {
      rtcSetGeometryIntersectFilterFunction(geom, &alphaFilter);
      rtcSetGeometryOccludedFilterFunction(geom, &alphaFilter);
    }
    rtcCommitGeometry(geom);
    const unsigned id = rtcAttachGeometry(im.scene, geom);
    im.check("building " + what);
    if (im.geoms.size() <= id) im.geoms.resize(size_t(id) + 1);
    im.geoms[id] = std::move(data);
  }
  rtcCommitScene(im.scene);
  im.check("rtcCommitScene");
}

ReflectionTracer::~ReflectionTracer() = default;

ReflectionReference ReflectionTracer::trace(const Camera& cam, const ImageData& depthAov,
                                            const ImageData& normalAov,
                                            const ImageData& roughnessAov, float roughnessCutoff,
                                            const PackedLights& lights,
                                            const Ambient& ambient) const {
  const uint32_t w = depthAov.width, h = depthAov.height;
  checkAov(depthAov, w, h, 1, "depth");
  checkAov(normalAov, w, h, 3, "normal");
  checkAov(roughnessAov, w, h, 1, "roughness");

  ReflectionReference out;
  const size_t n = size_t(w) * h;
  out.cls.assign(n, ReflectionClass::NotReflective);
  out.hitPixel.assign(n, glm::vec2(-1.0f));
  out.color.layer = "reflection_reference";
  out.color.width = w;
  out.color.height = h;
  out.color.channels = {"R", "G", "B"};
  out.color.type = PixelType::Float;
  out.color.pixels.assign(n * 3, 0.0f);
  if (n == 0) return out;

  const Impl& im = *impl_;
  const glm::dvec3 camPos(cam.position());
  const double aspect = double(w) / double(h);
  const glm::dmat4 viewProj = glm::dmat4(cam.projection(float(aspect))) * glm::dmat4(cam.view());

  auto tracePixel = [&](size_t i, uint32_t x, uint32_t y) {
    const double depth = depthAov.pixels[i];
    if (!(depth > 0.0) || !std::isfinite(depth)) return;
    if (!(roughnessAov.pixels[i] < roughnessCutoff)) return;
    glm::dvec3 nrm(normalAov.pixels[i * 3 + 0], normalAov.pixels[i * 3 + 1],
                   normalAov.pixels[i * 3 + 2]);
    const double len = glm::length(nrm);
    if (!(len > 0.0) || !std::isfinite(len)) return;  // no usable surface: NotReflective
    nrm /= len;
    const glm::dvec3 p = worldPosition(cam, w, h, x, y, depth);
    const glm::dvec3 v = glm::normalize(p - camPos);
    const glm::dvec3 r = glm::reflect(v, nrm);
    if (!(glm::dot(r, nrm) > 0.0)) {
      out.cls[i] = ReflectionClass::Miss;  // grazing or back-facing: leaves into the surface
      return;
    }
    const double eps = 1e-4 * std::max(1.0, glm::length(p));
    const glm::dvec3 o = p + nrm * eps;

    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    rh.ray.org_x = float(o.x);
    rh.ray.org_y = float(o.y);
    rh.ray.org_z = float(o.z);
    rh.ray.tnear = float(eps);
    rh.ray.dir_x = float(r.x);
    rh.ray.dir_y = float(r.y);
    rh.ray.dir_z = float(r.z);
    rh.ray.time = 0.0f;
    rh.ray.tfar = 1e30f;
    rh.ray.mask = ~0u;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(im.scene, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
      out.cls[i] = ReflectionClass::Miss;
      return;
    }
    const glm::dvec3 hp = o + r * double(rh.ray.tfar);

    // Screen-space visibility of the hit.
    const glm::dvec4 clip = viewProj * glm::dvec4(hp, 1.0);
    const double tH = clip.w;  // = -z_view
    ReflectionClass c = ReflectionClass::HiddenHit;
    glm::dvec2 px(-1.0);
    if (tH > 0.0) {
      px = glm::dvec2((clip.x / tH + 1.0) * 0.5 * w, (clip.y / tH + 1.0) * 0.5 * h);
      if (px.x >= 0.0 && px.x < double(w) && px.y >= 0.0 && px.y < double(h)) {
        const uint32_t hx = std::min(uint32_t(px.x), w - 1);
        const uint32_t hy = std::min(uint32_t(px.y), h - 1);
        const double d = depthAov.pixels[size_t(hy) * w + hx];
        if (std::abs(tH - d) <= 0.02 * d + 1e-3) c = ReflectionClass::VisibleHit;
      }
    }
    out.cls[i] = c;
    if (c == ReflectionClass::VisibleHit) out.hitPixel[i] = glm::vec2(px);

    // Shade the hit as the reflecting point sees it.
    const GeomData& g = *im.geoms[rh.hit.geomID];
    const Material& mat = im.materials[g.material];
    const float u = rh.hit.u, bv = rh.hit.v;
    const glm::vec3* tn = &g.normal[size_t(rh.hit.primID) * 3];
    glm::dvec3 sn = glm::dvec3((1.0f - u - bv) * tn[0] + u * tn[1] + bv * tn[2]);
    double snLen = glm::length(sn);
    if (!(snLen > 0.0) || !std::isfinite(snLen)) {
      sn = glm::dvec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);  // geometric normal
      snLen = glm::length(sn);
    }
    sn = snLen > 0.0 ? sn / snLen : -r;
    if (glm::dot(sn, r) > 0.0) sn = -sn;  // face the ray origin

    Surface s;
    s.position = hp;
    s.normal = sn;
    s.baseColor = glm::dvec3(glm::vec3(mat.baseColorFactor));
    if (g.baseTex) {
      const uint8_t* t = g.texel(g.uvAt(rh.hit.primID, u, bv));
      for (int k = 0; k < 3; ++k) {
        const double cv = t[k] / 255.0;
        s.baseColor[k] *= g.baseTex->srgb ? srgbDecode(cv) : cv;
      }
    }
    // Material factors only: metallic-roughness (and normal, occlusion, emissive) textures
    // are ignored by this reference.
    s.metallic = mat.metallic;
    s.roughness = mat.roughness;
    s.emissive = glm::dvec3(mat.emissiveFactor) * double(mat.emissiveStrength);
    const glm::dvec3 col = shade(lights, ambient, s, p, 1.0);
    for (int k = 0; k < 3; ++k) out.color.pixels[i * 3 + k] = float(col[k]);
  };

  std::atomic<uint32_t> nextRow{0};
  auto worker = [&] {
    for (uint32_t y = nextRow.fetch_add(1); y < h; y = nextRow.fetch_add(1))
      for (uint32_t x = 0; x < w; ++x) tracePixel(size_t(y) * w + x, x, y);
  };
  // Each pixel writes only its own outputs and depends on nothing else: the thread count
  // cannot change the result.
  const uint32_t threads = std::min(std::max(1u, std::thread::hardware_concurrency()), h);
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (uint32_t k = 1; k < threads; ++k) {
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
