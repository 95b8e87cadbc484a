// The integer lattice of a sequence (7.4.3): how input coordinates map to lattice points and back.
#pragma once

#include <array>
#include <vector>

#include "canonical.h"
#include "mesh_io.h"
#include "outliers.h"

namespace d3dmc::enc {

// One step for all axes, so that distances keep their proportions: the bounding box of every
// frame, its longest side spanning 2^bits - 1 steps.
struct Lattice {
  double origin[3] = {0, 0, 0};
  double step = 1;
  int bits = 0;

  // With `within`, only the vertices inside its bounds count (OutlierPolicy::fit).
  static Lattice fit(const std::vector<meshio::Mesh>& frames, int bits, const OutlierReport* within = nullptr);
  // The same from the bounding box: origin lo, the longest side of [lo, hi] 2^bits - 1 steps.
  static Lattice from_box(const double lo[3], const double hi[3], int bits);
  // The nearest lattice point, clamped to [0, 2^bits - 1].
  LatticePoint to_lattice(const std::array<double, 3>& x) const;
  std::array<double, 3> to_input(const LatticePoint& p) const {
    return {origin[0] + step * p[0], origin[1] + step * p[1], origin[2] + step * p[2]};
  }
};

}  // namespace d3dmc::enc
