// What an encode knows before its first mesh is coded: its options and frames checked, the
// lattice fitted to the frames (or to a box declared), the lattice's resolution from lambda.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "encoder.h"
#include "lattice.h"
#include "outliers.h"
#include "sequence_checks.h"

namespace d3dmc::enc {

const char* mode_name(Mode mode) {
  switch (mode) {
    case Mode::direct: return "direct";
    case Mode::fixed: return "fixed";
    case Mode::rdo_trilinear: return "rdo-ti";
    case Mode::rdo_trilinear_direct: return "rdo-ti-direct";
    case Mode::rdo: return "rdo";
  }
  return "?";
}

bool parse_mode(const std::string& name, Mode* mode) {
  for (Mode m : {Mode::direct, Mode::fixed, Mode::rdo_trilinear, Mode::rdo_trilinear_direct, Mode::rdo})
    if (name == mode_name(m)) {
      *mode = m;
      return true;
    }
  return false;
}

void validate_options(const EncoderConfig& config) {
  if (config.position_bits < 0 || config.position_bits > kMaxPositionBits)
    throw EncodeError("position bits must be 1 to " + std::to_string(kMaxPositionBits) + " (or 0: from lambda)");
  const int max_bits = max_quant_bits(config.tools.any() ? 1 : 0);
  if (config.mv_quant_bits != 0 && (config.mv_quant_bits < kMinQuantBits || config.mv_quant_bits > max_bits))
    throw EncodeError("motion vector quantization must be 5 to " + std::to_string(max_bits) +
                      " bits (or 0: chosen by the encoder)" + (config.tools.any() ? "" : "; up to 15 with coding tools on"));
  if (!(config.lambda >= 0) || !std::isfinite(config.lambda)) throw EncodeError("lambda must be a finite number >= 0");
  if (config.threads < 0) throw EncodeError("the thread count must not be negative");
  if (config.time_scale == 0) throw EncodeError("the time scale must be positive");
  if ((config.draco_speed < 0 || config.draco_speed > 10) && config.draco_speed != kDracoSpeedSmallest)
    throw EncodeError("the Draco speed must be 0 to 10, or kDracoSpeedSmallest");
  if (config.gom_length < 0) throw EncodeError("the GOM length must not be negative");
  if (config.texcoord_bits < 1 || config.texcoord_bits > kMaxTexCoordBits)
    throw EncodeError("texture coordinate bits must be 1 to " + std::to_string(kMaxTexCoordBits));
  if (!(config.intra_screen >= 0) || !std::isfinite(config.intra_screen))
    throw EncodeError("the intra screen must be a finite number >= 0");
  if (config.overrides && config.overrides->permutation_mode == IntraOrderMode::edgebreaker_mapped && !config.tools.order_map)
    throw EncodeError("intra_order_mode 4 (the vertex map) needs the order-map tool");
}

// The checks of the frame count and the mesh times, before any frame is read.
void validate_length(size_t frame_count, const EncoderConfig& config) {
  if (frame_count == 0) throw EncodeError("the sequence has no frames");
  if (frame_count > uint64_t(info(SyntaxElement::frame_count).max)) throw EncodeError("too many frames");
  if (!config.mesh_times.empty()) {
    if (config.mesh_times.size() != frame_count)
      throw EncodeError("there are " + std::to_string(config.mesh_times.size()) + " mesh times for " +
                        std::to_string(frame_count) + " frames");
    for (size_t i = 1; i < frame_count; ++i)
      if (config.mesh_times[i] <= config.mesh_times[i - 1])
        throw EncodeError("mesh times must increase: frame " + std::to_string(i) + " has time " +
                          std::to_string(config.mesh_times[i]) + " after " + std::to_string(config.mesh_times[i - 1]));
  }
}

void validate_frame(const meshio::Mesh& frame, size_t i) {
  if (frame.positions.empty()) throw EncodeError("frame " + std::to_string(i) + " has no vertices");
  if (frame.positions.size() > kMaxVertexCount) throw EncodeError("frame " + std::to_string(i) + " has too many vertices");
  if (frame.faces.size() > uint64_t(info(SyntaxElement::face_count).max))
    throw EncodeError("frame " + std::to_string(i) + " has too many faces");
  for (const auto& x : frame.positions)
    for (double v : x)
      if (!std::isfinite(v)) throw EncodeError("frame " + std::to_string(i) + " has a coordinate that is not finite");
  for (const auto& f : frame.faces)
    for (uint32_t v : f)
      if (v >= frame.positions.size()) throw EncodeError("frame " + std::to_string(i) + " has a face index out of range");
}

namespace {

// A bounding box wider than a double holds (coordinates near -+1.7e308) has no lattice step.
void check_extent(const double lo[3], const double hi[3], const Lattice& lattice) {
  if (std::isfinite(lattice.step)) return;
  static constexpr const char* axis_names[] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c)
    if (!std::isfinite(hi[c] - lo[c])) {
      char text[160];
      std::snprintf(text, sizeof text, "the %s coordinates run from %.6g to %.6g, a range wider than a double holds",
                    axis_names[c], lo[c], hi[c]);
      throw EncodeError(text);
    }
  throw EncodeError("the lattice step is not finite");
}

}  // namespace

