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

std::string unit_size_code(int version_minor, uint64_t payload_size) {
  std::string out;
  if (!variable_unit_size(version_minor)) {
    for (int i = 3; i >= 0; --i) out.push_back(char(uint8_t(payload_size >> (8 * i))));
    return out;
  }
  const int n = unit_header_bytes(version_minor, payload_size) - 1;
  for (int i = n - 1; i >= 0; --i) out.push_back(char(uint8_t(((payload_size >> (7 * i)) & 0x7F) | (i > 0 ? 0x80 : 0))));
  return out;
}

UnitSizeCode parse_unit_size(const uint8_t* p, size_t n, int version_minor, uint64_t* size, int* bytes) {
  if (!variable_unit_size(version_minor)) {
    if (n < 4) return UnitSizeCode::incomplete;
    *size = uint64_t(p[0]) << 24 | uint64_t(p[1]) << 16 | uint64_t(p[2]) << 8 | uint64_t(p[3]);
    *bytes = 4;
    return UnitSizeCode::ok;
  }
  uint64_t value = 0;
  for (int i = 0; i < kMaxUnitSizeBytes; ++i) {
    if (size_t(i) >= n) return UnitSizeCode::incomplete;
    if (i == 0 && p[0] == 0x80) return UnitSizeCode::leading_zero;
    value = value << 7 | (p[i] & 0x7F);
    if ((p[i] & 0x80) == 0) {
      *size = value;
      *bytes = i + 1;
      return UnitSizeCode::ok;
    }
  }
  return UnitSizeCode::too_long;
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
