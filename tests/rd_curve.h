// Rate-distortion points of the tests' encodes and the rate of a curve at a distortion.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace d3dmc::test {

struct RdPoint {
  double bits;   // the rate a test compares
  double error;  // d_m, input units
};

// Whether error lies within the distortions a curve measured.
inline bool within(const std::vector<RdPoint>& points, double error) {
  const auto [lo, hi] = std::minmax_element(points.begin(), points.end(),
                                            [](const RdPoint& a, const RdPoint& b) { return a.error < b.error; });
  return !points.empty() && lo->error <= error && error <= hi->error;
}

// The rate of a curve at a distortion, interpolated in log-rate over its lower convex hull (a
// point of less distortion counts at its own rate).
inline double rate_at(std::vector<RdPoint> points, double error) {
  std::sort(points.begin(), points.end(), [](const RdPoint& a, const RdPoint& b) { return a.error < b.error; });
  double best = 1e300;
  for (size_t i = 0; i < points.size(); ++i) {
    if (points[i].error <= error) best = std::min(best, points[i].bits);
    for (size_t j = i + 1; j < points.size(); ++j)
      if (points[i].error <= error && error <= points[j].error && points[j].error > points[i].error) {
        const double t = (error - points[i].error) / (points[j].error - points[i].error);
        best = std::min(best, std::exp(std::log(points[i].bits) * (1 - t) + std::log(points[j].bits) * t));
      }
  }
  return best;
}

}  // namespace d3dmc::test
