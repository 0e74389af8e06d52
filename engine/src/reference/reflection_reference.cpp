#include "reference/reflection_reference.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "gloam/error.hpp"
#include "reference/embree_scene.h"
#include "reference/parallel_rows.h"
#include "reference/shadow_reference.h"

namespace gloam::reference {

namespace {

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

// Base colour texel at texture coordinate st, nearest filtering with the texture's wrap modes.
const uint8_t* texel(const Texture& tex, glm::vec2 st) {
  const uint32_t x = wrapTexel(st.x, tex.width, tex.wrapU);
  const uint32_t y = wrapTexel(st.y, tex.height, tex.wrapV);
  return &tex.rgba[(size_t(y) * tex.width + x) * 4];
}

void checkAov(const ImageData& img, uint32_t w, uint32_t h, size_t channels, const char* name) {
  if (img.width != w || img.height != h || img.channelCount() != channels ||
      img.pixels.size() != size_t(w) * h * channels) {
    throw Error(std::string("ReflectionTracer::trace: ") + name + " AOV is " +
                std::to_string(img.width) + "x" + std::to_string(img.height) + " with " +
                std::to_string(img.channelCount()) + " channels; expected " + std::to_string(w) +
                "x" + std::to_string(h) + " with " + std::to_string(channels));
  }
}

// A reflecting pixel as both traces see it: its surface point, unit normal, the direction from
// the eye to it (one direction for every pixel of an orthographic camera), and the ray origin
// pushed off the surface by an epsilon relative to the point's magnitude and its view depth,
// never to 1 world unit (a 1 cm scene once lost its reflections' first 1e-4, 1 % of the
// scene, to this guard). Empty for sky, roughness at or above the cutoff, or an unusable
// normal.
struct PixelSurface {
  glm::dvec3 p, n, v, o;
  double depth = 0, eps = 0, roughness = 0;
};
std::optional<PixelSurface> pixelSurface(const Camera& cam, const ImageData& depthAov,
                                         const ImageData& normalAov, const ImageData& roughnessAov,
                                         float roughnessCutoff, size_t i, uint32_t x, uint32_t y) {
  PixelSurface s;
  s.depth = depthAov.pixels[i];
  if (!(s.depth > 0.0) || !std::isfinite(s.depth)) return std::nullopt;
  s.roughness = roughnessAov.pixels[i];
  if (!(s.roughness < roughnessCutoff)) return std::nullopt;
  s.n = glm::dvec3(normalAov.pixels[i * 3 + 0], normalAov.pixels[i * 3 + 1],
                   normalAov.pixels[i * 3 + 2]);
  const double len = glm::length(s.n);
  if (!(len > 0.0) || !std::isfinite(len)) return std::nullopt;
  s.n /= len;
  s.p = worldPosition(cam, depthAov.width, depthAov.height, x, y, s.depth);
  s.v = cam.orthographic ? glm::dvec3(cam.forward())
                         : glm::normalize(s.p - glm::dvec3(cam.position()));
  s.eps = 1e-4 * std::max(s.depth, glm::length(s.p));
  s.o = s.p + s.n * s.eps;
  return s;
}

// Whether the frame shadows any light (spot.w > 0.5: markShadowedLights): hits then cast
// shadow rays.
bool anyShadowed(const PackedLights& lights) {
  return std::any_of(lights.lights.begin(), lights.lights.end(),
                     [](const shared::GpuLight& l) { return l.spot.w > 0.5f; });
}

// A w x h float RGB layer of zeros.
ImageData rgbLayer(const char* layer, uint32_t w, uint32_t h) {
  ImageData img;
  img.layer = layer;
  img.width = w;
  img.height = h;
  img.channels = {"R", "G", "B"};
  img.type = PixelType::Float;
  img.pixels.assign(size_t(w) * h * 3, 0.0f);
  return img;
}

}  // namespace

struct ReflectionTracer::Impl {
  detail::EmbreeScene embree;  // first: it validates the scene before anything is copied
  std::vector<Material> materials;
  std::vector<Texture> textures;  // a copy: the Scene need not outlive us

  explicit Impl(const Scene& scene)
      : embree(scene, {"ReflectionTracer",
                       // Mirror rays may reach back faces (e.g. the inside of open or
                       // single-sided geometry); hitting them is what the real scene does,
                       // so culling would disagree.
                       "this Embree build culls back faces",
                       /*cornerAttributes=*/true}),
        materials(scene.materials),
        textures(scene.textures) {}

