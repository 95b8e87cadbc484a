// The d3dmc encoder (informative): a mesh sequence in, a stream and its reconstruction out.
#pragma once

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <stdexcept>
#include <vector>

#include <memory>

#include "canonical.h"
#include "lattice.h"
#include "mesh_io.h"
#include "metrics.h"
#include "octree_plan.h"
#include "outliers.h"
#include "rd_planner.h"
#include "syntax.h"

namespace d3dmc::enc {

// The five coders of the paper's comparisons (its Figs. 9-12).
enum class Mode {
  direct,            // every motion vector coded, one direct cell per mesh (MPEG-4 AFX-IC)
  fixed,             // Zhang & Owen: trilinear cells split while their error exceeds a threshold
  rdo_trilinear,     // RD-optimized octree, trilinear interpolation only
  rdo_trilinear_direct,  // RD-optimized octree, trilinear interpolation and direct coding
  rdo,               // the full RDO: direct, mean replacement and trilinear interpolation
};
const char* mode_name(Mode mode);
bool parse_mode(const std::string& name, Mode* mode);

// The coding tools beyond the paper (stream versions 1.1 and 1.2), each switched for a whole
// stream. All off is the paper's configuration, written as a version 1.0 stream; all on is the
// default. A stream is version 1.2 only where the mesh lattice is used (its first frame lies on a
// grid of its own), else 1.1.
struct CodingTools {
  bool spatial_prediction = false;   // cell_mode predicted: motion predicted from decoded mesh neighbours
  bool temporal_prediction = false;  // per P-mesh: the reference extrapolated at constant velocity
  bool order_map = false;            // I-mesh: the vertex order kept by a CABAC-coded point-to-vertex map
  bool intra_shift = false;          // I-mesh: coded on a coarser lattice where that lowers J
  bool mesh_lattice = false;         // P-mesh: snapped to the input's own per-frame grid (version 1.2)
  bool residual_context = false;     // mv_residual contexts chosen by the neighbours' residuals (version 1.3)
  bool residual_prediction = false;  // a share of the neighbours' residuals added to the prediction (1.3)
  bool affine_prediction = false;    // the prediction corrected by an affine fit of the neighbours (1.4)
  // Encoder only (no syntax): one quantization step for the three motion components of a P-mesh.
  bool uniform_step = false;
  // The P-mesh header of version 1.5: one mv_range where the three are equal, octree_max_depth as
  // its distance below RootLog2. With a tool of version 1.1 or later on, the stream is version 1.5.
  bool lean_header = false;
  // The P-mesh header of version 1.6: the quantization and entropy-coder parameters inherited from
  // the previous P-mesh of the GOM, the motion ranges as differences from its. With a tool of
  // version 1.1 or later and the lean header on, the stream is version 1.6 (which keeps the 1.5
  // header's elements); without the lean header it does nothing.
  bool compact_header = false;
  // The affine fit on the positions of the GOM's I-mesh rather than the reference's (version 1.7),
  // with affine prediction and the lean and compact headers only (version 1.7 keeps their syntax).
  bool affine_key_geometry = false;

