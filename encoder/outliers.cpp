#include "outliers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace d3dmc::enc {

namespace {

constexpr size_t kOutliersKept = 8;

// The value of rank `k` (0-based) of `values`, which it reorders.
double rank(std::vector<double>& values, size_t k) {
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
  return values[k];
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

}  // namespace

OutlierReport find_outliers(const std::vector<meshio::Mesh>& frames) {
  OutlierReport report;
  size_t total = 0;
  for (const meshio::Mesh& frame : frames) total += frame.positions.size();
  if (total < 4) return report;
  std::vector<double> values(total);
  double spread = 0;
  for (int c = 0; c < 3; ++c) {
    size_t i = 0;
    for (const meshio::Mesh& frame : frames)
      for (const auto& x : frame.positions) values[i++] = x[c];
    const double q1 = rank(values, (total - 1) / 4);
    const double q3 = rank(values, (3 * (total - 1) + 3) / 4);
    report.median[c] = rank(values, (total - 1) / 2);
    spread = std::max(spread, q3 - q1);
  }
  report.spread = spread;
  if (!(spread > 0) || !std::isfinite(spread)) return report;
  for (int c = 0; c < 3; ++c) {
    report.low[c] = report.median[c] - kOutlierFactor * spread;
    report.high[c] = report.median[c] + kOutlierFactor * spread;
  }
  for (size_t f = 0; f < frames.size(); ++f)
    for (size_t v = 0; v < frames[f].positions.size(); ++v) {
      bool outlying = false;
      for (int c = 0; c < 3; ++c) {
        const double x = frames[f].positions[v][c];
        if (x >= report.low[c] && x <= report.high[c]) continue;
        outlying = true;
        ++report.count;
        if (report.first.size() < kOutliersKept) report.first.push_back({f, v, c, x});
      }
      report.vertices += outlying;
    }
  return report;
}

std::string describe_outliers(const OutlierReport& report) {
  if (report.first.empty()) return "no outliers";
  const Outlier& o = report.first.front();
  static constexpr const char* axis_names[] = {"x", "y", "z"};
  const double distance = std::fabs(o.value - report.median[o.axis]);
  std::string text = "frame " + std::to_string(o.frame) + " vertex " + std::to_string(o.vertex) + ": " +
                     axis_names[o.axis] + " = " + number(o.value) + " lies " + number(distance) +
                     " from the median " + axis_names[o.axis] + " (" + number(report.median[o.axis]) +
                     "), " + number(distance / report.spread) + " times the spread of the sequence (" +
                     number(report.spread) + ", the largest interquartile range)";
  if (report.count > 1)
    text += "; " + std::to_string(report.count - 1) + " more coordinate" + (report.count > 2 ? "s" : "") +
            " beyond " + number(kOutlierFactor) + " times the spread, in " + std::to_string(report.vertices) +
            " vertex-frame" + (report.vertices > 1 ? "s" : "") + " in all";
  return text;
}

}  // namespace d3dmc::enc
