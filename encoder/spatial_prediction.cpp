#include "spatial_prediction.h"

#include <algorithm>
#include <cmath>

#include "affine_fit.h"
#include "contexts.h"
#include "mesh_lattice.h"

namespace d3dmc::enc {

namespace {

// The sum of the values of v's neighbours earlier in the prediction order, and their count.
int64_t earlier_neighbours_sum(const Neighbourhood& n, const std::vector<Motion>& values, uint32_t v, int64_t sum[3]) {
  int64_t count = 0;
  sum[0] = sum[1] = sum[2] = 0;
  for (uint32_t k = n.first[v]; k < n.first[v + 1]; ++k) {
    const uint32_t u = n.neighbours[k];
    if (n.rank[u] > n.rank[v]) continue;
    ++count;
    for (int c = 0; c < 3; ++c) sum[c] += values[u][c];
  }
  return count;
}

// The rounded mean of the motion of v's neighbours earlier in the prediction order, open loop.
void earlier_neighbours_mean(const Neighbourhood& n, const std::vector<Motion>& motion, uint32_t v, int64_t mean[3]) {
  int64_t sum[3];
  const int64_t count = earlier_neighbours_sum(n, motion, v, sum);
  for (int c = 0; c < 3; ++c) mean[c] = rounded_mean(sum[c], count);
}

}  // namespace

std::vector<Motion> open_loop_residuals(const Neighbourhood& n, const std::vector<Motion>& motion) {
  std::vector<Motion> residual(motion.size());
  for (uint32_t v = 0; v < motion.size(); ++v) {
    int64_t mean[3];
    earlier_neighbours_mean(n, motion, v, mean);
    for (int c = 0; c < 3; ++c) residual[v][c] = motion[v][c] - mean[c];
  }
  return residual;
}

std::vector<Motion> open_loop_residuals(const Neighbourhood& n, const std::vector<LatticePoint>& reference,
                                        const std::vector<Motion>& motion, int ridge) {
  if (ridge == 0) return open_loop_residuals(n, motion);
  std::vector<Motion> residual(motion.size());
  for (uint32_t v = 0; v < motion.size(); ++v) {
    int64_t sum[3] = {0, 0, 0}, count = 0;
    FitNeighbours fit;
    for (uint32_t k = n.first[v]; k < n.first[v + 1]; ++k) {
      const uint32_t u = n.neighbours[k];
      if (n.rank[u] > n.rank[v]) continue;
      ++count;
      for (int c = 0; c < 3; ++c) sum[c] += motion[u][c];
      fit.add(reference[u].data(), motion[u].data());
    }
    int64_t mean[3], correction[3];
    for (int c = 0; c < 3; ++c) mean[c] = rounded_mean(sum[c], count);
    affine_fit_correction(ridge, fit, reference[v].data(), mean, correction);
    for (int c = 0; c < 3; ++c) residual[v][c] = motion[v][c] - mean[c] - correction[c];
  }
  return residual;
}

std::vector<std::vector<Motion>> open_loop_residuals_by_ridge(const Neighbourhood& n, const std::vector<LatticePoint>& reference,
                                                              const std::vector<Motion>& motion, int ridges) {
  std::vector<std::vector<Motion>> residual(size_t(ridges), std::vector<Motion>(motion.size()));
  for (uint32_t v = 0; v < motion.size(); ++v) {
    int64_t sum[3] = {0, 0, 0}, count = 0;
    FitNeighbours fit;
    for (uint32_t k = n.first[v]; k < n.first[v + 1]; ++k) {
      const uint32_t u = n.neighbours[k];
      if (n.rank[u] > n.rank[v]) continue;
      ++count;
      for (int c = 0; c < 3; ++c) sum[c] += motion[u][c];
      if (ridges > 1) fit.add(reference[u].data(), motion[u].data());
    }
    int64_t mean[3];
    for (int c = 0; c < 3; ++c) mean[c] = rounded_mean(sum[c], count);
    for (int c = 0; c < 3; ++c) residual[0][v][c] = motion[v][c] - mean[c];
    if (ridges == 1) continue;
    const AffineSystem system(fit, reference[v].data(), mean);
    for (int ridge = 1; ridge < ridges; ++ridge) {
      int64_t correction[3];
      system.correction(ridge, correction);
      for (int c = 0; c < 3; ++c) residual[size_t(ridge)][v][c] = motion[v][c] - mean[c] - correction[c];
    }
  }
  return residual;
}

namespace {

// fits[ v ] for the vertices v where wanted( v ), their neighbours u fitted where known( u, v ).
template <typename Wanted, typename Known>
AffineFits fits_of(const Neighbourhood& n, const std::vector<LatticePoint>& geometry, unsigned ridges, Wanted wanted,
                   Known known) {
  AffineFits fits(n.rank.size());
  for (uint32_t v = 0; v < fits.size(); ++v) {
    if (!wanted(v)) continue;
    FitNeighbours fit;
    uint32_t indices[kAffineMaxNeighbours];
    const int64_t no_motion[3] = {0, 0, 0};
    for (uint32_t k = n.first[v]; k < n.first[v + 1] && fit.count < kAffineMaxNeighbours; ++k) {
      const uint32_t u = n.neighbours[k];
      if (!known(u, v)) continue;
      indices[fit.count] = u;
      fit.add(geometry[u].data(), no_motion);
    }
    fits[v].set(fit, indices, geometry[v].data(), ridges);
  }
  return fits;
}

// The fitted neighbours' motion, gathered for AffineGeometry::correction.
void gather_motion(const AffineGeometry& g, const std::vector<Motion>& motion, int64_t out[kAffineMaxNeighbours][3]) {
  for (int i = 0; i < g.count; ++i)
    for (int c = 0; c < 3; ++c) out[i][c] = motion[g.neighbour[i]][c];
}

}  // namespace

AffineFits open_loop_fits(const Neighbourhood& n, const std::vector<LatticePoint>& geometry, unsigned ridges) {
  return fits_of(n, geometry, ridges, [](uint32_t) { return true; },
                 [&](uint32_t u, uint32_t v) { return n.rank[u] <= n.rank[v]; });
}

const AffineFits& OpenLoopFitCache::fits(const Neighbourhood& n, const std::vector<LatticePoint>& geometry,
                                          unsigned ridges) {
  if (held_ && ridges == ridges_ && n.first == first_ && n.neighbours == neighbours_ && n.rank == rank_ &&
      geometry == geometry_)
    return fits_;
  fits_ = open_loop_fits(n, geometry, ridges);
  first_ = n.first;
  neighbours_ = n.neighbours;
  rank_ = n.rank;
  geometry_ = geometry;
  ridges_ = ridges;
  held_ = true;
  return fits_;
}

AffineFits predicted_fits(const Neighbourhood& n, const std::vector<uint8_t>& predicted,
                          const std::vector<LatticePoint>& geometry, unsigned ridges) {
  return fits_of(n, geometry, ridges, [&](uint32_t v) { return predicted[v] != 0; },
                 [&](uint32_t u, uint32_t v) { return !predicted[u] || n.rank[u] < n.rank[v]; });
}

namespace {

// The open-loop residuals of vertex v at ridges 0 .. ridges - 1 from its fit's geometry:
// residual[ r ][ v ] for each.
void open_loop_residual(const Neighbourhood& n, const AffineGeometry& geometry, const std::vector<Motion>& motion,
                        uint32_t v, int first_ridge, int ridges, std::vector<Motion>* residual) {
  int64_t mean[3];
  earlier_neighbours_mean(n, motion, v, mean);
  if (first_ridge == 0)
    for (int c = 0; c < 3; ++c) residual[0][v][c] = motion[v][c] - mean[c];
  if (ridges <= 1) return;
  int64_t fitted[kAffineMaxNeighbours][3], cross[3][3];
  gather_motion(geometry, motion, fitted);
  geometry.cross(fitted, mean, cross);
  for (int ridge = std::max(1, first_ridge); ridge < ridges; ++ridge) {
    int64_t correction[3];
    geometry.correction(ridge, cross, correction);
    for (int c = 0; c < 3; ++c) residual[ridge - first_ridge][v][c] = motion[v][c] - mean[c] - correction[c];
  }
}

}  // namespace

std::vector<Motion> open_loop_residuals(const Neighbourhood& n, const AffineFits& fits, const std::vector<Motion>& motion,
                                        int ridge) {
  if (ridge == 0) return open_loop_residuals(n, motion);
  std::vector<Motion> residual(motion.size());
  for (uint32_t v = 0; v < motion.size(); ++v) open_loop_residual(n, fits[v], motion, v, ridge, ridge + 1, &residual);
  return residual;
}

std::vector<std::vector<Motion>> open_loop_residuals_by_ridge(const Neighbourhood& n, const AffineFits& fits,
                                                              const std::vector<Motion>& motion, int ridges) {
  std::vector<std::vector<Motion>> residual(size_t(ridges), std::vector<Motion>(motion.size()));
  for (uint32_t v = 0; v < motion.size(); ++v) open_loop_residual(n, fits[v], motion, v, 0, ridges, residual.data());
  return residual;
}

std::vector<Motion> weighted_residuals(const Neighbourhood& n, const std::vector<Motion>& residuals, int weight) {
  if (weight == 0) return residuals;
  std::vector<Motion> out(residuals.size());
  for (uint32_t v = 0; v < residuals.size(); ++v) {
    int64_t sum[3];
    const int64_t count = earlier_neighbours_sum(n, residuals, v, sum);
    for (int c = 0; c < 3; ++c) out[v][c] = residuals[v][c] - (count ? rounded_mean(weight * sum[c], 4 * count) : 0);
  }
  return out;
}

PredictedVertices code_predicted_vertices(const Neighbourhood& n, const std::vector<uint8_t>& predicted,
                                          const std::vector<LatticePoint>& reference,
                                          const std::vector<Motion>& motion, const Quantizer& quantizer,
                                          const ValueRates& rates, double lambda, bool squared_error,
                                          int position_bits,
                                          std::vector<LatticePoint>* recon, const MeshLattice* snap,
                                          const std::vector<ValueRates>* class_rates, int residual_weight,
                                          int affine_ridge, const std::vector<LatticePoint>* key_positions,
                                          const AffineFits* fits) {
  const std::vector<LatticePoint>& fit_geometry = key_positions ? *key_positions : reference;
  const int64_t lattice_max = (int64_t{1} << position_bits) - 1;
  std::vector<uint8_t> known(predicted.size());
  for (size_t v = 0; v < known.size(); ++v) known[v] = !predicted[v];
  const bool track = class_rates || residual_weight > 0;
  std::vector<uint8_t> has_residual(track ? predicted.size() : 0, 0);
  std::vector<Values> levels(track ? predicted.size() : 0);
  std::vector<Motion> dequantized(track ? predicted.size() : 0);
  PredictedVertices out;
  for (const uint32_t v : n.order) {
    if (known[v]) continue;
    // 9.3.2 mirrored: the context classes from the neighbours coded before v in predicted cells.
    const ValueRates* component_rates[3] = {&rates, &rates, &rates};
    std::array<uint8_t, 3> classes{0, 0, 0};
    int64_t correction[3] = {0, 0, 0};
    if (track) {
      int64_t count = 0, magnitude_sum[3] = {0, 0, 0}, residual_sum[3] = {0, 0, 0};
      for (uint32_t k = n.first[v]; k < n.first[v + 1]; ++k) {
        const uint32_t u = n.neighbours[k];
        if (!has_residual[u]) continue;
        ++count;
        for (int c = 0; c < 3; ++c) {
          magnitude_sum[c] += std::abs(levels[u][c]);
          residual_sum[c] += dequantized[u][c];
        }
      }
      for (int c = 0; c < 3; ++c) {
        if (class_rates) {
          classes[c] = uint8_t(residual_context_class(count, magnitude_sum[c]));
          component_rates[c] = &(*class_rates)[classes[c]];
        }
        if (residual_weight > 0 && count > 0) correction[c] = rounded_mean(residual_weight * residual_sum[c], 4 * count);
      }
    }
    int64_t sum[3] = {0, 0, 0}, count = 0;
    FitNeighbours fit;
    const bool fit_here = affine_ridge > 0 && !fits;
    for (uint32_t k = n.first[v]; k < n.first[v + 1]; ++k) {
      const uint32_t u = n.neighbours[k];
      if (!known[u]) continue;
      ++count;
      int64_t decoded[3];
      for (int c = 0; c < 3; ++c) {
        decoded[c] = int64_t((*recon)[u][c]) - reference[u][c];
        sum[c] += decoded[c];
      }
      if (fit_here) fit.add(fit_geometry[u].data(), decoded);
    }
    int64_t prediction[3], mean[3], fitted[3] = {0, 0, 0};
    for (int c = 0; c < 3; ++c) mean[c] = rounded_mean(sum[c], count);
    if (fit_here) {
      affine_fit_correction(affine_ridge, fit, fit_geometry[v].data(), mean, fitted);
    } else if (affine_ridge > 0) {
      const AffineGeometry& g = (*fits)[v];
      int64_t decoded[kAffineMaxNeighbours][3];
      for (int i = 0; i < g.count; ++i)
        for (int c = 0; c < 3; ++c) decoded[i][c] = int64_t((*recon)[g.neighbour[i]][c]) - reference[g.neighbour[i]][c];
      int64_t cross[3][3];
      g.cross(decoded, mean, cross);
      g.correction(affine_ridge, cross, fitted);
    }
    int32_t candidates[3][2];
    int choices[3];
    for (int c = 0; c < 3; ++c) {
      prediction[c] = mean[c] + fitted[c] + correction[c];
      int32_t q = quantizer.quantize(double(motion[v][c] - prediction[c]), c);
      if (snap)
        q = snapped_value(*snap, quantizer, c, q, reference[v][c] + prediction[c], int64_t(reference[v][c]) + motion[v][c]);
      candidates[c][0] = q;
      candidates[c][1] = q > 0 ? q - 1 : q < 0 ? q + 1 : q;
      choices[c] = q != 0 ? 2 : 1;
    }
    // Each component's candidates: their reconstruction, squared error and bits, which every
    // combination only adds up, in the order c = 0, 1, 2 (the same sums to the bit).
    int32_t point[3][2];
    double square[3][2], rate[3][2];
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < choices[c]; ++k) {
        const int32_t q = candidates[c][k];
        const int64_t d = prediction[c] + (quantizer.range[c] > 0 ? quantizer.dequantize(q, c) : 0);
        const int64_t x = std::clamp<int64_t>(reference[v][c] + d, 0, lattice_max);
        point[c][k] = snap ? snap->snap(x, c) : int32_t(x);
        const double err = double(point[c][k] - reference[v][c] - motion[v][c]);
        square[c][k] = err * err;
        rate[c][k] = component_rates[c]->bits(c, q);
      }
    // The combination of candidates with the least J (at most 8).
    double best_cost = INFINITY;
    Values best{0, 0, 0};
    LatticePoint best_point{};
    for (int a = 0; a < choices[0]; ++a)
      for (int b = 0; b < choices[1]; ++b)
        for (int e = 0; e < choices[2]; ++e) {
          double error2 = 0;
          error2 += square[0][a];
          error2 += square[1][b];
          error2 += square[2][e];
          const double cost =
              (squared_error ? error2 : std::sqrt(error2)) + lambda * (rate[0][a] + rate[1][b] + rate[2][e]);
          if (cost < best_cost) {
            best_cost = cost;
            best = {candidates[0][a], candidates[1][b], candidates[2][e]};
            best_point = {point[0][a], point[1][b], point[2][e]};
          }
        }
    (*recon)[v] = best_point;
    out.cost += best_cost;
    known[v] = 1;
    out.vertices.push_back(v);
    out.residuals.push_back(best);
    if (track) {
      for (int c = 0; c < 3; ++c)
        if (quantizer.range[c] == 0) best[c] = 0;  // not coded: magnitude 0 (9.3.2)
      has_residual[v] = 1;
      levels[v] = best;
      for (int c = 0; c < 3; ++c) dequantized[v][c] = quantizer.range[c] > 0 ? quantizer.dequantize(best[c], c) : 0;
      if (class_rates) out.classes.push_back(classes);
    }
  }
  return out;
}

}  // namespace d3dmc::enc