  static CodingTools paper() { return CodingTools{}; }
  static CodingTools all();  // every tool of the table that is in_all
  // The tools of the encoder as it was when a stream version was the newest (the conformance
  // streams of those versions are made with them).
  static CodingTools up_to_version_1_2();  // every tool of versions 1.1 and 1.2 (all but the residual tools)
  static CodingTools up_to_version_1_3();  // every tool of versions 1.1 to 1.3 (all but affine prediction)
  static CodingTools up_to_version_1_4();  // every tool of versions 1.1 to 1.4 (all but the uniform step
                                           // and the lean and compact headers)
  static CodingTools up_to_version_1_5();  // every tool of versions 1.1 to 1.5 (all but the compact header)
  static CodingTools up_to_version_1_6();  // every tool of versions 1.1 to 1.6 (all but the affine key geometry)
  // Some tool with syntax is on (version 1.1 or later; the lattice alone may go unused); the
  // encoder-only uniform step does not count, nor the lean or compact header or the affine key
  // geometry, which alone leave version 1.0.
  bool any() const;
  bool operator==(const CodingTools& o) const {
    return spatial_prediction == o.spatial_prediction && temporal_prediction == o.temporal_prediction &&
           order_map == o.order_map && intra_shift == o.intra_shift && mesh_lattice == o.mesh_lattice &&
           residual_context == o.residual_context && residual_prediction == o.residual_prediction &&
           affine_prediction == o.affine_prediction && uniform_step == o.uniform_step &&
           lean_header == o.lean_header && compact_header == o.compact_header &&
           affine_key_geometry == o.affine_key_geometry;
  }
};

// One row per tool: what the command line, the statistics and the proposal workflow call it.
struct ToolInfo {
  const char* name;
  const char* description;
  bool CodingTools::*flag;
  // In CodingTools::all() (the encoder's default). A tool that no longer pays for itself is left
  // out, still available by name: its syntax stays, and the proposal shows it added to all.
  bool in_all = true;
  // In all for the decoding time it saves rather than for rate: it need only cost (almost) none.
  bool for_speed = false;
};
const std::vector<ToolInfo>& coding_tool_table();
// "paper" (all off), "all", or a comma-separated list applied left to right: "all,-temporal",
// "paper,spatial", "spatial,temporal" (a list that starts with a tool name starts from paper).
bool parse_tools(const std::string& text, CodingTools* tools, std::string* error);
std::string tools_text(const CodingTools& tools);  // "paper", "all" or the names of the tools on

// Rate control's lambda chosen mesh by mesh as the rate accrues (rate_control.cpp): mesh i is
// coded at EncoderConfig::lambda times the factor that brings the bits expected of the meshes
// from i on to what the stream has left of stream_bits (steering_factor).
struct RateSteering {
  double stream_bits = 0;  // where the stream is to end
  // Element i: the bits expected at EncoderConfig::lambda of meshes i to the last (one more
  // element, 0, at the end): those that lambda moves (the P-meshes' octrees and values), and the
  // rest (I-meshes, headers, hashes, the stream's end).
  std::vector<double> steerable_from, fixed_from;
  double slope = 1;       // -d log( steerable ) / d log( lambda ), positive
  double max_factor = 4;  // the factor stays within 1 / max_factor .. max_factor
};
// The factor for mesh `mesh` when the stream so far holds bits_so_far, and the P-meshes steered so
// far took `taken` of the steerable bits where `expected` were expected at their lambdas (by the
// slope): the meshes to come are expected to take more or less in that proportion (a closed
// loop codes at another lambda from another reference), by a prior of two meshes' worth.
double steering_factor(const RateSteering& steering, size_t mesh, double bits_so_far, double taken = 0, double expected = 0);
// What mesh `mesh` was expected to take of the steerable bits at `factor`.
double steering_expected(const RateSteering& steering, size_t mesh, double factor);

// EncoderConfig::draco_speed: each I-mesh coded at whichever of Draco's speeds 0 and 2 gives the
// fewer bytes.
inline constexpr int kDracoSpeedSmallest = -1;

struct EncoderConfig {
  Mode mode = Mode::rdo;
  CodingTools tools = CodingTools::all();  // the best; paper() for a version 1.0 stream
  int position_bits = 0;          // lattice resolution, 1..24; 0 (default): chosen from lambda (position_bits_for)
  int mv_quant_bits = 0;          // motion vector quantization 5..11; 0: direct and fixed use 8,
                                  // the RDO modes search 5..11 for the least J
  double lambda = 2e-5;           // RDO: J = D + lambda R, D the summed vertex error relative to the
                                  // lattice's extent (so lambda is scale free), R in bits
  int threads = 0;                // 0: the machine's cores; the stream does not depend on it
  double fixed_threshold = 0;     // mean error allowed in a trilinear cell, input units; <= 0: one quantization step
  int gom_length = 0;             // the most meshes per GOM (random access); 0: no I-mesh forced by length
  // RDO modes: any mesh whose I-mesh costs less, by J = D + lambda R, than its P-mesh is coded
  // intra (gom_decision.h); false: I-meshes only at the first mesh, connectivity changes and
  // gom_length.
  bool intra_switch = true;
  // The switch weighs an I-mesh only where the P-mesh's J exceeds this share of the least J of
  // an I-mesh of the same connectivity so far; 0: at every mesh.
  double intra_screen = 0.5;
  bool preserve_order = true;     // decoder outputs the input's vertex order (else Draco's)
  uint32_t time_scale = 30;       // ticks per second
  std::vector<uint32_t> mesh_times;  // per frame, in ticks, increasing; empty: 0, 1, 2, ...
  bool frame_hash = true;         // write a frame_hash unit after every mesh
  // Version 1.8: carry the input's texture coordinates (per face corner) with every I-mesh, when
  // the first frame has them; false drops them (a smaller stream of an earlier version).
  bool texcoords = true;
  int texcoord_bits = 16;         // their lattice: 2^texcoord_bits values over the larger UV extent (1..24)
  bool measure_quality = true;    // EncodeResult::quality: d_m, Hausdorff, D_A, KG against the input
  int draco_speed = 0;            // Draco encoder speed, 0 (smallest, decodes as fast) .. 10, or
                                  // kDracoSpeedSmallest: each I-mesh at whichever of speeds 0 and 2
                                  // codes it in fewer bytes (d3dmc-enc's default)
  OutlierPolicy outliers = OutlierPolicy::refuse;  // coordinates that would collapse the lattice (outliers.h)
  bool squared_error = true;      // RDO: D sums squared vertex errors (what KG and RMSE measure);
                                  // false: Euclidean errors, the paper's d_m-like criterion
  // RDO: the weight of D in the choice of each P-mesh's quantization, J = w D + lambda R (the
  // cells' modes are chosen with w = 1). A mesh's error stays in the reference the next meshes
  // are predicted from until they pay to correct it: counted once (w = 1), a coarser
  // quantization wins where it barely does, and the sequence settles on a noisier reference
  // and more costly residuals for the rest of it (about 2.5 % more rate at equal KG on
  // horse-gallop). 1.5 is the best of 1 .. 2 on the shared sequences. It applies with the
  // squared error only: with the paper's Euclidean error (squared_error false) the quantizations
  // are compared by D + lambda R, as the paper does (the weight there took 2 to 2.5 points off
  // the paper's RDO coders' BD-rate against direct coding on faerie-md2 and fox-walk).
  double quant_distortion_weight = 1.5;
  std::ostream* trace = nullptr;  // 7.5 trace of every syntax element written
  const StreamOverrides* overrides = nullptr;  // test-stream generation only
  // Called after every mesh with the meshes done and the stream bytes so far.
  std::function<void(size_t done, size_t total, uint64_t bytes)> progress;
  // RDO modes (rate control): lambdas at which EncodeResult::lambda_grid reports what the RD
  // search would have chosen; the stream does not depend on them.
  std::vector<double> lambda_grid;
  // RDO modes: lambda per mesh from the rate so far (rate control); null: lambda for every mesh.
  const RateSteering* steering = nullptr;
};

// Why a mesh is an I-mesh.
enum class IntraReason {
  none,          // a P-mesh
  first,         // the first mesh
  connectivity,  // its vertex count or faces differ from the GOM's
  gom_length,    // the GOM held EncoderConfig::gom_length meshes
  cost,          // the intra switch: its I-mesh costs less than its P-mesh
};
const char* intra_reason_name(IntraReason reason);  // "", "first", "connectivity", "gom", "cost"

struct MeshStats {
  uint32_t mesh_index = 0;
  uint32_t mesh_time = 0;
  uint32_t vertex_count = 0;
  bool intra = false;
  IntraReason intra_reason = IntraReason::none;
  // The intra switch weighed an I-mesh here: J of each choice (with the next P-mesh's, when the
  // decision looked ahead), D in lattice units as the RDO measures it.
  bool intra_weighed = false;
  double cost_intra = 0;
  double cost_inter = 0;
  uint64_t bytes = 0;  // the mesh's units, frame_hash included
  IntraOrderMode order_mode = IntraOrderMode::sequential;
  int intra_shift = 0;        // I-mesh: intra_lattice_shift
  uint64_t order_bytes = 0;   // I-mesh: bytes spent on the vertex_permutation or the vertex map
  uint64_t texcoord_bytes = 0;  // I-mesh: bytes of texcoord_data( ) (version 1.8)
  int mv_quant_bits = 0;
  uint32_t leaf_cells = 0;    // coded leaf cells, all-zero ones included
  uint32_t zero_cells = 0;
  uint32_t mode_cells[4] = {0, 0, 0, 0};  // by CellMode
  int temporal_weight = 0;                // P-mesh: temporal_prediction_weight (0: not extrapolated)
  bool mesh_lattice = false;              // P-mesh: mesh_lattice_flag
  double bits_structure = 0;  // P-mesh: cell_nonzero_flag and split_flag bins
  double bits_modes = 0;      // P-mesh: cell_mode bins
  double bits_vectors = 0;    // P-mesh: motion value bins
  double bits_header = 0;     // unit framing, mesh headers, frame hash; I-mesh: all but Draco's payload
  double bits_intra = 0;      // I-mesh: the Draco payload and the vertex permutation or map
  double mean_error = 0;      // mean vertex distance to the input, input units
  double max_error = 0;
  double lambda = 0;          // RDO: the lambda it was coded at (EncoderConfig::lambda unless steered)
  // P-mesh, by EncoderConfig::lambda_grid: what its RD search would choose at each grid lambda.
  std::vector<RdGridPoint> lambda_grid;
};

struct EncodeResult {
  std::vector<uint8_t> stream;               // empty when EncodeOutput::bytes took it
  uint64_t stream_bytes = 0;                 // the stream's size either way
  std::vector<LatticeFrame> reconstruction;  // what a conforming decoder outputs (empty when
                                             // EncodeOutput::reconstruction took it)
  std::vector<MeshStats> meshes;
  double lattice_origin[3] = {0, 0, 0};
  double lattice_step = 1;
  int position_bits = 0;             // of the lattice (position_bits_for)
  bool quality_measured = false;     // asked for, and the vertex count never changed
  metrics::SequenceMetrics quality;  // when measured: the reconstruction against the input
  // By EncoderConfig::lambda_grid: the RD search's estimated CABAC bits and distortion (its own
  // measure, lattice units) summed over the P-meshes, each mesh planned against the reference
  // this encode reconstructed (open loop).
  std::vector<RdGridPoint> lambda_grid;
};

// Bad input (no frames, an empty mesh, bad options): the message says what and where.
class EncodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

EncodeResult encode_sequence(const std::vector<meshio::Mesh>& frames, const EncoderConfig& config);

// The frames of a sequence, read by index in order and possibly more than once: the encoder reads
// a sequence once to check it and fit its lattice (a few times more where it searches for
// outliers), then again as it codes it, holding only the frames it is coding.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual size_t size() const = 0;
  // Frame `index`; throws (naming its file) when it cannot be read.
  virtual meshio::Mesh read(size_t index) = 0;
};

