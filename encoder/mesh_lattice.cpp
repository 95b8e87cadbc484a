#include "mesh_lattice.h"

#include <algorithm>
#include <cmath>

#include "syntax.h"

namespace d3dmc::enc {

int32_t MeshLattice::snap(int64_t x, int c) const {
  const int64_t t = x > origin[c] ? x - origin[c] : 0;
  const int64_t k = (2 * (t << kMeshLatticePeriodShift) + period[c]) / (2 * period[c]);
  return point(k, c);
}

int32_t MeshLattice::point(int64_t k, int c) const {
  const int64_t y = origin[c] + ((k * period[c] + (int64_t{1} << (kMeshLatticePeriodShift - 1))) >> kMeshLatticePeriodShift);
  return int32_t(std::min(y, lattice_max));
}

namespace {

struct AxisGrid {
  double origin = 0, period = 0;
  std::vector<int64_t> index;  // per vertex
};

std::optional<AxisGrid> axis_grid(const meshio::Mesh& frame, int c) {
  std::vector<double> values(frame.positions.size());
  for (size_t v = 0; v < values.size(); ++v) values[v] = frame.positions[v][c];
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  if (values.size() < 3) return std::nullopt;
  double smallest = INFINITY;
  for (size_t i = 1; i < values.size(); ++i) smallest = std::min(smallest, values[i] - values[i - 1]);
  const double span = values.back() - values.front();
  if (!(smallest > 0) || span / smallest > 65536) return std::nullopt;
  AxisGrid grid;
  grid.origin = values.front();
  // The period by least squares over the indices the smallest gap gives, then checked.
  double period = smallest;
  for (int pass = 0; pass < 2; ++pass) {
    double xk = 0, kk = 0;
    for (const double x : values) {
      const double k = std::round((x - grid.origin) / period);
      xk += (x - grid.origin) * k;
      kk += k * k;
    }
    period = xk / kk;
  }
  grid.period = period;
  grid.index.resize(frame.positions.size());
  for (size_t v = 0; v < frame.positions.size(); ++v) {
    const double x = frame.positions[v][c] - grid.origin;
    const double k = std::round(x / period);
    if (std::abs(x - k * period) > 1e-3 * period) return std::nullopt;
    grid.index[v] = int64_t(k);
  }
  return grid;
}

}  // namespace

std::optional<MeshLattice> detect_mesh_lattice(const meshio::Mesh& frame, const Lattice& lattice,
                                               std::vector<LatticePoint>* targets) {
  MeshLattice out;
  out.lattice_max = (int64_t{1} << lattice.bits) - 1;
  AxisGrid grids[3];
  for (int c = 0; c < 3; ++c) {
    std::optional<AxisGrid> grid = axis_grid(frame, c);
    if (!grid) return std::nullopt;
    const double period = grid->period / lattice.step;
    const double origin = std::round((grid->origin - lattice.origin[c]) / lattice.step);
    if (period < 4 || origin < 0 || origin > double(out.lattice_max)) return std::nullopt;
    out.origin[c] = int64_t(origin);
    out.period[c] = std::min<int64_t>(std::llround(period * double(kMinMeshLatticePeriod)), kMaxMeshLatticePeriod);
    grids[c] = std::move(*grid);
  }
  std::vector<LatticePoint> points(frame.positions.size());
  for (size_t v = 0; v < points.size(); ++v) {
    const LatticePoint quantized = lattice.to_lattice(frame.positions[v]);
    for (int c = 0; c < 3; ++c) {
      points[v][c] = out.point(grids[c].index[v], c);
      if (std::abs(int64_t(points[v][c]) - quantized[c]) > 2) return std::nullopt;
    }
  }
  *targets = std::move(points);
  return out;
}

int32_t snapped_value(const MeshLattice& lattice, const Quantizer& quantizer, int c, int32_t q, int64_t base,
                      int64_t target) {
  if (quantizer.range[c] == 0) return 0;
  int32_t best = q;
  int64_t best_error = INT64_MAX;
  for (const int32_t candidate : {q, q - 1, q + 1}) {
    if (candidate < -quantizer.max_coded || candidate > quantizer.max_coded) continue;
    const int64_t x = std::clamp<int64_t>(base + quantizer.dequantize(candidate, c), 0, lattice.lattice_max);
    const int64_t error = std::abs(int64_t(lattice.snap(x, c)) - target);
    if (error < best_error) {
      best_error = error;
      best = candidate;
    }
  }
  return best;
}

void snap_direct_values(const MeshLattice& lattice, const Quantizer& quantizer, const std::vector<LatticePoint>& reference,
                        const std::vector<LatticePoint>& current, CellPlan* plan) {
  if (!plan->nonzero) return;
  if (plan->split) {
    for (CellPlan& child : plan->children) snap_direct_values(lattice, quantizer, reference, current, &child);
    return;
  }
  if (plan->mode != CellMode::direct) return;
  for (size_t i = 0; i < plan->vertices.size(); ++i) {
    const uint32_t v = plan->vertices[i];
    for (int c = 0; c < 3; ++c)
      plan->values[i][c] = snapped_value(lattice, quantizer, c, plan->values[i][c], reference[v][c], current[v][c]);
  }
}

}  // namespace d3dmc::enc
