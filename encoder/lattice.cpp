#include "lattice.h"

#include <algorithm>
#include <cmath>

namespace d3dmc::enc {

Lattice Lattice::fit(const std::vector<meshio::Mesh>& frames, int bits, const OutlierReport* within) {
  double lo[3], hi[3];
  bool first = true;
  for (const meshio::Mesh& frame : frames)
    for (const auto& x : frame.positions) {
      if (within && !within->inside(x)) continue;
      if (first) {
        for (int c = 0; c < 3; ++c) lo[c] = hi[c] = x[c];
        first = false;
      }
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], x[c]);
        hi[c] = std::max(hi[c], x[c]);
      }
    }
  if (first) for (int c = 0; c < 3; ++c) lo[c] = hi[c] = frames.at(0).positions.at(0)[c];
  return from_box(lo, hi, bits);
}

Lattice Lattice::from_box(const double lo[3], const double hi[3], int bits) {
  Lattice lattice;
  lattice.bits = bits;
  double extent = 0;
  for (int c = 0; c < 3; ++c) {
    lattice.origin[c] = lo[c];
    extent = std::max(extent, hi[c] - lo[c]);
  }
  lattice.step = extent > 0 ? extent / double((int64_t{1} << bits) - 1) : 1.0;
  return lattice;
}

LatticePoint Lattice::to_lattice(const std::array<double, 3>& x) const {
  const double max = double((int64_t{1} << bits) - 1);
  LatticePoint p;
  for (int c = 0; c < 3; ++c) p[c] = int32_t(std::clamp(std::round((x[c] - origin[c]) / step), 0.0, max));
  return p;
}

}  // namespace d3dmc::enc