// Frames held in memory.
class VectorFrameSource : public FrameSource {
 public:
  explicit VectorFrameSource(const std::vector<meshio::Mesh>& frames) : frames_(frames) {}
  size_t size() const override { return frames_.size(); }
  meshio::Mesh read(size_t index) override { return frames_.at(index); }

 private:
  const std::vector<meshio::Mesh>& frames_;
};

// What the sequence header needs before the first mesh is coded.
struct SequenceLayout {
  size_t frame_count = 0;
  int position_bits = 0;
  Lattice lattice;
  // The lattice was given, not fitted to the frames: a vertex outside it is refused.
  bool declared = false;
  double box_lo[3] = {0, 0, 0}, box_hi[3] = {0, 0, 0};  // declared: the box every vertex lies in
};

// Checks the options and every frame (in order: the first error is the one encode_sequence
// throws), searches for outliers (by config.outliers, and whatever the policy when `outliers` is
// given for the report) and fits the lattice, reading the frames one at a time.
SequenceLayout analyse_sequence(FrameSource& frames, const EncoderConfig& config, OutlierReport* outliers = nullptr);

// A sequence known in advance by its frame count and bounding box (no outlier search): the same
// layout as analyse_sequence gives a sequence of that box and length.
SequenceLayout declared_layout(size_t frame_count, const double lo[3], const double hi[3], const EncoderConfig& config);

