#include "syntax.h"

namespace d3dmc {

namespace {

const SyntaxElementInfo kTable[] = {
#define D3DMC_SE(name, structure, descriptor, bits, min, max) \
  {#name, #structure, Descriptor::descriptor, bits, int64_t(min), int64_t(max)},
#include "syntax_elements.def"
#undef D3DMC_SE
};

static_assert(sizeof(kTable) / sizeof(kTable[0]) == size_t(SyntaxElement::count));

}  // namespace

const SyntaxElementInfo& info(SyntaxElement se) { return kTable[int(se)]; }
int syntax_element_count() { return int(SyntaxElement::count); }
const SyntaxElementInfo& info_by_index(int index) { return kTable[index]; }

std::string descriptor_text(const SyntaxElementInfo& info) {
  switch (info.descriptor) {
    case Descriptor::U: return "u(" + std::to_string(info.bits) + ")";
    case Descriptor::UV: return "u(v)";
    case Descriptor::UE: return "ue(v)";
    case Descriptor::SE: return "se(v)";
    case Descriptor::F64: return "f(64)";
    case Descriptor::B8: return "b(8)";
    case Descriptor::AE: return "ae(v)";
    case Descriptor::F1: return "f(1)";
  }
  return "?";
}

const char* unit_type_name(int unit_type) {
  switch (unit_type) {
    case 1: return "sequence_header";
    case 2: return "i_mesh";
    case 3: return "p_mesh";
    case 4: return "frame_hash";
    case 5: return "end_of_stream";
    default: return "unknown";
  }
}

const char* intra_order_mode_name(IntraOrderMode mode) {
  switch (mode) {
    case IntraOrderMode::sequential: return "sequential";
    case IntraOrderMode::edgebreaker_permuted: return "edgebreaker+permutation";
    case IntraOrderMode::edgebreaker_native: return "edgebreaker";
    case IntraOrderMode::edgebreaker_delta_permuted: return "edgebreaker+permutation deltas";
    case IntraOrderMode::edgebreaker_mapped: return "edgebreaker+vertex map";
  }
  return "?";
}

const char* cell_mode_name(CellMode mode) {
  switch (mode) {
    case CellMode::direct: return "direct";
    case CellMode::mean: return "mean";
    case CellMode::trilinear: return "trilinear";
    case CellMode::predicted: return "predicted";
  }
  return "?";
}

int permutation_bits(uint32_t vertex_count) {
  int bits = 0;
  while ((uint64_t{1} << bits) < vertex_count) ++bits;
  return bits;
}

}  // namespace d3dmc
