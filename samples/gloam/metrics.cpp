#include "metrics.h"

#include <algorithm>
#include <cmath>

namespace gloam::cli {

Summary summarize(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return s;
}

double relativeRmse(const ImageData& img, const ImageData& fwd, const ImageData& depth) {
  double err = 0, ref = 0;
  for (size_t i = 0; i < depth.pixels.size(); ++i) {
    if (!(depth.pixels[i] > 0.0f)) continue;
    for (size_t c = 0; c < 3; ++c) {
      const double a = img.pixels[i * 4 + c], b = fwd.pixels[i * 4 + c];
      err += (a - b) * (a - b);
      ref += b * b;
    }
  }
  return ref > 0 ? std::sqrt(err / ref) : 0.0;
}

TranslucentReference translucentReference(const std::shared_ptr<Context>& ctx, const Scene& scene,
                                          const Camera& camera, const Settings& settings) {
  TranslucentReference r;
  if (scene.features().blendDraws == 0) return r;
  Settings all = settings;
  all.translucentLights = 1024;
  all.aovs = AovSet::of({});
  r.full = Renderer(ctx, all).render(scene, camera).beauty;
  Scene opaque = scene;
  std::erase_if(opaque.draws, [&](const Draw& d) {
    return scene.materials[d.material].alphaMode == AlphaMode::Blend || scene.transmits(d.material);
  });
  opaque.touchGeometry();
  const Frame bare = Renderer(ctx, all).render(opaque, camera);
  r.covered.resize(r.full.pixels.size() / 4);
  for (size_t i = 0; i < r.covered.size(); ++i)
    for (size_t c = 0; c < 3; ++c)
      if (r.full.pixels[i * 4 + c] != bare.beauty.pixels[i * 4 + c]) r.covered[i] = true;
  return r;
}

double translucentRmse(const TranslucentReference& r, const Frame& frame) {
  if (r.full.pixels.empty()) return -1.0;
  double err = 0, ref = 0;
  for (size_t i = 0; i < r.covered.size(); ++i) {
    if (!r.covered[i]) continue;
    for (size_t c = 0; c < 3; ++c) {
      const double d = double(frame.beauty.pixels[i * 4 + c]) - r.full.pixels[i * 4 + c];
      err += d * d;
      ref += double(r.full.pixels[i * 4 + c]) * r.full.pixels[i * 4 + c];
    }
  }
  return ref > 0 ? std::sqrt(err / ref) : 0.0;
}

double translucentRmse(const std::shared_ptr<Context>& ctx, const Scene& scene,
                       const Camera& camera, const Settings& settings, const Frame& frame) {
  return translucentRmse(translucentReference(ctx, scene, camera, settings), frame);
}

// Rougher pixels jitter their ray (by roughness^2) away from the reference's mirror ray;
// hit positions are compared only where the two coincide.
constexpr float kMirrorRoughness = 0.1f;

reference::Ambient referenceAmbient(const Settings& s) {
  reference::Ambient a;
  for (int c = 0; c < 3; ++c) {
    a.sky[c] = s.ambientSky[c];
    a.ground[c] = s.ambientGround[c];
  }
  return a;
}

const char* caseName(int c) {
  static const char* names[SsrError::kCases] = {"visible", "occluded", "off_screen", "miss"};
  return c >= 0 && c < SsrError::kCases ? names[c] : "?";
}

SsrError ssrError(const Frame& f, const reference::ReflectionReference& ref,
                  const ImageData& roughness) {
  SsrError e;
  size_t within[SsrError::kCases] = {};
  size_t visible = 0, found = 0, hits = 0, rays = 0;
  double err = 0, norm = 0, iterations = 0;
  const ImageData& h = f.reflectionHits;
  const ImageData* refl = f.find(Aov::Reflection);
  for (size_t i = 0; i < ref.cls.size(); ++i) {
    if (ref.cls[i] == reference::ReflectionClass::NotReflective) continue;
    if (roughness.pixels[i] > kMirrorRoughness) continue;
    ++rays;
    iterations += h.pixels[i * 3 + 2];
    const glm::vec2 hit(h.pixels[i * 3], h.pixels[i * 3 + 1]);
    const bool isVisible = ref.cls[i] == reference::ReflectionClass::VisibleHit;
    const bool ssrHit = hit.x >= 0.0f;
    const bool ok = isVisible && ssrHit && glm::length(hit - ref.hitPixel[i]) <= 2.0f;
    visible += isVisible;
    hits += ssrHit;
    found += ok;
    const int kase = isVisible ? SsrError::kVisible
                     : ref.cls[i] == reference::ReflectionClass::Miss
                         ? SsrError::kMiss
                         : ref.cls[i] == reference::ReflectionClass::HiddenHit
                               ? (ref.offScreen[i] ? SsrError::kOffScreen : SsrError::kOccluded)
                               : -1;
    if (kase >= 0 && refl) {
      const bool kept = refl->pixels[i * 4 + 3] > 0.0f;
      double top = 0.1, worst = 0.0;
      for (size_t c = 0; c < 3; ++c) top = std::max(top, double(ref.color.pixels[i * 3 + c]));
      for (size_t c = 0; c < 3; ++c) {
        const double got = kept ? double(refl->pixels[i * 4 + c]) : 0.0;
        worst = std::max(worst, std::abs(got - ref.color.pixels[i * 3 + c]));
      }
      ++e.pixels[kase];
      within[kase] += worst <= 0.1 * top;
    }
    // Colour where both hit and the hit was kept (a faded-out hit, weight 0, stores no colour).
    if (ok && refl && refl->pixels[i * 4 + 3] > 0.0f)
      for (size_t c = 0; c < 3; ++c) {
        const double d = double(refl->pixels[i * 4 + c]) - ref.color.pixels[i * 3 + c];
        err += d * d;
        norm += double(ref.color.pixels[i * 3 + c]) * ref.color.pixels[i * 3 + c];
      }
  }
  e.recall = visible ? double(found) / double(visible) : 1.0;
  e.precision = hits ? double(found) / double(hits) : 1.0;
  e.colorRmse = norm > 0 ? std::sqrt(err / norm) : 0.0;
  e.meanIterations = rays ? iterations / double(rays) : 0.0;
  for (int c = 0; c < SsrError::kCases; ++c)
    e.within[c] = e.pixels[c] ? double(within[c]) / double(e.pixels[c]) : 0.0;
  return e;
}

double glossyRmse(const ImageData& reflection, const ImageData& glossy, const ImageData& roughness,
                  float cutoff) {
  double err = 0, norm = 0;
  for (size_t i = 0; i < roughness.pixels.size(); ++i) {
    const float r = roughness.pixels[i];
    if (!(r > kMirrorRoughness && r < cutoff) || !(reflection.pixels[i * 4 + 3] > 0.0f)) continue;
    for (size_t c = 0; c < 3; ++c) {
      const double d = double(reflection.pixels[i * 4 + c]) - glossy.pixels[i * 3 + c];
      err += d * d;
      norm += double(glossy.pixels[i * 3 + c]) * glossy.pixels[i * 3 + c];
    }
  }
  return norm > 0 ? std::sqrt(err / norm) : 0.0;
}

}  // namespace gloam::cli
