// The d3dmc syntax table (clause 7), unit types and limits, shared by decoder and encoder.
#pragma once

#include <cstdint>
#include <string>

namespace d3dmc {

inline constexpr uint32_t kStreamMagic = 0x44334D43;  // "D3MC"
inline constexpr int kVersionMajor = 1;
inline constexpr int kVersionMinor = 8;  // the highest this code reads and writes

enum class Descriptor { U, UV, UE, SE, F64, B8, AE, F1 };

enum class SyntaxElement {
#define D3DMC_SE(name, structure, descriptor, bits, min, max) name,
#include "syntax_elements.def"
#undef D3DMC_SE
  count
};

struct SyntaxElementInfo {
  const char* name;
  const char* structure;
  Descriptor descriptor;
  int bits;         // n of u(n) and f(n); 0 where the width is variable
  int64_t min;      // static range, clause 7.4
  int64_t max;
};

const SyntaxElementInfo& info(SyntaxElement se);
int syntax_element_count();
const SyntaxElementInfo& info_by_index(int index);

// "u(32)", "ue(v)", "ae(v)", ...
std::string descriptor_text(const SyntaxElementInfo& info);

// 7.4.2 unit_type values.
enum class UnitType : uint8_t {
  sequence_header = 1,
  i_mesh = 2,
  p_mesh = 3,
  frame_hash = 4,
  end_of_stream = 5,
};
const char* unit_type_name(int unit_type);

// Bytes of a unit that are not payload: unit_type, unit_size, unit_crc32 (unit_size u(32), as in
// streams of a version before 1.6).
inline constexpr int kUnitHeaderBytes = 5;
inline constexpr int kUnitTrailerBytes = 4;

// 7.3.2 (version 1.6): unit_size in 1 to 5 bytes of unit_size_more_flag u(1) and unit_size_bits
// u(7), the most significant 7 bits first; the first byte is not 0x80 (no leading zero group).
inline constexpr int kVariableUnitSizeVersionMinor = 6;
inline constexpr bool variable_unit_size(int version_minor) { return version_minor >= kVariableUnitSizeVersionMinor; }
inline constexpr int kMaxUnitSizeBytes = 5;
inline constexpr int kMaxUnitHeaderBytes = 1 + kMaxUnitSizeBytes;
// Bytes of unit_type and unit_size of a unit with a payload of payload_size bytes.
inline constexpr int unit_header_bytes(int version_minor, uint64_t payload_size) {
  if (!variable_unit_size(version_minor)) return kUnitHeaderBytes;
  int n = 1;
  while (n < kMaxUnitSizeBytes && (payload_size >> (7 * n)) != 0) ++n;
  return 1 + n;
}
// The unit_size bytes of a payload of payload_size bytes.
std::string unit_size_code(int version_minor, uint64_t payload_size);
enum class UnitSizeCode { ok, incomplete, leading_zero, too_long };
// Parses unit_size from the n bytes at p (those after unit_type): on ok, *size and its byte count
// *bytes; incomplete: more bytes are needed; leading_zero and too_long: not a conforming code.
UnitSizeCode parse_unit_size(const uint8_t* p, size_t n, int version_minor, uint64_t* size, int* bytes);

// 7.4.4 intra_order_mode values.
enum class IntraOrderMode : uint8_t {
  sequential = 0,          // Draco sequential connectivity: order kept by Draco
  edgebreaker_permuted = 1,  // Draco edgebreaker followed by vertex_permutation
  edgebreaker_native = 2,  // Draco edgebreaker; output in Draco's order
  edgebreaker_delta_permuted = 3,  // Draco edgebreaker followed by vertex_permutation_delta
  edgebreaker_mapped = 4,  // 1.1: Draco edgebreaker followed by vertex_map_data( ), CABAC coded
};
// The largest intra_order_mode of a stream with this version_minor (7.4.4).
inline constexpr int max_intra_order_mode(int version_minor) { return version_minor >= 1 ? 4 : 3; }

const char* intra_order_mode_name(IntraOrderMode mode);

// 7.4.5: the velocity weight W / 4 of temporal_prediction_weight 0..3.
inline constexpr int kTemporalWeight[4] = {0, 2, 3, 4};

// 8.4.7.1 (version 1.4): the affine fit of a predicted vertex's known neighbours. The fit uses the
// first kAffineMaxNeighbours of them, their reference offsets scaled below 2^kAffineOffsetBits,
// the vertex's own offset clipped to +-kAffineTargetClip, their motion deviations clipped to
// +-kAffineMotionClip, and the solve carries kAffineFractionBits fraction bits. The ridge G / 16
// of the mean squared offset for affine_prediction_ridge 1..3 (0: no fit).
inline constexpr int kAffineMaxNeighbours = 8;
inline constexpr int kAffineOffsetBits = 6;
inline constexpr int64_t kAffineTargetClip = 127;
inline constexpr int64_t kAffineMotionClip = int64_t{1} << 20;
inline constexpr int kAffineFractionBits = 20;
inline constexpr int kAffineRidge[4] = {0, 16, 4, 1};
// 7.3.3 (version 1.7): affine_key_geometry_flag, by which the fit's reference offsets are those of
// the I-mesh of the GOM (KeyPos) rather than those of the reference mesh.
inline constexpr int kAffineKeyGeometryVersionMinor = 7;
// 7.3.3 (version 1.8): texcoord_enabled_flag, in place of reserved_zero_1bit, by which every
// I-mesh with faces carries texcoord_data( ) (7.3.4.2), the texture coordinates of its corners.
inline constexpr int kTexCoordVersionMinor = 8;
inline constexpr int kMaxTexCoordBits = 24;

// 7.3.5 (version 1.5): the P-mesh header codes mv_range_shared_flag, then one shared mv_range or
// the three, and octree_depth_reduction in place of mv_range[ 3 ] and octree_max_depth.
inline constexpr int kLeanHeaderVersionMinor = 5;
inline constexpr bool lean_p_mesh_header(int version_minor) { return version_minor >= kLeanHeaderVersionMinor; }

// 7.3.5 (version 1.6): after the first P-mesh of a GOM, the P-mesh header codes
// p_header_inherit_flag, by which it takes its quantization and entropy-coder parameters from the
// previous P-mesh of the GOM, and its motion ranges as differences from that P-mesh's.
inline constexpr int kCompactHeaderVersionMinor = 6;
inline constexpr bool compact_p_mesh_header(int version_minor) { return version_minor >= kCompactHeaderVersionMinor; }

// 8.4.1 (version 1.6): what a P-mesh header leaves to the next P-mesh of its GOM. Emptied at
// every I-mesh (and so where random access starts decoding); set by every P-mesh.
struct PHeaderHistory {
  bool available = false;  // a P-mesh of the GOM precedes
  int mv_quant_bits = 0;
  int64_t mv_range[3] = {0, 0, 0};
  int octree_depth_reduction = 0;
  int mv_unary_cutoff = 0;
  int mv_eg_order = 0;
  int residual_unary_cutoff = 0;
  int residual_eg_order = 0;
  int residual_prediction_weight = 0;
  int affine_prediction_ridge = 0;
};

// 7.4.7 cell_mode values.
enum class CellMode : uint8_t { direct = 0, mean = 1, trilinear = 2, predicted = 3 };
const char* cell_mode_name(CellMode mode);

inline constexpr int kMinQuantBits = 5;
inline constexpr int kMaxQuantBits = 11;        // in version 1.0 streams
inline constexpr int kMaxQuantBitsV1_1 = 15;    // in version 1.1 streams (7.4.5)
inline constexpr int max_quant_bits(int version_minor) { return version_minor >= 1 ? kMaxQuantBitsV1_1 : kMaxQuantBits; }
inline constexpr int kMaxPositionBits = 24;
// 7.4.5, 8.4.8 (version 1.2): mesh_lattice_period is in 1/256 lattice units, at least one unit.
inline constexpr int kMeshLatticePeriodShift = 8;
inline constexpr int64_t kMinMeshLatticePeriod = int64_t{1} << kMeshLatticePeriodShift;
inline constexpr int64_t kMaxMeshLatticePeriod = int64_t{1} << 32;
inline constexpr int kMaxUnaryCutoff = 16;
inline constexpr int kMaxEgOrder = 12;
inline constexpr int kMaxEgPrefix = 24;  // 9.2.3: longer Exp-Golomb prefixes are an error
inline constexpr uint32_t kMaxVertexCount = 16777216;
inline constexpr int kFrameMd5Bytes = 16;

// 7.4.5, 8.4.3: the quantizer's level count on one side of zero, L = 2^(b-1) - 1.
inline constexpr int64_t quant_levels(int mv_quant_bits) { return (int64_t{1} << (mv_quant_bits - 1)) - 1; }
// 7.4.7: coded values lie in [-(2^b - 1), 2^b - 1].
inline constexpr int64_t max_coded_mv(int mv_quant_bits) { return (int64_t{1} << mv_quant_bits) - 1; }

// Number of bits of vertex_permutation[ i ]: Ceil( Log2( vertex_count ) ), 7.4.4.
int permutation_bits(uint32_t vertex_count);

}  // namespace d3dmc
