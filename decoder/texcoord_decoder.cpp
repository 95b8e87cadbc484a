#include "texcoord_decoder.h"

#include <cmath>
#include <cstring>
#include <string>

#include "coverage.h"
#include "syntax.h"

namespace d3dmc::dec {

namespace {

[[noreturn]] void fail(ErrorClass error_class, const std::string& message) {
  throw SyntaxFailure{error_class, message};
}

std::string corner_name(size_t f, int k) { return "[" + std::to_string(f) + "][" + std::to_string(k) + "]"; }

}  // namespace

std::shared_ptr<const TexCoordSet> decode_texcoords(BitReader& reader, Tracer& trace, uint32_t vertex_count,
                                                    const std::vector<Triangle>& faces) {
  const SyntaxElementInfo& bits_info = info(SyntaxElement::texcoord_bits);
  uint64_t position = reader.stream_position();
  const uint64_t bits = reader.read_bits(bits_info.bits);
  if (reader.error()) fail(ErrorClass::truncated, "unit ends inside texcoord_bits");
  trace.element(position, SyntaxElement::texcoord_bits, int64_t(bits));
  if (int64_t(bits) > bits_info.max)
    fail(ErrorClass::out_of_range, "texcoord_bits = " + std::to_string(bits) + " is outside [0, " +
                                       std::to_string(bits_info.max) + "]");
  if (bits == 0) {
    D3DMC_COVER("texcoord:none_in_gom");
    return nullptr;
  }
  auto set = std::make_shared<TexCoordSet>();
  set->bits = int(bits);
  auto read_f64 = [&](SyntaxElement se, const std::string& indices) {
    const uint64_t at = reader.stream_position();
    const double value = reader.read_f64();
    if (reader.error()) fail(ErrorClass::truncated, std::string("unit ends inside ") + info(se).name);
    if (trace.on()) {
      uint64_t pattern;
      std::memcpy(&pattern, &value, sizeof pattern);
      trace.element(at, se, int64_t(pattern), indices);
    }
    if (!std::isfinite(value)) fail(ErrorClass::out_of_range, std::string(info(se).name) + indices + " is not finite");
    return value;
  };
  for (int c = 0; c < 2; ++c) set->origin[c] = read_f64(SyntaxElement::texcoord_origin, "[" + std::to_string(c) + "]");
  set->step = read_f64(SyntaxElement::texcoord_step, "");
  if (!(set->step > 0)) fail(ErrorClass::out_of_range, "texcoord_step is not positive");
  if (bits == uint64_t(kMaxTexCoordBits)) D3DMC_COVER("texcoord:bits_max");
  const int64_t value_max = (int64_t{1} << bits) - 1;
  // 8.3.5: VertexTexCoords( v ), the values the corners of vertex v have used so far, in order.
  std::vector<std::vector<uint32_t>> vertex_values(vertex_count);
  set->corners.resize(faces.size());
  TexCoordPoint previous{0, 0};
  for (size_t f = 0; f < faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = faces[f][k];
      std::vector<uint32_t>& used = vertex_values[v];
      bool reuse = false;
      if (!used.empty()) {
        position = reader.stream_position();
        reuse = reader.read_bit() != 0;
        if (reader.error()) fail(ErrorClass::truncated, "unit ends inside texcoord_reuse_flag" + corner_name(f, k));
        if (trace.on()) trace.element(position, SyntaxElement::texcoord_reuse_flag, reuse, corner_name(f, k));
      }
      uint32_t index;
      if (reuse) {
        uint64_t idx = 0;
        if (used.size() > 1) {
          position = reader.stream_position();
          idx = reader.read_ue();
          if (reader.error()) fail(ErrorClass::truncated, "unit ends inside texcoord_reuse_idx" + corner_name(f, k));
          if (trace.on()) trace.element(position, SyntaxElement::texcoord_reuse_idx, int64_t(idx), corner_name(f, k));
          if (idx >= used.size())
            fail(ErrorClass::out_of_range, "texcoord_reuse_idx" + corner_name(f, k) + " = " + std::to_string(idx) +
                                               " is not below NumVertexTexCoords = " + std::to_string(used.size()) +
                                               " (vertex " + std::to_string(v) + ")");
          D3DMC_COVER("texcoord:reuse_choice");
        }
        D3DMC_COVER("texcoord:reuse");
        index = used[size_t(idx)];
      } else {
        if (!used.empty()) D3DMC_COVER("texcoord:seam");
        TexCoordPoint value;
        for (int c = 0; c < 2; ++c) {
          position = reader.stream_position();
          const int64_t delta = reader.read_se();
          const std::string where = corner_name(f, k) + "[" + std::to_string(c) + "]";
          if (reader.error()) fail(ErrorClass::truncated, "unit ends inside texcoord_delta" + where);
          if (trace.on()) trace.element(position, SyntaxElement::texcoord_delta, delta, where);
          const int64_t coordinate = int64_t(previous[c]) + delta;
          if (coordinate < 0 || coordinate > value_max)
            fail(ErrorClass::out_of_range, "texture coordinate" + where + " = " + std::to_string(coordinate) +
                                               " (texcoord_delta " + std::to_string(delta) +
                                               ") is outside [0, 2^texcoord_bits - 1] = [0, " +
                                               std::to_string(value_max) + "]");
          if (coordinate == 0) D3DMC_COVER("texcoord:coordinate_0");
          if (coordinate == value_max) D3DMC_COVER("texcoord:coordinate_max");
          value[c] = int32_t(coordinate);
        }
        index = uint32_t(set->values.size());
        set->values.push_back(value);
        used.push_back(index);
      }
      set->corners[f][k] = index;
      previous = set->values[index];
    }
  }
  while (!reader.byte_aligned()) {
    position = reader.stream_position();
    const uint32_t bit = reader.read_bit();
    if (reader.error()) fail(ErrorClass::truncated, "unit ends inside texcoord_alignment_zero_bit");
    trace.element(position, SyntaxElement::texcoord_alignment_zero_bit, bit);
    if (bit != 0) fail(ErrorClass::out_of_range, "texcoord_alignment_zero_bit is 1");
  }
  return set;
}

}  // namespace d3dmc::dec
