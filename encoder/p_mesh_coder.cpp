#include "p_mesh_coder.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "bit_writer.h"
#include "cabac_encoder.h"
#include "fixed_planner.h"
#include "octree_plan.h"
#include "p_mesh_tree_writer.h"
#include "rate_model.h"
#include "rd_planner.h"
#include "spatial_prediction.h"
#include "trace_format.h"

namespace d3dmc::enc {

namespace {

// Counts the magnitude of each component of q.
void count_magnitudes(const Values& q, std::vector<int64_t> histogram[3]) {
  for (int c = 0; c < 3; ++c) {
    const size_t magnitude = size_t(std::abs(q[c]));
    if (histogram[c].size() <= magnitude) histogram[c].resize(magnitude + 1, 0);
    ++histogram[c][magnitude];
  }
}

void collect_values(const CellPlan& plan, std::vector<int64_t> histogram[3]) {
  if (!plan.nonzero) return;
  if (plan.split) {
    for (const CellPlan& child : plan.children) collect_values(child, histogram);
    return;
  }
  for (const Values& q : plan.values) count_magnitudes(q, histogram);
}

// log2( 1 + m ), the bits estimate of a magnitude m: tabulated for the small magnitudes most
// motions and residuals have (the estimates sum it over every vertex for each candidate).
double log2_one_plus(int64_t m) {
  static const std::vector<double> table = [] {
    std::vector<double> t(4096);
    for (size_t k = 0; k < t.size(); ++k) t[k] = std::log2(1.0 + double(k));
    return t;
  }();
  return size_t(m) < table.size() ? table[size_t(m)] : std::log2(1.0 + double(m));
}

RdModes rd_modes(Mode mode) {
  switch (mode) {
    case Mode::direct: return RdModes::direct_only;
    case Mode::rdo_trilinear: return RdModes::trilinear_only;
    case Mode::rdo_trilinear_direct: return RdModes::trilinear_direct;
    default: return RdModes::all;
  }
}

// Squared-error distortion: at the same operating point of a uniform quantizer at high rate,
// dD/dR of the squared error is about 9.5 lambda^2 when that of the Euclidean error is lambda.
double rd_lambda(const PMeshParams& params) {
  return params.squared_error ? 9.5 * params.lambda_lattice * params.lambda_lattice : params.lambda_lattice;
}

// A plan for one prediction reference, and what it was chosen with.
struct Planned {
  std::vector<Motion> motion;
  std::vector<Motion> residuals;  // open-loop residuals, with spatial prediction
  int residual_weight = 0;        // residual_prediction_weight they were estimated with
  int affine_ridge = 0;           // affine_prediction_ridge they were estimated with
  CellPlan plan;
  Quantizer quantizer;
  int max_depth = 0;
  int quant_bits = 0;
  double cost = 0;  // J of the RD search (RDO modes)
  std::vector<RdGridPoint> grid;  // PMeshParams::lambda_grid
};

// The quantizer whose step is the mesh lattice's period in every component, with the fewest
// mv_quant_bits that reach every motion; false when none does (or the period exceeds LatticeMax).
bool lattice_quantizer(const std::vector<Motion>& motion, const MeshLattice& lattice, int max_quant_bits,
                       Quantizer* quantizer, int* quant_bits) {
  int64_t largest[3] = {0, 0, 0};
  for (const Motion& m : motion)
    for (int c = 0; c < 3; ++c) largest[c] = std::max<int64_t>(largest[c], std::abs(m[c]));
  for (int b = kMinQuantBits; b <= max_quant_bits; ++b) {
    Quantizer q;
    q.levels = quant_levels(b);
    q.max_coded = max_coded_mv(b);
    bool reaches = true;
    for (int c = 0; c < 3; ++c) {
      const double step = double(lattice.period[c]) / double(kMinMeshLatticePeriod);
      q.range[c] = std::max<int64_t>(1, std::llround(step * double(q.levels)));
      if (q.range[c] > lattice.lattice_max) return false;
      const double needed = double(largest[c]) * double(q.levels) / double(q.range[c]) + 1;
      if (needed > double(q.max_coded)) reaches = false;
    }
    if (reaches) {
      *quantizer = q;
      *quant_bits = b;
      return true;
    }
  }
  return false;
}

// 8.4.7.1 mirrored: the positions the affine fit takes its offsets from.
const std::vector<LatticePoint>& fit_geometry(const PMeshParams& params, const std::vector<LatticePoint>& reference) {
  return params.key_positions ? *params.key_positions : reference;
}

// open_fits: where given, open_loop_fits of every ridge on the fit's geometry of this reference.
Planned plan_mesh(const std::vector<LatticePoint>& reference, const std::vector<LatticePoint>& current,
                  const PMeshParams& params, const ContextTable& contexts, const MeshLattice* snap,
                  const AffineFits* open_fits) {
  const size_t count = reference.size();
  Planned out;
  out.motion.resize(count);
  for (size_t v = 0; v < count; ++v)
    for (int c = 0; c < 3; ++c) out.motion[v][c] = int64_t(current[v][c]) - reference[v][c];
  const std::vector<Motion>& motion = out.motion;
  const OctreeGeometry geometry(reference);
  int quant_bits = params.mv_quant_bits;
  const StreamOverrides* overrides = params.overrides;
  if (overrides && overrides->mv_quant_bits) {
    const int forced = overrides->mv_quant_bits(params.mesh_index);
    if (forced != 0) quant_bits = forced;
  }
  const bool uniform_step =
      params.uniform_step && !(overrides && overrides->per_component_range && overrides->per_component_range(params.mesh_index));
  // The octree's depth: RootLog2, less a reduction a test stream forces (version 1.5 headers).
  const int reduction = params.lean_header && overrides && overrides->depth_reduction
                            ? std::clamp(overrides->depth_reduction(params.mesh_index), 0, geometry.root_log2)
                            : 0;
  if (overrides && overrides->plan) {
    if (quant_bits == 0) quant_bits = 8;
    out.quantizer = Quantizer(motion, quant_bits, 256, uniform_step);
    out.max_depth = geometry.root_log2 - reduction;
    out.plan = overrides->plan(PlanInputs{params.mesh_index, reference, motion, out.quantizer, geometry, out.max_depth});
  } else if (params.mode == Mode::fixed) {
    if (quant_bits == 0) quant_bits = 8;
    out.quantizer = Quantizer(motion, quant_bits, 256, uniform_step);
    out.max_depth = geometry.root_log2 - reduction;
    double threshold = params.threshold_lattice;
    if (threshold <= 0) {
      const int64_t widest = std::max({out.quantizer.range[0], out.quantizer.range[1], out.quantizer.range[2]});
      threshold = double(widest) / double(out.quantizer.levels);
    }
    out.plan = plan_fixed(reference, motion, out.quantizer, geometry, out.max_depth, threshold);
  } else {
    RdParams rd;
    rd.modes = rd_modes(params.mode);
    rd.lambda = rd_lambda(params);
    rd.squared_error = params.squared_error;
    rd.quant_distortion_weight = params.quant_distortion_weight;
    rd.uniform_step = uniform_step;
    rd.depth_reduction = reduction;
    rd.threads = params.threads;
    std::vector<double> rd_grid;
    if (params.lambda_grid) {
      PMeshParams at = params;
      for (double lambda_lattice : *params.lambda_grid) {
        at.lambda_lattice = lambda_lattice;
        rd_grid.push_back(rd_lambda(at));
      }
      rd.lambda_grid = &rd_grid;
    }
    if (params.neighbourhood) {
      // The affine prediction ridge and residual prediction weight whose open-loop residuals
      // promise the fewest bits.
      const int ridges = params.affine_prediction ? 4 : 1, weights = params.residual_prediction ? 4 : 1;
      double least = 0;
      const std::vector<std::vector<Motion>> by_ridge =
          open_fits ? open_loop_residuals_by_ridge(*params.neighbourhood, *open_fits, motion, ridges)
                    : open_loop_residuals_by_ridge(*params.neighbourhood, fit_geometry(params, reference), motion, ridges);
      for (int ridge = 0; ridge < ridges; ++ridge) {
        const std::vector<Motion>& fitted = by_ridge[size_t(ridge)];
        for (int w = 0; w < weights; ++w) {
          std::vector<Motion> weighted = weighted_residuals(*params.neighbourhood, fitted, w);
          double bits = 0;
          for (const Motion& m : weighted)
            for (int c = 0; c < 3; ++c) bits += log2_one_plus(std::abs(m[c]));
          if ((ridge == 0 && w == 0) || bits < least) {
            least = bits;
            out.residuals = std::move(weighted);
            out.residual_weight = w;
            out.affine_ridge = ridge;
          }
        }
      }
      rd.predicted_residuals = &out.residuals;
      if (params.residual_context) rd.residual_classes = params.neighbourhood;
    }
    if (quant_bits == 0 && params.mode == Mode::direct) quant_bits = 8;
    rd.max_quant_bits = params.max_quant_bits;
    if (quant_bits != 0) rd.min_quant_bits = rd.max_quant_bits = quant_bits;
    Quantizer fixed;
    if (snap) {
      // One grid step per quantization step; where no quantizer reaches the motion so, the
      // search over the quantizers, snapped.
      if (lattice_quantizer(motion, *snap, params.max_quant_bits, &fixed, &rd.fixed_quant_bits))
        rd.fixed_quantizer = &fixed;
      rd.snap = snap;
    }
    RdPlan best = rd_plan(reference, motion, geometry, contexts, rd);
    out.plan = std::move(best.plan);
    out.quantizer = best.quantizer;
    out.max_depth = best.max_depth;
    quant_bits = best.mv_quant_bits;
    out.cost = best.cost;
    out.grid = std::move(best.grid);
  }
  out.quant_bits = quant_bits;
  return out;
}

// 8.4.1 mirrored: the reference extrapolated with weight / 4 of its velocity, clipped to the lattice.
std::vector<LatticePoint> extrapolate(const std::vector<LatticePoint>& reference, const std::vector<LatticePoint>& before,
                                      int64_t weight, int position_bits) {
  const int64_t lattice_max = (int64_t{1} << position_bits) - 1;
  std::vector<LatticePoint> out(reference.size());
  for (size_t v = 0; v < out.size(); ++v)
    for (int c = 0; c < 3; ++c) {
      const int64_t p = reference[v][c];
      out[v][c] = int32_t(std::clamp<int64_t>(p + ((weight * (p - before[v][c]) + 2) >> 2), 0, lattice_max));
    }
  return out;
}

// An estimate of the bits of the motion against reference (of the open-loop residuals when
// spatial prediction is on): the sum over vertices and components of log2( 1 + |value| ).
// open_fits: as for plan_mesh.
double estimated_bits(const std::vector<LatticePoint>& reference, const std::vector<LatticePoint>& current,
                      const PMeshParams& params, int affine_ridge, const AffineFits* open_fits) {
  std::vector<Motion> motion(reference.size());
  for (size_t v = 0; v < motion.size(); ++v)
    for (int c = 0; c < 3; ++c) motion[v][c] = int64_t(current[v][c]) - reference[v][c];
  if (params.neighbourhood && open_fits)
    motion = open_loop_residuals(*params.neighbourhood, *open_fits, motion, affine_ridge);
  else if (params.neighbourhood)
    motion = open_loop_residuals(*params.neighbourhood, fit_geometry(params, reference), motion, affine_ridge);
  double sum = 0;
  for (const Motion& m : motion)
    for (int c = 0; c < 3; ++c) sum += log2_one_plus(std::abs(m[c]));
  return sum;
}

// One coding of the P-mesh: with the mesh lattice snap (mesh_lattice_flag 1), or without (null).
PMeshCoded code_p_mesh(const std::vector<LatticePoint>& previous, const std::vector<LatticePoint>& current,
                       const PMeshParams& params, ContextTable& contexts, uint64_t payload_bit_base, bool trace,
                       const MeshLattice* snap) {
  const size_t count = previous.size();
  // Temporal prediction: of the velocity weights, the one whose reference leaves the motion
  // (with spatial prediction, the open-loop residuals) of the fewest estimated bits; one RD
  // search, not one per weight (an RD search per weight: twice to four times the encoder time).
  const bool temporal_present = params.temporal_enabled && params.before_reference != nullptr;
  const bool rdo = params.mode != Mode::fixed && !(params.overrides && params.overrides->plan);
  std::vector<LatticePoint> extrapolated;
  int temporal_weight = 0;
  // With the key geometry, the fit's geometry is the same for every reference tried and every
  // P-mesh of the GOM: the geometric part of the open-loop fits set up once, for the estimates and
  // the RD search (kept per thread: the P-meshes of a GOM are coded one after another).
  thread_local OpenLoopFitCache open_fits;
  const bool shared_fits = params.neighbourhood && params.affine_prediction && params.key_positions && rdo;
  const AffineFits* fits = shared_fits ? &open_fits.fits(*params.neighbourhood, *params.key_positions, 0xe) : nullptr;
  if (temporal_present && rdo) {
    // An extrapolation must promise 5 % fewer bits than the reference itself: the estimate does
    // not see how the extrapolation's errors weaken mean and trilinear cells.
    // With affine prediction, estimated with its middle ridge.
    const int ridge = params.affine_prediction ? 2 : 0;
    double least = 0.95 * estimated_bits(previous, current, params, ridge, fits);
    for (int w = 1; w < 4; ++w) {
      std::vector<LatticePoint> candidate =
          extrapolate(previous, *params.before_reference, kTemporalWeight[w], params.position_bits);
      const double bits = estimated_bits(candidate, current, params, ridge, fits);
      if (bits < least) {
        least = bits;
        temporal_weight = w;
        extrapolated = std::move(candidate);
      }
    }
  }
  Planned planned = plan_mesh(temporal_weight != 0 ? extrapolated : previous, current, params, contexts, snap, fits);
  // Without spatial prediction the estimate does not see what the octree's cells make of an
  // extrapolation: the RD search on the reference itself decides.
  if (temporal_weight != 0 && params.neighbourhood == nullptr) {
    Planned unextrapolated = plan_mesh(previous, current, params, contexts, snap, fits);
    if (unextrapolated.cost <= planned.cost) {
      planned = std::move(unextrapolated);
      temporal_weight = 0;
    }
  }
  const bool temporal = temporal_weight != 0;
  const std::vector<LatticePoint>& reference = temporal ? extrapolated : previous;
  const std::vector<Motion>& motion = planned.motion;
  const CellPlan& plan = planned.plan;
  const Quantizer& quantizer = planned.quantizer;
  const int max_depth = planned.max_depth, quant_bits = planned.quant_bits;
  const OctreeGeometry geometry(reference);
  const StreamOverrides* overrides = params.overrides;

  PMeshCoded out;
  if (snap) snap_direct_values(*snap, quantizer, reference, current, &planned.plan);
  out.mv_quant_bits = quant_bits;
  out.temporal_weight = temporal_weight;
  out.mesh_lattice = snap != nullptr;
  out.grid = std::move(planned.grid);
  out.reconstruction.resize(count);
  reconstruct_plan(plan, 0, geometry.root_origin, geometry, quantizer, reference, params.position_bits,
                   &out.reconstruction, snap);

  std::vector<int64_t> histogram[3];
  collect_values(plan, histogram);
  const bool coded[3] = {quantizer.range[0] > 0, quantizer.range[1] > 0, quantizer.range[2] > 0};
  Binarization binarization = choose_binarization(histogram, coded);
  // 8.4.7 mirrored: the predicted vertices, coded against the octree's reconstruction, with rates
  // estimated under the binarization their open-loop residuals suggest.
  PredictedVertices predicted;
  Binarization residual_binarization;
  std::vector<int64_t> residual_histogram[3];
  if (params.neighbourhood) {
    std::vector<uint8_t> marks(count, 0);
    mark_predicted(plan, &marks);
    for (int c = 0; c < 3; ++c) residual_histogram[c].assign(1, 0);
    for (size_t v = 0; v < count; ++v)
      if (marks[v]) {
        const Motion& e = planned.residuals[v];
        const double r[3] = {double(e[0]), double(e[1]), double(e[2])};
        count_magnitudes(quantizer.quantize(r), residual_histogram);
      }
    const ValueRates rates(contexts, choose_binarization(residual_histogram, coded), quantizer.max_coded, coded,
                           kCtxResidualPrefix);
    const double lambda = rdo ? rd_lambda(params) : 0;
    std::vector<ValueRates> class_rates;
    if (params.residual_context) {
      const Binarization residual_guess = choose_binarization(residual_histogram, coded);
      for (int k = 0; k < kResidualContextClasses; ++k)
        class_rates.emplace_back(contexts, residual_guess, quantizer.max_coded, coded, residual_prefix_context(k, 0));
    }
    // Residual prediction and affine prediction: the weight, then the ridge, whose coding of the
    // predicted vertices has the least J (or the ones a test stream forces).
    const std::vector<LatticePoint> octree_reconstruction = out.reconstruction;
    const int forced_weight = overrides && overrides->residual_weight ? overrides->residual_weight(params.mesh_index) : -1;
    const int forced_ridge = overrides && overrides->affine_ridge ? overrides->affine_ridge(params.mesh_index) : -1;
    // Every ridge tried: the geometric part of the predicted vertices' fits, the same for each
    // candidate (which neighbours are known does not depend on the coding), set up once.
    AffineFits candidate_fits;
    const bool every_ridge = params.affine_prediction && forced_ridge < 0 && rdo;
    if (every_ridge) candidate_fits = predicted_fits(*params.neighbourhood, marks, fit_geometry(params, reference), 0xe);
    auto code_with = [&](int weight, int ridge, std::vector<LatticePoint>* reconstruction) {
      *reconstruction = octree_reconstruction;
      return code_predicted_vertices(*params.neighbourhood, marks, reference, motion, quantizer, rates, lambda,
                                     params.squared_error, params.position_bits, reconstruction, snap,
                                     params.residual_context ? &class_rates : nullptr, weight, ridge,
                                     params.key_positions, every_ridge ? &candidate_fits : nullptr);
    };
    out.residual_weight = params.residual_prediction && forced_weight >= 0 ? forced_weight : planned.residual_weight;
    out.affine_ridge = params.affine_prediction && forced_ridge >= 0 ? forced_ridge : planned.affine_ridge;
    predicted = code_with(out.residual_weight, out.affine_ridge, &out.reconstruction);
    auto try_candidate = [&](int weight, int ridge) {
      std::vector<LatticePoint> reconstruction;
      PredictedVertices candidate = code_with(weight, ridge, &reconstruction);
      if (candidate.cost < predicted.cost) {
        predicted = std::move(candidate);
        out.reconstruction = std::move(reconstruction);
        out.residual_weight = weight;
        out.affine_ridge = ridge;
      }
    };
    if (params.residual_prediction && forced_weight < 0 && rdo) {
      const int ridge = out.affine_ridge, planned_weight = out.residual_weight;
      for (int w = 0; w < 4; ++w)
        if (w != planned_weight) try_candidate(w, ridge);
    }
    if (params.affine_prediction && forced_ridge < 0 && rdo) {
      const int weight = out.residual_weight, planned_ridge = out.affine_ridge;
      for (int r = 0; r < 4; ++r)
        if (r != planned_ridge) try_candidate(weight, r);
    }
    for (int c = 0; c < 3; ++c) residual_histogram[c].assign(1, 0);
    for (const Values& q : predicted.residuals) count_magnitudes(q, residual_histogram);
    residual_binarization = choose_binarization(residual_histogram, coded);
  }
  if (overrides && overrides->binarization) {
    Binarization forced = binarization;
    if (overrides->binarization(params.mesh_index, &forced.unary_cutoff, &forced.eg_order)) binarization = forced;
  }
  // Version 1.6: the previous P-mesh's quantization and binarizations taken with one flag, where
  // they are the same, or where coding the magnitudes with the previous binarizations costs (by the
  // estimate that chose this mesh's) no more than the header bits the flag saves.
  const PHeaderHistory* history = params.compact_header && params.header_history && params.header_history->available
                                      ? params.header_history
                                      : nullptr;
  const int depth_reduction = geometry.root_log2 - max_depth;
  const bool inherit =
      history && inherit_header(*history, quant_bits, depth_reduction, histogram,
                                params.neighbourhood ? residual_histogram : nullptr, coded,
                                overrides && overrides->header_inherit ? overrides->header_inherit(params.mesh_index) : -1,
                                &binarization, &residual_binarization);
  out.header_inherited = inherit;
  out.header_history.available = params.compact_header;
  out.header_history.mv_quant_bits = quant_bits;
  for (int c = 0; c < 3; ++c) out.header_history.mv_range[c] = quantizer.range[c];
  out.header_history.octree_depth_reduction = depth_reduction;
  out.header_history.mv_unary_cutoff = binarization.unary_cutoff;
  out.header_history.mv_eg_order = binarization.eg_order;
  out.header_history.residual_unary_cutoff = params.neighbourhood ? residual_binarization.unary_cutoff : 0;
  out.header_history.residual_eg_order = params.neighbourhood ? residual_binarization.eg_order : 0;

  std::ostringstream trace_text;
  Tracer tracer(trace ? &trace_text : nullptr);
  BitWriter writer(payload_bit_base);
  auto header_element = [&](SyntaxElement se, uint64_t value, const std::string& indices = "") {
    const uint64_t position = writer.stream_position();
    if (info(se).descriptor == Descriptor::UE) writer.write_ue(value);
    else writer.write_bits(value, info(se).bits);
    tracer.element(position, se, int64_t(value), indices);
  };
  header_element(SyntaxElement::mesh_time_delta_minus1, params.time_delta - 1);
  if (temporal_present) header_element(SyntaxElement::temporal_prediction_weight, uint64_t(temporal_weight));
  if (params.lattice_enabled) {
    header_element(SyntaxElement::mesh_lattice_flag, snap != nullptr);
    if (snap)
      for (int c = 0; c < 3; ++c) {
        const std::string index = "[" + std::to_string(c) + "]";
        header_element(SyntaxElement::mesh_lattice_origin, uint64_t(snap->origin[c]), index);
        header_element(SyntaxElement::mesh_lattice_period, uint64_t(snap->period[c]), index);
      }
  }
  auto signed_element = [&](SyntaxElement se, int64_t value, const std::string& indices = "") {
    const uint64_t position = writer.stream_position();
    writer.write_se(value);
    tracer.element(position, se, value, indices);
  };
  if (history) header_element(SyntaxElement::p_header_inherit_flag, inherit);
  if (!inherit) header_element(SyntaxElement::mv_quant_bits, uint64_t(quant_bits));
  // Version 1.5: one mv_range when the three are equal, and octree_max_depth below RootLog2;
  // version 1.6: after the GOM's first P-mesh, the ranges as differences from the previous ones.
  const bool shared = params.lean_header && quantizer.range[0] == quantizer.range[1] && quantizer.range[1] == quantizer.range[2];
  if (params.lean_header) header_element(SyntaxElement::mv_range_shared_flag, shared);
  if (shared && history)
    signed_element(SyntaxElement::mv_range_shared_delta, quantizer.range[0] - history->mv_range[0]);
  else if (shared)
    header_element(SyntaxElement::mv_range_shared, uint64_t(quantizer.range[0]));
  else
    for (int c = 0; c < 3; ++c) {
      const std::string index = "[" + std::to_string(c) + "]";
      if (history)
        signed_element(SyntaxElement::mv_range_delta, quantizer.range[c] - history->mv_range[c], index);
      else
        header_element(SyntaxElement::mv_range, uint64_t(quantizer.range[c]), index);
    }
  if (inherit) {
  } else if (params.lean_header) {
    header_element(SyntaxElement::octree_depth_reduction, uint64_t(depth_reduction));
  } else {
    header_element(SyntaxElement::octree_max_depth, uint64_t(max_depth));
  }
  if (!inherit) {
    header_element(SyntaxElement::mv_unary_cutoff, uint64_t(binarization.unary_cutoff));
    header_element(SyntaxElement::mv_eg_order, uint64_t(binarization.eg_order));
  }
  if (params.neighbourhood) {
    if (!inherit) {
      header_element(SyntaxElement::residual_unary_cutoff, uint64_t(residual_binarization.unary_cutoff));
      header_element(SyntaxElement::residual_eg_order, uint64_t(residual_binarization.eg_order));
    }
    if (params.residual_prediction) header_element(SyntaxElement::residual_prediction_weight, uint64_t(out.residual_weight));
    if (params.affine_prediction) header_element(SyntaxElement::affine_prediction_ridge, uint64_t(out.affine_ridge));
  }
  while (!writer.byte_aligned()) header_element(SyntaxElement::cabac_alignment_zero_bit, 0);
  out.bits_header = double(writer.position());

  CabacEncoder cabac(&writer);
  TreeWriter tree(cabac, contexts, tracer, quantizer, max_depth, binarization, residual_binarization,
                  params.neighbourhood != nullptr, &out);
  tree.cell(plan, 0);
  tree.predicted(predicted);
  const uint64_t position = cabac.bin_count();
  cabac.encode_terminate(1);
  tracer.element(position, SyntaxElement::end_of_mesh_flag, 1);
  while (!writer.byte_aligned()) writer.write_bit(0);
  out.payload = writer.bytes();
  out.trace = trace_text.str();
  // Scale the estimates to the bits the arithmetic coder actually wrote.
  const double estimated = out.bits_structure + out.bits_modes + out.bits_vectors;
  const double actual = double(writer.position()) - out.bits_header;
  if (estimated > 0) {
    const double scale = actual / estimated;
    out.bits_structure *= scale;
    out.bits_modes *= scale;
    out.bits_vectors *= scale;
  } else {
    out.bits_structure = actual;
  }
  double distortion = 0;
  for (size_t v = 0; v < count; ++v) {
    double e2 = 0;
    for (int c = 0; c < 3; ++c) {
      const double e = double(out.reconstruction[v][c]) - double(current[v][c]);
      e2 += e * e;
    }
    distortion += params.squared_error ? e2 : std::sqrt(e2);
  }
  out.cost = distortion + rd_lambda(params) * 8.0 * double(out.payload.size());
  return out;
}

}  // namespace

PMeshCoded encode_p_mesh(const std::vector<LatticePoint>& previous, const std::vector<LatticePoint>& current,
                         const PMeshParams& params, ContextTable& contexts, uint64_t payload_bit_base, bool trace) {
  const bool rdo = params.mode != Mode::fixed && !(params.overrides && params.overrides->plan);
  if (params.lattice && params.lattice_forced)
    return code_p_mesh(previous, current, params, contexts, payload_bit_base, trace, params.lattice);
  if (!params.lattice || !params.lattice_enabled || !rdo)
    return code_p_mesh(previous, current, params, contexts, payload_bit_base, trace, nullptr);
  ContextTable snapped_contexts = contexts;
  PMeshCoded snapped = code_p_mesh(previous, current, params, snapped_contexts, payload_bit_base, trace, params.lattice);
  ContextTable plain_contexts = contexts;
  PMeshCoded plain = code_p_mesh(previous, current, params, plain_contexts, payload_bit_base, trace, nullptr);
  if (snapped.cost < plain.cost) {
    contexts = snapped_contexts;
    return snapped;
  }
  contexts = plain_contexts;
  return plain;
}

}  // namespace d3dmc::enc
