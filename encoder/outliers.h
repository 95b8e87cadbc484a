// Coordinates far outside the bulk of a sequence. The lattice (7.4.3) spans the bounding box of
// every frame with one step, so a single vertex at 1e30 would make the step so large that every
// other vertex falls onto one lattice point. The encoder refuses such input by default, naming
// the coordinate; on request it fits the lattice to the rest (the outliers are clamped to it)
// or keeps the full bounding box.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mesh_io.h"

namespace d3dmc::enc {

enum class OutlierPolicy {
  refuse,  // an EncodeError naming the first outlier (the default)
  fit,     // the lattice fitted to the vertices within the bounds; outliers clamped onto it
  keep,    // the lattice over everything, as if there were none
};

// A coordinate is an outlier when it lies further from the median of its axis than
// kOutlierFactor times the spread of the sequence: the largest interquartile range of the three
// axes over every vertex of every frame. Such a vertex leaves the rest of the sequence fewer
// than about log2(kOutlierFactor) bits less of the lattice.
inline constexpr double kOutlierFactor = 1000.0;

struct Outlier {
  size_t frame = 0;
  size_t vertex = 0;
  int axis = 0;  // 0 x, 1 y, 2 z
  double value = 0;
};

struct OutlierReport {
  double median[3] = {0, 0, 0};
  double spread = 0;                          // the largest interquartile range
  double low[3] = {0, 0, 0}, high[3] = {0, 0, 0};  // the bounds: median -+ kOutlierFactor x spread
  uint64_t count = 0;                         // outlying coordinates
  uint64_t vertices = 0;                      // vertex-frames with one at least
  std::vector<Outlier> first;                 // the first few, in frame and vertex order

  bool any() const { return count > 0; }
  bool inside(const std::array<double, 3>& x) const {
    return !any() || (x[0] >= low[0] && x[0] <= high[0] && x[1] >= low[1] && x[1] <= high[1] && x[2] >= low[2] &&
                      x[2] <= high[2]);
  }
};

// No outliers are found when the spread is 0 (three quarters of the vertices on one point) or
// the sequence has fewer than 4 vertex-frames.
OutlierReport find_outliers(const std::vector<meshio::Mesh>& frames);

// The same from a sequence read a frame at a time, in a few passes, so that it is never held
// whole: the quantiles are found by histograms of their leading bits, each pass narrowing them,
// until they are exact or the bounds they leave show there is no outlier. Use:
//   for each frame: add(frame)                     (the first pass)
//   while (needs_pass()) { for each frame: pass_frame(index, frame); end_pass(); }
//   report()
// With outliers, the report is find_outliers' to the bit; without, median and spread may be left
// at 0 (they are not needed then). Memory: about 2 MB of histograms, whatever the length.
class OutlierFinder {
 public:
  OutlierFinder();
  ~OutlierFinder();
  OutlierFinder(const OutlierFinder&) = delete;
  OutlierFinder& operator=(const OutlierFinder&) = delete;
  void add(const meshio::Mesh& frame);
  bool needs_pass();
  void pass_frame(size_t index, const meshio::Mesh& frame);
  void end_pass();
  const OutlierReport& report() const { return report_; }
  // The bounding box of the vertices inside the bounds (every vertex when there is no outlier);
  // false when no vertex is inside (the box is then the first vertex, as Lattice::fit has it).
  bool inside_box(double lo[3], double hi[3]) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
  OutlierReport report_;
};

// "frame 3 vertex 17: y = 1e+30 is 1.9e+30 from the median (0.52) of the sequence, 3.8e+30 times
// its spread (0.5)", and how many more there are.
std::string describe_outliers(const OutlierReport& report);

}  // namespace d3dmc::enc
