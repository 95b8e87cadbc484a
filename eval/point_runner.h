// One RD point: a sequence coded by one configuration at one knob value, decoded, checked and
// measured.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ctc_config.h"
#include "mesh_io.h"
#include "metrics.h"

namespace d3dmc::eval {

struct LoadedSequence {
  std::string name;
  std::vector<meshio::Mesh> frames;
  std::vector<metrics::Positions> originals;  // the frames' positions, as the metrics take them
  std::vector<double> times;                  // seconds
};

// The first max_frames frames (0: all) of the sequence's folder or pattern.
LoadedSequence load_sequence(const CtcSequence& sequence, double fps);

struct PointResult {
  std::string sequence, config, point;
  std::string tools;   // d3dmc: the coding tools used ("paper", "all", "spatial", ...); baselines: empty
  size_t frames = 0, vertices = 0;
  uint64_t bytes = 0;  // the whole stream: first mesh, connectivity and headers included
  double bpvf = 0, kbps = 0;
  double d_m = 0, d_a = 0, hausdorff = 0, kg = 0, rmse = 0;  // d_a: the normalized area distance
  double encode_s = 0, decode_s = 0;                          // wall time, one thread

  // By CSV column name (d_m, D_A, hausdorff, kg, rmse, bpvf, kbps, bytes).
  double value(const std::string& column) const;
};

// Encodes, decodes (the d3dmc decoder for d3dmc, the baseline's own decoder otherwise), checks
// that the decoded sequence is what it must be and measures it against the input. Throws
// std::runtime_error when the decoder's output is not the encoder's reconstruction (d3dmc) or
// the connectivity did not survive (baselines).
PointResult run_point(const LoadedSequence& sequence, const CtcConfig& config, size_t point_index, double fps);

}  // namespace d3dmc::eval