int position_bits_for(const EncoderConfig& config) {
  if (config.position_bits > 0) return config.position_bits;
  if (config.mode == Mode::direct || config.mode == Mode::fixed || !(config.lambda > 0)) return 14;
  // Fitted to the RD curves of the shared sequences (horse, fox, faerie) under the KG error.
  // With the intra-shift tool the I-mesh need not pay for a finer lattice: one bit more is
  // measured better (horse-gallop 3-8 % less rate at equal KG, fox and faerie within 2 %).
  const double bits = (config.tools.intra_shift ? 16.0 : 15.0) - 0.73 * std::log2(config.lambda / 2e-5);
  return int(std::lround(std::clamp(bits, 6.0, 20.0)));
}

SequenceLayout analyse_sequence(FrameSource& frames, const EncoderConfig& config, OutlierReport* outliers_out) {
  validate_options(config);
  const size_t frame_count = frames.size();
  validate_length(frame_count, config);
  SequenceLayout layout;
  layout.frame_count = frame_count;
  layout.position_bits = position_bits_for(config);
  const bool search = config.outliers != OutlierPolicy::keep || outliers_out;
  OutlierFinder finder;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (size_t i = 0; i < frame_count; ++i) {
    const meshio::Mesh frame = frames.read(i);
    validate_frame(frame, i);
    if (i == 0)
      for (int c = 0; c < 3; ++c) lo[c] = hi[c] = frame.positions[0][c];
    for (const auto& x : frame.positions)
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], x[c]);
        hi[c] = std::max(hi[c], x[c]);
      }
    if (search) finder.add(frame);
  }
  OutlierReport report;
  if (search) {
    while (finder.needs_pass()) {
      for (size_t i = 0; i < frame_count; ++i) finder.pass_frame(i, frames.read(i));
      finder.end_pass();
    }
    report = finder.report();
  }
  if (outliers_out) *outliers_out = report;
  if (report.any() && config.outliers == OutlierPolicy::refuse)
    throw EncodeError(describe_outliers(report) + "; a lattice over it would put the other vertices on a few lattice points");
  if (report.any() && config.outliers == OutlierPolicy::fit) {
    double in_lo[3], in_hi[3];
    finder.inside_box(in_lo, in_hi);
    layout.lattice = Lattice::from_box(in_lo, in_hi, layout.position_bits);
  } else {
    layout.lattice = Lattice::from_box(lo, hi, layout.position_bits);
  }
  check_extent(lo, hi, layout.lattice);
  return layout;
}

SequenceLayout declared_layout(size_t frame_count, const double lo[3], const double hi[3], const EncoderConfig& config) {
  validate_options(config);
  validate_length(frame_count, config);
  for (int c = 0; c < 3; ++c)
    if (!std::isfinite(lo[c]) || !std::isfinite(hi[c]) || !(lo[c] <= hi[c]))
      throw EncodeError("the bounding box is not finite, or its minimum exceeds its maximum");
  SequenceLayout layout;
  layout.frame_count = frame_count;
  layout.position_bits = position_bits_for(config);
  layout.lattice = Lattice::from_box(lo, hi, layout.position_bits);
  check_extent(lo, hi, layout.lattice);
  layout.declared = true;
  for (int c = 0; c < 3; ++c) {
    layout.box_lo[c] = lo[c];
    layout.box_hi[c] = hi[c];
  }
  return layout;
}

}  // namespace d3dmc::enc
