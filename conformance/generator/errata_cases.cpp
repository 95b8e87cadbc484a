#include "errata_cases.h"

#include <zlib.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "bit_reader.h"
#include "decoder.h"
#include "levels.h"
#include "synthetic_meshes.h"

namespace d3dmc::conformance {

namespace {

// ---- a stream as its units, to edit ------------------------------------------------------------

struct Unit {
  uint8_t type;
  std::vector<uint8_t> payload;
  bool corrupt_crc = false;  // written with a CRC that is one off
};

struct Units {
  std::vector<uint8_t> head;  // stream_magic, version_major, version_minor
  std::vector<Unit> units;
  std::vector<uint8_t> tail;  // bytes after the last unit
};

Units parse(const std::vector<uint8_t>& s) {
  Units out;
  out.head.assign(s.begin(), s.begin() + 6);
  size_t at = 6;
  while (at + 9 <= s.size()) {
    const size_t size = size_t(s[at + 1]) << 24 | size_t(s[at + 2]) << 16 | size_t(s[at + 3]) << 8 | s[at + 4];
    out.units.push_back({s[at], std::vector<uint8_t>(s.begin() + std::ptrdiff_t(at + 5), s.begin() + std::ptrdiff_t(at + 5 + size))});
    at += 9 + size;
  }
  return out;
}

void append_unit(std::vector<uint8_t>& s, const Unit& u) {
  const size_t start = s.size();
  s.push_back(u.type);
  const uint32_t size = uint32_t(u.payload.size());
  for (int i = 0; i < 4; ++i) s.push_back(uint8_t(size >> (24 - 8 * i)));
  s.insert(s.end(), u.payload.begin(), u.payload.end());
  uint32_t crc = uint32_t(crc32(crc32(0L, Z_NULL, 0), s.data() + start, uInt(5 + u.payload.size())));
  if (u.corrupt_crc) crc ^= 1;
  for (int i = 0; i < 4; ++i) s.push_back(uint8_t(crc >> (24 - 8 * i)));
}

std::vector<uint8_t> bytes_of(const Units& p) {
  std::vector<uint8_t> s = p.head;
  for (const Unit& u : p.units) append_unit(s, u);
  s.insert(s.end(), p.tail.begin(), p.tail.end());
  return s;
}

// The index of the nth unit of a type.
size_t find(const Units& p, UnitType type, int nth = 0) {
  for (size_t i = 0; i < p.units.size(); ++i)
    if (p.units[i].type == uint8_t(type) && nth-- == 0) return i;
  throw std::runtime_error("the base stream lacks a unit wanted");
}

uint32_t get32(const std::vector<uint8_t>& b, size_t at) {
  return uint32_t(b[at]) << 24 | uint32_t(b[at + 1]) << 16 | uint32_t(b[at + 2]) << 8 | uint32_t(b[at + 3]);
}

void put32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + size_t(i)] = uint8_t(v >> (24 - 8 * i));
}

void set_bits(std::vector<uint8_t>& b, uint64_t bit, int n, uint64_t value) {
  for (int i = 0; i < n; ++i) {
    const uint64_t at = bit + uint64_t(i);
    const int shift = 7 - int(at % 8);
    const uint8_t one = uint8_t((value >> (n - 1 - i)) & 1);
    b[size_t(at / 8)] = uint8_t((b[size_t(at / 8)] & ~(1 << shift)) | (one << shift));
  }
}

// Byte offsets in an I-mesh payload (7.3.4): mesh_index 0, mesh_time 4, vertex_count 8,
// face_count 12, then intra_lattice_shift (version 1.1 on), intra_order_mode, draco_size.
constexpr size_t kMeshTime = 4, kVertexCount = 8, kFaceCount = 12;
size_t order_mode_at(int version_minor) { return version_minor >= 1 ? 17 : 16; }
size_t draco_at(int version_minor) { return order_mode_at(version_minor) + 5; }

