#include "lean_header_cases.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "bit_reader.h"
#include "bit_writer.h"
#include "decoder.h"
#include "encoder.h"
#include "stream_edit.h"
#include "syntax.h"

namespace d3dmc::conformance {

namespace {

// The P-mesh header of a version 1.5 stream whose sequence header enables no tool of the header
// (no temporal prediction, mesh lattice or spatial prediction), as its elements.
struct LeanHeader {
  uint64_t time_delta_minus1 = 0;
  uint64_t quant_bits = 0;
  bool shared = false;
  uint64_t range[3] = {0, 0, 0};
  uint64_t depth_reduction = 0;
  uint64_t unary_cutoff = 0, eg_order = 0;
  size_t data_byte = 0;  // where the CABAC data start
};

LeanHeader parse_header(const std::vector<uint8_t>& payload) {
  dec::BitReader r(payload.data(), payload.size());
  LeanHeader h;
  h.time_delta_minus1 = r.read_ue();
  h.quant_bits = r.read_bits(4);
  h.shared = r.read_bits(1) != 0;
  if (h.shared) h.range[0] = h.range[1] = h.range[2] = r.read_ue();
  else
    for (uint64_t& range : h.range) range = r.read_ue();
  h.depth_reduction = r.read_ue();
  h.unary_cutoff = r.read_bits(5);
  h.eg_order = r.read_bits(4);
  if (r.error()) throw std::runtime_error("the base P-mesh header is cut short");
  h.data_byte = size_t((r.position() + 7) / 8);
  return h;
}

// The payload with its header written from h, the CABAC data kept.
std::vector<uint8_t> rewrite_header(const std::vector<uint8_t>& payload, const LeanHeader& h) {
  enc::BitWriter w;
  w.write_ue(h.time_delta_minus1);
  w.write_bits(h.quant_bits, 4);
  w.write_bits(h.shared, 1);
  if (h.shared) w.write_ue(h.range[0]);
  else
    for (uint64_t range : h.range) w.write_ue(range);
  w.write_ue(h.depth_reduction);
  w.write_bits(h.unary_cutoff, 5);
  w.write_bits(h.eg_order, 4);
  while (!w.byte_aligned()) w.write_bit(0);
  std::vector<uint8_t> out = w.bytes();
  out.insert(out.end(), payload.begin() + std::ptrdiff_t(h.data_byte), payload.end());
  return out;
}

}  // namespace

std::vector<Case> lean_header_cases(const CaseBuilders& build) {
  std::vector<Case> out;
  const std::string fox = "samples/fox-walk";
  {
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::all();
    c.tools.compact_header = false;  // every tool of version 1.5 (all as it was then)
    c.tools.affine_key_geometry = false;
    out.push_back(build.encoded_case(
        "LEAN_A_1",
        "The lean P-mesh header (version 1.5) as the reference encoder writes it, every tool on: one "
        "mv_range_shared where the uniform step makes the three motion ranges equal (mv_range_shared_flag 1), and "
        "octree_depth_reduction 0 (octree_max_depth equal to RootLog2, derived).",
        build.sample(22), c, fox + " frames 0-21", ""));
  }
  {
    enc::StreamOverrides overrides;
    overrides.per_component_range = [](uint32_t mesh) { return mesh % 2 == 1; };
    overrides.depth_reduction = [](uint32_t mesh) { return mesh % 3 == 1 ? 13 : mesh % 3 == 2 ? 24 : 0; };
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::all();
    c.tools.compact_header = false;
    c.tools.affine_key_geometry = false;
    c.tools.spatial_prediction = false;  // the octree codes every vertex: the depth limit binds
    c.overrides = &overrides;
    out.push_back(build.encoded_case(
        "LEAN_B_1",
        "Version 1.5 P-mesh headers of every kind in one stream (every tool but spatial prediction, so that the "
        "octree codes every vertex): the odd P-meshes quantized with a step per "
        "component (mv_range_shared_flag 0, three mv_range values), the even ones with one step "
        "(mv_range_shared_flag 1); octree_depth_reduction 13 for P-mesh n with n % 3 = 1, RootLog2 (octree_max_depth "
        "0, one root cell) for n % 3 = 2, and 0 for the others, the octree split no deeper than the derived "
        "octree_max_depth.",
        build.sample(9), c, fox + " frames 0-8",
        "overrides: a step per component for odd P-meshes; octree_depth_reduction 13, RootLog2, 0 by mesh % 3\n"));
  }
  // Rejects: a version 1.5 stream with no tool of the P-mesh header (the order map makes it 1.1
  // or later), so that its first P-mesh header is rewritten element by element.
  {
    enc::EncoderConfig c;
    c.tools = enc::CodingTools::paper();
    c.tools.order_map = c.tools.uniform_step = c.tools.lean_header = true;
    c.position_bits = 14;
    const std::vector<uint8_t> base = build.encode(build.sample(4), c, "lean reject base");
    if (base[5] != kLeanHeaderVersionMinor) throw std::runtime_error("lean reject base: not a version 1.5 stream");
    const std::string how = fox + " frames 0-3, version 1.5 (tools order-map, uniform-step, lean-header), "
                            "position_bits 14, mode rdo, frame hashes";
    // RootLog2 of the first P-mesh: of the I-mesh's decoded positions (no temporal prediction).
    std::vector<LatticePoint> reference;
    dec::decode_stream(base.data(), base.size(), {}, [&](const dec::DecodedFrame& f) {
      if (reference.empty()) reference = f.frame.positions;
    });
    int64_t extent = 0;
    for (int c3 = 0; c3 < 3; ++c3) {
      int64_t lo = reference[0][c3], hi = reference[0][c3];
      for (const LatticePoint& p : reference) {
        lo = std::min<int64_t>(lo, p[c3]);
        hi = std::max<int64_t>(hi, p[c3]);
      }
      extent = std::max(extent, hi - lo);
    }
    int root_log2 = 0;
    while ((int64_t{1} << root_log2) <= extent) ++root_log2;
    const size_t at = unit_at(base, UnitType::p_mesh);
    const size_t size = size_t(base[at + 1]) << 24 | size_t(base[at + 2]) << 16 | size_t(base[at + 3]) << 8 | base[at + 4];
    const std::vector<uint8_t> payload(base.begin() + std::ptrdiff_t(at + 5), base.begin() + std::ptrdiff_t(at + 5 + size));
    const LeanHeader header = parse_header(payload);
    if (rewrite_header(payload, header) != payload) throw std::runtime_error("lean reject base: the header does not rewrite");
    {
      LeanHeader h = header;
      h.depth_reduction = uint64_t(root_log2 + 1);
      const std::vector<uint8_t> s = with_payload(base, at, rewrite_header(payload, h));
      const std::string value = std::to_string(root_log2 + 1);
      expect_rejected("LEANDEPTH_A_1", s, dec::ErrorClass::out_of_range,
                      "octree_depth_reduction = " + value + " is outside [0, " + std::to_string(root_log2) + "]");
      out.push_back(edited_reject(
          "LEANDEPTH_A_1", dec::ErrorClass::out_of_range,
          "octree_depth_reduction " + value + ", within its static range 0 to 24 but greater than the RootLog2 " +
              std::to_string(root_log2) + " of the first P-mesh's reference (clause 8.4.1): rejected before the "
              "octree is decoded.",
          s, how, "octree_depth_reduction of the first p_mesh set to RootLog2 + 1 = " + value + ", CRC recomputed"));
    }
    {
      LeanHeader h = header;
      const uint64_t over = uint64_t{1} << c.position_bits;
      h.shared = true;
      h.range[0] = h.range[1] = h.range[2] = over;
      const std::vector<uint8_t> s = with_payload(base, at, rewrite_header(payload, h));
      expect_rejected("LEANRANGE_A_1", s, dec::ErrorClass::out_of_range,
                      "mv_range_shared = " + std::to_string(over) + " is outside [0, " + std::to_string(over - 1) + "]");
      out.push_back(edited_reject("LEANRANGE_A_1", dec::ErrorClass::out_of_range,
                           "mv_range_shared " + std::to_string(over) + ", one above LatticeMax = 2^position_bits - 1 "
                           "(position_bits 14), the limit of mv_range[ c ] that mv_range_shared shares.",
                           s, how, "mv_range_shared of the first p_mesh set to 2^14, CRC recomputed"));
    }
  }
  return out;
}

}  // namespace d3dmc::conformance