  // The colour a ray along `r` brings back from its Embree hit `rh` at `hp`: the hit
  // shaded as the reflecting point `p` sees it (base colour texture, material factors, every
  // light, shadow rays for the lights the frame shadows).
  glm::dvec3 shadeHit(const RTCRayHit& rh, glm::dvec3 r, glm::dvec3 hp, double depth,
                      glm::dvec3 p, const PackedLights& lights, const Ambient& ambient,
                      bool shadowed) const {
    // Shade the hit as the reflecting point sees it.
    const detail::EmbreeScene::Geometry& g = embree.geometry(rh.hit.geomID);
    const Material& mat = materials[g.material];
    const float u = rh.hit.u, bv = rh.hit.v;
    glm::dvec3 sn = glm::dvec3(g.normalAt(rh.hit.primID, u, bv));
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
    if (mat.baseColorTexture >= 0) {
      const Texture& tex = textures[size_t(mat.baseColorTexture)];
      const uint8_t* t = texel(tex, g.uvAt(rh.hit.primID, u, bv));
      for (int k = 0; k < 3; ++k) {
        const double cv = t[k] / 255.0;
        s.baseColor[k] *= tex.srgb ? srgbDecode(cv) : cv;
      }
    }
    // Material factors only: metallic-roughness (and normal, occlusion, emissive) textures
    // are ignored by this reference.
    s.metallic = mat.metallic;
    s.roughness = mat.roughness;
    s.emissive = glm::dvec3(mat.emissiveFactor) * double(mat.emissiveStrength);
    // Shadow rays for the lights the frame shadows (spot.w > 0.5: markShadowedLights), so the
    // reflected colour is shadowed exactly where the engine's lighting is.
    std::vector<double> vis;
    if (shadowed) {
      vis.assign(lights.lights.size(), 1.0);
      const double heps = 1e-4 * std::max(glm::length(hp), double(rh.ray.tfar) + depth);
      for (size_t k = 0; k < lights.lights.size(); ++k)
        if (lights.lights[k].spot.w > 0.5f)
          vis[k] = detail::shadowRay(embree, lights.lights[k], hp, sn, heps, nullptr);
    }
    return shade(lights, ambient, s, p, 1.0, vis);
  }
};

ReflectionTracer::ReflectionTracer(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}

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
  out.offScreen.assign(n, 0);
  out.color = rgbLayer("reflection_reference", w, h);
  if (n == 0) return out;

  const Impl& im = *impl_;
  const double aspect = double(w) / double(h);
  const glm::dmat4 view = glm::dmat4(cam.view());
  const glm::dmat4 viewProj = glm::dmat4(cam.projection(float(aspect))) * view;

  const bool shadowed = anyShadowed(lights);
  auto tracePixel = [&](size_t i, uint32_t x, uint32_t y) {
    // No surface, too rough, or no usable normal: NotReflective.
    const std::optional<PixelSurface> surface =
        pixelSurface(cam, depthAov, normalAov, roughnessAov, roughnessCutoff, i, x, y);
    if (!surface) return;
    const double depth = surface->depth, eps = surface->eps;
    const glm::dvec3 p = surface->p, o = surface->o;
    const glm::dvec3 r = glm::reflect(surface->v, surface->n);
    if (!(glm::dot(r, surface->n) > 0.0)) {
      out.cls[i] = ReflectionClass::Miss;  // grazing or back-facing: leaves into the surface
      return;
    }

    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh = detail::rayHit(o, r, eps);
    rtcIntersect1(im.embree.scene(), &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
      out.cls[i] = ReflectionClass::Miss;
      const double up = std::clamp(r.y * 0.5 + 0.5, 0.0, 1.0);
      const glm::dvec3 env = glm::mix(ambient.ground, ambient.sky, up);
      for (int k = 0; k < 3; ++k) out.color.pixels[i * 3 + k] = float(env[k]);
      return;
    }
    const glm::dvec3 hp = o + r * double(rh.ray.tfar);

    // Screen-space visibility of the hit.
    const glm::dvec4 clip = viewProj * glm::dvec4(hp, 1.0);
    // The view depth -z_view (clip.w for a perspective camera; an orthographic one has w = 1).
    const double tH = -(view * glm::dvec4(hp, 1.0)).z;
    ReflectionClass c = ReflectionClass::HiddenHit;
    out.offScreen[i] = 1;
    glm::dvec2 px(-1.0);
    if (tH > 0.0 && clip.w > 0.0) {
      px = glm::dvec2((clip.x / clip.w + 1.0) * 0.5 * w, (clip.y / clip.w + 1.0) * 0.5 * h);
      if (px.x >= 0.0 && px.x < double(w) && px.y >= 0.0 && px.y < double(h)) {
        out.offScreen[i] = 0;
        const uint32_t hx = std::min(uint32_t(px.x), w - 1);
        const uint32_t hy = std::min(uint32_t(px.y), h - 1);
        const double d = depthAov.pixels[size_t(hy) * w + hx];
        if (std::abs(tH - d) <= 0.02 * d) c = ReflectionClass::VisibleHit;  // scale-free
      }
    }
    out.cls[i] = c;
    if (c == ReflectionClass::VisibleHit) out.hitPixel[i] = glm::vec2(px);

    const glm::dvec3 col = im.shadeHit(rh, r, hp, depth, p, lights, ambient, shadowed);
    for (int k = 0; k < 3; ++k) out.color.pixels[i * 3 + k] = float(col[k]);
  };

  // Each pixel writes only its own outputs: the thread count cannot change the result.
  forEachRowParallel(h, [&](uint32_t y) {
    for (uint32_t x = 0; x < w; ++x) tracePixel(size_t(y) * w + x, x, y);
  });
  return out;
}

