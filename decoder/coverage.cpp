#include "coverage.h"

#include <mutex>
#include <set>

#include "syntax.h"

namespace d3dmc::dec::coverage {

namespace {
std::mutex& lock() {
  static std::mutex m;
  return m;
}
std::set<std::string>& points() {
  static std::set<std::string> s;
  return s;
}
}  // namespace

void hit(const std::string& point) {
  std::lock_guard<std::mutex> guard(lock());
  points().insert(point);
}

std::vector<std::string> reached() {
  std::lock_guard<std::mutex> guard(lock());
  return {points().begin(), points().end()};
}

std::vector<std::string> required_points() {
  std::vector<std::string> out;
  for (int i = 0; i < syntax_element_count(); ++i) out.push_back(std::string("se:") + info_by_index(i).name);
  // Every leaf kind at every depth of a 24-bit lattice's octree, and a split at every depth
  // that has children.
  for (int depth = 0; depth < kMaxPositionBits; ++depth) {
    for (const char* kind : {"zero", "direct", "mean", "trilinear"}) out.push_back("cell:" + std::string(kind) + ":d" + std::to_string(depth));
    if (depth + 1 < kMaxPositionBits) out.push_back("cell:split:d" + std::to_string(depth));
  }
  for (int b = kMinQuantBits; b <= kMaxQuantBitsV1_1; ++b) out.push_back("mv_quant_bits:" + std::to_string(b));
  for (const char* p : {
           "cell:unit_side",             // a leaf of side 1 (depth = RootLog2)
           "cell:at_max_depth_multi",    // several vertices where octree_max_depth forbids a split
           "cell:single_vertex", "cell:empty_child",
           "uegk:prefix_only", "uegk:suffix", "uegk:suffix_long",  // an Exp-Golomb prefix of 8 or more
           "uegk:cutoff_0", "uegk:cutoff_max", "uegk:order_0", "uegk:order_max",
           "uegk:negative", "uegk:positive", "uegk:zero", "uegk:magnitude_max",
           "mv_range:zero_component", "recon:clip_low", "recon:clip_high",
           "intra_order_mode:0", "intra_order_mode:1", "intra_order_mode:2", "intra_order_mode:3", "intra_shift:0", "intra_shift:nonzero",
           "intra_order_mode:4", "vertex_map:merged", "vertex_map:reuse", "vertex_map:reuse_choice",
           "vertex_map:far", "vertex_map:near", "vertex_map:candidate_choice", "vertex_map:class_long",
           "vertex_map:delta_negative", "vertex_map:delta_positive", "vertex_map:delta_zero",
           "position_bits:1", "position_bits:24", "lattice:coordinate_0", "lattice:coordinate_max",
           "mesh:single_vertex", "mesh:no_faces", "mesh:large",
           "time:delta_1", "time:delta_large", "gom:restart", "gom:contexts_carried_10",
           "stream:start_later", "frame_hash:present", "frame_hash:absent",
           // version 1.1 tools
           "version:1.0", "version:1.1", "tools:spatial_on", "tools:spatial_off", "tools:temporal_on",
           "tools:temporal_off", "temporal:weight_0", "temporal:weight_1", "temporal:weight_2", "temporal:weight_3", "temporal:clip", "cell:predicted:d0",
           "cell:predicted:d1", "cell:predicted:d2", "predicted:no_neighbour", "predicted:six_neighbours",
           // version 1.2: the mesh lattice
           "version:1.2", "tools:mesh_lattice_on", "tools:mesh_lattice_off", "mesh_lattice:on", "mesh_lattice:off",
           "mesh_lattice:below_origin", "mesh_lattice:clip_high",
           // version 1.3: the residual tools
           "version:1.3", "tools:residual_context_on", "tools:residual_context_off", "tools:residual_prediction_on",
           "tools:residual_prediction_off", "residual_context:class_0", "residual_context:class_1",
           "residual_context:class_2", "residual_context:class_3", "residual_context:class_4",
           "residual_prediction:weight_0", "residual_prediction:weight_1", "residual_prediction:weight_2",
           "residual_prediction:weight_3",
           // version 1.4: affine prediction
           "version:1.4", "tools:affine_prediction_on", "tools:affine_prediction_off", "affine_prediction:ridge_0",
           "affine_prediction:ridge_1", "affine_prediction:ridge_2", "affine_prediction:ridge_3",
           "affine_prediction:too_few_neighbours", "affine_prediction:neighbours_capped",
           "affine_prediction:offsets_scaled", "affine_prediction:target_clipped",
           // version 1.5: the lean P-mesh header
           "version:1.5", "p_header:mv_range_shared", "p_header:mv_range_per_component", "p_header:depth_reduced",
           // version 1.6: the compact P-mesh header
           "version:1.6", "p_header:inherited", "p_header:not_inherited", "p_header:mv_range_changed",
           "unit:size_bytes_1", "unit:size_bytes_2", "unit:size_leading_zero", "unit:size_too_long", "unit:size_truncated",
           // version 1.7: the affine key geometry; a vertex whose known neighbours (or ridge) differ
           // from those of its previous fit in the GOM, and KeyPos of a GOM after the first
           "version:1.7", "tools:affine_key_geometry_on", "tools:affine_key_geometry_off",
           "affine_key:neighbours_changed", "affine_key:ridge_changed", "affine_key:later_gom",
           // version 1.8: texture coordinates; a vertex with several values (a seam), a reuse among
           // several, lattice extremes, and a GOM without them in a stream with the flag
           "version:1.8", "tools:texcoord_on", "tools:texcoord_off", "texcoord:reuse", "texcoord:reuse_choice",
           "texcoord:seam", "texcoord:none_in_gom", "texcoord:bits_max", "texcoord:coordinate_0",
           "texcoord:coordinate_max",
           // rules of clauses 7 to 10 that only a non-conforming stream (or a level) reaches
           "intra_order_mode:1_single_vertex", "rule:i_mesh_alignment_bit", "rule:cabac_alignment_bit",
           "rule:cabac_init_p_mesh", "rule:cabac_init_vertex_map", "rule:end_of_mesh_flag_0",
           "rule:cabac_trailing_bit", "rule:cabac_trailing_byte", "rule:draco_header_counts",
           "rule:draco_mesh_for_point_cloud", "rule:draco_point_cloud_for_mesh", "rule:second_sequence_header",
           "rule:end_of_stream_before_i_mesh", "rule:i_mesh_time", "rule:no_i_mesh_at_start",
           "rule:verify_missing_hash"})
    out.push_back(p);
  // Every error class of Table 10-1.
  for (const char* error_class : {"bad_magic", "unsupported_version", "truncated", "crc_mismatch", "unit_order",
                                  "out_of_range", "intra_payload", "trailing_data", "hash_mismatch", "limit_exceeded"})
    out.push_back(std::string("error:") + error_class);
  // The decisions of the order of detection (clause 10.3) that two readings of the text could
  // take differently: each is reached by a stream in which both checks fail.
  for (const char* decision : {
           "order:magic_before_truncated",          // fewer than 4 bytes: bad_magic, not truncated
           "order:truncated_before_version",        // 4 or 5 bytes: truncated, whatever version_major is
           "order:trailing_before_unit_header",     // fewer than 5 bytes after end_of_stream: trailing_data
           "order:trailing_before_start_check",     // bytes after end_of_stream and no I-mesh at the start
           "order:crc_before_unit_type",            // a corrupt unit of a type not allowed there: crc_mismatch
           "order:reserved_type_before_unit_order", // a reserved first unit: out_of_range
           "order:second_sequence_header_before_payload",
           "order:sequence_header_elements_before_size",
           "order:level_frame_count_at_read",
           "order:i_mesh_index_and_time_after_payload",
           "order:draco_header_before_decode",      // check 0 before the decoded positions' range
           "order:alignment_before_trailing",
           "order:p_mesh_index_after_payload",
           "order:truncated_before_end_of_mesh_flag",
           "order:hash_mismatch_at_frame_hash_unit",
           "order:missing_hash_at_next_mesh",
           "order:end_of_stream_payload_before_unit_order",
           "order:end_truncated_before_frame_count"})
    out.push_back(decision);
  return out;
}

}  // namespace d3dmc::dec::coverage