// Where an encode's outputs go as they are complete; an output not set is gathered in the
// EncodeResult.
struct EncodeOutput {
  std::function<void(const std::vector<uint8_t>& bytes)> bytes;  // whole units, in stream order
  std::function<void(const LatticeFrame& frame)> reconstruction;  // each mesh once coded
  std::function<void(const MeshStats& mesh)> mesh_stats;          // each mesh's statistics (then
                                                                  // EncodeResult::meshes is empty)
};

// Codes a sequence frame by frame: push() each frame, then finish(). A mesh is coded (and its
// units go out) when the frame after it is pushed, the intra switch weighing both, and the last
// at finish(); the encoder holds two input frames, the GOM's connectivity and the reconstructed
// frames it predicts from, whatever the length. The stream is byte for byte encode_sequence's.
class SequenceEncoder {
 public:
  // Throws EncodeError for options that are not valid.
  SequenceEncoder(const EncoderConfig& config, const SequenceLayout& layout, EncodeOutput output = {});
  ~SequenceEncoder();
  SequenceEncoder(const SequenceEncoder&) = delete;
  SequenceEncoder& operator=(const SequenceEncoder&) = delete;
  // Throws EncodeError for a frame that cannot be coded (and for more frames than the layout's).
  void push(meshio::Mesh frame);
  // A frame and its mesh time, when the times come with the frames (config.mesh_times empty):
  // every frame then has one, increasing.
  void push(meshio::Mesh frame, uint32_t mesh_time);
  size_t pushed() const;
  // Codes the last mesh and ends the stream; throws EncodeError unless every frame was pushed.
  EncodeResult finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// analyse_sequence, then a SequenceEncoder over the frames read again one at a time.
EncodeResult encode_frames(FrameSource& frames, const EncoderConfig& config, const EncodeOutput& output = {});

// The lattice resolution an encode uses: config.position_bits, or where that is 0 (automatic),
// one from the RD trade-off: for the RDO modes 15 - 0.73 log2( lambda / 2e-5 ) (16 - ... with
// the intra-shift tool), rounded, in
// [ 6, 20 ] (a coarser lattice where the motion's error dominates, so that the I-mesh costs less),
// and 14 for the direct and fixed coders, which have no lambda.
int position_bits_for(const EncoderConfig& config);

// A target the RDO encoder meets by its choice of lambda (the paper's RD point selection).
struct Target {
  enum Kind { none, bpvf, kbps, mean_error, area_distance } kind = none;
  // bits per vertex per frame, kbit/s at the time scale, d_m in input units, or normalized D_A
  double value = 0;
};

// How a target is searched for (rate_control.cpp).
struct TargetOptions {
  // A rate target is met within tolerance * target either side; a distortion target at or
  // below the target and within 2 * tolerance * target of it (or, where no lambda gives so much
  // distortion, at the least rate).
  double tolerance = 0.02;
  bool best_effort = false;  // a target not met gives the closest encode instead of an error
  int max_encodes = 8;
  // A rate target: a probe of some frames estimates lambda, and the whole encodes that follow
  // choose it mesh by mesh as the rate accrues (RateSteering), so that the first usually meets
  // the target; false: one lambda for every mesh, searched by whole encodes.
  bool steer = true;
  // Called after every mesh of every encode of the search.
  struct Progress {
    int encode;              // 1, 2, ...; 0: a probe (of some frames only)
    double lambda;           // of this encode
    size_t meshes_done;      // over the whole search so far
    size_t meshes_expected;  // over the whole search, as now expected
  };
  std::function<void(const Progress&)> progress;
};

struct TargetOutcome {
  Target target;
  double lambda = 0;   // of the encode returned
  double reached = 0;  // the target's measure for it
  bool met = false;
  int encodes = 0;     // whole encodes the search ran
  // Probes (TargetOptions::steer): encodes of probe_frames frames of the sequence, in segments
  // spread over it, from which the first whole encode's lambda is estimated.
  int probes = 0;
  size_t probe_frames = 0;
  // A distortion target inside a step of the measure: between two lambdas less than
  // kStepLambdaRatio apart the distortion jumps over the band the target allows; the lower side
  // is returned and counts as met (the least distortion at or below the target that any lambda
  // near there gives).
  bool stepped = false;
  double step_above = 0;  // the distortion just past the step
  // The encode returned chose lambda mesh by mesh (TargetOptions::steer) around `lambda`, from
  // lambda_low to lambda_high.
  bool steered = false;
  double lambda_low = 0, lambda_high = 0;
  std::string advice;  // when not met: what was reached and what would help
};

// The target was not met (and best effort was not asked for).
class TargetNotMet : public EncodeError {
 public:
  TargetNotMet(const std::string& message, const TargetOutcome& outcome) : EncodeError(message), outcome_(outcome) {}
  const TargetOutcome& outcome() const { return outcome_; }

 private:
  TargetOutcome outcome_;
};

// Chooses lambda for a target: each encode also reports what its RD search would choose at a
// grid of lambdas around its own (EncoderConfig::lambda_grid), from which the next lambda is
// read, corrected by what that encode measured; usually two or three encodes for a distortion
// target, and for a rate target (steered, TargetOptions::steer) a probe and one or two encodes.
// config.lambda is the first lambda tried. Throws TargetNotMet unless the target is met or best effort is
// asked for; *outcome is filled either way.
EncodeResult encode_to_target(const std::vector<meshio::Mesh>& frames, const EncoderConfig& config, const Target& target,
                              const TargetOptions& options, TargetOutcome* outcome);

const char* target_name(Target::Kind kind);  // the option's name without --target-: bpvf, kbps, dm, da
// The target's measure of a result: bpvf, kbit/s, d_m or D_A (quality must be measured).
double target_measure(const EncodeResult& result, const EncoderConfig& config, Target::Kind kind);

// Rate and distortion of a result, as the target search and the reports see them.
double result_bpvf(const EncodeResult& result);
double result_kbps(const EncodeResult& result, const EncoderConfig& config);
double result_mean_error(const EncodeResult& result);

}  // namespace d3dmc::enc
