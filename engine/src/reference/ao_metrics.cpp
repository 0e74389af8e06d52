#include "reference/ao_metrics.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace gloam::reference {

AoError aoError(const ImageData& ao, const ImageData& ref, const ImageData& depth) {
  const uint32_t w = depth.width, h = depth.height;
  auto d = [&](int x, int y) { return depth.pixels[size_t(y) * w + size_t(x)]; };
  // Discontinuity mask, then dilated by 2 px: the halo band where screen-space AO errs.
  std::vector<uint8_t> edge(size_t(w) * h, 0), halo(size_t(w) * h, 0);
  for (int y = 0; y < int(h); ++y)
    for (int x = 0; x < int(w); ++x) {
      const float c = d(x, y);
      for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= int(w) || ny >= int(h)) continue;
        const float n = d(nx, ny);
        if ((c > 0) != (n > 0) || std::abs(n - c) > 0.1f * std::max(c, n))
          edge[size_t(y) * w + x] = 1;
      }
    }
  for (int y = 0; y < int(h); ++y)
    for (int x = 0; x < int(w); ++x) {
      if (!edge[size_t(y) * w + x]) continue;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx >= 0 && ny >= 0 && nx < int(w) && ny < int(h)) halo[size_t(ny) * w + nx] = 1;
        }
    }
  const int band = std::max(1, int(std::lround(0.05 * std::min(w, h))));
  AoError e;
  double sum = 0, sum2 = 0, haloSum = 0, borderSum = 0;
  for (int y = 0; y < int(h); ++y)
    for (int x = 0; x < int(w); ++x) {
      const size_t i = size_t(y) * w + x;
      if (!(depth.pixels[i] > 0.0f)) continue;
      const double err = std::abs(double(ao.pixels[i]) - double(ref.pixels[i]));
      sum += err;
      sum2 += err * err;
      ++e.pixels;
      if (halo[i]) {
        haloSum += err;
        ++e.haloPixels;
      }
      if (x < band || y < band || x >= int(w) - band || y >= int(h) - band) {
        borderSum += err;
        ++e.borderPixels;
      }
    }
  if (e.pixels) {
    e.mae = sum / double(e.pixels);
    e.rmse = std::sqrt(sum2 / double(e.pixels));
  }
  if (e.haloPixels) e.haloMae = haloSum / double(e.haloPixels);
  if (e.borderPixels) e.borderMae = borderSum / double(e.borderPixels);
  return e;
}

}  // namespace gloam::reference
