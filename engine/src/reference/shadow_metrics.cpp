#include "reference/shadow_metrics.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gloam/error.hpp"

namespace gloam::reference {

ShadowError shadowError(const ImageData& engine, const ShadowVisibility& ref,
                        const ShadowMetricParams& params) {
  const uint32_t w = ref.width, h = ref.height;
  const size_t n = size_t(w) * h;
  if (engine.width != w || engine.height != h || engine.channelCount() != 1 ||
      engine.pixels.size() != n || ref.visibility.pixels.size() != n || ref.measured.size() != n ||
      ref.occluderPixels.size() != n)
    throw Error("shadowError: the shadow AOV is " + std::to_string(engine.width) + "x" +
                std::to_string(engine.height) + " with " + std::to_string(engine.channelCount()) +
                " channels; the reference is " + std::to_string(w) + "x" + std::to_string(h) +
                " (1 channel expected)");
  const std::vector<float>& r = ref.visibility.pixels;
  auto idx = [&](int x, int y) { return size_t(y) * w + size_t(x); };
  // Reference edges, then dilated by edgePixels.
  std::vector<uint8_t> edge(n, 0), nearEdge(n, 0);
  for (int y = 0; y < int(h); ++y)
    for (int x = 0; x < int(w); ++x) {
      const size_t i = idx(x, y);
      if (!ref.measured[i]) continue;
      for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= int(w) || ny >= int(h)) continue;
        const size_t j = idx(nx, ny);
        if (ref.measured[j] && (r[i] < 0.5f) != (r[j] < 0.5f)) edge[i] = 1;
      }
    }
  const int k = std::max(0, params.edgePixels);
  for (int y = 0; y < int(h); ++y)
    for (int x = 0; x < int(w); ++x) {
      if (!edge[idx(x, y)]) continue;
      for (int dy = -k; dy <= k; ++dy)
        for (int dx = -k; dx <= k; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx >= 0 && ny >= 0 && nx < int(w) && ny < int(h)) nearEdge[idx(nx, ny)] = 1;
        }
    }
  ShadowError e;
  double sum = 0.0;
  size_t pp = 0, ed = 0, acne = 0, missed = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!ref.measured[i]) continue;
    ++e.pixels;
    const double v = std::isfinite(engine.pixels[i]) ? engine.pixels[i] : 0.0;  // NaN: wrong
    const double d = v - double(r[i]);
    sum += std::abs(d);
    if (!(std::abs(d) > params.wrong)) continue;
    if (d > 0.0 && ref.occluderPixels[i] < params.contactPixels)
      ++pp;
    else if (nearEdge[i])
      ++ed;
    else if (d < 0.0)
      ++acne;
    else
      ++missed;
  }
  if (e.pixels) {
    const double px = double(e.pixels);
    e.mae = sum / px;
    e.peterPanning = double(pp) / px;
    e.edge = double(ed) / px;
    e.acne = double(acne) / px;
    e.missed = double(missed) / px;
    e.wrong = double(pp + ed + acne + missed) / px;
  }
  return e;
}

}  // namespace gloam::reference