namespace {

// Van der Corput's radical inverse in base 2: the second coordinate of Hammersley's points.
double radicalInverse(uint32_t i) {
  i = (i << 16u) | (i >> 16u);
  i = ((i & 0x55555555u) << 1u) | ((i & 0xAAAAAAAAu) >> 1u);
  i = ((i & 0x33333333u) << 2u) | ((i & 0xCCCCCCCCu) >> 2u);
  i = ((i & 0x0F0F0F0Fu) << 4u) | ((i & 0xF0F0F0F0u) >> 4u);
  i = ((i & 0x00FF00FFu) << 8u) | ((i & 0xFF00FF00u) >> 8u);
  return double(i) * 2.3283064365386963e-10;
}

// A per-pixel shift of the point set in [0, 1)^2 (Cranley-Patterson rotation), from a hash of
// the pixel, so neighbouring pixels do not share the same sample directions.
glm::dvec2 pixelShift(uint32_t x, uint32_t y) {
  uint32_t hsh = x * 73856093u ^ y * 19349663u;
  hsh ^= hsh >> 16u, hsh *= 0x7feb352du, hsh ^= hsh >> 15u, hsh *= 0x846ca68bu, hsh ^= hsh >> 16u;
  return {double(hsh & 0xFFFFu) / 65536.0, double(hsh >> 16u) / 65536.0};
}

}  // namespace

ImageData ReflectionTracer::traceGlossy(const Camera& cam, const ImageData& depthAov,
                                        const ImageData& normalAov,
                                        const ImageData& roughnessAov, float roughnessCutoff,
                                        const PackedLights& lights, const Ambient& ambient,
                                        uint32_t samples) const {
  const uint32_t w = depthAov.width, h = depthAov.height;
  checkAov(depthAov, w, h, 1, "depth");
  checkAov(normalAov, w, h, 3, "normal");
  checkAov(roughnessAov, w, h, 1, "roughness");
  if (samples < 1 || samples > 65536)
    throw Error("ReflectionTracer::traceGlossy: samples must be 1..65536, got " +
                std::to_string(samples));
  ImageData out = rgbLayer("reflection_glossy_reference", w, h);
  const Impl& im = *impl_;
  const bool shadowed = anyShadowed(lights);
  auto tracePixel = [&](size_t i, uint32_t x, uint32_t y) {
    const std::optional<PixelSurface> surface =
        pixelSurface(cam, depthAov, normalAov, roughnessAov, roughnessCutoff, i, x, y);
    if (!surface) return;
    const double depth = surface->depth, eps = surface->eps, roughness = surface->roughness;
    const glm::dvec3 p = surface->p, n = surface->n, v = surface->v, o = surface->o;
    // GGX (alpha = roughness^2, the BRDF's) half vectors around n, the reflection of the view
    // ray about each, weighted by n.l: the lobe-filtered radiance of Karis 2013's split sum,
    // which the composite multiplies by the Fresnel term.
    const double alpha = std::max(roughness * roughness, 1e-8);
    const glm::dvec3 t = glm::normalize(std::abs(n.y) < 0.99 ? glm::cross(n, glm::dvec3(0, 1, 0))
                                                            : glm::cross(n, glm::dvec3(1, 0, 0)));
    const glm::dvec3 b = glm::cross(n, t);
    const glm::dvec2 shift = pixelShift(x, y);
    glm::dvec3 sum(0.0);
    double weight = 0.0;
    for (uint32_t k = 0; k < samples; ++k) {
      const double u1 = std::fmod((double(k) + 0.5) / double(samples) + shift.x, 1.0);
      const double u2 = std::fmod(radicalInverse(k) + shift.y, 1.0);
      const double phi = 2.0 * 3.14159265358979323846 * u1;
      const double cosT = std::sqrt((1.0 - u2) / (1.0 + (alpha * alpha - 1.0) * u2));
      const double sinT = std::sqrt(std::max(0.0, 1.0 - cosT * cosT));
      const glm::dvec3 hv = t * (sinT * std::cos(phi)) + b * (sinT * std::sin(phi)) + n * cosT;
      const glm::dvec3 l = glm::reflect(v, hv);
      const double nol = glm::dot(n, l);
      if (!(nol > 0.0)) continue;
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      RTCRayHit rh = detail::rayHit(o, l, eps);
      rtcIntersect1(im.embree.scene(), &context, &rh);
      glm::dvec3 c;
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
        c = glm::mix(ambient.ground, ambient.sky, std::clamp(l.y * 0.5 + 0.5, 0.0, 1.0));
      } else {
        c = im.shadeHit(rh, l, o + l * double(rh.ray.tfar), depth, p, lights, ambient,
                        shadowed);
      }
      sum += nol * c;
      weight += nol;
    }
    if (weight > 0.0)
      for (int k = 0; k < 3; ++k) out.pixels[i * 3 + k] = float(sum[k] / weight);
  };
  forEachRowParallel(h, [&](uint32_t y) {
    for (uint32_t x = 0; x < w; ++x) tracePixel(size_t(y) * w + x, x, y);
  });
  return out;
}

}  // namespace gloam::reference