// The bit after the last header element of a P-mesh of a version 1.0 stream (7.3.5):
// mesh_time_delta_minus1, mv_quant_bits, mv_range[ 3 ], octree_max_depth, mv_unary_cutoff and
// mv_eg_order; the alignment bits follow up to the byte boundary, where the CABAC data start.
uint64_t p_header_end_bit(const std::vector<uint8_t>& payload) {
  dec::BitReader r(payload.data(), payload.size());
  r.read_ue();
  r.read_bits(4);
  for (int c = 0; c < 3; ++c) r.read_ue();
  r.read_bits(5 + 5 + 4);
  return r.position();
}
uint64_t p_data_bit(const std::vector<uint8_t>& payload) { return (p_header_end_bit(payload) + 7) / 8 * 8; }

// ---- checking what a case makes ---------------------------------------------------------------

dec::DecoderOptions options_for(const std::string& args) {
  dec::DecoderOptions options;
  const size_t start = args.find("--start ");
  if (start != std::string::npos) options.start_mesh_index = uint32_t(std::stoul(args.substr(start + 8)));
  if (args.find("--verify") != std::string::npos) options.verify = true;
  const size_t level = args.find("--level ");
  if (level != std::string::npos) options.limits = *level_limits(std::stoi(args.substr(level + 8)));
  return options;
}

struct Outcome {
  std::string error_class;  // empty: decoded
  std::string message;
};

Outcome decode(const std::vector<uint8_t>& s, const dec::DecoderOptions& options) {
  try {
    dec::decode_stream(s.data(), s.size(), options, [](const dec::DecodedFrame&) {});
  } catch (const dec::DecodeError& e) {
    return {dec::error_class_name(e.error_class()), e.what()};
  }
  return {};
}

// Insists that the stream fails as intended: with the class and a message naming the check.
void expect(const std::string& name, const std::vector<uint8_t>& s, const dec::DecoderOptions& options,
            const std::string& error_class, const std::string& message) {
  const Outcome got = decode(s, options);
  if (got.error_class != error_class || got.message.find(message) == std::string::npos)
    throw std::runtime_error(name + ": expected " + (error_class.empty() ? "no error" : error_class) + " (" + message +
                             "), the decoder gives " + (got.error_class.empty() ? "no error" : got.message));
}

// Collects the reject cases, each checked as it is made.
class Maker {
 public:
  // A reject case: the reference decoder must reject `stream` with `error_class` and an error
  // message that contains `message`. Where a case tells two orders of detection apart, the
  // caller has also checked (with expect) what its second condition alone gives.
  void reject(const std::string& name, const std::string& error_class, const std::string& message,
              const std::string& description, const std::vector<uint8_t>& stream, const std::string& base,
              const std::string& edit, const std::string& args = "") {
    expect(name, stream, options_for(args), error_class, message);
    Case c;
    c.name = name;
    c.reject = true;
    c.expected_error = error_class;
    c.description = description;
    c.config = "generated by: d3dmc-make-conformance --only " + name + "\nbase: " + base + "\nedit: " + edit + "\n";
    c.stream = stream;
    c.decode_args = args;
    out.push_back(std::move(c));
  }

  std::vector<Case> out;
};

enc::EncoderConfig paper() {
  enc::EncoderConfig c;
  c.tools = enc::CodingTools::paper();
  c.position_bits = 14;
  c.squared_error = false;
  return c;
}

}  // namespace

