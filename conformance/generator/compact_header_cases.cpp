#include "compact_header_cases.h"

#include <zlib.h>

#include <stdexcept>
#include <string>

#include "bit_reader.h"
#include "bit_writer.h"
#include "encoder.h"
#include "stream_edit.h"
#include "syntax.h"

namespace d3dmc::conformance {

namespace {

// The second P-mesh header of a GOM in a version 1.6 stream whose sequence header enables no tool
// of the header (no temporal prediction, mesh lattice or spatial prediction), as its elements;
// the first (no p_header_inherit_flag, mv_range_shared absolute) when `first`.
struct CompactHeader {
  bool first = false;
  uint64_t time_delta_minus1 = 0;
  bool inherit = false;
  uint64_t quant_bits = 0;
  bool shared = false;
  int64_t range[3] = {0, 0, 0};  // mv_range_shared or mv_range (first), else the differences
  uint64_t depth_reduction = 0;
  uint64_t unary_cutoff = 0, eg_order = 0;
  size_t data_byte = 0;  // where the CABAC data start
};

CompactHeader parse_header(const std::vector<uint8_t>& payload, bool first) {
  dec::BitReader r(payload.data(), payload.size());
  CompactHeader h;
  h.first = first;
  h.time_delta_minus1 = r.read_ue();
  if (!first) h.inherit = r.read_bits(1) != 0;
  if (!h.inherit) h.quant_bits = r.read_bits(4);
  h.shared = r.read_bits(1) != 0;
  for (int c = 0; c < (h.shared ? 1 : 3); ++c) h.range[c] = first ? int64_t(r.read_ue()) : r.read_se();
  if (!h.inherit) {
    h.depth_reduction = r.read_ue();
    h.unary_cutoff = r.read_bits(5);
    h.eg_order = r.read_bits(4);
  }
  if (r.error()) throw std::runtime_error("the base P-mesh header is cut short");
  h.data_byte = size_t((r.position() + 7) / 8);
  return h;
}

// The payload with its header written from h, the CABAC data kept.
std::vector<uint8_t> rewrite_header(const std::vector<uint8_t>& payload, const CompactHeader& h) {
  enc::BitWriter w;
  w.write_ue(h.time_delta_minus1);
  if (!h.first) w.write_bits(h.inherit, 1);
  if (!h.inherit) w.write_bits(h.quant_bits, 4);
  w.write_bits(h.shared, 1);
  for (int c = 0; c < (h.shared ? 1 : 3); ++c)
    if (h.first) w.write_ue(uint64_t(h.range[c]));
    else w.write_se(h.range[c]);
  if (!h.inherit) {
    w.write_ue(h.depth_reduction);
    w.write_bits(h.unary_cutoff, 5);
    w.write_bits(h.eg_order, 4);
  }
  while (!w.byte_aligned()) w.write_bit(0);
  std::vector<uint8_t> out = w.bytes();
  out.insert(out.end(), payload.begin() + std::ptrdiff_t(h.data_byte), payload.end());
  return out;
}

// The stream with the unit at `at` written with `size_code` as its unit_size bytes (its payload and
// a CRC-32 over the new header kept right).
std::vector<uint8_t> with_size_code(const std::vector<uint8_t>& s, size_t at, const std::vector<uint8_t>& size_code) {
  const std::vector<uint8_t> payload = payload_at(s, at);
  const size_t old_header = unit_header_bytes(s[5], payload.size());
  std::vector<uint8_t> out(s.begin(), s.begin() + std::ptrdiff_t(at + 1));
  out.insert(out.end(), size_code.begin(), size_code.end());
  out.insert(out.end(), payload.begin(), payload.end());
  const uint32_t crc = uint32_t(crc32(crc32(0L, Z_NULL, 0), out.data() + at, uInt(out.size() - at)));
  for (int i = 0; i < 4; ++i) out.push_back(uint8_t(crc >> (24 - 8 * i)));
  out.insert(out.end(), s.begin() + std::ptrdiff_t(at + old_header + payload.size() + 4), s.end());
  return out;
}

}  // namespace

std::vector<Case> compact_header_cases(const CaseBuilders& build) {
  std::vector<Case> out;
  const std::string fox = "samples/fox-walk";
  {
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::all();
    c.tools.affine_key_geometry = false;  // every tool of version 1.6 (all as it was then)
    out.push_back(build.encoded_case(
        "COMPACT_A_1",
        "The compact P-mesh header (version 1.6) as the reference encoder writes it, every tool on: after the first "
        "P-mesh, p_header_inherit_flag 1 where the encoder keeps the previous P-mesh's quantization and "
        "binarizations, 0 where it codes them, and mv_range_shared_delta, the difference from the previous "
        "P-mesh's mv_range.",
        build.sample(22), c, fox + " frames 0-21", ""));
  }
  {
    enc::StreamOverrides overrides;
    overrides.mv_quant_bits = [](uint32_t mesh) { return mesh % 4 == 3 ? 7 : 6; };
    overrides.header_inherit = [](uint32_t mesh) { return mesh % 3 == 2 ? 0 : 1; };
    overrides.per_component_range = [](uint32_t mesh) { return mesh % 5 >= 3; };
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::all();
    c.tools.affine_key_geometry = false;  // every tool of version 1.6 (all as it was then)
    c.gom_length = 6;
    c.overrides = &overrides;
    out.push_back(build.encoded_case(
        "COMPACT_B_1",
        "Version 1.6 P-mesh headers of every kind in GOMs of 6 meshes (every tool on): p_header_inherit_flag 1 "
        "for P-mesh n with n % 3 != 2 wherever mv_quant_bits (7 for n % 4 = 3, else 6) is the previous P-mesh's, "
        "0 otherwise, the binarization parameters then coded; P-mesh n with n % 5 = 3 or 4 quantized with a step per "
        "component (three mv_range_delta), the others with one (mv_range_shared_delta); each GOM's first P-mesh "
        "with the header of version 1.5, nothing inherited across its I-mesh.",
        build.sample(14), c, fox + " frames 0-13",
        "overrides: mv_quant_bits 7 for mesh % 4 = 3, else 6; p_header_inherit_flag 0 for mesh % 3 = 2, else 1 "
        "where allowed; a step per component for mesh % 5 = 3 or 4\n"));
  }
  // Reject: a version 1.6 stream with no tool of the P-mesh header but the compact one (the order
  // map makes it 1.1 or later), so that its second P-mesh header is rewritten element by element.
  {
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::paper();
    c.tools.order_map = c.tools.uniform_step = c.tools.lean_header = c.tools.compact_header = true;
    c.position_bits = 14;
    const std::vector<uint8_t> base = build.encode(build.sample(4), c, "compact reject base");
    if (base[5] != kCompactHeaderVersionMinor) throw std::runtime_error("compact reject base: not a version 1.6 stream");
    const std::string how = fox + " frames 0-3, version 1.6 (tools order-map, uniform-step, lean-header, "
                            "compact-header), position_bits 14, mode rdo, frame hashes";
    const CompactHeader first = parse_header(payload_at(base, unit_at(base, UnitType::p_mesh, 0)), true);
    const size_t at = unit_at(base, UnitType::p_mesh, 1);
    const std::vector<uint8_t> payload = payload_at(base, at);
    const CompactHeader second = parse_header(payload, false);
    if (!first.shared || !second.shared) throw std::runtime_error("compact reject base: the ranges are not shared");
    if (rewrite_header(payload, second) != payload)
      throw std::runtime_error("compact reject base: the header does not rewrite");
    CompactHeader h = second;
    h.range[0] = -first.range[0] - 1;
    const std::vector<uint8_t> s = with_payload(base, at, rewrite_header(payload, h));
    const std::string delta = std::to_string(h.range[0]);
    expect_rejected("COMPACTRANGE_A_1", s, dec::ErrorClass::out_of_range,
                    "mv_range_shared_delta gives mv_range -1, outside [0, 16383]");
    out.push_back(edited_reject(
        "COMPACTRANGE_A_1", dec::ErrorClass::out_of_range,
        "mv_range_shared_delta " + delta + " in the second P-mesh, within its static range but one more than the "
            "previous P-mesh's mv_range " + std::to_string(first.range[0]) +
            " below zero: the mv_range it gives, -1, is outside [0, LatticeMax] (clause 7.4.5).",
        s, how, "mv_range_shared_delta of the second p_mesh set to -(previous mv_range) - 1 = " + delta +
                    ", CRC recomputed"));
    // The unit_size of version 1.6 (clause 7.3.2) of the first p_mesh unit, mis-coded.
    const size_t first_at = unit_at(base, UnitType::p_mesh, 0);
    const uint64_t size = payload_at(base, first_at).size();
    if (size < 128) throw std::runtime_error("compact reject base: the first P-mesh has fewer than 128 bytes");
    const std::string code = unit_size_code(base[5], size);
    std::vector<uint8_t> zero_first{0x80};
    zero_first.insert(zero_first.end(), code.begin(), code.end());
    const std::vector<uint8_t> leading = with_size_code(base, first_at, zero_first);
    expect_rejected("UNITSIZE_A_1", leading, dec::ErrorClass::out_of_range, "unit_size starts with a zero group");
    out.push_back(edited_reject(
        "UNITSIZE_A_1", dec::ErrorClass::out_of_range,
        "The unit_size of the first p_mesh unit (" + std::to_string(size) + " bytes) coded in " +
            std::to_string(zero_first.size()) + " bytes with a leading zero group (a first byte of 0x80: "
            "unit_size_more_flag 1, unit_size_bits 0), which clause 7.4.2 forbids, the CRC-32 made right: "
            "rejected as the header is read.",
        leading, how, "unit_size of the first p_mesh prefixed with the byte 0x80, CRC recomputed"));
    const std::vector<uint8_t> six{0x81, 0x80, 0x80, 0x80, 0x80, 0x00};
    const std::vector<uint8_t> long_code = with_size_code(base, first_at, six);
    expect_rejected("UNITSIZE_B_1", long_code, dec::ErrorClass::out_of_range, "unit_size takes more than 5 bytes");
    out.push_back(edited_reject(
        "UNITSIZE_B_1", dec::ErrorClass::out_of_range,
        "A unit_size of the first p_mesh unit whose fifth byte still has unit_size_more_flag 1 (81 80 80 80 80 "
        "00): more than the 5 bytes clause 7.4.2 allows, rejected at the fifth byte.",
        long_code, how, "unit_size of the first p_mesh replaced by the bytes 81 80 80 80 80 00, CRC recomputed"));
    const std::vector<uint8_t> cut(base.begin(), base.begin() + std::ptrdiff_t(first_at + 2));
    expect_rejected("UNITSIZE_C_1", cut, dec::ErrorClass::truncated, "the stream ends inside a unit header");
    out.push_back(edited_reject(
        "UNITSIZE_C_1", dec::ErrorClass::truncated,
        "The stream cut after the unit_type and the first unit_size byte of the first p_mesh unit, a byte with "
        "unit_size_more_flag 1: it ends inside the unit header.",
        cut, how, "the stream cut " + std::to_string(first_at + 2) + " bytes in, after the first byte of the first "
                  "p_mesh unit's unit_size"));
  }
  return out;
}

}  // namespace d3dmc::conformance
