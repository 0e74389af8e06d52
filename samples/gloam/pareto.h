#pragma once
// The Pareto front of (cost, error) points, both to be minimized (docs/tradeoffs.md).
#include <algorithm>
#include <vector>

namespace gloam::cli {

struct ParetoPoint {
  double cost = 0, error = 0;
};

// true where no other point is at least as good on both axes and better on one.
inline std::vector<bool> paretoFront(const std::vector<ParetoPoint>& p) {
  std::vector<bool> front(p.size(), true);
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = 0; j < p.size() && front[i]; ++j)
      if (j != i && p[j].cost <= p[i].cost && p[j].error <= p[i].error &&
          (p[j].cost < p[i].cost || p[j].error < p[i].error))
        front[i] = false;
  return front;
}

// How far a point is behind the front: the largest m such that some other point is cheaper
// by at least m x cost AND more accurate by at least m x error (relative). 0 on or next to
// the front; 0.2 = another setting is both 20 % faster and 20 % more accurate. An error of
// 0 cannot be beaten on error, so such a point has margin 0.
inline std::vector<double> frontMargins(const std::vector<ParetoPoint>& p) {
  std::vector<double> margin(p.size(), 0.0);
  for (size_t i = 0; i < p.size(); ++i) {
    if (!(p[i].cost > 0) || !(p[i].error > 0)) continue;
    for (size_t j = 0; j < p.size(); ++j) {
      if (j == i) continue;
      const double byCost = (p[i].cost - p[j].cost) / p[i].cost;
      const double byError = (p[i].error - p[j].error) / p[i].error;
      margin[i] = std::max(margin[i], std::min(byCost, byError));
    }
  }
  return margin;
}

}  // namespace gloam::cli