std::vector<Case> errata_cases(const CaseBuilders& build) {
  Maker make;
  const std::string fox4 = "samples/fox-walk frames 0-3, version 1.0, mode rdo, frame hashes (units: sequence_header, "
                           "then i_mesh, p_mesh, p_mesh, p_mesh, each followed by a frame_hash, end_of_stream)";
  const std::vector<uint8_t> base = build.encode(build.sample(4), paper(), "errata base");
  const Units units = parse(base);
  const size_t seq = find(units, UnitType::sequence_header), imesh = find(units, UnitType::i_mesh);
  const size_t eos = find(units, UnitType::end_of_stream);
  const dec::DecoderOptions plain;

  // ---- streams that decode ----
  {
    enc::EncoderConfig c = paper();
    Units u = parse(build.encode(single_vertex_sequence(4), c, "ORDER_D_1"));
    Unit& i = u.units[find(u, UnitType::i_mesh)];
    if (i.payload[order_mode_at(0)] != 0) throw std::runtime_error("ORDER_D_1: the I-mesh is not sequential");
    i.payload[order_mode_at(0)] = uint8_t(IntraOrderMode::edgebreaker_permuted);
    Case s;
    s.name = "ORDER_D_1";
    s.description =
        "intra_order_mode 1 with vertex_count 1: a vertex_permutation element of 0 bits, whose value is 0 (clause "
        "7.4.4); its trace line has the position of the next bit. The Draco payload is a point cloud of one point "
        "(the decoding process does not check the connectivity method of Table 7-4).";
    s.config = "generated by: d3dmc-make-conformance --only ORDER_D_1\nbase: synthetic, one vertex moving, 4 frames, "
               "version 1.0, frame hashes\nedit: intra_order_mode of the I-mesh set from 0 to 1, CRC recomputed\n";
    s.stream = bytes_of(u);
    expect(s.name, s.stream, plain, "", "");
    make.out.push_back(std::move(s));
  }

  // ---- alignment bits ----
  {
    Units u = units;
    std::vector<uint8_t>& p = u.units[imesh].payload;
    if (p.back() & 1) throw std::runtime_error("ALIGN: the I-mesh's last bit is not an alignment bit");
    p.back() |= 1;
    make.reject("ALIGN_A_1", "out_of_range", "alignment_zero_bit is 1",
                "The last alignment_zero_bit of an I-mesh (after its vertex_permutation) equal to 1.", bytes_of(u), fox4,
                "the last bit of the i_mesh payload set to 1, CRC recomputed");
    p.push_back(0);
    make.reject("ALIGN_B_1", "out_of_range", "alignment_zero_bit is 1",
                "ALIGN_A_1 with a zero byte after the alignment bits: out_of_range for the alignment bit comes "
                "before trailing_data for the byte (clause 10.3), not the payload's size first.",
                bytes_of(u), fox4, "the last bit of the i_mesh payload set to 1 and a zero byte appended, CRC recomputed");
  }
  {
    // The first P-mesh whose header ends before a byte boundary.
    int nth = 0;
    while (nth < 3 && p_header_end_bit(units.units[find(units, UnitType::p_mesh, nth)].payload) % 8 == 0) ++nth;
    if (nth == 3) throw std::runtime_error("ALIGN_C_1: no P-mesh header has an alignment bit");
    Units u = units;
    std::vector<uint8_t>& p = u.units[find(u, UnitType::p_mesh, nth)].payload;
    p[p_data_bit(p) / 8 - 1] |= 1;
    make.reject("ALIGN_C_1", "out_of_range", "cabac_alignment_zero_bit is 1",
                "The last cabac_alignment_zero_bit of a P-mesh header equal to 1.", bytes_of(u), fox4,
                "the bit before the CABAC data of p_mesh " + std::to_string(nth + 1) + " set to 1, CRC recomputed");
  }

  // ---- the arithmetic decoding engine ----
  {
    Units u = units;
    std::vector<uint8_t>& p = u.units[find(u, UnitType::p_mesh)].payload;
    set_bits(p, p_data_bit(p), 9, 510);
    make.reject("CABACINIT_A_1", "out_of_range", "codIOffset is 510 or 511",
                "codIOffset 510 at the initialization of the arithmetic decoding engine of a P-mesh (clause 9.3.3.1).",
                bytes_of(u), fox4, "the first 9 bits of the first p_mesh's CABAC data set to 111111110, CRC recomputed");
  }
  {
    enc::EncoderConfig c = paper();
    c.tools.order_map = true;
    Units u = parse(build.encode(build.sample(3), c, "CABACINIT_B_1"));
    Unit& i = u.units[find(u, UnitType::i_mesh)];
    if (i.payload[order_mode_at(1)] != uint8_t(IntraOrderMode::edgebreaker_mapped))
      throw std::runtime_error("CABACINIT_B_1: the encoder did not write a vertex map");
    const size_t map_byte = draco_at(1) + get32(i.payload, order_mode_at(1) + 1);
    set_bits(i.payload, map_byte * 8, 9, 511);
    make.reject("CABACINIT_B_1", "out_of_range", "codIOffset is 510 or 511 at the vertex map",
                "codIOffset 511 at the initialization of the arithmetic decoding engine of a vertex map "
                "(intra_order_mode 4, clause 8.3.3).",
                bytes_of(u), "samples/fox-walk frames 0-2, version 1.1 with the tool order-map, frame hashes",
                "the first 9 bits after draco_data set to 111111111, CRC recomputed");
  }
  {
    // end_of_mesh_flag 0: one of the last bits of a P-mesh's CABAC data inverted, the first that
    // makes DecodeTerminate return 0 with every bit it needs inside the payload.
    bool found = false;
    for (int nth = 0; nth < 3 && !found; ++nth) {
      const size_t at = find(units, UnitType::p_mesh, nth);
      for (int back = 1; back <= 16 && !found; ++back) {
        Units u = units;
        std::vector<uint8_t>& p = u.units[at].payload;
        const uint64_t bit = uint64_t(p.size()) * 8 - uint64_t(back);
        p[size_t(bit / 8)] ^= uint8_t(0x80 >> (bit % 8));
        const std::vector<uint8_t> s = bytes_of(u);
        if (decode(s, plain).message.find("end_of_mesh_flag is 0") == std::string::npos) continue;
        found = true;
        make.reject("EOMFLAG_A_1", "out_of_range", "end_of_mesh_flag is 0",
                    "end_of_mesh_flag equal to 0: a bit near the end of a P-mesh's CABAC data inverted, so that "
                    "DecodeTerminate returns 0 (and its renormalization reads bits of the payload).",
                    s, fox4, "bit " + std::to_string(bit) + " of p_mesh " + std::to_string(nth + 1) +
                                 "'s payload inverted, CRC recomputed");
      }
    }
    if (!found) throw std::runtime_error("EOMFLAG_A_1: no bit gives end_of_mesh_flag 0");
  }
  {
    // The last byte of a P-mesh cut off: the engine reads zeros past the end, end_of_mesh_flag is 0.
    bool found = false;
    for (int nth = 0; nth < 3 && !found; ++nth) {
      Units u = units;
      std::vector<uint8_t>& p = u.units[find(u, UnitType::p_mesh, nth)].payload;
      for (int cut = 1; cut <= 2 && !found; ++cut) {
        std::vector<uint8_t> q(p.begin(), p.end() - cut);
        std::swap(p, q);
        const std::vector<uint8_t> s = bytes_of(u);
        std::swap(p, q);
        std::ostringstream trace;
        dec::DecoderOptions traced;
        traced.trace = &trace;
        if (decode(s, traced).message.find("unit ends inside the P-mesh data") == std::string::npos) continue;
        const std::string t = trace.str();
        const size_t flag = t.rfind("end_of_mesh_flag");
        if (flag == std::string::npos || t.compare(t.find(':', flag), 4, ": 0\n") != 0) continue;
        found = true;
        make.reject("EOMFLAG_B_1", "truncated", "unit ends inside the P-mesh data",
                    "A P-mesh payload without its last " + std::to_string(cut) + " byte(s): with zero bits in their "
                    "place end_of_mesh_flag decodes as 0, and bits beyond the payload were needed: truncated comes "
                    "before out_of_range for end_of_mesh_flag 0 (clause 10.3).",
                    s, fox4, "the last " + std::to_string(cut) + " byte(s) of p_mesh " + std::to_string(nth + 1) +
                                 " removed, unit_size and CRC recomputed");
      }
    }
    if (!found) throw std::runtime_error("EOMFLAG_B_1: no cut gives end_of_mesh_flag 0");
  }
  {
    // A 1 bit after the last bit the engine read: the lowest bit of a last byte that is 0.
    bool found = false;
    for (int nth = 0; nth < 3 && !found; ++nth) {
      Units u = units;
      std::vector<uint8_t>& p = u.units[find(u, UnitType::p_mesh, nth)].payload;
      if (p.back() & 1) continue;
      p.back() |= 1;
      const std::vector<uint8_t> s = bytes_of(u);
      if (decode(s, plain).message.find("nonzero bit after end_of_mesh_flag") == std::string::npos) continue;
      found = true;
      make.reject("CABACTRAIL_A_1", "trailing_data", "nonzero bit after end_of_mesh_flag",
                  "A bit equal to 1 between the last bit the arithmetic decoding engine read for end_of_mesh_flag "
                  "and the byte boundary (clauses 7.4.6, 9.3.3.5).",
                  s, fox4, "the last bit of p_mesh " + std::to_string(nth + 1) + "'s payload set to 1, CRC recomputed");
    }
    if (!found) throw std::runtime_error("CABACTRAIL_A_1: no P-mesh ends with padding bits");
  }
  {
    Units u = units;
    u.units[find(u, UnitType::p_mesh)].payload.push_back(0);
    make.reject("CABACTRAIL_B_1", "trailing_data", "bytes after end_of_mesh_flag",
                "A zero byte after the byte that holds the last bit of a P-mesh's CABAC data.", bytes_of(u), fox4,
                "a zero byte appended to the first p_mesh payload, unit_size and CRC recomputed");
  }

  // ---- the Draco payload (clause 8.3.1 check 0) ----
  {
    // The edgebreaker header (after "DRACO", version, type, method, flags and the traversal byte):
    // the number of encoded vertices, then of faces, as varints. The face count is made one more,
    // in a varint of the same length.
    Units u = units;
    std::vector<uint8_t>& p = u.units[imesh].payload;
    const size_t draco = draco_at(0);
    if (p[draco + 8] != 1) throw std::runtime_error("DRACOCOUNT_A_1: the I-mesh is not edgebreaker");
    size_t at = draco + 12;
    while (p[at] & 0x80) ++at;  // the vertex count
    ++at;
    if ((p[at] & 0x7F) == 0x7F) throw std::runtime_error("DRACOCOUNT_A_1: the face count's varint would grow");
    ++p[at];
    make.reject("DRACOCOUNT_A_1", "intra_payload", "the Draco header declares",
                "A Draco payload whose header declares one face more than face_count: rejected by the header check "
                "(clause 8.3.1 check 0) before Draco decodes it.",
                bytes_of(u), fox4, "the face count of the Draco edgebreaker header (a varint) made one more, CRC recomputed");
  }
  {
    // position_bits 13 puts the Draco positions above LatticeMax (check 3); face_count one more
    // fails check 0 first.
    Units u = units;
    u.units[seq].payload[4] = 13;
    expect("DRACOCOUNT_B_1", bytes_of(u), plain, "out_of_range", "outside the lattice");
    std::vector<uint8_t>& p = u.units[imesh].payload;
    put32(p, kFaceCount, get32(p, kFaceCount) + 1);
    make.reject("DRACOCOUNT_B_1", "intra_payload", "the Draco header declares",
                "A Draco payload whose positions lie above LatticeMax (position_bits 13 for a 14-bit payload) in an "
                "I-mesh whose face_count is one more than the Draco header's: the header check (check 0, "
                "intra_payload) comes before the range of the decoded positions (check 3, out_of_range).",
                bytes_of(u), fox4, "position_bits set to 13 and the i_mesh's face_count made one more, CRCs recomputed");
  }
  {
    enc::EncoderConfig c = paper();
    c.frame_hash = false;
    Units u = parse(build.encode(build.sample(4), c, "DRACOTYPE_A_1"));
    put32(u.units[find(u, UnitType::i_mesh)].payload, kFaceCount, 0);
    make.reject("DRACOTYPE_A_1", "intra_payload", "not a point cloud",
                "A Draco triangular mesh payload (encoder type 1) in an I-mesh with face_count 0, which requires a "
                "point cloud (clause 8.3.1 check 0). A decoder that decoded it as a point cloud would find "
                "vertex_count points and no faces; the stream has no frame_hash units.",
                bytes_of(u), "samples/fox-walk frames 0-3, version 1.0, no frame hashes",
                "face_count of the i_mesh set to 0, CRC recomputed");
  }
  {
    Units u = parse(build.encode(single_vertex_sequence(2), paper(), "DRACOTYPE_B_1"));
    put32(u.units[find(u, UnitType::i_mesh)].payload, kFaceCount, 1);
    make.reject("DRACOTYPE_B_1", "intra_payload", "not a triangular mesh",
                "A Draco point cloud payload (encoder type 0, bitstream version 2.3) in an I-mesh with face_count 1, "
                "which requires a triangular mesh (clause 8.3.1 check 0).",
                bytes_of(u), "synthetic, one vertex moving, 2 frames, version 1.0, frame hashes",
                "face_count of the i_mesh set to 1, CRC recomputed");
  }

  // ---- units and their order ----
  {
    Units u = units;
    u.units.insert(u.units.begin() + std::ptrdiff_t(seq + 1), units.units[seq]);
    make.reject("SEQTWICE_A_1", "unit_order", "a second sequence_header",
                "A second sequence_header unit, a copy of the first, after it.", bytes_of(u), fox4,
                "the sequence_header unit repeated after itself");
    u.units[seq + 1].payload.pop_back();
    make.reject("SEQTWICE_B_1", "unit_order", "a second sequence_header",
                "A second sequence_header unit whose payload is one byte short: unit_order is found before the "
                "payload is parsed (clause 10.3), not truncated.",
                bytes_of(u), fox4, "the sequence_header unit repeated after itself without its last byte");
  }
  {
    Units u = units;
    std::vector<uint8_t>& p = u.units[seq].payload;
    p.pop_back();
    expect("SEQORDER_A_1", bytes_of(u), plain, "truncated", "time_scale");
    put32(p, 0, 0);
    make.reject("SEQORDER_A_1", "out_of_range", "frame_count = 0",
                "A sequence header payload one byte short (40 bytes in version 1.0) whose frame_count is 0: the "
                "elements are checked one by one (clause 10.3), so frame_count's range (out_of_range) is found "
                "before time_scale runs past the payload (truncated); the payload's size is not checked first.",
                bytes_of(u), fox4, "the sequence_header payload's last byte removed and frame_count set to 0");
  }
  {
    Units u;
    u.head = units.head;
    u.units = {units.units[seq], Unit{uint8_t(UnitType::end_of_stream), {}}};
    make.reject("EOSFIRST_A_1", "unit_order", "end_of_stream before any mesh",
                "An end_of_stream unit right after the sequence header: no I-mesh precedes it (clause 7.4.2).",
                bytes_of(u), fox4, "the sequence_header unit followed by an end_of_stream unit");
    u.units[1].payload.push_back(0);
    make.reject("EOSFIRST_B_1", "trailing_data", "end_of_stream has a payload",
                "EOSFIRST_A_1 with a one-byte end_of_stream payload: trailing_data for the payload comes before "
                "unit_order (clause 10.3).",
                bytes_of(u), fox4, "the sequence_header unit followed by an end_of_stream unit with one zero byte");
  }
  {
    Units u;
    u.head = units.head;
    u.units = units.units;
    u.units.insert(u.units.begin(), Unit{6, {}});
    make.reject("UNITTYPE_A_1", "out_of_range", "is reserved",
                "A unit of the reserved unit_type 6, with a valid CRC, as the first unit: out_of_range for the "
                "reserved type comes before unit_order (clause 10.3), and the unit is not skipped.",
                bytes_of(u), fox4, "an empty unit of type 6 inserted before the sequence_header");
  }
  {
    Units u = units;
    Unit p = units.units[find(units, UnitType::p_mesh)];
    p.corrupt_crc = true;
    u.units.insert(u.units.begin() + std::ptrdiff_t(imesh), p);
    make.reject("UNITTYPE_B_1", "crc_mismatch", "unit is corrupt",
                "A p_mesh unit before the first i_mesh (as UNITORDER_A_1) with a CRC one off: the CRC is checked "
                "before the unit's type and order (clause 10.3).",
                bytes_of(u), fox4, "a copy of the first p_mesh unit, its CRC's lowest bit inverted, inserted before the i_mesh");
  }

  // ---- mesh times, indices and counts ----
  enc::EncoderConfig gom = paper();
  gom.gom_length = 4;
  const std::string fox8 = "samples/fox-walk frames 0-7 in groups of 4 (I-meshes 0 and 4), version 1.0, frame hashes";
  const Units gom_units = parse(build.encode(build.sample(8), gom, "errata GOM base"));
  {
    Units u = gom_units;
    std::vector<uint8_t>& p = u.units[find(u, UnitType::i_mesh, 1)].payload;
    put32(p, kMeshTime, get32(p, kMeshTime) - 1);
    make.reject("IMESHTIME_A_1", "out_of_range", "does not follow the previous mesh time",
                "The second I-mesh (mesh 4) with mesh_time 3, the mesh time of the P-mesh before it: not greater "
                "than the previous mesh time (clause 8.1.3), though greater than that of the previous I-mesh.",
                bytes_of(u), fox8, "mesh_time of the second i_mesh lowered by 1, CRC recomputed");
    put32(p, 0, get32(p, 0) + 1);
    for (size_t b = 0; b < 16; ++b) p[draco_at(0) + b] = 0xA5;
    make.reject("IMESHTIME_B_1", "intra_payload", "Draco header",
                "IMESHTIME_A_1 with mesh_index 5 and a garbage Draco header: the I-mesh's own checks (intra_payload) "
                "come before its mesh_index and mesh_time checks (out_of_range, clause 10.3), which are made "
                "after the I-mesh is decoded.",
                bytes_of(u), fox8,
                "the second i_mesh's mesh_time lowered by 1, mesh_index raised by 1, draco_data bytes 0-15 set to 0xA5, "
                "CRC recomputed");
  }
  {
    const std::vector<uint8_t> s = bytes_of(gom_units);
    make.reject("START_A_1", "out_of_range", "no I-mesh has a mesh_index",
                "Decoded with --start 5 (decode_args): no I-mesh has a mesh_index of 5 or more (the I-meshes are 0 "
                "and 4); found at the end of the stream (clause 8.1.4).",
                s, fox8, "none", "--start 5");
    Units u = gom_units;
    u.tail = {0, 0, 0, 0};
    make.reject("START_B_1", "trailing_data", "bytes after end_of_stream",
                "START_A_1 with four bytes after the end_of_stream unit: trailing_data, found in the unit loop, comes "
                "before the end-of-stream check for the start (clause 10.3).",
                bytes_of(u), fox8, "4 zero bytes appended", "--start 5");
  }
  {
    Units u = units;
    put32(u.units[seq].payload, 0, 3);
    expect("PCOUNT_A_1", bytes_of(u), plain, "out_of_range", "more meshes than frame_count");
    u.units[find(u, UnitType::p_mesh, 2)].payload.push_back(0);
    make.reject("PCOUNT_A_1", "trailing_data", "bytes after end_of_mesh_flag",
                "frame_count 3 for 4 meshes, and a zero byte after the last P-mesh's CABAC data: the P-mesh is "
                "parsed before its mesh_index is checked against frame_count (clause 10.3), so trailing_data comes "
                "first.",
                bytes_of(u), fox4, "frame_count set to 3, a zero byte appended to the third p_mesh payload, CRCs recomputed");
  }
  {
    Units u = units;
    put32(u.units[seq].payload, 0, 5);
    u.units.erase(u.units.begin() + std::ptrdiff_t(eos));
    make.reject("ENDORDER_A_1", "truncated", "without an end_of_stream unit",
                "frame_count 5 for 4 meshes, and no end_of_stream unit: the missing end_of_stream (truncated) is "
                "found before the number of meshes (out_of_range, clause 8.1.4).",
                bytes_of(u), fox4, "frame_count set to 5, the end_of_stream unit removed");
  }
  {
    Units u = units;
    put32(u.units[seq].payload, 0, 70000);
    expect("LEVEL_A_1", bytes_of(u), plain, "out_of_range", "frame_count is 70000");
    make.reject("LEVEL_A_1", "limit_exceeded", "exceeds the decoder's limit",
                "frame_count 70000 (for 4 meshes) decoded at level 1 (decode_args --level 1, MaxFrames 65536): "
                "refused as limit_exceeded right after frame_count is read (clauses 10.3, 10.4), before the number "
                "of meshes is found to differ (out_of_range). A decoder that does not support levels decodes at "
                "its own and reports out_of_range.",
                bytes_of(u), fox4, "frame_count set to 70000, CRC recomputed", "--level 1");
  }

  // ---- the stream header ----
  make.reject("MAGIC_B_1", "bad_magic", "stream_magic", "A stream of the 3 bytes \"D3M\": fewer than 4 bytes is "
              "bad_magic, not truncated (clause 10.3).",
              std::vector<uint8_t>(base.begin(), base.begin() + 3), fox4, "the first 3 bytes");
  {
    std::vector<uint8_t> s(base.begin(), base.begin() + 5);
    s[4] = 2;
    make.reject("HEADER_A_1", "truncated", "ends inside its header",
                "A stream of 5 bytes, \"D3MC\" and version_major 2: a stream of 4 or 5 bytes is truncated before "
                "its version is looked at (clause 10.3), not unsupported_version.",
                s, fox4, "the first 5 bytes, byte 4 (version_major) set to 2");
  }

  // ---- frame hashes ----
  {
    enc::EncoderConfig c = paper();
    c.frame_hash = false;
    make.reject("VERIFY_A_1", "hash_mismatch", "has no frame_hash unit",
                "A stream without frame_hash units decoded with --verify (decode_args): the first output frame has "
                "no frame_hash unit (clause 8.6.3).",
                build.encode(build.sample(4), c, "VERIFY_A_1"), "samples/fox-walk frames 0-3, version 1.0, no frame hashes",
                "none", "--verify");
  }
  {
    Units u = units;
    u.units.erase(u.units.begin() + std::ptrdiff_t(eos));
    u.units.erase(u.units.begin() + std::ptrdiff_t(imesh + 1));
    expect("VERIFY_B_1", bytes_of(u), plain, "truncated", "without an end_of_stream unit");
    make.reject("VERIFY_B_1", "hash_mismatch", "has no frame_hash unit",
                "The I-mesh's frame_hash unit and the end_of_stream unit removed, decoded with --verify: the missing "
                "frame_hash is found at the next mesh unit (clause 8.1.3), before the end of the stream is found "
                "missing (truncated).",
                bytes_of(u), fox4, "the first frame_hash unit and the end_of_stream unit removed", "--verify");
  }
  {
    Units u = units;
    u.units[imesh + 1].payload[0] ^= 0xFF;
    u.units.erase(u.units.begin() + std::ptrdiff_t(eos));
    dec::DecoderOptions unchecked;
    unchecked.check_hashes = false;
    expect("BADHASH_B_1", bytes_of(u), unchecked, "truncated", "without an end_of_stream unit");
    make.reject("BADHASH_B_1", "hash_mismatch", "frame_md5",
                "A frame_md5 of the I-mesh that does not match, and no end_of_stream unit, decoded with --verify: "
                "the mismatch is found at the frame_hash unit (clause 8.6.3), before the end of the stream is "
                "found missing (truncated).",
                bytes_of(u), fox4, "the first byte of the first frame_md5 inverted, the end_of_stream unit removed", "--verify");
  }
  return std::move(make.out);
}

}  // namespace d3dmc::conformance
