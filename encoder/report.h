// What an encode spent its bits on: per mesh and for the sequence, as text, JSON and CSV.
#pragma once

#include <cstdio>
#include <ostream>

#include "encoder.h"

namespace d3dmc::enc {

struct SequenceTotals {
  uint64_t bytes = 0;
  double bits_intra = 0, bits_header = 0, bits_structure = 0, bits_modes = 0, bits_vectors = 0;
  uint64_t leaf_cells = 0, zero_cells = 0, mode_cells[4] = {0, 0, 0, 0};
  uint64_t temporal_meshes = 0;  // P-meshes coded with temporal_prediction_weight above 0
  uint64_t lattice_meshes = 0;   // P-meshes coded with mesh_lattice_flag
  uint64_t quant_bits_meshes[kMaxQuantBitsV1_1 + 1] = {};  // P-meshes by chosen mv_quant_bits
  double bpvf = 0, kbps = 0, mean_error = 0;
};

SequenceTotals totals(const EncodeResult& result, const EncoderConfig& config);

// The one-line summary and, unless quiet, one line per mesh.
void print_report(std::FILE* out, const EncodeResult& result, const EncoderConfig& config, bool per_mesh);
// target: the rate control's outcome when a target was asked for.
void write_json(std::ostream& out, const EncodeResult& result, const EncoderConfig& config, double seconds,
                const TargetOutcome* target = nullptr);
void write_csv(std::ostream& out, const EncodeResult& result);

}  // namespace d3dmc::enc
