#include "refraction_report.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "reference/refraction_reference.h"

namespace gloam::cli {

namespace {

// Bilinear at continuous pixel position p (centres at +0.5), clamped to the image.
glm::dvec3 bilinear(const ImageData& img, glm::vec2 p) {
  const size_t ch = img.channelCount();
  const double tx = double(p.x) - 0.5, ty = double(p.y) - 0.5;
  const int x0 = int(std::floor(tx)), y0 = int(std::floor(ty));
  const double fx = tx - x0, fy = ty - y0;
  auto at = [&](int x, int y) {
    x = std::clamp(x, 0, int(img.width) - 1);
    y = std::clamp(y, 0, int(img.height) - 1);
    const float* v = &img.pixels[(size_t(y) * img.width + size_t(x)) * ch];
    return glm::dvec3(v[0], v[1], v[2]);
  };
  return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), fx),
                  glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), fx), fy);
}

bool onImage(const ImageData& img, glm::vec2 p) {
  return p.x >= 0.0f && p.y >= 0.0f && p.x < float(img.width) && p.y < float(img.height);
}

}  // namespace

RefractionReport refractionReport(const std::shared_ptr<Context>& ctx, const Scene& scene,
                                  const Camera& camera, const Settings& settings,
                                  const ImageData& depth) {
  RefractionReport r;
  if (scene.features().transmissionDraws == 0) return r;
  const reference::RefractionReference ref = reference::RefractionTracer(scene).trace(camera, depth);
  r.measured = true;
  if (ref.transmitting == 0) return r;
  // What the refraction pass reads: the lit opaque image, without the transmitting draws.
  Scene bare = scene;
  std::erase_if(bare.draws, [&](const Draw& d) { return scene.transmits(d.material); });
  bare.touchGeometry();
  Settings s = settings;
  s.aovs = AovSet::of({});
  const ImageData lit = Renderer(ctx, s).render(bare, camera).beauty;
  // The figures over the pixels of one material (all when `only` is ~0u).
  auto measure = [&](RefractionReport& out, uint32_t only) {
    std::vector<double> shifts;
    double err = 0, errChord = 0, norm = 0, chordShift = 0;
    uint32_t counts[6] = {};
    for (size_t i = 0; i < ref.cls.size(); ++i) {
      if (ref.cls[i] == reference::RefractionClass::NotTransmitting) continue;
      if (only != ~0u && ref.material[i] != only) continue;
      ++counts[size_t(ref.cls[i])];
      if (ref.cls[i] != reference::RefractionClass::Visible) continue;
      const glm::vec2 truth = ref.truePixel[i];
      const glm::dvec3 want = bilinear(lit, truth);
      norm += glm::dot(want, want);
      // A model point off the image is read at the pixel straight behind (the engine's fade).
      const glm::vec2 straight(float(i % lit.width) + 0.5f, float(i / lit.width) + 0.5f);
      const glm::vec2 model = onImage(lit, ref.modelPixel[i]) ? ref.modelPixel[i] : straight;
      const glm::vec2 chord = onImage(lit, ref.chordPixel[i]) ? ref.chordPixel[i] : straight;
      shifts.push_back(glm::length(glm::dvec2(model - truth)));
      chordShift += glm::length(glm::dvec2(chord - truth));
      const glm::dvec3 a = bilinear(lit, model) - want, b = bilinear(lit, chord) - want;
      err += glm::dot(a, a);
      errChord += glm::dot(b, b);
    }
    using C = reference::RefractionClass;
    uint32_t total = 0;
    for (size_t c = 1; c < 6; ++c) total += counts[c];
    out.measured = true;
    out.pixels = total;
    if (total == 0) return;
    const double n = double(total);
    out.visible = counts[size_t(C::Visible)] / n;
    out.hidden = counts[size_t(C::Hidden)] / n;
    out.offScreen = counts[size_t(C::OffScreen)] / n;
    out.miss = counts[size_t(C::Miss)] / n;
    out.internal = counts[size_t(C::Internal)] / n;
    if (shifts.empty()) return;
    double sum = 0;
    for (double v : shifts) sum += v;
    out.meanShiftPx = sum / double(shifts.size());
    out.chordMeanShiftPx = chordShift / double(shifts.size());
    std::sort(shifts.begin(), shifts.end());
    out.p95ShiftPx = shifts[std::min(shifts.size() - 1, size_t(0.95 * double(shifts.size())))];
    out.colorRmse = norm > 0 ? std::sqrt(err / norm) : 0.0;
    out.chordColorRmse = norm > 0 ? std::sqrt(errChord / norm) : 0.0;
  };
  measure(r, ~0u);
  std::vector<bool> seen(scene.materials.size(), false);
  for (size_t i = 0; i < ref.cls.size(); ++i)
    if (ref.cls[i] != reference::RefractionClass::NotTransmitting) seen[ref.material[i]] = true;
  for (uint32_t m = 0; m < seen.size(); ++m) {
    if (!seen[m]) continue;
    RefractionReport one;
    one.material = scene.materials[m].name;
    measure(one, m);
    r.perMaterial.push_back(std::move(one));
  }
  return r;
}

void writeRefraction(JsonWriter& j, const RefractionReport& r) {
  if (!r.measured) return;
  j.beginObject(r.material.empty() ? "refraction" : r.material).value("pixels", uint64_t(r.pixels));
  j.value("visible", r.visible).value("hidden", r.hidden).value("off_screen", r.offScreen);
  j.value("miss", r.miss).value("internal", r.internal);
  j.value("slab_mean_shift_px", r.meanShiftPx).value("slab_p95_shift_px", r.p95ShiftPx);
  j.value("slab_color_rmse", r.colorRmse);
  j.value("chord_mean_shift_px", r.chordMeanShiftPx).value("chord_color_rmse", r.chordColorRmse);
  if (!r.perMaterial.empty()) {
    j.beginObject("materials");
    for (const RefractionReport& m : r.perMaterial) writeRefraction(j, m);
    j.endObject();
  }
  j.endObject();
}

}  // namespace gloam::cli
